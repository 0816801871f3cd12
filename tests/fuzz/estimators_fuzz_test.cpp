// The core's estimators on hostile sample streams: good samples at a known tilt with bursts of
// junk mixed in — NaN, infinities, the largest finite values, denormals, the zero vector, -1 g,
// wild but finite accelerations and rates, broken time stamps and steps (zero, backwards,
// nanoseconds, days), absurd temperatures — and calls such as a tare on junk. The contract:
// no bad sample poisons the state. After the junk, a stretch of good samples brings the
// outputs back to finite values at the true tilt (for the dynamic inclinometer, after corrupt
// values; physically possible wrong readings may teach it a wrong bias, and there only
// finiteness is asked). Under the sanitizers (scripts/dev sanitize)
// this also proves no undefined behaviour (overflowing casts included) on any such path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "clino/fusion/dynamic_inclinometer.hpp"
#include "clino/static_inclinometer.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace clino;

template <typename T>
struct Junk {
    std::mt19937_64& rng;
    T value() {
        const T big = std::numeric_limits<T>::max();
        const T values[] = {std::numeric_limits<T>::quiet_NaN(),
                            std::numeric_limits<T>::infinity(),
                            -std::numeric_limits<T>::infinity(),
                            big,
                            -big,
                            big / T(4),
                            std::numeric_limits<T>::denorm_min(),
                            -std::numeric_limits<T>::min(),
                            T(0),
                            T(-0.0),
                            T(300),
                            T(-255.5),
                            T(1e30),
                            T(-1e-30)};
        return values[rng() % (sizeof values / sizeof values[0])];
    }
    // A finite value anywhere in [-range, range].
    T finite(T range) { return std::uniform_real_distribution<T>(-range, range)(rng); }
    bool chance(int one_in) { return rng() % static_cast<unsigned>(one_in) == 0; }
};

// The up vector (sensor frame, 1 g) of a part tilted by pitch and roll.
template <typename T>
Vec3<T> up_at(double pitch_rad, double roll_rad) {
    return {T(std::sin(pitch_rad)), T(std::cos(pitch_rad) * std::sin(roll_rad)),
            T(std::cos(pitch_rad) * std::cos(roll_rad))};
}

template <typename T>
void static_inclinometer_survives_junk() {
    const long runs = std::max(40L, clino_fuzz::cases() / 20);
    std::mt19937_64 rng(11 + sizeof(T));
    Junk<T> junk{rng};
    long configured = 0;
    for (long run = 0; run < runs; ++run) {
        StaticInclinometerParams<T> p;
        p.axes = junk.chance(2) ? 2 : 3;
        p.sample_rate_hz = T(std::uniform_real_distribution<double>(10.0, 1000.0)(rng));
        const int kind = static_cast<int>(rng() % 3);
        p.filter = kind == 0 ? FilterKind::kMovingAverage : kind == 1 ? FilterKind::kLowPass : FilterKind::kNone;
        p.window_samples = 1 + static_cast<int>(rng() % 64);
        // Cut-offs down to rate / 200: the recovery below is 60 time constants at the least.
        p.lowpass_cutoff_hz = p.sample_rate_hz * T(std::uniform_real_distribution<double>(0.005, 0.45)(rng));
        p.full_scale_g = junk.chance(3) ? T(0) : T(2);
        StaticInclinometer<T, 64> inc;
        if (inc.configure(p) != InclinometerConfigError::kNone) continue;
        ++configured;
        // XY plane level enough for a two-axis part to see its tilt (it cannot tell up from down).
        const double pitch = std::uniform_real_distribution<double>(-0.6, 0.6)(rng);
        const double roll = std::uniform_real_distribution<double>(-0.6, 0.6)(rng);
        const Vec3<T> up = up_at<T>(pitch, roll);
        std::normal_distribution<double> noise(0.0, 2e-4);
        auto good = [&] {
            AccSample<T> s;
            s.acc_g = {up.x + T(noise(rng)), up.y + T(noise(rng)), up.z + T(noise(rng))};
            s.temp_degc = T(25);
            return s;
        };
        for (int k = 0; k < 2000; ++k) {
            AccSample<T> s = good();
            if (junk.chance(8)) {
                switch (rng() % 5) {
                    case 0: s.acc_g = {junk.value(), junk.value(), junk.value()}; break;
                    case 1: s.acc_g = {junk.finite(T(20)), junk.finite(T(20)), junk.finite(T(20))}; break;
                    case 2: s.acc_g = T(-1) * up; break;
                    case 3: s.acc_g = {T(0), T(0), T(0)}; break;
                    default: s.temp_degc = junk.value(); s.time_s = junk.value(); break;
                }
            }
            inc.update(s);
            if (junk.chance(500)) inc.zero_to({junk.value(), junk.value(), junk.value()});
            if (junk.chance(700)) inc.zero();
            if (junk.chance(300)) (void)inc.output();
        }
        inc.clear_zero();
        const int recovery = 60 * static_cast<int>(std::ceil(p.sample_rate_hz / p.lowpass_cutoff_hz)) + 200;
        for (int k = 0; k < recovery; ++k) inc.update(good());
        // The noise is measured on still samples only (the estimate holds while flag 4 is set),
        // and junk of 20 g keeps the motion flag's scatter up for a while: go on until the flag
        // has been clear for three samples (the first second difference).
        int still = 0;
        for (long k = 0; k < 100000 && still < 3; ++k) still = (inc.update(good()) & kTiltMotion) ? 0 : still + 1;
        ASSERT_EQ(still, 3) << "run " << run << ": the motion flag does not clear on still samples";
        const TiltOutput<T> o = inc.output();
        ASSERT_TRUE(std::isfinite(o.theta_rad) && std::isfinite(o.psi_rad) && std::isfinite(o.plane_rad))
            << "run " << run;
        ASSERT_TRUE(std::isfinite(o.theta_sigma_rad)) << "run " << run;
        EXPECT_NEAR(double(o.theta_rad), std::asin(double(up.x)), 2e-3) << "run " << run << ", axes " << p.axes;
        EXPECT_NEAR(double(o.psi_rad), std::asin(double(up.y)), 2e-3) << "run " << run << ", axes " << p.axes;
        EXPECT_EQ(o.flags & kTiltNoEstimate, 0) << "run " << run;
    }
    EXPECT_GT(configured, runs / 2);
}

