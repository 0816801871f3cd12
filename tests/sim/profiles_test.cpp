// The motion profiles: truth consistent with itself (quaternion, up vector, rate, lever-arm
// acceleration, the core's tilt formulas), profile timing, the moving flag, reproducibility.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "clino/host/errors.hpp"
#include "clino/host/sim/profiles.hpp"
#include "clino/host/sim/quaternion.hpp"
#include "clino/host/sim/simulate_csv.hpp"
#include "clino/scalar_traits.hpp"
#include "clino/tilt.hpp"
#include "sim_support.hpp"

namespace clino::host::sim {
namespace {


constexpr double kDeg = kRadPerDeg<double>;
constexpr double kG = kStandardGravity_mps2;

// The true states at `rate_hz` over a profile, evaluated as the simulator does.
std::vector<TrueState> states(const std::string& name, const ProfileParams& p, double rate_hz, std::uint64_t seed = 1) {
    Trajectory t(make_profile(name, p, seed));
    t.start(rate_hz, 99);
    std::vector<TrueState> out;
    const long n = std::lround(t.duration_s() * rate_hz);
    for (long k = 0; k < n; ++k) out.push_back(t.at(static_cast<double>(k) / rate_hz));
    return out;
}

// True when a segment of the attitude track starts within (t0, t1]: differences across it
// see the jump of the angular acceleration's derivative, not an error of the truth.
bool spans_boundary(const Trajectory& t, double t0, double t1) {
    for (double b : t.parts().attitude.start_times_s())
        if (b > t0 && b <= t1) return true;
    return false;
}

const char* const kMotionProfiles[] = {"static",   "sweep",     "rolling4", "six_position", "random_rests",
                                       "vehicle",  "rotations", "vibration_sine"};

TEST(ProfileTruth, QuaternionUpVectorAndAnglesAgree) {
    for (const char* name : kMotionProfiles) {
        ProfileParams p;
        p.duration_s = 120.0;
        for (const TrueState& s : states(name, p, 500.0)) {
            const Quat& q = s.q_earth_from_sensor;
            ASSERT_NEAR(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1.0, 1e-12) << name;
            // up = R(q)^T e_z, and the vertical of the Earth frame is where it points.
            const Vec3<double> up = rotate_inverse(q, {0, 0, 1});
            ASSERT_NEAR(norm(up - s.up_sensor), 0.0, 1e-12) << name << " t " << s.time_s;
            const Vec3<double> back = rotate(q, s.up_sensor);
            ASSERT_NEAR(back.z, 1.0, 1e-12) << name;
        }
    }
}

TEST(ProfileTruth, RateIsTheDerivativeOfTheOrientation) {
    // omega (sensor frame) = 2 vec(q* dq/dt), by central differences at 10 kHz (error
    // about dt^2 / 6 x the angular jerk: 1e-6 rad/s for the fastest turns here).
    for (const char* name : {"sweep", "rolling4", "six_position", "random_rests", "vehicle", "rotations"}) {
        ProfileParams p;
        p.duration_s = 40.0;
        const double rate = 10000.0;
        const std::vector<TrueState> s = states(name, p, rate);
        double worst = 0;
        for (std::size_t k = 1; k + 1 < s.size(); k += 7) {
            const Quat& a = s[k - 1].q_earth_from_sensor;
            const Quat& b = s[k + 1].q_earth_from_sensor;
            const Quat d = conjugate(s[k].q_earth_from_sensor) *
                           Quat{(b.w - a.w) * rate / 2, (b.x - a.x) * rate / 2, (b.y - a.y) * rate / 2,
                                (b.z - a.z) * rate / 2};
            const Vec3<double> w{2 * d.x, 2 * d.y, 2 * d.z};
            // Away from the rate steps of constant-rate segments (sweep ends).
            if (norm(s[k - 1].rate_rads - s[k + 1].rate_rads) > 1e-3) continue;
            worst = std::fmax(worst, norm(w - s[k].rate_rads));
        }
        EXPECT_LT(worst, 2e-6) << name;  // rad/s
    }
}

TEST(ProfileTruth, LeverArmAccelerationIsTheSecondDerivativeOfPosition) {
    ProfileParams p;
    p.duration_s = 30.0;
    p.lever_arm_m = {0.1, -0.05, 0.2};
    const double rate = 1000.0, dt = 1.0 / rate;
    const std::vector<TrueState> s = states("rotations", p, rate, 5);
    const Trajectory track(make_profile("rotations", p, 5));
    double worst = 0, largest = 0;
    for (std::size_t k = 1; k + 1 < s.size(); k += 11) {
        if (spans_boundary(track, s[k - 1].time_s, s[k + 1].time_s)) continue;
        // Position of the sensor in the Earth frame: R r (the rotation centre at the origin).
        auto pos = [&](std::size_t i) { return rotate(s[i].q_earth_from_sensor, p.lever_arm_m); };
        const Vec3<double> acc_earth = (1.0 / (dt * dt)) * (pos(k + 1) - 2.0 * pos(k) + pos(k - 1));
        const Vec3<double> expected = (1.0 / kG) * rotate_inverse(s[k].q_earth_from_sensor, acc_earth);
        worst = std::fmax(worst, norm(expected - s[k].nongravity_g));
        largest = std::fmax(largest, norm(s[k].nongravity_g));
    }
    EXPECT_GT(largest, 0.01);  // the test has something to see
    EXPECT_LT(worst, 1e-5);
}

TEST(ProfileTruth, VehicleAccelerationIsHorizontalAndStopsAreAtRest) {
    ProfileParams p;
    p.duration_s = 600.0;
    p.pitch_deg = 3.0;  // the sensor sits tilted in the vehicle
    p.roll_deg = -2.0;
    const std::vector<TrueState> s = states("vehicle", p, 50.0, 8);
    double largest = 0;
    long rest = 0;
    for (const TrueState& x : s) {
        const Vec3<double> a_earth = rotate(x.q_earth_from_sensor, x.nongravity_g);
        ASSERT_NEAR(a_earth.z, 0.0, 1e-12);  // flat road
        ASSERT_LE(std::hypot(a_earth.x, a_earth.y), 3.0 / kG * 1.0001);  // --max-accel, forward and lateral
        largest = std::fmax(largest, std::hypot(a_earth.x, a_earth.y));
        // The mount tilt never changes (turns are about the vertical).
        ASSERT_NEAR(pitch_rad(x.up_sensor), 3.0 * kDeg, 1e-9);
        ASSERT_NEAR(roll_rad(x.up_sensor), -2.0 * kDeg, 1e-9);
        if (!x.moving) {
            ++rest;
            ASSERT_EQ(norm(x.nongravity_g), 0.0);
            ASSERT_EQ(norm(x.rate_rads), 0.0);
        }
    }
    EXPECT_GT(largest, 0.1);
    EXPECT_GT(rest, 50 * 10);  // at least the first 10 s stand still
}

TEST(ProfileTruth, CsvAnglesAreTheCoreFormulasOfTheTrueUpVector) {
    const std::string dir = sim_test::temp_folder();
    SimulateOptions o;
    o.sensor = "ideal";
    o.profile = "random_rests";
    o.params.duration_s = 60.0;
    o.output = dir + "/r.csv";
    run_simulate(o);
    const sim_test::Table t = sim_test::parse_csv(sim_test::read_text(o.output));
    ASSERT_GT(t.rows.size(), 1000u);
    const int ux = t.column("true_up_x"), qw = t.column("true_qw");
    const char* const angles[] = {"true_theta_deg", "true_psi_deg",   "true_phi_deg", "true_tilt_deg",
                                  "true_pitch_deg", "true_roll_deg", "true_plane_deg"};
    for (std::size_t row = 0; row < t.rows.size(); ++row) {
        const std::vector<double>& r = t.rows[row];
        const Vec3<double> u{r[static_cast<std::size_t>(ux)], r[static_cast<std::size_t>(ux + 1)],
                             r[static_cast<std::size_t>(ux + 2)]};
        const Quat q{r[static_cast<std::size_t>(qw)], r[static_cast<std::size_t>(qw + 1)],
                     r[static_cast<std::size_t>(qw + 2)], r[static_cast<std::size_t>(qw + 3)]};
        // Written with 8 digits: agreement to a few parts in 1e8.
        ASSERT_NEAR(norm(up_in_sensor(normalized(q)) - u), 0.0, 1e-7);
        const double expected[] = {theta_rad(u), psi_rad(u),  phi_rad(u), tilt_rad(u),
                                   pitch_rad(u), roll_rad(u), plane_rad(u)};
        for (int i = 0; i < 7; ++i) {
            double d = r[static_cast<std::size_t>(t.column(angles[i]))] - expected[i] / kDeg;
            if (i >= 5) d -= 360.0 * std::round(d / 360.0);  // roll and plane wrap
            ASSERT_NEAR(d, 0.0, 1e-5) << angles[i];
        }
        // An ideal sensor reads the truth one sample late (at rest up, moving up + lin): the
        // first row reads the first state, every later one the truth of the row before.
        const std::vector<double>& before = t.rows[row > 0 ? row - 1 : 0];
        const int ax = t.column("acc_x_g"), lx = t.column("true_lin_x_g"), gx = t.column("gyr_x_dps"),
                  tg = t.column("true_gyr_x_dps");
        for (int i = 0; i < 3; ++i) {
            const auto c = static_cast<std::size_t>(i);
            ASSERT_NEAR(r[static_cast<std::size_t>(ax) + c],
                        before[static_cast<std::size_t>(ux) + c] + before[static_cast<std::size_t>(lx) + c], 1e-7);
            ASSERT_NEAR(r[static_cast<std::size_t>(gx) + c], before[static_cast<std::size_t>(tg) + c], 1e-4);
        }
    }
    std::remove(o.output.c_str());
    ::rmdir(dir.c_str());
}

// ---- timing ---------------------------------------------------------------------------------

TEST(ProfileTiming, SweepFollowsItsRateAndRests) {
    ProfileParams p;
    p.angle_deg = 60.0;
    p.steps = 2;
    p.rate_dps = 2.0;
    p.rest_s = 5.0;
    Trajectory t(make_profile("sweep", p, 1));
    // rest 5, ramp 15, rest 5, ramp 15, rest 5, then back: 2 x (15 + 5) more.
    EXPECT_NEAR(t.duration_s(), 5 + 2 * (15 + 5) + 2 * (15 + 5), 1e-9);
    t.start(100.0, 1);
    auto plane_deg = [&](double time) { return plane_rad(t.at(time).up_sensor) / kDeg; };
    EXPECT_NEAR(plane_deg(2.0), 0.0, 1e-9);
    EXPECT_NEAR(plane_deg(12.5), 15.0, 1e-9);  // mid-ramp at 2 deg/s
    EXPECT_NEAR(plane_deg(22.0), 30.0, 1e-9);  // the rest between the steps
    EXPECT_NEAR(plane_deg(42.0), 60.0, 1e-9);
    EXPECT_NEAR(plane_deg(47.0), 56.0, 1e-9);
    EXPECT_NEAR(plane_deg(60.0), 30.0, 1e-9);  // on the way back
    EXPECT_NEAR(plane_deg(84.0), 0.0, 1e-9);
    EXPECT_NEAR(t.at(12.5).rate_rads.z, 2.0 * kDeg, 1e-12);
    EXPECT_FALSE(t.at(22.0).moving);
    EXPECT_TRUE(t.at(12.5).moving);
    // The note's set-up: XY plane vertical, X = sin(a), Y = cos(a).
    const TrueState s = t.at(12.5);
    EXPECT_NEAR(s.up_sensor.x, std::sin(15.0 * kDeg), 1e-12);
    EXPECT_NEAR(s.up_sensor.y, std::cos(15.0 * kDeg), 1e-12);
    EXPECT_NEAR(theta_rad(s.up_sensor) / kDeg, 15.0, 1e-9);
}

TEST(ProfileTiming, RollingFourRestsAtTheFourAngles) {
    ProfileParams p;
    Trajectory t(make_profile("rolling4", p, 1));
    // Rests of 10 s; turns of 90 deg at a peak of 30 deg/s take 2 x 90 / 30 = 6 s.
    EXPECT_NEAR(t.duration_s(), 4 * 10 + 3 * 6, 1e-9);
    t.start(100.0, 1);
    const double mid[] = {5.0, 21.0, 37.0, 53.0};
    for (int i = 0; i < 4; ++i) {
        const TrueState s = t.at(mid[i]);
        EXPECT_FALSE(s.moving);
        EXPECT_NEAR(std::remainder(plane_rad(s.up_sensor) / kDeg - 90.0 * i, 360.0), 0.0, 1e-9);
        EXPECT_NEAR(s.up_sensor.z, 0.0, 1e-12);  // both axes stay in the vertical plane
    }
    // Peak rate mid-turn.
    EXPECT_NEAR(norm(t.at(13.0).rate_rads), 30.0 * kDeg, 1e-9);
}

TEST(ProfileTiming, SixPositionPutsEachAxisUpAndDown) {
    ProfileParams p;
    p.rest_s = 8.0;
    Trajectory t(make_profile("six_position", p, 1));
    t.start(100.0, 1);
    const Vec3<double> ups[6] = {{0, 0, 1}, {1, 0, 0}, {0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    const std::vector<AttitudeSegment>& segs = t.parts().attitude.segments();
    const std::vector<double>& starts = t.parts().attitude.start_times_s();
    ASSERT_EQ(segs.size(), 11u);
    for (int i = 0; i < 6; ++i) {
        const std::size_t k = static_cast<std::size_t>(2 * i);
        EXPECT_EQ(segs[k].angle_rad, 0.0);
        EXPECT_NEAR(segs[k].duration_s, 8.0, 1e-12);
        const TrueState s = t.at(starts[k] + 4.0);
        EXPECT_NEAR(norm(s.up_sensor - ups[i]), 0.0, 1e-9) << "pose " << i;
    }
}

TEST(ProfileTiming, TemperatureProgrammes) {
    ProfileParams p;
    p.temp_from_degc = -20.0;
    p.temp_to_degc = 60.0;
    p.temp_rate_degc_per_min = 2.0;
    p.soak_s = 100.0;
    Trajectory ramp(make_profile("temp_ramp", p, 1));
    EXPECT_NEAR(ramp.duration_s(), 100 + 80 / 2.0 * 60 + 100, 1e-9);
    EXPECT_NEAR(ramp.at(50).temp_degc, -20.0, 1e-12);
    EXPECT_NEAR(ramp.at(100 + 1200).temp_degc, 20.0, 1e-9);  // 20 min at 2 degC/min
    EXPECT_NEAR(ramp.at(2500).temp_degc, 60.0, 1e-12);
    EXPECT_FALSE(ramp.at(1300).moving);

    p.temp_levels = 3;
    Trajectory soak(make_profile("temp_soak", p, 1));
    // Levels -20, 20, 60, each soaked 100 s, 20 min ramps between.
    EXPECT_NEAR(soak.duration_s(), 3 * 100 + 2 * 1200, 1e-9);
    EXPECT_NEAR(soak.at(100 + 1200 + 50).temp_degc, 20.0, 1e-12);

    p.cycles = 2;
    Trajectory cycle(make_profile("temp_cycle", p, 1));
    // 25 -> 60 -> 25 -> -20 -> 25: 35 + 35 + 45 + 45 degC at 2 degC/min, 5 soaks per cycle
    // (the first one once).
    EXPECT_NEAR(cycle.duration_s(), 100 + 2 * (160 / 2.0 * 60 + 4 * 100), 1e-9);
}

TEST(ProfileTiming, VibrationTruthHasTheConfiguredRmsAndFrequency) {
    ProfileParams p;
    p.duration_s = 10.0;
    p.vib_g_rms = 0.7;
    p.vib_hz = 25.0;
    p.vib_axes = "z";
    const std::vector<TrueState> s = states("vibration_sine", p, 1000.0);
    double ss = 0;
    int crossings = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        ss += s[k].nongravity_g.z * s[k].nongravity_g.z;
        EXPECT_EQ(s[k].nongravity_g.x, 0.0);
        if (k > 0 && (s[k - 1].nongravity_g.z < 0) != (s[k].nongravity_g.z < 0)) ++crossings;
        EXPECT_TRUE(s[k].moving);
    }
    EXPECT_NEAR(std::sqrt(ss / static_cast<double>(s.size())), 0.7, 1e-9);  // whole periods: exact
    EXPECT_NEAR(crossings, 2 * 25 * 10, 1);
}

TEST(ProfileTiming, DurationTruncatesOrHoldsTheLastPose) {
    ProfileParams p;
    p.duration_s = 20.0;
    Trajectory shortened(make_profile("rolling4", p, 1));
    EXPECT_NEAR(shortened.duration_s(), 20.0, 1e-12);
    p.duration_s = 100.0;
    Trajectory held(make_profile("rolling4", p, 1));
    held.start(100.0, 1);
    EXPECT_FALSE(held.at(90.0).moving);
    EXPECT_NEAR(std::remainder(plane_rad(held.at(90.0).up_sensor) / kDeg - 270.0, 360.0), 0.0, 1e-9);
}

TEST(ProfileTiming, UnknownProfileAndBadParametersAreUsageErrors) {
    ProfileParams p;
    try {
        make_profile("orbit", p, 1);
        FAIL();
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("known: static, sweep"), std::string::npos) << e.what();
    }
    p.rate_dps = -1.0;
    EXPECT_THROW(make_profile("sweep", p, 1), UsageError);
    ProfileParams q;
    q.vib_axes = "xw";
    EXPECT_THROW(make_profile("vibration_sine", q, 1), UsageError);
    ProfileParams r;
    r.temp_from_degc = 0.0;  // without --temp-to on a non-temperature profile
    EXPECT_THROW(make_profile("static", r, 1), UsageError);
    ProfileParams s;
    s.pitch_deg = 100.0;
    EXPECT_THROW(make_profile("static", s, 1), UsageError);
}

// ---- reproducibility -------------------------------------------------------------------------

std::string simulate_to_text(const std::string& sensor, const std::string& profile, std::uint64_t seed, bool draw) {
    const std::string dir = sim_test::temp_folder();
    SimulateOptions o;
    o.sensor = sensor;
    o.profile = profile;
    o.seed = seed;
    o.draw = draw;
    o.params.duration_s = 30.0;
    o.output = dir + "/x.csv";
    run_simulate(o);
    std::string text = sim_test::read_text(o.output);
    std::remove(o.output.c_str());
    ::rmdir(dir.c_str());
    return text;
}

TEST(Reproducibility, SameSeedSameFileDifferentSeedDifferentFile) {
    for (const char* profile : {"random_rests", "vibration_broadband", "vehicle", "rotations"}) {
        const std::string a = simulate_to_text("ISM330DHCX", profile, 7, false);
        const std::string b = simulate_to_text("ISM330DHCX", profile, 7, false);
        const std::string c = simulate_to_text("ISM330DHCX", profile, 8, false);
        EXPECT_EQ(a, b) << profile;
        EXPECT_NE(a, c) << profile;
        EXPECT_GT(a.size(), 10000u);
    }
}

TEST(Reproducibility, DrawnPartsDifferBySeedTypicalPartDoesNot) {
    SimulateOptions o;
    o.sensor = "IIS2ICLX";
    o.seed = 1;
    const SensorSet typical1 = resolve_sensors(o);
    o.seed = 2;
    const SensorSet typical2 = resolve_sensors(o);
    EXPECT_EQ(typical1.acc.offset_g.x, typical2.acc.offset_g.x);
    EXPECT_NEAR(typical1.acc.offset_g.x, 8e-3, 1e-15);   // +typ on x
    EXPECT_NEAR(typical1.acc.offset_g.y, -8e-3, 1e-15);  // -typ on y
    o.draw = true;
    const SensorSet drawn2 = resolve_sensors(o);
    o.seed = 3;
    const SensorSet drawn3 = resolve_sensors(o);
    const SensorSet drawn3b = resolve_sensors(o);
    EXPECT_NE(drawn2.acc.offset_g.x, drawn3.acc.offset_g.x);
    EXPECT_EQ(drawn3.acc.offset_g.x, drawn3b.acc.offset_g.x);
}

TEST(DatabaseParts, PerRangeBandwidthAndNoiseReproduceThePrintedRms) {
    // SCL3300 prints a noise RMS and a low-pass per mode: mode 1 (+-1.2 g) 0.32 mg in 40 Hz,
    // mode 2 (+-2.4 g) 0.49 mg in 70 Hz. The simulated white noise must have that RMS.
    SimulateOptions o;
    o.sensor = "scl3300";
    for (const auto& [fs, bw, rms] : {std::tuple{1.2, 40.0, 0.32e-3}, std::tuple{2.4, 70.0, 0.49e-3}}) {
        o.full_scale_g = fs;
        const SensorSet s = resolve_sensors(o);
        EXPECT_EQ(s.acc.full_scale_g, fs);
        EXPECT_EQ(s.acc.bandwidth_hz, bw);
        EXPECT_NEAR(s.acc.lsb_g, fs == 1.2 ? 1.0 / 6000 : 1.0 / 3000, 1e-15);
        SimulatedAccelerometer acc(s.acc, 1);
        EXPECT_NEAR(acc.white_sigma_g() / rms, 1.0, 0.01) << fs << " g";
    }
    o.full_scale_g = 3.0;
    EXPECT_THROW(resolve_sensors(o), UsageError);  // not one of the part's ranges
}

TEST(Reproducibility, DrawnOffsetsFollowTheTypicalSpread) {
    // Typ = 1 sigma: over many draws the offsets scatter by the typical figure.
    SimulateOptions o;
    o.sensor = "IIS2ICLX";
    o.draw = true;
    sim_test::Moments m;
    for (std::uint64_t seed = 1; seed <= 500; ++seed) {
        o.seed = seed;
        const SensorSet s = resolve_sensors(o);
        m.add(s.acc.offset_g.x);
        m.add(s.acc.offset_g.y);
    }
    EXPECT_NEAR(m.mean, 0.0, 4.0 * 8e-3 / std::sqrt(m.n));
    EXPECT_NEAR(m.sd() / 8e-3, 1.0, 4.0 / std::sqrt(2.0 * m.n));
}

}  // namespace
}  // namespace clino::host::sim
