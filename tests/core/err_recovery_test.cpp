// err_deg after a disturbance: once the device is still again, the predicted 1-sigma of theta
// must match the real scatter of theta, whatever happened before. The device rests at one
// orientation (the noise estimate settled), then changes position from one sample to the next,
// or sees a single outlier sample, a 50 ms knock or a 3 s ramp to another orientation, and
// rests there. From 2 s after the motion flag last cleared (for the step: the earlier of that
// and 3 s after it) every output's theta_sigma_rad must lie within +-30 % of the real scatter,
// for moving averages, low-passes and no filter, two and three axes, float and double.
//
// The real scatter is computed by hand from the known noise: the filter's steady variance
// ratio (1/n for the moving average of n samples, a / (2 - a) with a = 1 - exp(-2 pi fc / fs)
// for the low-pass) times the sum over the axes of (d theta / d a_i)^2 sigma_i^2 at the final
// orientation, with theta = atan2(x, sqrt(y^2 + z^2)) for three axes and asin(x) for two (z is
// synthesised from x and y). The scatter of theta over the seeds at each time index checks it.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "clino/static_inclinometer.hpp"
#include "test_support.hpp"

namespace {

using clino::FilterKind;
using clino::Vec3;
using clino_test::rad;

constexpr double kRate_hz = 100.0;
constexpr double kSigma_g[3] = {1e-3, 2e-3, 0.5e-3};  // unequal per axis
constexpr double kStill_s = 12.0;                     // before the disturbance
constexpr double kAfter_s = 8.0;                      // still after it

enum class Kind { kStep, kSpike, kKnock, kRamp, kHandling };

struct Case {
    Kind kind;
    int axes;
    FilterKind filter;
    int window;
    double cutoff_hz;
};

std::string describe(const Case& c) {
    std::ostringstream s;
    const char* kinds[] = {"step", "spike", "knock 50 ms", "ramp 3 s", "handling 20 s"};
    s << kinds[static_cast<int>(c.kind)] << ", " << c.axes << " axes, ";
    if (c.filter == FilterKind::kLowPass)
        s << "low-pass " << c.cutoff_hz << " Hz";
    else if (c.filter == FilterKind::kNone)
        s << "no filter";
    else
        s << "window " << c.window;
    return s.str();
}

struct Orientation {
    double pitch_deg, roll_deg;
};
constexpr Orientation kBefore{10, 5};

Orientation after_of(const Case& c) {
    if (c.kind == Kind::kSpike || c.kind == Kind::kKnock) return kBefore;
    return c.axes == 3 ? Orientation{-50, 120} : Orientation{-40, 30};  // two axes: z stays up
}
double duration_s(const Case& c) {
    switch (c.kind) {
        case Kind::kStep: return 0;
        case Kind::kSpike: return 1 / kRate_hz;
        case Kind::kKnock: return 0.05;
        case Kind::kRamp: return 3;
        case Kind::kHandling: return 20;
    }
    return 0;
}

double steady_variance_ratio(const Case& c) {
    if (c.filter == FilterKind::kMovingAverage) return 1.0 / c.window;
    if (c.filter == FilterKind::kLowPass) {
        const double a = 1 - std::exp(-2 * clino_test::kPi * c.cutoff_hz / kRate_hz);
        return a / (2 - a);
    }
    return 1;
}

// The real 1-sigma of theta at rest at orientation o (see the file comment).
double theta_scatter_rad(const Case& c, const Orientation& o) {
    const Vec3<double> u = clino_test::up_from_pitch_roll(rad(o.pitch_deg), rad(o.roll_deg));
    double s2;
    if (c.axes == 2) {
        const double gx = 1 / std::sqrt(1 - u.x * u.x);
        s2 = gx * gx * kSigma_g[0] * kSigma_g[0];
    } else {
        const double r = std::sqrt(u.y * u.y + u.z * u.z);
        const double g[3] = {r, -u.x * u.y / r, -u.x * u.z / r};
        s2 = 0;
        for (int i = 0; i < 3; ++i) s2 += g[i] * g[i] * kSigma_g[i] * kSigma_g[i];
    }
    return std::sqrt(steady_variance_ratio(c) * s2);
}

struct Outcome {
    double low = 1e300, high = 0;  // extremes of err / real scatter from the evaluation start
    long evaluated = 0;
    double mc_over_theory = 0;     // scatter over the seeds, pooled, against the closed form
    double restart_low = 1e300;    // handling: the lowest ratio between the flag clearing and the start
};

template <typename T>
Outcome run(const Case& c, int seeds, std::uint64_t seed0) {
    typename clino::StaticInclinometer<T>::Params p;
    p.axes = c.axes;
    p.sample_rate_hz = T(kRate_hz);
    p.filter = c.filter;
    p.window_samples = c.window;
    p.lowpass_cutoff_hz = T(c.cutoff_hz);
    const double dur = duration_s(c);
    const long n = std::lround((kStill_s + dur + kAfter_s) * kRate_hz);
    const long i0 = std::lround(kStill_s * kRate_hz);
    const long i_end = std::lround((kStill_s + dur) * kRate_hz);
    const Orientation b = after_of(c);
    const double truth = theta_scatter_rad(c, b);
    std::vector<double> sum(static_cast<std::size_t>(n)), sum2(static_cast<std::size_t>(n));
    Outcome out;
    for (int seed = 0; seed < seeds; ++seed) {
        clino::StaticInclinometer<T> inc;
        EXPECT_EQ(inc.configure(p), clino::InclinometerConfigError::kNone);
        clino_test::Gauss g(seed0 + static_cast<std::uint64_t>(seed));
        std::vector<double> ratio(static_cast<std::size_t>(n));
        long clear = i_end;  // one past the last motion-flagged sample from the disturbance on
        for (long k = 0; k < n; ++k) {
            Orientation o = k < i0 ? kBefore : b;
            if (k >= i0 && k < i_end && (c.kind == Kind::kRamp || c.kind == Kind::kHandling)) {
                const double f = static_cast<double>(k - i0) / static_cast<double>(i_end - i0);
                o = {kBefore.pitch_deg + f * (b.pitch_deg - kBefore.pitch_deg),
                     kBefore.roll_deg + f * (b.roll_deg - kBefore.roll_deg)};
            }
            Vec3<double> u = clino_test::up_from_pitch_roll(rad(o.pitch_deg), rad(o.roll_deg));
            if (c.kind == Kind::kSpike && k == i0) u = {u.x + 0.5, u.y - 0.3, u.z};
            if ((c.kind == Kind::kKnock || c.kind == Kind::kHandling) && k >= i0 && k < i_end) {
                const double shake_g = c.kind == Kind::kKnock ? 0.3 : 0.05;
                u = {u.x + shake_g * g(), u.y + shake_g * g(), u.z + shake_g * g()};
            }
            clino::AccSample<T> s;
            s.acc_g = {static_cast<T>(u.x + kSigma_g[0] * g()), static_cast<T>(u.y + kSigma_g[1] * g()),
                       static_cast<T>(u.z + kSigma_g[2] * g())};
            const std::uint16_t f = inc.update(s);
            if (k >= i0 && (f & clino::kTiltMotion) != 0) clear = k + 1;
            const clino::TiltOutput<T> o_out = inc.output();
            const double theta = static_cast<double>(o_out.theta_rad);
            sum[static_cast<std::size_t>(k)] += theta;
            sum2[static_cast<std::size_t>(k)] += theta * theta;
            ratio[static_cast<std::size_t>(k)] = static_cast<double>(o_out.theta_sigma_rad) / truth;
        }
        long start = clear + std::lround(2 * kRate_hz);
        if (c.kind == Kind::kStep) start = std::min(start, i0 + std::lround(3 * kRate_hz));
        if (c.kind == Kind::kHandling) {
            // after a motion longer than the noise time constant the estimate restarts on
            // kMinSamples still second differences (the first two reach back into the motion)
            const long restart = clear + clino::DifferenceNoiseEstimator<T>::kMinSamples + 2;
            for (long k = clear; k < restart; ++k)
                out.restart_low = std::min(out.restart_low, ratio[static_cast<std::size_t>(k)]);
            start = restart;
        }
        EXPECT_LT(start, n - 100) << describe(c) << ": the motion flag cleared too late, seed " << seed;
        for (long k = start; k < n; ++k) {
            const double q = ratio[static_cast<std::size_t>(k)];
            out.low = std::min(out.low, q);
            out.high = std::max(out.high, q);
            ++out.evaluated;
        }
    }
    // pooled over the last 5 s (the filters' transients are long gone)
    double mc = 0, th = 0;
    for (long k = n - std::lround(5 * kRate_hz); k < n; ++k) {
        const double m = sum[static_cast<std::size_t>(k)] / seeds;
        mc += (sum2[static_cast<std::size_t>(k)] / seeds - m * m) * seeds / (seeds - 1.0);
        th += truth * truth;
    }
    out.mc_over_theory = std::sqrt(mc / th);
    return out;
}

std::vector<Case> filters_for(Kind kind, int axes) {
    return {{kind, axes, FilterKind::kNone, 1, 1.0},          {kind, axes, FilterKind::kMovingAverage, 3, 1.0},
            {kind, axes, FilterKind::kMovingAverage, 16, 1.0}, {kind, axes, FilterKind::kMovingAverage, 64, 1.0},
            {kind, axes, FilterKind::kLowPass, 16, 0.5},       {kind, axes, FilterKind::kLowPass, 16, 2.0}};
}

template <typename T>
void expect_recovers(Kind kind, std::uint64_t seed0) {
    for (const int axes : {3, 2})
        for (const Case& c : filters_for(kind, axes)) {
            const Outcome r = run<T>(c, 12, seed0);
            const std::string ctx = describe(c);
            ASSERT_GT(r.evaluated, 0) << ctx;
            EXPECT_NEAR(r.mc_over_theory, 1.0, 0.15) << ctx << ": the reference scatter itself is off";
            EXPECT_GT(r.low, 0.7) << ctx << ": err_deg / real scatter fell to " << r.low;
            EXPECT_LT(r.high, 1.3) << ctx << ": err_deg / real scatter rose to " << r.high;
        }
}

template <typename T>
class ErrRecovery : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ErrRecovery, Scalars);