TEST(EstimatorsFuzz, StaticInclinometerDouble) { static_inclinometer_survives_junk<double>(); }
TEST(EstimatorsFuzz, StaticInclinometerFloat) { static_inclinometer_survives_junk<float>(); }

template <typename T>
void dynamic_inclinometer_survives_junk() {
    const long runs = std::max(20L, clino_fuzz::cases() / 80);
    std::mt19937_64 rng(23 + sizeof(T));
    Junk<T> junk{rng};
    for (long run = 0; run < runs; ++run) {
        DynamicInclinometer<T> f;
        DynamicInclinometerParams<T> p;
        p.sample_rate_hz = junk.chance(2) ? T(100) : T(0);  // with and without a nominal rate
        ASSERT_EQ(f.configure(p), FusionConfigError::kNone);
        const double pitch = std::uniform_real_distribution<double>(-1.2, 1.2)(rng);
        const double roll = std::uniform_real_distribution<double>(-1.2, 1.2)(rng);
        const Vec3<T> up = up_at<T>(pitch, roll);
        std::normal_distribution<double> noise(0.0, 1e-3);
        double t = 0.0;
        auto good = [&] {
            t += 0.01;
            FusionSample<T> s;
            s.time_s = T(t);
            s.acc_g = {up.x + T(noise(rng)), up.y + T(noise(rng)), up.z + T(noise(rng))};
            s.gyr_rads = {T(noise(rng)), T(noise(rng)), T(noise(rng))};
            s.temp_degc = T(25);
            return s;
        };
        // Odd runs are "wild": besides corrupt values, physically possible but wrong readings
        // (single samples of +-16 g, +-40 rad/s, 10 % of the time). They may teach the filter a
        // wrong bias, so only finiteness is asked there; after corrupt values alone (NaN, Inf,
        // beyond any sensor, broken clocks) the tilt must also come back.
        const bool wild = (run % 2) == 1;
        for (int k = 0; k < 1500; ++k) {
            FusionSample<T> s = good();
            if (junk.chance(10)) {
                switch (rng() % 7) {
                    case 0: s.acc_g = {junk.value(), junk.value(), junk.value()}; break;
                    case 1: s.gyr_rads = {junk.value(), junk.value(), junk.value()}; break;
                    case 2:
                        if (wild) s.acc_g = {junk.finite(T(16)), junk.finite(T(16)), junk.finite(T(16))};
                        else s.acc_g.x = T(400);
                        break;
                    case 3:
                        if (wild) s.gyr_rads = {junk.finite(T(40)), junk.finite(T(40)), junk.finite(T(40))};
                        else s.gyr_rads.z = T(-1e5);
                        break;
                    case 4: s.time_s = junk.chance(2) ? junk.value() : T(t - double(junk.finite(T(5)))); break;
                    case 5: s.dt_s = junk.chance(2) ? junk.value() : T(std::pow(10.0, double(junk.finite(T(7))))); break;
                    default: s.temp_degc = junk.value(); break;
                }
            }
            f.update(s);
        }
        // 40 s at rest: past the long-stillness reset (tilt_reset_still_s, 10 s) with room to settle.
        for (int k = 0; k < 4000; ++k) f.update(good());
        const auto o = f.output();
        ASSERT_TRUE(std::isfinite(o.q.w) && std::isfinite(o.up.x) && std::isfinite(o.up.y) && std::isfinite(o.up.z))
            << "run " << run;
        for (T v : f.state().P) ASSERT_TRUE(std::isfinite(v)) << "run " << run;
        const double qn = double(o.q.w) * double(o.q.w) + double(o.q.x) * double(o.q.x) +
                          double(o.q.y) * double(o.q.y) + double(o.q.z) * double(o.q.z);
        EXPECT_NEAR(qn, 1.0, 1e-4) << "run " << run;
        if (wild) continue;
        const double dot = double(o.up.x) * double(up.x) + double(o.up.y) * double(up.y) + double(o.up.z) * double(up.z);
        EXPECT_LT(std::acos(std::min(1.0, dot)) * 180.0 / M_PI, 0.5) << "run " << run;
    }
}

TEST(EstimatorsFuzz, DynamicInclinometerDouble) { dynamic_inclinometer_survives_junk<double>(); }
TEST(EstimatorsFuzz, DynamicInclinometerFloat) { dynamic_inclinometer_survives_junk<float>(); }

}  // namespace
