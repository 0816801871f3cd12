// Golden tests of `clino fuse` against truth: a device at rest at a known tilt (pitch -10 deg,
// roll 20 deg), then turning about its own x axis at 30 deg/s for 3 s (roll 20 -> 110 deg, past
// the horizon), then at rest again; 100 Hz, noise-free, bias-free. The test writes the input and
// the expected output from the closed form below, not from an earlier run of the program:
//
//   up(t)   = (sin th0, cos th0 sin phi(t), cos th0 cos phi(t)),  phi(t) = phi0 + w clamp(t - 2, 0, 3)
//             (a turn about sensor x by a turns the fixed up vector by -a in the sensor frame,
//             which adds a to roll = atan2(up_y, up_z));
//   readings: the gyro the mean rate over the step before the stamp, the accelerometer up at
//             the middle of that step, the instant the gyro reading describes (one digital
//             chain: the filter compares the accelerometer with that instant, docs/fusion.md;
//             after the skipped row the step is two rows long);
//   output  = the attitude led by (gyro_delay_periods - 1/2) steps at the row's rate
//             (docs/fusion.md: q_out = q exp(w (delay - 1/2) dt)): roll phi(t) + (d - 1/2) dt w;
//             offline at the rate the rows after it read (for d = 1: 1/4 of the row's and 3/4
//             of the next row's, the mean rate over the lead);
//   q       = q_first * (cos(a/2), sin(a/2), 0, 0), a = the roll turned since the first row (the
//             heading of q is arbitrary, so q is checked relative to the first row, and through
//             its third row, which must be the up columns);
//   lin     = the accelerometer reading minus the output's up; bias 0; pitch th0.
//
// Data consistent to 10 digits leave the filter nothing to correct, so its output is exact to
// the printed digits; the lead (0.15 deg during the turn) is 750 times the tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace clino_cli_test;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kPitch0 = -10.0 * kDeg;
constexpr double kRoll0 = 20.0 * kDeg;
constexpr double kRate = 30.0 * kDeg;  // rad/s about sensor x
constexpr double kTurnStart = 2.0, kTurnEnd = 5.0;
constexpr double kRateHz = 100.0;
constexpr int kRows = 701;          // t = 0 .. 7 s
constexpr int kNoGyroRow = 0;       // empty gyro field: no estimate yet (flags 1 + 256)
constexpr int kSkippedRow = 350;    // empty acc_x in the turn: skipped, the estimate held (flag 1)

double time_of(int k) { return k / kRateHz; }
// The instant the accelerometer of row k describes: the middle of the step since the row before
// the filter takes (two rows after the skipped one).
double acc_time_of(int k) { return time_of(k) - (k == kSkippedRow + 1 ? 1.0 : 0.5) / kRateHz; }
double roll_of(double t) { return kRoll0 + kRate * std::fmin(std::fmax(t - kTurnStart, 0.0), kTurnEnd - kTurnStart); }
// The gyro reading at a row: the mean rate over the step before its time stamp.
double rate_of(double t) { return t > kTurnStart + 1e-9 && t <= kTurnEnd + 1e-9 ? kRate : 0.0; }
struct V3 {
    double x, y, z;
};
V3 up_of(double roll) {
    return {std::sin(kPitch0), std::cos(kPitch0) * std::sin(roll), std::cos(kPitch0) * std::cos(roll)};
}

// The input in one of two spellings: BROAD's (time_s, m/s^2, rad/s) or named columns in ms, mg
// and deg/s with a text column.
enum class Spelling { kBroad, kNamedMgDps };