TYPED_TEST(ErrRecovery, AfterAChangeOfPositionFromOneSampleToTheNext) { expect_recovers<TypeParam>(Kind::kStep, 100); }
TYPED_TEST(ErrRecovery, AfterASingleOutlierSample) { expect_recovers<TypeParam>(Kind::kSpike, 200); }
TYPED_TEST(ErrRecovery, AfterAKnockOf50ms) { expect_recovers<TypeParam>(Kind::kKnock, 300); }
TYPED_TEST(ErrRecovery, AfterARampToAnotherOrientation) { expect_recovers<TypeParam>(Kind::kRamp, 400); }

// Carried about for 20 s (longer than the noise estimate's 10 s time constant, so the motion is
// taken into the estimate): while the restart collects its still differences err_deg stays on
// the cautious side, and from then on it is honest again.
TYPED_TEST(ErrRecovery, AfterHandlingLongerThanTheNoiseTimeConstant) {
    for (const int axes : {3, 2})
        for (const Case& c : {Case{Kind::kHandling, axes, FilterKind::kMovingAverage, 16, 1.0},
                              Case{Kind::kHandling, axes, FilterKind::kLowPass, 16, 1.0}}) {
            const Outcome r = run<TypeParam>(c, 8, 500);
            const std::string ctx = describe(c);
            ASSERT_GT(r.evaluated, 0) << ctx;
            EXPECT_GT(r.restart_low, 0.7) << ctx << ": err_deg fell below the real scatter during the restart";
            EXPECT_GT(r.low, 0.7) << ctx;
            EXPECT_LT(r.high, 1.3) << ctx;
        }
}

