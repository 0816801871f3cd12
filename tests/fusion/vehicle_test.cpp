// Sustained acceleration: the simulator's vehicle profile (speed-ups of up to 40 s, curves,
// braking, stops) with an ideal sensor, without and with a forward-speed input; speed dropouts
// and wheel slip; and the centripetal compensation against its closed form. The errors are
// measured against the simulator's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "clino/host/sim/profiles.hpp"
#include "clino/host/sim/random.hpp"
#include "fusion_support.hpp"

namespace clino::fusion_test {
namespace {

using Params = DynamicInclinometerParams<double>;

constexpr double kOdr_hz = 100.0;

std::vector<SimulatedSample> vehicle_record(std::uint64_t seed) {
    const TrajectoryParts parts = host::sim::make_profile(
        "vehicle", host::sim::ProfileParams{}, host::sim::derive_seed(seed, host::sim::Stream::kProfile));
    return simulate(parts, host::sim::ideal_sensor(kOdr_hz), kOdr_hz, seed);
}

// A speed sensor: the true speed times `factor` inside the slip window, plus white noise, at
// rate_hz; nothing inside the dropout windows.
struct SpeedInput {
    double noise_mps = 0.1;
    double rate_hz = 20.0;
    std::vector<std::pair<double, double>> dropouts;  // [start, end) s
    double slip_from_s = 0, slip_to_s = 0, slip_factor = 1.0;
};

std::vector<double> speed_readings(const std::vector<SimulatedSample>& rec, const SpeedInput& in, std::uint64_t seed) {
    host::sim::Rng rng(seed);
    std::vector<double> out(rec.size(), std::nan(""));
    const long every = std::lround(kOdr_hz / in.rate_hz);
    for (std::size_t i = 0; i < rec.size(); i += static_cast<std::size_t>(every)) {
        const double t = rec[i].truth.time_s;
        const double noise = in.noise_mps * rng.normal();
        bool dropped = false;
        for (const auto& d : in.dropouts) dropped = dropped || (t >= d.first && t < d.second);
        if (dropped) continue;
        const double f = t >= in.slip_from_s && t < in.slip_to_s ? in.slip_factor : 1.0;
        out[i] = f * rec[i].truth.speed_mps + noise;
    }
    return out;
}

// The filter over the record with the speed readings (empty: none).
Trace run_aided(const std::vector<SimulatedSample>& rec, const std::vector<double>& speed, const Params& p = {}) {
    DynamicInclinometer<double> f;
    EXPECT_EQ(f.configure(p), FusionConfigError::kNone);
    Trace tr;
    for (std::size_t i = 0; i < rec.size(); ++i) {
        FusionSample<double> s = sample_of<double>(rec[i]);
        if (!speed.empty()) s.speed_mps = speed[i];
        tr.flags.push_back(f.update(s));
        tr.t_s.push_back(rec[i].truth.time_s);
        tr.err_deg.push_back(angle_deg(rec[i].truth.up_sensor, f.up()));
        tr.sigma_deg.push_back(f.tilt_sigma_rad() * kDeg);
        tr.bias_rads.push_back(f.gyro_bias_rads());
    }
    return tr;
}

// Without a speed the vehicle is recognised by its velocity (beyond any hand), and its
// accelerations are modelled as lasting: the gyro carries the tilt through them.
TEST(FusionVehicle, WithoutSpeedTheSustainedAccelerationsDoNotTakeTheTilt) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const Trace tr = run_aided(vehicle_record(seed), {});
        ::testing::Test::RecordProperty("rms_deg_seed" + std::to_string(seed), std::to_string(tr.rms()));
        EXPECT_LE(tr.rms(), 0.35) << "seed " << seed;
        EXPECT_LE(tr.max(), 1.0) << "seed " << seed;
    }
}

TEST(FusionVehicle, WithSpeedTheAccelerationsAreRemoved) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const auto rec = vehicle_record(seed);
        const Trace tr = run_aided(rec, speed_readings(rec, SpeedInput{}, 100 + seed));
        ::testing::Test::RecordProperty("rms_deg_seed" + std::to_string(seed), std::to_string(tr.rms()));
        EXPECT_LE(tr.rms(), 0.15) << "seed " << seed;
        EXPECT_LE(tr.max(), 0.6) << "seed " << seed;
        long rejected = 0;
        for (std::uint16_t f : tr.flags) rejected += (f & kFusionSpeedRejected) != 0;
        // A 4-sigma gate passes all but ~1e-4 of good readings (two degrees of freedom: e^-8).
        EXPECT_LT(rejected, 60) << "seed " << seed;
    }
}

