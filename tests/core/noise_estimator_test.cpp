// Noise estimators (noise_estimators.hpp): the second-difference estimator recovers the
// white-noise sigma of each axis within a few per cent and is blind to a tilt changing at a
// constant rate (a first-difference estimate, computed beside it, is not); an outlier moves it
// by no more than its clip, a real rise of the noise is followed, motion is held and a long
// motion restarts it; the exponentially
// weighted variance works in float on a 1 g signal with micro-g scatter, where the textbook
// E[x^2] - E[x]^2 (also computed beside it) cancels to nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "clino/noise_estimators.hpp"
#include "test_support.hpp"

namespace {

using clino::DifferenceNoiseEstimator;
using clino::EwVariance3;
using clino::Vec3;

template <typename T>
double D(T v) {
    return static_cast<double>(v);
}

template <typename T>
class NoiseEstimator : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NoiseEstimator, Scalars);

// Unequal noise on the three axes around a tilted 1 g vector: sigma per axis within 4 %
// (the estimate's own scatter with a 5000-sample time constant is about 1 %).
TYPED_TEST(NoiseEstimator, RecoversSigmaPerAxis) {
    using T = TypeParam;
    const double sigma[3] = {1e-4, 3e-4, 1e-3};
    const double mean[3] = {0.2, -0.5, 0.84};
    DifferenceNoiseEstimator<T> e;
    e.configure(T(5000));
    clino_test::Gauss g(21);
    for (int k = 0; k < 40000; ++k) {
        Vec3<T> x;
        for (int i = 0; i < 3; ++i) x[i] = static_cast<T>(mean[i] + sigma[i] * g());
        e.push(x);
    }
    ASSERT_TRUE(e.ready());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(D(e.variance()[i])) / sigma[i], 1.0, 0.04) << "axis " << i;
}

// A slow tilt at a constant rate (1 deg/s at 50 Hz) with IIS2ICLX-level noise
// (15 ug/sqrt(Hz) * sqrt(1.6 * 25 Hz) = 95 ug): the second differences see only the noise.
// The first-difference estimate of the same data is more than twice too high, so an
// estimator that ignored the ramp's curvature-free part would fail here.
TYPED_TEST(NoiseEstimator, InsensitiveToAConstantRateTilt) {
    using T = TypeParam;
    const double sigma = 15e-6 * std::sqrt(1.6 * 25.0);
    const double rate_rad_per_sample = clino_test::rad(1.0) / 50.0;
    DifferenceNoiseEstimator<T> still, tilting;
    still.configure(T(5000));
    tilting.configure(T(5000));
    clino_test::Gauss g(3);
    clino_test::Stats half_sq_first_diff;
    double prev = 0;
    for (int k = 0; k < 40000; ++k) {
        // a triangle sweep between -20 and +20 deg: constant rate but at the turning points
        const int phase = k % 4000;
        const double angle = clino_test::rad(-20.0) + rate_rad_per_sample * (phase < 2000 ? phase : 4000 - phase);
        const double n0 = sigma * g(), n1 = sigma * g();
        const double x = std::sin(angle) + n0;
        tilting.push(Vec3<T>{static_cast<T>(x), T(0), static_cast<T>(std::cos(angle) + n1)});
        still.push(Vec3<T>{static_cast<T>(0.3 + sigma * g()), T(0), static_cast<T>(0.95 + sigma * g())});
        if (k > 0) half_sq_first_diff.add(0.5 * (x - prev) * (x - prev));
        prev = x;
    }
    const double s_tilt = std::sqrt(D(tilting.variance().x));
    const double s_still = std::sqrt(D(still.variance().x));
    EXPECT_NEAR(s_tilt / sigma, 1.0, 0.04);
    EXPECT_NEAR(std::sqrt(D(tilting.variance().z)) / sigma, 1.0, 0.04);
    EXPECT_NEAR(s_still / sigma, 1.0, 0.04);
    // first differences: E[dx^2] / 2 = sigma^2 + (rate cos)^2 / 2, about (2.7 sigma)^2 here
    EXPECT_GT(std::sqrt(half_sq_first_diff.mean()), 2 * sigma);
}