std::string input_csv(Spelling spelling) {
    std::string s = spelling == Spelling::kBroad
                        ? "time_s,acc_x_mps2,acc_y_mps2,acc_z_mps2,gyr_x_rads,gyr_y_rads,gyr_z_rads,moving\n"
                        : "t,ax,ay,az,wx,wy,wz,note\n";
    const double acc_unit = spelling == Spelling::kBroad ? 1.0 / 9.80665 : 1e-3;  // g per unit
    const double gyr_unit = spelling == Spelling::kBroad ? 1.0 : kDeg;           // rad/s per unit
    char line[512];
    for (int k = 0; k < kRows; ++k) {
        const double t = time_of(k);
        const V3 a = up_of(roll_of(acc_time_of(k)));
        char acc_x[64];
        std::snprintf(acc_x, sizeof acc_x, "%.10g", a.x / acc_unit);
        char gyr_x[64];
        std::snprintf(gyr_x, sizeof gyr_x, "%.10g", rate_of(t) / gyr_unit);
        std::snprintf(line, sizeof line, "%.10g,%s,%.10g,%.10g,%s,0,0,%s\n",
                      spelling == Spelling::kBroad ? t : 1000.0 * t, k == kSkippedRow ? "" : acc_x,
                      a.y / acc_unit, a.z / acc_unit, k == kNoGyroRow ? "" : gyr_x,
                      spelling == Spelling::kBroad ? (rate_of(t) > 0 ? "1" : "0") : "some text");
        s += line;
    }
    return s;
}

std::string column_flags(Spelling spelling) {
    return spelling == Spelling::kBroad ? ""
                                        : " --time-col t --time-unit ms --acc-cols ax,ay,az --acc-unit mg "
                                          "--gyr-cols wx,wy,wz --gyr-unit dps";
}

std::vector<std::vector<std::string>> split_csv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::string::size_type start = 0;
    while (start < text.size()) {
        auto end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(start, end - start);
        std::vector<std::string> fields;
        std::string::size_type f = 0;
        for (;;) {
            const auto comma = line.find(',', f);
            fields.push_back(line.substr(f, comma == std::string::npos ? std::string::npos : comma - f));
            if (comma == std::string::npos) break;
            f = comma + 1;
        }
        rows.push_back(fields);
        start = end + 1;
    }
    return rows;
}

double num(const std::string& s) {
    EXPECT_FALSE(s.empty());
    return std::strtod(s.c_str(), nullptr);
}

struct Tolerance {
    double deg;   // roll, pitch
    double unit;  // up, lin (g), quaternion components
};
constexpr Tolerance kDouble{2e-4, 2e-6};  // 7 printed digits (measured: 3e-14 deg, 5e-8)
constexpr Tolerance kSingle{1e-3, 2e-5};  // measured: 1.1e-4 deg, 1.9e-6

enum Col { kTime, kQw, kQx, kQy, kQz, kUpX, kUpY, kUpZ, kRoll, kPitch, kLinX, kLinY, kLinZ, kBiasX, kBiasY, kBiasZ, kErr, kFlags };