// Shaking that never stops (0.01 g per axis, well above the motion threshold) is the noise the
// angle sees: after the hold of one noise time constant (10 s) the estimate follows it, and
// err_deg within 30 s reads the shaking's own scatter, computed as above with 0.01 g per axis.
TYPED_TEST(ErrRecovery, LastingVibrationIsTakenAsTheNoise) {
    using T = TypeParam;
    typename clino::StaticInclinometer<T>::Params p;
    p.sample_rate_hz = T(kRate_hz);
    p.window_samples = 16;
    clino::StaticInclinometer<T> inc;
    ASSERT_EQ(inc.configure(p), clino::InclinometerConfigError::kNone);
    clino_test::Gauss g(600);
    const Vec3<double> u = clino_test::up_from_pitch_roll(rad(kBefore.pitch_deg), rad(kBefore.roll_deg));
    const double shake_g = 0.01;
    auto sample = [&](double sigma_x, double sigma_y, double sigma_z) {
        clino::AccSample<T> s;
        s.acc_g = {static_cast<T>(u.x + sigma_x * g()), static_cast<T>(u.y + sigma_y * g()),
                   static_cast<T>(u.z + sigma_z * g())};
        return s;
    };
    for (int k = 0; k < 1500; ++k) inc.update(sample(kSigma_g[0], kSigma_g[1], kSigma_g[2]));
    const double quiet = static_cast<double>(inc.output().theta_sigma_rad);
    long moving = 0;
    for (int k = 0; k < 4000; ++k)
        moving += (inc.update(sample(shake_g, shake_g, shake_g)) & clino::kTiltMotion) != 0;
    EXPECT_GT(moving, 3900);
    const double r = std::sqrt(u.y * u.y + u.z * u.z);
    const double gx = r, gy = -u.x * u.y / r, gz = -u.x * u.z / r;
    const double shaking = shake_g * std::sqrt((gx * gx + gy * gy + gz * gz) / 16.0);
    const double got = static_cast<double>(inc.output().theta_sigma_rad);
    EXPECT_GT(shaking, 3 * quiet);
    EXPECT_NEAR(got / shaking, 1.0, 0.3);
}

}  // namespace