// A noise-free ramp in g cancels exactly in the second differences (up to input rounding).
TYPED_TEST(NoiseEstimator, NoiseFreeRampGivesZero) {
    using T = TypeParam;
    DifferenceNoiseEstimator<T> e;
    e.configure(T(100));
    for (int k = 0; k < 1000; ++k) {
        // steps of 2^-12 g from a value on the grid: exact in float and double
        const double v = 0.25 + k / 4096.0;
        e.push(Vec3<T>{static_cast<T>(v), static_cast<T>(-v), T(1)});
    }
    EXPECT_EQ(D(e.variance().x), 0.0);
    EXPECT_EQ(D(e.variance().y), 0.0);
    EXPECT_EQ(D(e.variance().z), 0.0);
}

// Lifecycle: the first second difference needs three samples; ready() after kMinSamples of
// them; the first estimate is the arithmetic mean (no prior); reset() starts over.
TEST(NoiseEstimatorLifecycle, CountsReadyAndReset) {
    DifferenceNoiseEstimator<double> e;
    e.configure(500.0);
    EXPECT_FALSE(e.ready());
    e.push(Vec3<double>{0, 0, 1});
    e.push(Vec3<double>{0, 0, 1});
    EXPECT_EQ(e.count(), 0);
    e.push(Vec3<double>{0.006, 0, 1});  // d = 0.006: variance 0.006^2 / 6
    EXPECT_EQ(e.count(), 1);
    EXPECT_DOUBLE_EQ(e.variance().x, 0.006 * 0.006 / 6);
    e.push(Vec3<double>{0.006, 0, 1});  // d = 0.006 - 0.012 + 0 = -0.006: mean of d^2 unchanged
    EXPECT_DOUBLE_EQ(e.variance().x, 0.006 * 0.006 / 6);
    const int need = DifferenceNoiseEstimator<double>::kMinSamples;
    while (e.count() < need - 1) e.push(Vec3<double>{0, 0, 1});
    EXPECT_FALSE(e.ready());
    e.push(Vec3<double>{0, 0, 1});
    EXPECT_TRUE(e.ready());
    e.reset();
    EXPECT_FALSE(e.ready());
    EXPECT_EQ(e.count(), 0);
    EXPECT_EQ(e.variance().x, 0.0);
}

// The clip's bias correction: E[min(z^2, c^2)] for a standard normal z, in closed form
// (P(|z| < c) - 2 c phi(c) + c^2 P(|z| > c)) with c = 3.
TEST(NoiseEstimatorRobust, ClipMeanIsTheClosedForm) {
    const double c = 3;
    const double tail = std::erfc(c / std::sqrt(2.0));
    const double phi = std::exp(-c * c / 2) / std::sqrt(2 * clino_test::kPi);
    const double kappa = (1 - tail) - 2 * c * phi + c * c * tail;
    EXPECT_NEAR(DifferenceNoiseEstimator<double>::kClipMean, kappa, 1e-15);
    EXPECT_NEAR(DifferenceNoiseEstimator<double>::kClipLimit, c * c / kappa, 1e-14);
}

// One outlier sample of 0.5 g (nothing flags it) among 1 mg of noise: its three second
// differences each raise the average by at most alpha (kClipLimit - 1) of it, so sigma^2 rises
// by at most (1 + alpha (kClipLimit - 1))^3 - 1, 2.4 % at tau = 1000. Unclipped it would be
// (0.5^2 + 1 + 0.5^2) / (6e-6) times alpha: a 250-fold rise.
TYPED_TEST(NoiseEstimator, OneOutlierMovesTheEstimateByTheClipAtMost) {
    using T = TypeParam;
    const double sigma = 1e-3, tau = 1000;
    DifferenceNoiseEstimator<T> e;
    e.configure(T(tau));
    clino_test::Gauss g(31);
    auto noisy = [&](double spike) {
        return Vec3<T>{static_cast<T>(0.1 + spike + sigma * g()), static_cast<T>(0.2 + sigma * g()),
                       static_cast<T>(0.97 + sigma * g())};
    };
    for (int k = 0; k < 3000; ++k) e.push(noisy(0));
    const Vec3<T> before = e.variance();
    e.push(noisy(0.5));
    e.push(noisy(0));
    e.push(noisy(0));
    const double a = 1 / tau, bound = std::pow(1 + a * (D(DifferenceNoiseEstimator<T>::kClipLimit) - 1), 3);
    EXPECT_LE(D(e.variance().x) / D(before.x), bound * (1 + 1e-5));
    EXPECT_NEAR(std::sqrt(D(e.variance().x)) / sigma, 1.0, 0.06);
}

