// The dynamic inclinometer as a component: configuration, quaternion helpers, invariants,
// bad input (NaN/Inf, time, gaps, saturation), checkpoints, float against double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "clino/fusion/dynamic_inclinometer.hpp"
#include "fusion_support.hpp"

namespace clino::fusion_test {
namespace {

using Filter = DynamicInclinometer<double>;
using Params = DynamicInclinometerParams<double>;

// ---- configuration -------------------------------------------------------------------------

TEST(FusionConfig, DefaultsAreValid) {
    EXPECT_EQ(Filter::validate(Params{}), FusionConfigError::kNone);
    EXPECT_EQ(DynamicInclinometer<float>::validate(DynamicInclinometerParams<float>{}), FusionConfigError::kNone);
}

TEST(FusionConfig, RejectsBadValuesAndKeepsTheOldOnes) {
    Filter f;
    Params p;
    p.gyro_noise_density_rads_per_rthz = -1;
    EXPECT_EQ(f.configure(p), FusionConfigError::kNegative);
    p = Params{};
    p.ext_acc_time_constant_s = 0;
    EXPECT_EQ(f.configure(p), FusionConfigError::kZero);
    p = Params{};
    p.filter_period_s = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(f.configure(p), FusionConfigError::kNegative);
    p = Params{};
    p.gyro_bias_sigma_max_rads = p.gyro_bias_sigma_init_rads / 2;
    EXPECT_EQ(f.configure(p), FusionConfigError::kBiasSigma);
    p = Params{};
    p.saturation_fraction = 1.5;
    EXPECT_EQ(f.configure(p), FusionConfigError::kSaturation);
    p = Params{};
    p.sample_rate_hz = -5;
    EXPECT_EQ(f.configure(p), FusionConfigError::kSampleRate);
    EXPECT_EQ(f.params().gate_sigma, Params{}.gate_sigma);
    EXPECT_STRNE(describe(FusionConfigError::kZero), "unknown error");
}

// ---- quaternion helpers ----------------------------------------------------------------------

TEST(FusionQuaternion, FromUpRoundTripsEveryDirection) {
    for (double pitch = -90; pitch <= 90; pitch += 15)
        for (double roll = -180; roll < 180; roll += 20) {
            const Vec3<double> u{std::sin(rad(pitch)), std::cos(rad(pitch)) * std::sin(rad(roll)),
                                 std::cos(rad(pitch)) * std::cos(rad(roll))};
            const Quaternion<double> q = quaternion_from_up(2.5 * u);
            EXPECT_NEAR(norm_squared(q), 1.0, 1e-14);
            EXPECT_LT(angle_deg(up_in_sensor(q), u), 1e-9) << pitch << " " << roll;
            EXPECT_NEAR(q.z, 0.0, 1e-15);  // heading 0: no rotation about the vertical
        }
    // Upside down and the zero vector.
    EXPECT_LT(angle_deg(up_in_sensor(quaternion_from_up(Vec3<double>{0, 0, -1})), {0, 0, -1}), 1e-12);
    EXPECT_LT(angle_deg(up_in_sensor(quaternion_from_up(Vec3<double>{1e-9, 0, -1})), {1e-9, 0, -1}), 1e-9);
    EXPECT_EQ(quaternion_from_up(Vec3<double>{0, 0, 0}).w, 1.0);
}

TEST(FusionQuaternion, RotationVectorMatchesSinCos) {
    for (double a : {1e-9, 1e-4, 0.01, 0.1, 0.19, 0.21, 1.0, 3.0}) {
        const Vec3<double> axis{0.48, -0.6, 0.64};
        const Quaternion<double> q = quaternion_from_rotation_vector(a * axis);
        // The series below |v| = 0.1 rad is exact to 1e-15 (its first omitted term); beyond, each
        // halving squared back doubles the error.
        EXPECT_NEAR(q.w, std::cos(a / 2), 1e-12) << a;
        EXPECT_NEAR(q.x, std::sin(a / 2) * axis.x, 1e-12) << a;
        EXPECT_NEAR(q.z, std::sin(a / 2) * axis.z, 1e-12) << a;
    }
}

TEST(FusionQuaternion, RotationMatrixAndUpAgree) {
    const Quaternion<double> q = normalized(Quaternion<double>{0.8, 0.3, -0.4, 0.2});
    const Mat3<double> r = rotation_matrix(q);
    const Vec3<double> up = up_in_sensor(q);
    EXPECT_NEAR(up.x, r.m[2][0], 1e-15);
    EXPECT_NEAR(up.y, r.m[2][1], 1e-15);
    EXPECT_NEAR(up.z, r.m[2][2], 1e-15);
}

// ---- a stream with motion and bad samples ---------------------------------------------------

// 100 s at 200 Hz of the consumer IMU: rest, turns about many axes, rest.
const std::vector<SimulatedSample>& motion_record() {
    static const std::vector<SimulatedSample> rec =
        simulate(turning(10.0, 24, 120.0, 2.5, 1.0, 6.0), consumer_imu(200.0), 200.0, 7);
    return rec;
}

// Cholesky of the unpacked 7 x 7 covariance: true when symmetric positive definite.
template <typename T>
bool positive_definite(const T (&P)[kFusionPacked]) {
    double a[kFusionStates][kFusionStates];
    for (int i = 0; i < kFusionStates; ++i)
        for (int j = 0; j < kFusionStates; ++j) a[i][j] = static_cast<double>(P[fusion_index(i, j)]);
    for (int i = 0; i < kFusionStates; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = a[i][j];
            for (int k = 0; k < j; ++k) s -= a[i][k] * a[j][k];
            if (i == j) {
                if (!(s > 0)) return false;
                a[i][i] = std::sqrt(s);
            } else {
                a[i][j] = s / a[j][j];
            }
        }
    return true;
}

template <typename T>
void check_invariants() {
    DynamicInclinometer<T> f;
    const auto& rec = motion_record();
    for (std::size_t i = 0; i < rec.size(); ++i) {
        FusionSample<T> s = sample_of<T>(rec[i]);
        if (i % 997 == 500) s.gyr_rads.y = std::numeric_limits<T>::quiet_NaN();
        if (i % 1499 == 700) s.acc_g.x = std::numeric_limits<T>::infinity();
        f.update(s);
        const auto& st = f.state();
        const double tol = std::is_same_v<T, float> ? 2e-6 : 1e-12;
        ASSERT_NEAR(static_cast<double>(norm_squared(st.q)), 1.0, tol) << i;
        ASSERT_TRUE(positive_definite(st.P)) << "sample " << i;
        const auto o = f.output();
        ASSERT_TRUE(std::isfinite(o.q.w) && std::isfinite(o.up.x) && std::isfinite(o.tilt_sigma_rad) &&
                    std::isfinite(o.pitch_rad) && std::isfinite(o.roll_rad) && std::isfinite(o.linear_acc_g.z))
            << i;
        ASSERT_NEAR(static_cast<double>(norm_squared(o.up)), 1.0, 1e-5);
    }
}

TEST(FusionInvariants, UnitQuaternionAndPositiveDefiniteCovarianceDouble) { check_invariants<double>(); }
TEST(FusionInvariants, UnitQuaternionAndPositiveDefiniteCovarianceFloat) { check_invariants<float>(); }

TEST(FusionOutputs, AreConsistentWithEachOther) {
    Filter f;
    const auto& rec = motion_record();
    for (std::size_t i = 0; i < 8000; ++i) f.update(sample_of<double>(rec[i]));
    const auto o = f.output();
    EXPECT_LT(angle_deg(o.up, up_in_sensor(o.q)), 1e-12);
    EXPECT_NEAR(o.pitch_rad, std::asin(o.up.x), 1e-12);
    EXPECT_NEAR(o.roll_rad, std::atan2(o.up.y, o.up.z), 1e-12);
    EXPECT_EQ(o.gravity_g.x, o.up.x);
    const Vec3<double> a = f.state().acc_g;
    EXPECT_NEAR(o.linear_acc_g.y, a.y - o.up.y, 1e-15);
    const double so = f.params().acc_offset_sigma_g;
    EXPECT_NEAR(o.tilt_sigma_rad, std::sqrt(f.state().P[0] + f.state().P[fusion_index(1, 1)] + 2 * so * so), 1e-15);
}

TEST(FusionOutputs, NoEstimateBeforeTheFirstSample) {
    Filter f;
    const auto o = f.output();
    EXPECT_TRUE(std::isnan(o.q.w));
    EXPECT_TRUE(std::isnan(o.tilt_sigma_rad));
    EXPECT_NE(o.flags & kFusionNoEstimate, 0);
    FusionSample<double> nan;
    nan.acc_g.x = std::nan("");
    EXPECT_EQ(f.update(nan), kFusionInvalid | kFusionNoEstimate);
}

// ---- bad samples ----------------------------------------------------------------------------

TEST(FusionBadInput, InvalidSamplesAreFlaggedAndLeaveTheStateUntouched) {
    Filter f;
    const auto& rec = motion_record();
    for (std::size_t i = 0; i < 4000; ++i) f.update(sample_of<double>(rec[i]));
    const auto before = f.state();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<FusionSample<double>> bad(7, sample_of<double>(rec[4000]));
    bad[0].acc_g.z = std::nan("");
    bad[1].gyr_rads.x = -inf;
    bad[2].time_s = inf;
    bad[3].acc_g.y = 300.0;  // beyond +-255 g: a corrupted sample
    bad[4].time_s = before.time_s;  // time not increasing
    bad[5].time_s = before.time_s - 1.0;
    bad[6].gyr_rads.y = 1e30;  // beyond 1e4 rad/s (found by tests/fuzz: it overflowed into NaN)
    for (const auto& s : bad) {
        EXPECT_EQ(f.update(s), kFusionInvalid);
        EXPECT_EQ(std::memcmp(&before.P, &f.state().P, sizeof before.P), 0);
        EXPECT_EQ(f.state().q.w, before.q.w);
        EXPECT_EQ(f.state().time_s, before.time_s);
        EXPECT_TRUE(std::isfinite(f.output().q.w));
    }
}

// A still sample at tilt (pitch 0.3 rad), 100 Hz, 25 degC.
FusionSample<double> still_at(double t) {
    FusionSample<double> s;
    s.time_s = t;
    s.acc_g = {std::sin(0.3), 0.0, std::cos(0.3)};
    s.temp_degc = 25.0;
    return s;
}

// Found by tests/fuzz: a finite temperature no die reaches (1.8e308 degC) overflowed the
// temperature terms into NaN for good. It is now no temperature; the sample still counts.
TEST(FusionBadInput, ATemperatureNoDieReachesIsIgnored) {
    Filter f;
    double t = 0.0;
    for (int k = 0; k < 300; ++k) f.update(still_at(t += 0.01));
    FusionSample<double> hot = still_at(t += 0.01);
    hot.temp_degc = std::numeric_limits<double>::max();
    EXPECT_EQ(f.update(hot) & kFusionInvalid, 0);
    for (int k = 0; k < 1500; ++k) f.update(still_at(t += 0.01));
    for (double v : f.state().P) EXPECT_TRUE(std::isfinite(v));
    EXPECT_NEAR(f.output().up.x, std::sin(0.3), 1e-4);
}

// Found by tests/fuzz: one corrupt time stamp far in the future (1e30) made every later sample
// "not after the previous one", so the filter refused the rest of the file. Eight samples in a
// row behind the clock, each after the one before, are a clock restart: re-initialised as after
// a gap. A single late sample is still refused.
TEST(FusionBadInput, AClockRestartIsFollowedALateSampleIsNot) {
    Filter f;
    double t = 0.0;
    for (int k = 0; k < 300; ++k) f.update(still_at(t += 0.01));
    EXPECT_EQ(f.update(still_at(t - 1.0)), kFusionInvalid);  // late: refused
    EXPECT_EQ(f.update(still_at(t += 0.01)) & kFusionInvalid, 0);  // and the clock goes on
    const std::uint16_t future = f.update(still_at(1e30));
    EXPECT_NE(future & kFusionGap, 0);  // a jump forward is a gap, as before
    for (int k = 1; k < kClockRestartSamples; ++k)
        EXPECT_EQ(f.update(still_at(t += 0.01)), kFusionInvalid) << k;
    const std::uint16_t restart = f.update(still_at(t += 0.01));
    EXPECT_EQ(restart, kFusionReinitialised | kFusionGap);
    EXPECT_EQ(f.state().time_s, t);
    for (int k = 0; k < 100; ++k) EXPECT_EQ(f.update(still_at(t += 0.01)) & kFusionInvalid, 0) << k;
    EXPECT_NEAR(f.output().up.x, std::sin(0.3), 1e-3);
}

TEST(FusionBadInput, NoTimeUsesTheNominalRateOrIsRefused) {
    Filter f;
    FusionSample<double> s;
    s.acc_g = {0, 0, 1};
    EXPECT_EQ(f.update(s), kFusionReinitialised);  // the first sample needs no step
    EXPECT_EQ(f.update(s), kFusionInvalid);          // no stamp, no nominal rate
    Params p;
    p.sample_rate_hz = 100;
    f.configure(p);
    f.update(s);
    EXPECT_EQ(f.update(s) & kFusionInvalid, 0);
    EXPECT_NEAR(f.state().sample_dt_s, 0.01, 1e-15);
    s.dt_s = 0.005;  // an explicit step wins
    f.update(s);
    EXPECT_NEAR(f.state().sample_dt_s, 0.005, 1e-15);
}

// Error at most 0.5 deg within 2 s after `t0`, to the end of the rest that follows.
void expect_recovered(const Trace& tr, double t0, double t1) {
    double first_good = std::nan("");
    for (std::size_t i = 0; i < tr.t_s.size(); ++i)
        if (tr.t_s[i] >= t0 && tr.err_deg[i] <= 0.5) {
            first_good = tr.t_s[i];
            break;
        }
    ASSERT_FALSE(std::isnan(first_good)) << "never back below 0.5 deg after " << t0 << " s";
    EXPECT_LE(first_good - t0, 2.0);
    EXPECT_LE(tr.max(t0 + 2.0, t1), 0.5);
}

TEST(FusionBadInput, NanAndInfBurstsDuringMotionRecover) {
    auto rec = simulate(turning(8.0, 6, 90.0, 2.0, 0.5, 10.0), consumer_imu(200.0), 200.0, 3);
    // 0.25 s of NaN/Inf in the middle of the turns (at 12 s).
    std::vector<FusionSample<double>> in;
    for (const auto& s : rec) in.push_back(sample_of<double>(s));
    for (std::size_t i = 2400; i < 2450; ++i) in[i].gyr_rads.z = (i % 2) ? std::nan("") : HUGE_VAL;
    Filter f;
    double worst = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const std::uint16_t flags = f.update(in[i]);
        const auto o = f.output();
        ASSERT_TRUE(std::isfinite(o.up.x) && std::isfinite(o.q.w)) << i;
        if (i >= 2400 && i < 2450) {
            EXPECT_NE(flags & kFusionInvalid, 0);
        }
        if (rec[i].truth.time_s > 24.0) worst = std::fmax(worst, angle_deg(rec[i].truth.up_sensor, o.up));
    }
    EXPECT_LT(worst, 0.5);  // after the turns, at rest
}

TEST(FusionBadInput, AGapReinitialisesAndRecoversWithinTwoSeconds) {
    auto rec = simulate(turning(10.0, 4, 60.0, 3.0, 2.0, 12.0), consumer_imu(200.0), 200.0, 5);
    // Drop 1 s of samples during the rest after the turns.
    std::vector<SimulatedSample> cut;
    for (const auto& s : rec)
        if (s.truth.time_s < 31.0 || s.truth.time_s >= 32.0) cut.push_back(s);
    const Trace tr = run_filter<double>(cut);
    std::size_t k = 0;
    while (tr.t_s[k] < 32.0) ++k;
    EXPECT_NE(tr.flags[k] & kFusionGap, 0);
    EXPECT_NE(tr.flags[k] & kFusionReinitialised, 0);
    EXPECT_EQ(tr.flags[k + 1] & (kFusionGap | kFusionReinitialised), 0);
    expect_recovered(tr, 32.0, 42.0);
    // The bias estimate survives the gap.
    EXPECT_LT(norm(tr.bias_rads[k + 1] - Vec3<double>{rad(0.3), rad(-0.2), rad(0.5)}), rad(0.05));
}

TEST(FusionBadInput, GyroOverRangeIsFlaggedAndRecovers) {
    // A 1 s turn of 720 deg peaking at 1440 deg/s, with the gyro clipping at 1000 deg/s.
    std::vector<AttitudeSegment> segs{{10.0, {0, 0, 1}, 0.0, RateShape::kSmooth},
                                      {1.0, {0.6, 0.8, 0.0}, rad(720.0), RateShape::kSmooth},
                                      {12.0, {0, 0, 1}, 0.0, RateShape::kSmooth}};
    TrajectoryParts parts;
    parts.attitude = host::sim::AttitudeTrack({}, segs);
    parts.duration_s = parts.attitude.duration_s();
    SensorSet imu = consumer_imu(200.0);
    imu.gyro->full_scale_rads = rad(1000.0);
    const auto rec = simulate(parts, imu, 200.0, 9);
    Params p;
    p.gyro_full_scale_rads = rad(1000.0);
    const Trace tr = run_filter<double>(rec, p);
    bool flagged = false;
    double sigma_during = 0;
    for (std::size_t i = 0; i < tr.t_s.size(); ++i)
        if ((tr.flags[i] & kFusionGyroSaturated) != 0) {
            flagged = true;
            sigma_during = std::fmax(sigma_during, tr.sigma_deg[i]);
        }
    EXPECT_TRUE(flagged);
    const double lost = tr.max(10.0, 11.0);
    EXPECT_GT(lost, 1.0);                 // the clipping does cost tilt,
    EXPECT_GT(sigma_during, 0.3 * lost);  // and the uncertainty says so
    expect_recovered(tr, 11.0, 23.0);
}

// The same clipped turn without the full scale given: the filter cannot know the gyro clipped,
// and after the turn its tilt is off by many degrees while the accelerometer of the resting
// device disagrees. A disagreement that stays still for tilt_reset_still_s, with the gyro
// known to be still, is taken as a tilt error: rest, and back to 0.5 deg soon after.
TEST(FusionBadInput, ATiltJumpTheGyroMissedIsCorrectedAtRest) {
    std::vector<AttitudeSegment> segs{{10.0, {0, 0, 1}, 0.0, RateShape::kSmooth},
                                      {1.0, {0.6, 0.8, 0.0}, rad(720.0), RateShape::kSmooth},
                                      {40.0, {0, 0, 1}, 0.0, RateShape::kSmooth}};
    TrajectoryParts parts;
    parts.attitude = host::sim::AttitudeTrack({}, segs);
    parts.duration_s = parts.attitude.duration_s();
    SensorSet imu = consumer_imu(200.0);
    imu.gyro->full_scale_rads = rad(1000.0);
    const auto rec = simulate(parts, imu, 200.0, 9);
    // Seconds after the turn until the error is below 0.5 deg for good (-1: never).
    auto recovery_s = [&](const Params& p) {
        const Trace tr = run_filter<double>(rec, p);
        double jump = 0, last_bad = 11.0;
        for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
            if (tr.t_s[i] > 11.0 && tr.t_s[i] < 12.0) jump = std::fmax(jump, tr.err_deg[i]);
            if (tr.t_s[i] > 11.0 && tr.err_deg[i] >= 0.5) last_bad = tr.t_s[i];
        }
        EXPECT_GT(jump, 5.0);  // the clipped turn did cost tilt
        return last_bad >= tr.t_s.back() - 0.01 ? -1.0 : last_bad - 11.0;
    };
    const Params p;  // no gyro full scale: the clipping is not flagged
    const double with_reset = recovery_s(p);
    Params no_reset = p;
    no_reset.tilt_reset_still_s = 1000.0;  // the rest detector as before: only in line
    const double without = recovery_s(no_reset);
    sim_test::report("back_within_half_degree_s", with_reset);
    sim_test::report("back_within_half_degree_without_reset_s", without);
    // The default 10 s of stillness, the rest detector's 1.5 s and the update: within 13 s.
    EXPECT_GT(with_reset, 0.0);
    EXPECT_LT(with_reset, 13.0);
    // Without the reset the update waits out the gate (reject_timeout_s) and then creeps in
    // down-weighted: later, by how much depends on the tilt the turn left (11 s here).
    EXPECT_TRUE(without < 0.0 || without > with_reset + 0.5) << without;
}