// Checks every row of an output against the closed form, for a gyro delay of `delay` periods.
void expect_truth(const std::string& out, double delay, Tolerance tol, bool offline = false) {
    const auto rows = split_csv(out);
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRows + 1));
    ASSERT_EQ(rows[0].size(), 18u);
    EXPECT_EQ(out.substr(0, out.find('\n')),
              "time_s,qw,qx,qy,qz,up_x,up_y,up_z,roll_deg,pitch_deg,lin_x_g,lin_y_g,lin_z_g,bias_x_dps,bias_y_dps,"
              "bias_z_dps,err_deg,flags");
    // Row 0: gyro field empty, nothing estimated yet: time, 16 empty fields, flags 1 + 256.
    {
        const auto& r = rows[1];
        ASSERT_EQ(r.size(), 18u);
        EXPECT_EQ(num(r[kTime]), 0.0);
        for (int c = kQw; c <= kErr; ++c) EXPECT_TRUE(r[static_cast<std::size_t>(c)].empty()) << c;
        EXPECT_EQ(r[kFlags], "257");
    }
    double q_first[4] = {0, 0, 0, 0};
    double last_valid_t = 0;
    double previous_roll = 0;
    for (int k = 1; k < kRows; ++k) {
        SCOPED_TRACE("row " + std::to_string(k) + " (t = " + std::to_string(time_of(k)) + " s)");
        const auto& r = rows[static_cast<std::size_t>(k) + 1];
        ASSERT_EQ(r.size(), 18u);
        const double t = time_of(k);
        EXPECT_NEAR(num(r[kTime]), t, 1e-12);
        const int flags = std::stoi(r[kFlags]);
        double roll_out;  // the expected output roll, rad
        if (k == kSkippedRow) {
            EXPECT_EQ(flags, 1);  // skipped: the estimate of the row before, unchanged
            roll_out = previous_roll;
        } else {
            // The first estimate has no rate yet, hence no lead.
            // Offline (delay 1): the rate of the lead from this row and the next, when the next
            // is a valid row.
            const bool next_valid = k + 1 < kRows && k + 1 != kSkippedRow;
            const double w = offline && next_valid ? 0.25 * rate_of(t) + 0.75 * rate_of(time_of(k + 1)) : rate_of(t);
            const double lead = k == 1 ? 0.0 : (delay - 0.5) * (t - last_valid_t) * w;
            roll_out = roll_of(t) + lead;
            last_valid_t = t;
        }
        previous_roll = roll_out;
        const V3 up = up_of(roll_out);
        const V3 reading = up_of(roll_of(acc_time_of(k == kSkippedRow ? k - 1 : k)));
        EXPECT_NEAR(num(r[kUpX]), up.x, tol.unit);
        EXPECT_NEAR(num(r[kUpY]), up.y, tol.unit);
        EXPECT_NEAR(num(r[kUpZ]), up.z, tol.unit);
        EXPECT_NEAR(num(r[kPitch]), kPitch0 / kDeg, tol.deg);
        const double roll_deg = std::remainder(roll_out / kDeg, 360.0);  // (-180, 180]
        EXPECT_NEAR(num(r[kRoll]), roll_deg, tol.deg);
        EXPECT_NEAR(num(r[kLinX]), reading.x - up.x, tol.unit);
        EXPECT_NEAR(num(r[kLinY]), reading.y - up.y, tol.unit);
        EXPECT_NEAR(num(r[kLinZ]), reading.z - up.z, tol.unit);
        for (int c = kBiasX; c <= kBiasZ; ++c) EXPECT_NEAR(num(r[static_cast<std::size_t>(c)]), 0.0, 1e-4) << c;
        // err_deg: at least the accelerometer offset's share, 0.005 g on both horizontal axes.
        const double err = num(r[kErr]);
        EXPECT_TRUE(std::isfinite(err));
        EXPECT_GE(err, std::sqrt(2.0) * 0.005 / kDeg * 0.999);
        // The quaternion: unit length, its third row is the up vector (docs/conventions.md), and
        // relative to the first estimate it is the turn about sensor x.
        const double q[4] = {num(r[kQw]), num(r[kQx]), num(r[kQy]), num(r[kQz])};
        EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 2 * tol.unit);
        EXPECT_NEAR(2 * (q[1] * q[3] - q[0] * q[2]), up.x, 2 * tol.unit);
        EXPECT_NEAR(2 * (q[2] * q[3] + q[0] * q[1]), up.y, 2 * tol.unit);
        EXPECT_NEAR(1 - 2 * (q[1] * q[1] + q[2] * q[2]), up.z, 2 * tol.unit);
        if (k == 1) {
            for (int i = 0; i < 4; ++i) q_first[i] = q[i];
        } else {
            // conj(q_first) * q, Hamilton product.
            const double* a = q_first;
            const double rel[4] = {a[0] * q[0] + a[1] * q[1] + a[2] * q[2] + a[3] * q[3],
                                   a[0] * q[1] - a[1] * q[0] - a[2] * q[3] + a[3] * q[2],
                                   a[0] * q[2] + a[1] * q[3] - a[2] * q[0] - a[3] * q[1],
                                   a[0] * q[3] - a[1] * q[2] + a[2] * q[1] - a[3] * q[0]};
            const double half = 0.5 * (roll_out - kRoll0);
            const double sign = rel[0] * std::cos(half) + rel[1] * std::sin(half) >= 0 ? 1.0 : -1.0;
            EXPECT_NEAR(sign * rel[0], std::cos(half), 4 * tol.unit);
            EXPECT_NEAR(sign * rel[1], std::sin(half), 4 * tol.unit);
            EXPECT_NEAR(rel[2], 0.0, 4 * tol.unit);
            EXPECT_NEAR(rel[3], 0.0, 4 * tol.unit);
        }
        // Flags: 64 on the first estimate; rest (8) once the device has been still for
        // rest_min_duration_s = 1.5 s, never while turning; nothing else.
        if (k == kSkippedRow) continue;
        if (k == 1) {
            EXPECT_EQ(flags, 64);
            continue;
        }
        EXPECT_EQ(flags & ~8, 0);
        const bool turning = rate_of(t) > 0;
        const double still_since = t <= kTurnEnd ? time_of(1) : kTurnEnd;
        if (turning || t - still_since < 1.4) {
            EXPECT_EQ(flags & 8, 0);
        } else if (t - still_since > 1.6) {
            EXPECT_EQ(flags & 8, 8);
        }
    }
}