// A real rise of the noise (1 mg to 4 mg, nothing flagged) is still followed: the clipped
// average grows by up to a factor 1 + 8 alpha per sample, so the sixteen-fold variance is
// reached in about 0.35 tau; after 2 tau sigma is within 10 % of the new level.
TYPED_TEST(NoiseEstimator, FollowsARiseOfTheNoise) {
    using T = TypeParam;
    const double tau = 1000;
    DifferenceNoiseEstimator<T> e;
    e.configure(T(tau));
    clino_test::Gauss g(32);
    for (int k = 0; k < 3000; ++k) e.push(Vec3<T>{static_cast<T>(0.3 + 1e-3 * g()), T(0), T(1)});
    for (int k = 0; k < 2000; ++k) e.push(Vec3<T>{static_cast<T>(0.3 + 4e-3 * g()), T(0), T(1)});
    EXPECT_NEAR(std::sqrt(D(e.variance().x)) / 4e-3, 1.0, 0.1);
}

// While the caller flags motion the average holds, bit for bit, for tau samples; a motion that
// lasts longer is taken in; when it ends, the motion's estimate stays until kMinSamples still
// differences (after two that reach into the motion) have been averaged, which then replace it.
TYPED_TEST(NoiseEstimator, HoldsDuringMotionAndRestartsAfterALongOne) {
    using T = TypeParam;
    const int tau = 500;
    DifferenceNoiseEstimator<T> e;
    e.configure(T(tau));
    clino_test::Gauss g(33);
    auto noisy = [&](double sigma) {
        return Vec3<T>{static_cast<T>(0.3 + sigma * g()), static_cast<T>(-0.1 + sigma * g()), T(0.95)};
    };
    for (int k = 0; k < 2000; ++k) e.push(noisy(1e-3));
    const Vec3<T> quiet = e.variance();
    const int count = e.count();
    for (int k = 0; k < tau; ++k) e.push(noisy(0.05), true);  // shaken, flagged: held
    EXPECT_EQ(D(e.variance().x), D(quiet.x));
    EXPECT_EQ(D(e.variance().y), D(quiet.y));
    EXPECT_EQ(e.count(), count);
    for (int k = 0; k < 2000; ++k) e.push(noisy(0.05), true);  // longer than tau: taken in
    const Vec3<T> shaken = e.variance();
    EXPECT_GT(std::sqrt(D(shaken.x)), 10e-3);
    const int n_min = DifferenceNoiseEstimator<T>::kMinSamples;
    for (int k = 0; k < n_min + 1; ++k) {
        e.push(noisy(1e-3));
        EXPECT_EQ(D(e.variance().x), D(shaken.x)) << k;
    }
    e.push(noisy(1e-3));
    EXPECT_NEAR(std::sqrt(D(e.variance().x)) / 1e-3, 1.0, 0.25);  // 200 differences: 7 % scatter
    EXPECT_NEAR(std::sqrt(D(e.variance().y)) / 1e-3, 1.0, 0.25);
    EXPECT_EQ(e.count(), n_min);
    EXPECT_TRUE(e.ready());
}

// A motion shorter than tau leaves the estimate as it was: no restart, the average continues.
TYPED_TEST(NoiseEstimator, AShortMotionLeavesTheEstimate) {
    using T = TypeParam;
    DifferenceNoiseEstimator<T> e;
    e.configure(T(500));
    clino_test::Gauss g(34);
    for (int k = 0; k < 2000; ++k) e.push(Vec3<T>{static_cast<T>(0.3 + 1e-3 * g()), T(0), T(1)});
    const double quiet = D(e.variance().x);
    for (int k = 0; k < 100; ++k) e.push(Vec3<T>{static_cast<T>(0.3 + 0.2 * g()), T(0), T(1)}, true);
    e.push(Vec3<T>{static_cast<T>(0.3 + 1e-3 * g()), T(0), T(1)});  // two differences reach into
    e.push(Vec3<T>{static_cast<T>(0.3 + 1e-3 * g()), T(0), T(1)});  // the motion: clipped
    const double bound = std::pow(1 + (D(DifferenceNoiseEstimator<T>::kClipLimit) - 1) / 500, 2);
    EXPECT_LT(D(e.variance().x) / quiet, bound * 1.00001);
    EXPECT_GT(D(e.variance().x) / quiet, 0.99);
}

