// Speed aiding through the command line: the simulator's speed columns (rate, noise, dropouts,
// slip, their own random stream) and `clino fuse` reading them (the default column, a named
// one, km/h, the vehicle axis, the refusals). Errors against the simulator's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/clino_run.hpp"

namespace {

using clino_test::run;

// A CSV file as columns of numbers (an empty field is NaN).
struct Table {
    std::vector<std::string> names;
    std::map<std::string, std::vector<double>> col;
    const std::vector<double>& operator[](const std::string& n) const { return col.at(n); }
    bool has(const std::string& n) const { return col.count(n) > 0; }
};

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
}

Table read_table(const std::string& path) {
    std::stringstream in(clino_test::read_file(path));
    Table t;
    std::string line;
    std::getline(in, line);
    t.names = split(line);
    for (const std::string& n : t.names) t.col[n];
    while (std::getline(in, line)) {
        const std::vector<std::string> f = split(line);
        for (std::size_t i = 0; i < t.names.size(); ++i)
            t.col[t.names[i]].push_back(i < f.size() && !f[i].empty() ? std::stod(f[i]) : std::nan(""));
    }
    return t;
}

// RMS angle between the true and the estimated up vectors, degrees.
double rms_error_deg(const Table& truth, const Table& est) {
    double s = 0;
    long n = 0;
    for (std::size_t i = 0; i < est["up_x"].size(); ++i) {
        const double c = truth["true_up_x"][i] * est["up_x"][i] + truth["true_up_y"][i] * est["up_y"][i] +
                         truth["true_up_z"][i] * est["up_z"][i];
        if (std::isnan(c)) continue;
        const double e = std::acos(std::fmin(1.0, c)) * 180.0 / 3.14159265358979323846;
        s += e * e;
        ++n;
    }
    return std::sqrt(s / static_cast<double>(n));
}

// The file with one header name replaced (the values unchanged, or scaled).
void rename_column(const std::string& from, const std::string& to, const std::string& old_name,
                   const std::string& new_name, double scale = 1.0) {
    std::stringstream in(clino_test::read_file(from));
    std::string line, out;
    std::getline(in, line);
    std::vector<std::string> h = split(line);
    std::size_t k = 0;
    for (std::size_t i = 0; i < h.size(); ++i)
        if (h[i] == old_name) k = i;
    for (std::size_t i = 0; i < h.size(); ++i) out += (i ? "," : "") + (i == k ? new_name : h[i]);
    out += "\n";
    while (std::getline(in, line)) {
        std::vector<std::string> f = split(line);
        if (scale != 1.0 && !f[k].empty()) {
            std::ostringstream v;
            v.precision(12);
            v << std::stod(f[k]) * scale;
            f[k] = v.str();
        }
        for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
        out += "\n";
    }
    clino_test::write_file(to, out);
}

