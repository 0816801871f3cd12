// clino tilt after a change of position and after an outlier row: err_deg from 3 s after the
// event on stays within +-30 % of the real scatter of theta_deg, computed by hand: 1 mg of
// white noise per axis times sqrt(the filter's variance ratio) (1/n for --window n, a / (2 - a)
// with a = 1 - exp(-2 pi fc / fs) for --lowpass), times 1 for three axes (equal noise) and
// 1 / cos(theta) for two (theta = asin(x) there), in degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace clino_cli_test;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRateHz = 100.0;
constexpr double kSigmaG = 1e-3;
constexpr int kEventRow = 1500;  // 15 s still before it, 10 s after

struct Up {
    double x, y, z;
};
Up up_of(double pitch_deg, double roll_deg) {
    const double p = pitch_deg * kPi / 180, r = roll_deg * kPi / 180;
    return {std::sin(p), std::cos(p) * std::sin(r), std::cos(p) * std::cos(r)};
}

// A log at rest at A that either turns to B from one row to the next (step) or has one
// outlier row (spike); two axes: no acc_z column.
std::string write_log(const std::string& dir, bool step, int axes, const Up& a, const Up& b) {
    const std::string path = dir + "/log.csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, axes == 3 ? "time_s,acc_x_g,acc_y_g,acc_z_g\n" : "time_s,acc_x_g,acc_y_g\n");
    std::mt19937_64 rng(91);
    std::normal_distribution<double> unit(0.0, 1.0);
    for (int k = 0; k < 2500; ++k) {
        Up u = step && k >= kEventRow ? b : a;
        if (!step && k == kEventRow) u = {u.x + 0.5, u.y - 0.3, u.z};
        const double x = u.x + kSigmaG * unit(rng), y = u.y + kSigmaG * unit(rng), z = u.z + kSigmaG * unit(rng);
        if (axes == 3)
            std::fprintf(f, "%.2f,%.9f,%.9f,%.9f\n", k / kRateHz, x, y, z);
        else
            std::fprintf(f, "%.2f,%.9f,%.9f\n", k / kRateHz, x, y);
    }
    std::fclose(f);
    return path;
}

// err_deg / real scatter over the rows from 3 s after the event: lowest and highest.
void expect_honest_after(const std::string& options, double ratio, bool step, int axes) {
    const Up a = up_of(10, 5);
    const Up b = step ? (axes == 3 ? up_of(-50, 120) : up_of(-40, 30)) : a;
    const std::string dir = temp_dir();
    const std::string log = write_log(dir, step, axes, a, b);
    const Result r = run("tilt '" + log + "' " + options);
    ::unlink(log.c_str());
    ::rmdir(dir.c_str());
    ASSERT_EQ(r.status, 0) << r.err;
    const double real_deg =
        kSigmaG * std::sqrt(ratio) / (axes == 3 ? 1.0 : std::sqrt(1 - b.x * b.x)) * 180 / kPi;
    std::istringstream s(r.out);
    std::string line;
    std::getline(s, line);  // header; err_deg is the 12th column
    double low = 1e300, high = 0;
    int row = 0, checked = 0;
    while (std::getline(s, line)) {
        const int k = row++;
        if (k < kEventRow + 300) continue;
        std::vector<std::string> fields;
        std::stringstream fs(line);
        for (std::string field; std::getline(fs, field, ',');) fields.push_back(field);
        ASSERT_GE(fields.size(), 12u) << line;
        const double q = std::stod(fields[11]) / real_deg;
        low = std::fmin(low, q);
        high = std::fmax(high, q);
        ++checked;
    }
    const std::string ctx = (step ? "step, " : "spike, ") + std::to_string(axes) + " axes, " + options;
    EXPECT_EQ(checked, 2500 - kEventRow - 300) << ctx;
    EXPECT_GT(low, 0.7) << ctx;
    EXPECT_LT(high, 1.3) << ctx;
}

double lowpass_ratio(double fc) {
    const double a = 1 - std::exp(-2 * kPi * fc / kRateHz);
    return a / (2 - a);
}

TEST(TiltErrRecovery, AfterAChangeOfPosition) {
    for (const int axes : {3, 2}) {
        expect_honest_after("", 1.0 / 16, true, axes);
        expect_honest_after("--window 1", 1.0, true, axes);
        expect_honest_after("--window 64", 1.0 / 64, true, axes);
        expect_honest_after("--lowpass 1", lowpass_ratio(1), true, axes);
    }
}

TEST(TiltErrRecovery, AfterAnOutlierRow) {
    for (const int axes : {3, 2}) {
        expect_honest_after("", 1.0 / 16, false, axes);
        expect_honest_after("--lowpass 0.5", lowpass_ratio(0.5), false, axes);
    }
}

}  // namespace
