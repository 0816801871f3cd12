// `clino fuse --float` on a log whose time stamps start 30 days in (a device that has run for a
// month at 1 kHz): a float holds such a stamp to 0.25 s, so the step must not come from float
// stamps. The run must match the same samples stamped from zero, and the double run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "clino/host/fusion/fuse_csv.hpp"
#include "fusion_support.hpp"

namespace clino::fusion_test {
namespace {

namespace fs = std::filesystem;

constexpr double kThirtyDays_s = 30.0 * 86400.0;

struct Scratch {
    fs::path path;
    Scratch() {
        char tmpl[] = "/tmp/clino-longlog-XXXXXX";
        path = mkdtemp(tmpl);
    }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

void write_log(const std::vector<SimulatedSample>& rec, double t0_s, const std::string& path) {
    std::ofstream out(path);
    out << "time_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_rads,gyr_y_rads,gyr_z_rads\n";
    char line[256];
    for (const auto& r : rec) {
        // Microseconds: 13 significant digits at 30 days, as a logger writes them.
        std::snprintf(line, sizeof line, "%.6f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f\n", t0_s + r.truth.time_s, r.acc_g.x,
                      r.acc_g.y, r.acc_g.z, r.gyr_rads.x, r.gyr_rads.y, r.gyr_rads.z);
        out << line;
    }
}

struct Result {
    host::FuseCsvSummary summary;
    std::vector<Vec3<double>> up;
};

Result fuse(const std::string& in, const std::string& out, bool single) {
    host::FuseCsvOptions o;
    o.input = in;
    o.output = out;
    o.single_precision = single;
    Result r;
    r.summary = host::run_fuse_csv(o);
    std::ifstream f(out);
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
        std::stringstream ss(line);
        std::string x;
        std::vector<double> v;
        while (std::getline(ss, x, ',')) v.push_back(x.empty() ? std::nan("") : std::stod(x));
        r.up.push_back({v[5], v[6], v[7]});
    }
    return r;
}

TEST(FusionLongLog, FloatThirtyDaysInBehavesLikeTheFirstMinute) {
    // 20 s at 1 kHz: rest, turns, rest.
    const auto rec = simulate(turning(4.0, 4, 90.0, 2.0, 0.5, 4.0), consumer_imu(1000.0), 1000.0, 41);
    Scratch dir;
    write_log(rec, 0.0, dir / "start.csv");
    write_log(rec, kThirtyDays_s, dir / "month.csv");
    const Result start = fuse(dir / "start.csv", dir / "start_out.csv", true);
    const Result month = fuse(dir / "month.csv", dir / "month_out.csv", true);
    const Result dbl = fuse(dir / "month.csv", dir / "dbl_out.csv", false);
    ASSERT_EQ(start.up.size(), rec.size());
    ASSERT_EQ(month.up.size(), rec.size());
    EXPECT_EQ(start.summary.invalid_rows, 0);
    EXPECT_EQ(month.summary.invalid_rows, 0);
    EXPECT_EQ(month.summary.reinitialised, 1);
    double worst_vs_start = 0, worst_vs_double = 0, worst_truth = 0;
    for (std::size_t i = 0; i < rec.size(); ++i) {
        worst_vs_start = std::fmax(worst_vs_start, angle_deg(start.up[i], month.up[i]));
        worst_vs_double = std::fmax(worst_vs_double, angle_deg(dbl.up[i], month.up[i]));
        if (rec[i].truth.time_s > 2.0) worst_truth = std::fmax(worst_truth, angle_deg(rec[i].truth.up_sensor, month.up[i]));
    }
    RecordProperty("worst_vs_start_deg", std::to_string(worst_vs_start));
    RecordProperty("worst_vs_double_deg", std::to_string(worst_vs_double));
    // Float rounding of the same steps (a step of 1 ms is the same float either way to 1e-7 of
    // it): the runs differ by float noise only, far below the filter's error.
    EXPECT_LT(worst_vs_start, 0.02);
    EXPECT_LT(worst_vs_double, 0.05);
    EXPECT_LT(worst_truth, 2.0);
}

}  // namespace
}  // namespace clino::fusion_test