TEST(SpeedCli, TheSimulatorWritesTheSpeedAtItsRateWithItsNoiseDropoutsAndSlip) {
    const std::string dir = clino_test::temp_dir();
    const std::string base = "simulate --profile vehicle --duration 120 --seed 4 ";
    ASSERT_EQ(run(base + "--speed-noise 0.2 --speed-rate 25 --speed-dropout 20:5,90:1 --speed-slip 40:10:1.5 -o " +
                  dir + "/a.csv").status, 0);
    ASSERT_EQ(run(base + "-o " + dir + "/b.csv").status, 0);
    const Table a = read_table(dir + "/a.csv"), b = read_table(dir + "/b.csv");
    ASSERT_GE(a.names.size(), 3u);
    EXPECT_EQ(a.names[a.names.size() - 3], "speed_mps");
    EXPECT_EQ(a.names[a.names.size() - 2], "true_speed_mps");
    EXPECT_EQ(a.names.back(), "moving");
    // 12000 rows at 100 Hz: a reading every 4 rows, none in the 6 s of dropouts.
    long readings = 0, in_dropout = 0;
    double sum = 0, sum2 = 0, slip_sum = 0;
    long n = 0, n_slip = 0;
    for (std::size_t i = 0; i < a["time_s"].size(); ++i) {
        const double t = a["time_s"][i], v = a["speed_mps"][i], truth = a["true_speed_mps"][i];
        if (std::isnan(v)) continue;
        ++readings;
        EXPECT_EQ(i % 4, 0u) << "row " << i;
        if ((t >= 20 && t < 25) || (t >= 90 && t < 91)) ++in_dropout;
        if (t >= 40 && t < 50) {
            slip_sum += v - 1.5 * truth;
            ++n_slip;
        } else {
            sum += v - truth;
            sum2 += (v - truth) * (v - truth);
            ++n;
        }
    }
    EXPECT_EQ(readings, 3000 - 150);
    EXPECT_EQ(in_dropout, 0);
    const double mean = sum / static_cast<double>(n);
    const double sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
    // 4 standard errors: 0.2 / sqrt(n) for the mean, 0.2 / sqrt(2 n) for the deviation.
    EXPECT_NEAR(mean, 0.0, 4 * 0.2 / std::sqrt(static_cast<double>(n)));
    EXPECT_NEAR(sd, 0.2, 4 * 0.2 / std::sqrt(2.0 * static_cast<double>(n)));
    EXPECT_NEAR(slip_sum / static_cast<double>(n_slip), 0.0, 4 * 0.2 / std::sqrt(static_cast<double>(n_slip)));
    // The speed has its own random stream: every other column is the same without the options.
    for (const std::string& c : b.names) {
        if (c == "speed_mps") continue;
        EXPECT_EQ(a[c], b[c]) << c;
    }
    // A profile without a vehicle has no speed columns, and ignores the speed options (at an
    // ODR below the default speed rate, too).
    ASSERT_EQ(run("simulate --profile static --duration 1 --odr 10 -o " + dir + "/s.csv").status, 0);
    EXPECT_FALSE(read_table(dir + "/s.csv").has("speed_mps"));
    // Below 20 Hz the default speed rate is the ODR: a reading in every row.
    ASSERT_EQ(run("simulate --profile vehicle --duration 5 --odr 10 -o " + dir + "/v10.csv").status, 0);
    for (double v : read_table(dir + "/v10.csv")["speed_mps"]) EXPECT_FALSE(std::isnan(v));
    // Bad options: one line, status 2.
    for (const std::string bad : {"--speed-rate 200", "--speed-rate 0", "--speed-noise -1", "--speed-dropout 5",
                                  "--speed-slip 1:2", "--speed-slip 1:-2:1", "--speed-slip 1:2:-1"}) {
        const auto r = run(base + bad + " -o " + dir + "/x.csv");
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_EQ(clino_test::count_lines(r.err), 1) << bad << ": " << r.err;
        EXPECT_FALSE(clino_test::exists(dir + "/x.csv")) << bad;
    }
    std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(SpeedCli, FuseTakesTheSpeedColumn) {
    const std::string dir = clino_test::temp_dir();
    ASSERT_EQ(run("simulate --profile vehicle --seed 3 -o " + dir + "/v.csv").status, 0);
    const Table truth = read_table(dir + "/v.csv");
    auto fused = [&](const std::string& input, const std::string& options) {
        const auto r = run("fuse " + dir + "/" + input + " " + options + " -o " + dir + "/f.csv");
        EXPECT_EQ(r.status, 0) << options << ": " << r.err;
        return read_table(dir + "/f.csv");
    };
    const double aided = rms_error_deg(truth, fused("v.csv", ""));
    EXPECT_LE(aided, 0.15);
    // The same file with the speed column under another name: unaided unless named.
    rename_column(dir + "/v.csv", dir + "/odo.csv", "speed_mps", "odometer");
    const double unaided = rms_error_deg(truth, fused("odo.csv", ""));
    EXPECT_LE(unaided, 0.35);
    EXPECT_GT(unaided, aided);
    EXPECT_NEAR(rms_error_deg(truth, fused("odo.csv", "--speed-col odometer --speed-unit mps")), aided, 1e-9);
    EXPECT_LE(rms_error_deg(truth, fused("v.csv", "--speed-col true_speed_mps")), 0.15);
    // km/h, from the name's suffix.
    rename_column(dir + "/v.csv", dir + "/kmh.csv", "speed_mps", "speed_kmh", 3.6);
    EXPECT_NEAR(rms_error_deg(truth, fused("kmh.csv", "")), aided, 1e-3);
    // The wrong axis: the speeds disagree with the accelerometer and are rejected, flagged 512.
    const Table wrong = fused("v.csv", "--speed-axis -x");
    long flagged = 0;
    for (double f : wrong["flags"]) flagged += (static_cast<long>(f) & 512) != 0;
    EXPECT_GT(flagged, 1000);
    EXPECT_NEAR(rms_error_deg(truth, fused("v.csv", "--speed-axis +x")), aided, 1e-9);
    for (const std::string bad : {"--speed-axis x+", "--speed-axis w", "--speed-col nope",
                                  "--speed-unit mph", "--set speed_axis_x=0"}) {
        const auto r = run("fuse " + dir + "/v.csv " + bad + " -o " + dir + "/x.csv");
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_EQ(clino_test::count_lines(r.err), 1) << bad << ": " << r.err;
        EXPECT_FALSE(clino_test::exists(dir + "/x.csv")) << bad;
    }
    std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