// Dropouts of 3 s and 60 s: the filter falls back on the unaided model and takes the speed
// again when it returns.
TEST(FusionVehicle, SpeedDropoutsFallBackAndRecover) {
    const auto rec = vehicle_record(1);
    SpeedInput in;
    in.dropouts = {{100.0, 103.0}, {200.0, 260.0}, {400.0, 400.5}};
    const Trace tr = run_aided(rec, speed_readings(rec, in, 7));
    for (double e : tr.err_deg) ASSERT_TRUE(std::isfinite(e));
    EXPECT_LE(tr.rms(), 0.25);
    EXPECT_LE(tr.max(), 1.0);
    EXPECT_LE(tr.rms(300.0), 0.15);  // aided again
}

// Wheel slip: the speed reads 30 % high for 4 s in a speed-up (a spinning wheel) and 0 for 2 s
// while the car moves (locked wheels). Those readings disagree with the integrated
// acceleration: rejected and flagged, and the tilt keeps the aided accuracy.
TEST(FusionVehicle, WheelSlipIsRejectedAndFlagged) {
    const auto rec = vehicle_record(1);
    // Find a speed-up: the forward speed rising through 5 m/s, and a moment at speed.
    double rising_s = -1, moving_s = -1;
    for (std::size_t i = 1; i < rec.size(); ++i) {
        const double v0 = rec[i - 1].truth.speed_mps, v1 = rec[i].truth.speed_mps;
        if (rising_s < 0 && v0 < 5.0 && v1 >= 5.0) rising_s = rec[i].truth.time_s;
        if (rising_s > 0 && moving_s < 0 && rec[i].truth.time_s > rising_s + 20 && v1 > 10.0)
            moving_s = rec[i].truth.time_s;
    }
    ASSERT_GT(rising_s, 0);
    ASSERT_GT(moving_s, 0);
    const auto clean = speed_readings(rec, SpeedInput{}, 9);
    SpeedInput spin;
    spin.slip_from_s = rising_s;
    spin.slip_to_s = rising_s + 4.0;
    spin.slip_factor = 1.3;
    auto speed = speed_readings(rec, spin, 9);
    SpeedInput lock;
    lock.slip_from_s = moving_s;
    lock.slip_to_s = moving_s + 2.0;
    lock.slip_factor = 0.0;
    const auto locked = speed_readings(rec, lock, 9);
    for (std::size_t i = 0; i < speed.size(); ++i)
        if (rec[i].truth.time_s >= moving_s && rec[i].truth.time_s < moving_s + 2.0) speed[i] = locked[i];
    const Trace tr = run_aided(rec, speed);
    const Trace ref = run_aided(rec, clean);
    // The share of the readings in [t0, t1) flagged: a reading is used at the end of its filter
    // step (20 ms: this sample or the next), whose flags the samples up to the next step carry.
    auto flagged = [&](double t0, double t1) {
        long n = 0, all = 0;
        for (std::size_t i = 0; i + 2 < tr.t_s.size(); ++i)
            if (tr.t_s[i] >= t0 && tr.t_s[i] < t1 && !std::isnan(speed[i])) {
                ++all;
                n += ((tr.flags[i] | tr.flags[i + 1] | tr.flags[i + 2]) & kFusionSpeedRejected) != 0;
            }
        return static_cast<double>(n) / static_cast<double>(all);
    };
    // The clean readings are almost never flagged.
    long clean_flags = 0;
    for (std::uint16_t f : ref.flags) clean_flags += (f & kFusionSpeedRejected) != 0;
    EXPECT_LT(clean_flags, 60);
    // The first readings of a slowly growing spin still pass the gate (5 % at 5 m/s is 0.25 m/s).
    EXPECT_GT(flagged(rising_s + 1.0, rising_s + 4.0), 0.9);
    EXPECT_GT(flagged(moving_s, moving_s + 2.0), 0.9);
    ::testing::Test::RecordProperty("rms_slip_deg", std::to_string(tr.rms()));
    ::testing::Test::RecordProperty("rms_clean_deg", std::to_string(ref.rms()));
    EXPECT_LE(tr.rms(), 0.15);
    EXPECT_LE(tr.max(), 0.6);
}