// EwVariance3 in float on 1 g with 100 ug of scatter (the motion flag's use: tau of a few
// hundred samples): the time-averaged total variance within 5 %. A float E[x^2] - E[x]^2 of the
// same data and weights is off by more than the variance itself.
TEST(EwVariance, FloatOnOneGWithSmallScatter) {
    EwVariance3<float> v;
    v.configure(200.0f);
    clino_test::Gauss g(8);
    const double s[3] = {1e-4, 2e-4, 1e-4};
    const float a = 1.0f / 200.0f;
    float m1 = 1.0f, m2 = 1.0f;  // textbook moments of z, same weights
    clino_test::Stats est, naive;
    for (int k = 0; k < 100000; ++k) {
        const float z = static_cast<float>(1.0 + s[2] * g());
        v.push(Vec3<float>{static_cast<float>(0.01 + s[0] * g()), static_cast<float>(-0.02 + s[1] * g()), z});
        m1 += a * (z - m1);
        m2 += a * (z * z - m2);
        if (k > 2000) {
            est.add(D(v.total_variance()));
            naive.add(D(m2 - m1 * m1));
        }
    }
    const double want = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    EXPECT_NEAR(est.mean() / want, 1.0, 0.05);
    EXPECT_GT(std::fabs(naive.mean() - s[2] * s[2]) + naive.stddev(), s[2] * s[2]);
}

// A long time constant in float (tau = 1e5 samples): each step of the mean, alpha * d ~ 3e-8,
// is below half float's spacing at 1 g (6e-8), so a mean kept at 1 g would stall where the first
// sample put it (3 sigma off) and the variance would settle near (1 + 9) sigma^2. The shifted
// mean converges: variance within 5 % of sigma^2, mean within 1e-5 of the truth; a 0.5 g step
// later (folded into the reference) is followed as in double.
TEST(EwVariance, FloatDoesNotStallWithALongTimeConstant) {
    const double sigma = 1e-3, tau = 1e5;
    EwVariance3<float> f;
    EwVariance3<double> d;
    f.configure(static_cast<float>(tau));
    d.configure(tau);
    clino_test::Gauss g(21);
    const Vec3<double> first{0.0, 0.0, 1.0 + 3.0 * sigma};
    f.push(Vec3<float>{0.0f, 0.0f, static_cast<float>(first.z)});
    d.push(first);
    clino_test::Stats est;
    const int n = 1200000;
    for (int k = 0; k < n; ++k) {
        const double z = 1.0 + sigma * g();
        f.push(Vec3<float>{0.0f, 0.0f, static_cast<float>(z)});
        d.push(Vec3<double>{0.0, 0.0, z});
        if (k > n / 2) est.add(D(f.total_variance()));
    }
    EXPECT_NEAR(est.mean() / (sigma * sigma), 1.0, 0.05);
    EXPECT_NEAR(D(f.mean().z), 1.0, 1e-5);
    EXPECT_NEAR(D(f.mean().z), d.mean().z, 2e-6);
    for (int k = 0; k < 2 * static_cast<int>(tau); ++k) {
        const double z = 0.5 + sigma * g();
        f.push(Vec3<float>{0.0f, 0.0f, static_cast<float>(z)});
        d.push(Vec3<double>{0.0, 0.0, z});
    }
    EXPECT_NEAR(D(f.mean().z), d.mean().z, 2e-6);
    // Float rounds 1 - alpha by up to 3e-8: a time constant off by 0.3 %, not a stall.
    EXPECT_NEAR(D(f.total_variance()) / d.total_variance(), 1.0, 1e-2);
}

// The first sample sets the mean: no variance from a start at zero.
TEST(EwVariance, FirstSampleInitialises) {
    EwVariance3<double> v;
    v.configure(10.0);
    v.push(Vec3<double>{0.3, 0.4, 0.87});
    EXPECT_EQ(v.total_variance(), 0.0);
    v.push(Vec3<double>{0.3, 0.4, 0.87});
    EXPECT_EQ(v.total_variance(), 0.0);
    v.push(Vec3<double>{0.3 + 1e-3, 0.4, 0.87});  // West: var = (1 - a)(0 + a d^2), a = 0.1
    EXPECT_NEAR(v.total_variance(), 0.9 * 0.1 * 1e-6, 1e-18);
}

}  // namespace
