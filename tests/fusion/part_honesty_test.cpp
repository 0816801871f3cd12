// err_deg with the part's own figures: the mapping of a part's datasheet figures to the filter's
// parameters (`clino fuse --sensor PART`), the accelerometer's tilt variance against a Monte
// Carlo of drawn parts, the precedence --sensor < --params < --set (and --cal in err_deg), and
// RMS(real error) / RMS(err_deg) on every simulator profile (short records; the full table is
// bench/fusion_honesty.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "clino/host/calib/calibration_json.hpp"
#include "clino/host/errors.hpp"
#include "clino/host/fusion/part_params.hpp"
#include "clino/host/fusion/sim_honesty.hpp"
#include "fusion_support.hpp"
#include "support/clino_run.hpp"

namespace clino::fusion_test {
namespace {

using host::FusionParams;
using host::fusion_params_for_part;

constexpr double kRadPerDeg = kPi / 180.0;

bool has_note(const std::vector<std::string>& notes, const std::string& text) {
    for (const std::string& n : notes)
        if (n.find(text) != std::string::npos) return true;
    return false;
}

// The figures of data/sensors/ism330dhcx.json (typ), each mapped by hand.
TEST(FusionPartParams, MapsTheFiguresByTheirPhysics) {
    const host::PartFusionParams r = fusion_params_for_part("ISM330DHCX", FusionParams{});
    const FusionParams& p = r.params;
    EXPECT_DOUBLE_EQ(p.acc_noise_density_g_per_rthz, 60e-6);
    EXPECT_DOUBLE_EQ(p.acc_offset_sigma_g, 0.010);
    EXPECT_DOUBLE_EQ(p.acc_sensitivity_sigma, 0.02);
    EXPECT_DOUBLE_EQ(p.acc_cross_axis_sigma, 0.005);
    EXPECT_DOUBLE_EQ(p.acc_full_scale_g, 2.0);  // the smallest range >= 2 g, as clino simulate
    EXPECT_NEAR(p.gyro_full_scale_rads, 250 * kRadPerDeg, 1e-12);
    EXPECT_NEAR(p.gyro_noise_density_rads_per_rthz, 0.005 * kRadPerDeg, 1e-15);
    EXPECT_NEAR(p.gyro_bias_sigma_init_rads, 1.0 * kRadPerDeg, 1e-15);
    EXPECT_GE(p.gyro_bias_sigma_max_rads, p.gyro_bias_sigma_init_rads);
    EXPECT_NEAR(p.tempco_sigma_rads_per_degc, 0.005 * kRadPerDeg, 1e-15);
    // Bias instability 3 deg/h: the walk's Allan deviation K sqrt(tau / 3) is the flicker floor
    // 0.664 B at tau = 100 s.
    const double b_rads = 3.0 / 3600.0 * kRadPerDeg;
    EXPECT_NEAR(p.gyro_bias_walk_rads_per_rts * std::sqrt(100.0 / 3.0), 0.664 * b_rads, 1e-12);
    // No gyro scale figure: the rate-proportional noise keeps its default, and says so.
    EXPECT_EQ(p.gyro_scale_noise_per_rthz, FusionParams{}.gyro_scale_noise_per_rthz);
    EXPECT_TRUE(has_note(r.notes, "gives no gyro sensitivity tolerance")) << r.notes.size();
    EXPECT_EQ(DynamicInclinometer<double>::validate(p), FusionConfigError::kNone);
}

TEST(FusionPartParams, KeepsTheDefaultOfWhatThePartLacksAndSaysSo) {
    const FusionParams d;
    const host::PartFusionParams r = fusion_params_for_part("asm330lhh", d);
    EXPECT_DOUBLE_EQ(r.params.acc_noise_density_g_per_rthz, 60e-6);
    EXPECT_DOUBLE_EQ(r.params.acc_offset_sigma_g, d.acc_offset_sigma_g);
    EXPECT_DOUBLE_EQ(r.params.gyro_bias_sigma_init_rads, d.gyro_bias_sigma_init_rads);
    EXPECT_DOUBLE_EQ(r.params.gyro_bias_walk_rads_per_rts, d.gyro_bias_walk_rads_per_rts);
    for (const char* figure : {"zero-g offset", "sensitivity tolerance", "cross-axis sensitivity", "zero-rate level",
                               "bias instability", "zero-rate tempco"})
        EXPECT_TRUE(has_note(r.notes, std::string("ASM330LHH gives no ") + figure)) << figure;
    // The base is where the kept values come from.
    FusionParams base;
    base.acc_offset_sigma_g = 0.003;
    EXPECT_DOUBLE_EQ(fusion_params_for_part("asm330lhh", base).params.acc_offset_sigma_g, 0.003);
}

TEST(FusionPartParams, TheIdealPartHasNoOffsetAndTinyNoise) {
    const FusionParams p = fusion_params_for_part("Ideal", FusionParams{}).params;
    EXPECT_EQ(p.acc_offset_sigma_g, 0.0);
    EXPECT_EQ(p.acc_sensitivity_sigma, 0.0);
    EXPECT_EQ(p.acc_cross_axis_sigma, 0.0);
    EXPECT_LT(p.acc_noise_density_g_per_rthz, 10e-6);                  // below any MEMS part
    EXPECT_LT(p.gyro_noise_density_rads_per_rthz, 0.001 * kRadPerDeg);  // below any MEMS gyro
    EXPECT_EQ(p.acc_full_scale_g, 0.0);
    EXPECT_EQ(DynamicInclinometer<double>::validate(p), FusionConfigError::kNone);
}

TEST(FusionPartParams, APartFileAsClinoSimulateTakesIt) {
    const std::string dir = clino_test::temp_dir();
    std::ifstream in(std::string(CLINO_TEST_SENSOR_DIR) + "/ism330dhcx.json");
    nlohmann::json j;
    in >> j;
    j["part"] = "MYIMU";
    j["accelerometer"]["noise_density_ug_per_rthz"]["typ"] = 80;
    const std::string path = dir + "/myimu.json";
    std::ofstream(path) << j.dump(2);
    EXPECT_DOUBLE_EQ(fusion_params_for_part(path, FusionParams{}).params.acc_noise_density_g_per_rthz, 80e-6);
    // Same refusals and messages as clino simulate --sensor.
    for (const std::string& name : {std::string("nosuchpart"), dir + "/missing.json"}) {
        const clino_test::Result f = clino_test::run("fuse " + path + " --sensor " + name);
        const clino_test::Result s = clino_test::run("simulate --sensor " + name);
        EXPECT_EQ(f.status, 2) << name;
        EXPECT_EQ(s.status, 2) << name;
        EXPECT_EQ(f.err, s.err) << name;
        EXPECT_EQ(clino_test::count_lines(f.err), 1) << f.err;
    }
    // The part file is an input: -o naming it is refused and it stays as it was.
    const std::string before = clino_test::read_file(path);
    clino_test::write_file(dir + "/log.csv", "time_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_dps,gyr_y_dps,gyr_z_dps\n0,0,0,1,0,0,0\n");
    const clino_test::Result w = clino_test::run("fuse " + dir + "/log.csv --sensor " + path + " -o " + path);
    EXPECT_EQ(w.status, 2) << w.err;
    EXPECT_EQ(clino_test::read_file(path), before);
    std::remove((dir + "/log.csv").c_str());
    std::remove(path.c_str());
    ::rmdir(dir.c_str());
}

// The expected squared tilt of a drawn part's reading, by drawing parts: the reading
// (I + diag(e) + C) u + o of the true up u, its angle to u. Independent of the closed form.
double monte_carlo_tilt_var(const Vec3<double>& u, double so, double ss, double sc, std::mt19937_64& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    double sum = 0;
    const int draws = 40000;
    for (int k = 0; k < draws; ++k) {
        Vec3<double> r{};
        for (int i = 0; i < 3; ++i) {
            double v = (1 + ss * n(rng)) * u[i] + so * n(rng);
            for (int j = 0; j < 3; ++j)
                if (j != i) v += sc * n(rng) * u[j];
            r[i] = v;
        }
        const double a = angle_deg(r, u) / kDeg;
        sum += a * a;
    }
    return sum / draws;
}

TEST(FusionPartParams, AccelerometerTiltVarianceMatchesDrawnParts) {
    std::mt19937_64 rng(7);
    const double so = 0.01, ss = 0.02, sc = 0.005;
    DynamicInclinometerParams<double> p;
    p.acc_offset_sigma_g = so;
    p.acc_sensitivity_sigma = ss;
    p.acc_cross_axis_sigma = sc;
    DynamicInclinometer<double> f;
    ASSERT_EQ(f.configure(p), FusionConfigError::kNone);
    const Vec3<double> ups[] = {{0, 0, 1}, {std::sqrt(0.5), 0, std::sqrt(0.5)}, {0.48, -0.6, 0.64}, {-1, 0, 0}};
    for (const Vec3<double>& u : ups) {
        const double mc = monte_carlo_tilt_var(u, so, ss, sc, rng);
        // 40000 draws of a chi-square-like variable: 1 % of statistical scatter, plus the
        // second-order terms the closed form leaves out (~1e-4 relative).
        EXPECT_NEAR(f.accelerometer_tilt_variance_rad2(u) / mc, 1.0, 0.03) << u.x << " " << u.y << " " << u.z;
    }
    // A calibration's residuals replace the figures: offset_sigma_g and gain_sigma; the
    // couplings only when its matrix has off-diagonal terms.
    AccCalibration<double> c;
    c.offset_sigma_g = 0.001;
    c.gain_sigma = 0.002;
    f.set_calibration(c);
    const Vec3<double> u{0.48, -0.6, 0.64};
    const double n4 = std::pow(0.48, 4) + std::pow(0.6, 4) + std::pow(0.64, 4);
    EXPECT_NEAR(f.accelerometer_tilt_variance_rad2(u),
                2 * 0.001 * 0.001 + 0.002 * 0.002 * (1 - n4) + sc * sc * (1 + n4), 1e-15);
    c.gain.m[0][1] = 1e-3;
    f.set_calibration(c);
    EXPECT_NEAR(f.accelerometer_tilt_variance_rad2(u), 2 * 0.001 * 0.001 + 0.002 * 0.002 * 2, 1e-15);
}

// A resting log at level: at rest the filter's own tilt variance is tiny, so err_deg is the
// accelerometer's: sqrt(2 so^2 + 2 sc^2) at level (the gain error tilts nothing there).
TEST(FusionPartParams, PrecedenceSensorThenParamsThenSetAndTheCalibrationInErrDeg) {
    const std::string dir = clino_test::temp_dir();
    auto param = [](const std::string& json, const char* name) {
        return nlohmann::json::parse(json).at(name).get<double>();
    };
    clino_test::Result r = clino_test::run("fuse --print-params --sensor ism330dhcx");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_DOUBLE_EQ(param(r.out, "acc_noise_density_ug_per_rthz"), 60);
    EXPECT_NE(r.err.find("clino: note: ISM330DHCX gives no gyro sensitivity tolerance"), std::string::npos) << r.err;
    clino_test::write_file(dir + "/p.json", "{\"acc_noise_density_ug_per_rthz\": 100}");
    r = clino_test::run("fuse --print-params --sensor ism330dhcx --params " + dir + "/p.json");
    EXPECT_DOUBLE_EQ(param(r.out, "acc_noise_density_ug_per_rthz"), 100);
    EXPECT_DOUBLE_EQ(param(r.out, "acc_offset_sigma_g"), 0.01);  // the part's, not the file's
    r = clino_test::run("fuse --print-params --sensor ism330dhcx --params " + dir +
                        "/p.json --set acc_noise_density_ug_per_rthz=120");
    EXPECT_DOUBLE_EQ(param(r.out, "acc_noise_density_ug_per_rthz"), 120);

    TrajectoryParts parts;
    parts.attitude = host::sim::AttitudeTrack({}, {{20.0, {0, 0, 1}, 0.0, RateShape::kSmooth}});
    parts.duration_s = 20.0;
    const auto rec = simulate(parts, consumer_imu(100.0), 100.0, 5);
    std::ofstream log(dir + "/log.csv");
    log << "time_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_rads,gyr_y_rads,gyr_z_rads\n";
    char line[256];
    for (const auto& s : rec) {
        std::snprintf(line, sizeof line, "%.4f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f\n", s.truth.time_s, s.acc_g.x, s.acc_g.y,
                      s.acc_g.z, s.gyr_rads.x, s.gyr_rads.y, s.gyr_rads.z);
        log << line;
    }
    log.close();
    host::calib::Calibration c;
    c.axes = 3;
    c.model.offset_sigma_g = 0.001;
    c.model.gain_sigma = 0.002;
    host::calib::write_calibration_file(c, dir + "/imu.cal.json");
    auto last_err_deg = [](const std::string& out) {
        const std::string last = out.substr(out.rfind('\n', out.size() - 2) + 1);
        std::vector<std::string> f;
        std::string x;
        std::stringstream ls(last);
        while (std::getline(ls, x, ',')) f.push_back(x);
        return std::stod(f.at(16));
    };
    const double part_deg = std::sqrt(2 * 0.01 * 0.01 + 2 * 0.005 * 0.005) / kRadPerDeg;
    const double cal_deg = std::sqrt(2 * 0.001 * 0.001 + 2 * 0.005 * 0.005) / kRadPerDeg;
    r = clino_test::run("fuse " + dir + "/log.csv --sensor ism330dhcx");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NEAR(last_err_deg(r.out), part_deg, 0.02 * part_deg);
    r = clino_test::run("fuse " + dir + "/log.csv --sensor ism330dhcx --cal " + dir + "/imu.cal.json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NEAR(last_err_deg(r.out), cal_deg, 0.02 * cal_deg);
    // --set after --sensor: the offset figure replaced.
    r = clino_test::run("fuse " + dir + "/log.csv --sensor ism330dhcx --set acc_offset_sigma_g=0.001");
    EXPECT_NEAR(last_err_deg(r.out), cal_deg, 0.02 * cal_deg);
    for (const char* f : {"/log.csv", "/p.json", "/imu.cal.json"}) std::remove((dir + f).c_str());
    ::rmdir(dir.c_str());
}

// RMS(real tilt error) / RMS(err_deg) per simulator profile, with the part given to both the
// simulator and the filter; 60 s records. A drawn part is pooled over eight draws: one draw's
// offset is one sample of the spread err_deg describes, so its own ratio scatters as the
// chi distribution of |o_perp| does (half of the draws fall outside [0.67, 1.5] at rest).
TEST(FusionSimHonesty, ErrDegTracksTheRealErrorWithThePartsFigures) {
    const char* profiles[] = {"static", "random_rests", "rotations", "vibration_sine", "vibration_broadband", "vehicle"};
    for (const char* profile : profiles) {
        host::SimHonestyCase c;
        c.profile = profile;
        c.duration_s = 60;
        c.sensor = "ism330dhcx";
        const host::SimHonesty typical = host::run_sim_honesty(c, false).online;
        host::SimHonesty drawn;
        c.draw = true;
        for (std::uint64_t seed = 1; seed <= 8; ++seed) {
            c.seed = seed;
            drawn += host::run_sim_honesty(c, false).online;
        }
        RecordProperty(std::string(profile) + "_typical", std::to_string(typical.ratio()));
        RecordProperty(std::string(profile) + "_drawn", std::to_string(drawn.ratio()));
        EXPECT_GE(typical.ratio(), 0.67) << profile;
        EXPECT_LE(typical.ratio(), 1.5) << profile;
        EXPECT_GE(drawn.ratio(), 0.67) << profile;
        EXPECT_LE(drawn.ratio(), 1.5) << profile;
    }
}

}  // namespace
}  // namespace clino::fusion_test