// A constant speed on a circle: the accelerometer reads up plus the centripetal v w / g. With
// the speed it is removed exactly (the innovation is the tilt error, here ~0); without, the
// innovation holds atan(v w / g).
TEST(FusionVehicle, CentripetalAccelerationIsRemovedInClosedForm) {
    const double v_mps = 10.0, w_rads = 0.2;  // 2 m/s^2: 11.5 deg
    std::vector<AttitudeSegment> att{{30.0, {0, 0, 1}, 0.0, RateShape::kSmooth},
                                     {30.0, {0, 0, 1}, w_rads * 30.0, RateShape::kConstant}};
    TrajectoryParts parts;
    parts.attitude = host::sim::AttitudeTrack(Quat{}, att);
    parts.vehicle = host::sim::VehicleTrack({{10.0, 0.0}, {10.0, v_mps}, {40.0, 0.0}});
    parts.duration_s = 60.0;
    const auto rec = simulate(parts, host::sim::ideal_sensor(kOdr_hz), kOdr_hz, 1);
    for (bool aided : {true, false}) {
        DynamicInclinometer<double> f;
        double worst = 0, least = 1;
        for (const SimulatedSample& s : rec) {
            FusionSample<double> in = sample_of<double>(s);
            if (aided) in.speed_mps = s.truth.speed_mps;
            f.update(in);
            if (s.truth.time_s < 32.0 || !f.diagnostics().fused) continue;
            const double nu = std::hypot(f.diagnostics().innovation_rad[0], f.diagnostics().innovation_rad[1]);
            const double err = rad(angle_deg(s.truth.up_sensor, f.up()));
            if (aided) worst = std::fmax(worst, std::fabs(nu - err));
            else least = std::fmin(least, nu);
        }
        const double centripetal = std::atan(v_mps * w_rads / 9.80665);
        if (aided) EXPECT_LT(worst, 1e-3) << "the innovation is the tilt error alone";
        else EXPECT_GT(least, centripetal - 0.03) << "the innovation holds the centripetal acceleration";
    }
}

TEST(FusionVehicle, TheSpeedAxisIsAParameter) {
    Params p;
    p.speed_axis_x = 0;
    EXPECT_EQ(DynamicInclinometer<double>::validate(p), FusionConfigError::kSpeedAxis);
    p.speed_axis_y = std::nan("");
    EXPECT_EQ(DynamicInclinometer<double>::validate(p), FusionConfigError::kSpeedAxis);
    p.speed_axis_y = 1.01;  // not a unit vector
    EXPECT_EQ(DynamicInclinometer<double>::validate(p), FusionConfigError::kSpeedAxis);
    p.speed_axis_y = -0.6;
    p.speed_axis_z = 0.8;
    EXPECT_EQ(DynamicInclinometer<double>::validate(p), FusionConfigError::kNone);
    // The vehicle moving along -y of a sensor turned by 90 deg about z: the same result as +x.
    const auto rec = vehicle_record(2);
    std::vector<SimulatedSample> turned = rec;
    for (SimulatedSample& s : turned) {  // old +x is new -y: (x, y, z) -> (y, -x, z)
        s.acc_g = {s.acc_g.y, -s.acc_g.x, s.acc_g.z};
        s.gyr_rads = {s.gyr_rads.y, -s.gyr_rads.x, s.gyr_rads.z};
        s.truth.up_sensor = {s.truth.up_sensor.y, -s.truth.up_sensor.x, s.truth.up_sensor.z};
    }
    Params q;
    q.speed_axis_x = 0;
    q.speed_axis_y = -1;
    const auto speed = speed_readings(rec, SpeedInput{}, 5);
    EXPECT_NEAR(run_aided(turned, speed, q).rms(), run_aided(rec, speed).rms(), 1e-6);
}

}  // namespace
}  // namespace clino::fusion_test