TEST(FusionBadInput, AccelerometerSaturationSkipsTheUpdate) {
    Params p;
    p.acc_full_scale_g = 2.0;
    Filter f;
    f.configure(p);
    FusionSample<double> s;
    for (int i = 0; i < 400; ++i) {
        s.time_s = i * 0.005;
        s.acc_g = {0, 0, 1};
        f.update(s);
    }
    s.time_s += 0.005;
    s.acc_g = {1.99, 0, 1};  // clipped: would tilt the estimate by 63 deg
    EXPECT_NE(f.update(s) & kFusionAccSaturated, 0);
    EXPECT_LT(angle_deg(f.up(), {0, 0, 1}), 1e-3);
}

// ---- checkpoints and arithmetic ---------------------------------------------------------------

TEST(FusionState, ASplitRunEqualsOneRun) {
    const auto& rec = motion_record();
    Params p;
    Filter one;
    one.configure(p);
    std::vector<Quaternion<double>> q1;
    for (const auto& s : rec) {
        one.update(sample_of<double>(s));
        q1.push_back(one.quaternion());
    }
    for (std::size_t split : {std::size_t{1}, std::size_t{3001}, std::size_t{9999}}) {
        Filter a;
        a.configure(p);
        for (std::size_t i = 0; i < split; ++i) a.update(sample_of<double>(rec[i]));
        const DynamicInclinometerState<double> saved = a.state();  // e.g. written to flash
        Filter b;  // a new instance, as after a power cycle
        b.configure(p);
        b.set_state(saved);
        for (std::size_t i = split; i < rec.size(); ++i) {
            b.update(sample_of<double>(rec[i]));
            const Quaternion<double> q = b.quaternion();
            ASSERT_EQ(std::memcmp(&q, &q1[i], sizeof q), 0) << "split " << split << " sample " << i;
        }
    }
}