// The input written to a scratch folder, removed with it.
struct InputFile {
    std::string dir = temp_dir();
    std::string path;
    explicit InputFile(Spelling spelling) : path(dir + "/imu.csv") { write_file(path, input_csv(spelling)); }
    ~InputFile() {
        for (const std::string& n : list_dir(dir)) ::unlink((dir + "/" + n).c_str());
        ::rmdir(dir.c_str());
    }
};

TEST(GoldenFuse, RestThenATurnAboutXMatchesTheClosedForm) {
    InputFile in(Spelling::kBroad);
    const Result r = run("fuse '" + in.path + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    expect_truth(r.out, 1.0, kDouble);
}

TEST(GoldenFuse, WithoutTheGyroLeadTheOutputIsAtTheTimeStamp) {
    InputFile in(Spelling::kBroad);
    const Result r = run("fuse '" + in.path + "' --set gyro_delay_periods=0.5");
    ASSERT_EQ(r.status, 0) << r.err;
    expect_truth(r.out, 0.5, kDouble);
}

TEST(GoldenFuse, NamedColumnsInMsMgAndDpsGiveTheSameAttitude) {
    InputFile in(Spelling::kNamedMgDps);
    const Result r = run("fuse '" + in.path + "'" + column_flags(Spelling::kNamedMgDps));
    ASSERT_EQ(r.status, 0) << r.err;
    expect_truth(r.out, 1.0, kDouble);
}

TEST(GoldenFuse, OfflineSmootherMatchesTheClosedForm) {
    InputFile in(Spelling::kBroad);
    const Result r = run("fuse '" + in.path + "' --offline");
    ASSERT_EQ(r.status, 0) << r.err;
    expect_truth(r.out, 1.0, kDouble, true);
}

TEST(GoldenFuse, SinglePrecisionMatchesTheClosedFormWithinFloatResolution) {
    InputFile in(Spelling::kBroad);
    const Result r = run("fuse '" + in.path + "' --float");
    ASSERT_EQ(r.status, 0) << r.err;
    expect_truth(r.out, 1.0, kSingle);
}

TEST(GoldenFuse, StandardInputAndOutputFileGiveTheSameBytes) {
    InputFile in(Spelling::kBroad);
    const Result piped = run("fuse - < '" + in.path + "'");
    ASSERT_EQ(piped.status, 0) << piped.err;
    const std::string out = in.dir + "/attitude.csv";
    const Result to_file = run("fuse '" + in.path + "' -o '" + out + "'");
    ASSERT_EQ(to_file.status, 0) << to_file.err;
    EXPECT_TRUE(to_file.out.empty());
    EXPECT_EQ(read_file(out), piped.out);
    const std::vector<std::string> names = list_dir(in.dir);
    EXPECT_EQ(names.size(), 2u);  // imu.csv and attitude.csv: no temporary file left
    expect_truth(piped.out, 1.0, kDouble);
}

}  // namespace