TEST(FusionState, FloatAgreesWithDouble) {
    const auto& rec = motion_record();
    DynamicInclinometer<float> ff;
    Filter fd;
    double worst = 0, worst_sigma = 0;
    for (const auto& s : rec) {
        // (In the first seconds the start of rest may fall one sample apart in float, where the
        // time at rest sums differently; from then on the two follow the same decisions.)
        FusionSample<float> sf = sample_of<float>(s);
        sf.time_s = std::nanf("");                        // a float time stamp has too few digits:
        sf.dt_s = static_cast<float>(1.0 / 200.0);        // the MCU gives the step
        ff.update(sf);
        fd.update(sample_of<double>(s));
        if (s.truth.time_s < 3.0) continue;
        const Vec3<float> uf = ff.up();
        worst = std::fmax(worst, angle_deg(fd.up(), {uf.x, uf.y, uf.z}));
        worst_sigma = std::fmax(worst_sigma, std::fabs(static_cast<double>(ff.tilt_sigma_rad()) - fd.tilt_sigma_rad()) /
                                                 fd.tilt_sigma_rad());
    }
    EXPECT_LT(worst, 0.02);
    EXPECT_LT(worst_sigma, 0.02);
}

TEST(FusionState, ResetForgetsEverything) {
    Filter f;
    for (std::size_t i = 0; i < 3000; ++i) f.update(sample_of<double>(motion_record()[i]));
    f.reset();
    EXPECT_FALSE(f.initialised());
    EXPECT_NE(f.output().flags & kFusionNoEstimate, 0);
}

}  // namespace
}  // namespace clino::fusion_test
