// Online estimators of the sample-to-sample noise and of short-term variability.
#pragma once

#include <cmath>
#include <cstdint>

#include "clino/vec.hpp"

namespace clino {

// Per-axis white-noise variance from second differences d = x[k] - 2 x[k-1] + x[k-2].
//
// Why second differences: for white noise var(d) = 6 sigma^2, while a tilt that changes at a
// constant rate cancels exactly (first differences would count a slow 1 deg/s tilt of a
// 15 ug/sqrt(Hz) part as ten times its noise). The average is exponential with a time
// constant of `tau_samples`, and an arithmetic mean over the first samples so it converges
// without a prior.
//
// Why robust: a change of position, an outlier sample or a knock puts second differences of
// thousands of sigma into the average, and an exponential average needs many time constants to
// forget them. Two defences, both O(1):
//  * clipping — each d^2 counts at most kClipLimit times the current average (d clipped at
//    3 sigma; the average of clipped squares of Gaussian d is kClipMean = 0.995 of their
//    variance, corrected on reading). One second difference, however large, raises the
//    estimate by a fraction 8 / tau_samples at most; a real rise of the noise is still
//    followed, the average growing by up to a factor exp(8 / tau_samples) per sample.
//  * holding — while the caller flags motion the average is left as it is (motion is no
//    noise). A motion that lasts tau_samples is taken as the noise (the average resumes,
//    clipped); when such a long motion ends, the average restarts from the next kMinSamples
//    still differences, the estimate of the motion being reported meanwhile.
template <typename T>
class DifferenceNoiseEstimator {
public:
    // Second differences before the estimate counts (and the inclinometer's settling flag may
    // clear). Why 200: second differences of white noise are correlated (lag 1: -2/3, lag 2:
    // 1/6), so the mean of N of their squares scatters by sqrt(3.9 / N) and sigma by about
    // 1 / sqrt(N): 25 % for 16, 7 % for 200. err_deg must be within +-30 % of the truth once
    // settled; 200 makes that a 4-sigma event (4 s at 50 Hz).
    static constexpr int kMinSamples = 200;
    // E[min(z^2, 9)] for a standard normal z: the mean of squares clipped at 3 sigma.
    static constexpr T kClipMean = T(0.9950072780344535);
    // The clip on d^2 as a multiple of the average kept (which is kClipMean * 6 sigma^2): 9 / kClipMean.
    static constexpr T kClipLimit = T(9.045159968858401);
    // Differences averaged before clipping starts: before, the average itself scatters too much
    // (+-50 % after 16) to judge a difference by.
    static constexpr int kClipFrom = 16;
    // Added to the clip (squared input unit; (1 ug)^2 for input in g): an average of exactly 0,
    // from input without noise, would otherwise clip every later difference to 0.
    static constexpr T kClipFloor = T(1e-12);

    void configure(T tau_samples) noexcept {
        alpha_min_ = tau_samples > T(1) ? T(1) / tau_samples : T(1);
        // 1/count >= alpha_min exactly while count <= 1/alpha_min: past that the weight is
        // constant and the per-sample division is skipped.
        const T limit = T(1) / alpha_min_;
        mean_phase_ = limit < T(kCountCap) ? static_cast<int>(limit) : kCountCap;
        counted_ = mean_phase_ > kMinSamples ? mean_phase_ : kMinSamples;
        // tau_samples rounded (mean_phase may fall one short of it: 1 / (1 / tau) rounds)
        hold_limit_ = tau_samples <= T(1) ? 1
                      : (tau_samples < T(kCountCap) ? static_cast<int>(tau_samples + T(0.5)) : kCountCap);
        reset();
    }
    void reset() noexcept {
        pushed_ = 0;
        prev1_ = diff1_ = Vec3<T>{};
        avg_ = fresh_ = Vec3<T>{};
        held_ = 0;
        fresh_samples_ = 0;
        state_ = State::kQuiet;
        restarting_ = false;
    }

    // d = (x - x[k-1]) - (x[k-1] - x[k-2]) from the first differences: two subtractions per axis,
    // exact while consecutive readings lie within a factor of 2 of each other (Sterbenz), where
    // x - 2 x[k-1] + x[k-2] rounds at the size of x. `moving`: the caller's motion flag for x
    // (the average holds, see above).
    void push(const Vec3<T>& x, bool moving = false) noexcept {
        const Vec3<T> d1 = x - prev1_;
        if (static_cast<int>(state_) != static_cast<int>(moving)) {  // not quiet, or not the long motion
            disturbed(d1, moving);
        } else if (pushed_ > counted_ + 1) {  // past the count: exponential, the weight alpha_min
            // average_into(avg_, d, alpha_min_, true) written out: some compilers do not inline it
            const Vec3<T> d = d1 - diff1_;
            T q[3], limit[3];
            for (int i = 0; i < 3; ++i) q[i] = d[i] * d[i];
            for (int i = 0; i < 3; ++i) limit[i] = kClipLimit * avg_[i] + kClipFloor;
            for (int i = 0; i < 3; ++i) q[i] = q[i] < limit[i] ? q[i] : limit[i];
            for (int i = 0; i < 3; ++i) avg_[i] += alpha_min_ * (q[i] - avg_[i]);
        } else {
            start(d1);
        }
        diff1_ = d1;
        prev1_ = x;
    }

    bool ready() const noexcept { return pushed_ >= kMinSamples + 2; }
    // Second differences averaged so far, counted up to max(tau_samples, kMinSamples) (restarted
    // after a long motion at kMinSamples).
    int count() const noexcept { return pushed_ > 2 ? pushed_ - 2 : 0; }
    // The last sample pushed (the zero vector after a reset).
    const Vec3<T>& last() const noexcept { return prev1_; }
    // sigma^2 per axis, in the squared unit of the input.
    Vec3<T> variance() const noexcept { return (T(1) / (T(6) * kClipMean)) * avg_; }

private:
    static constexpr int kCountCap = 1 << 30;

    // avg += a (q - avg) per axis with q = d^2, clipped (`clip`), or else q = kClipMean d^2, the
    // unclipped square scaled to what the average keeps. One loop per operation: compilers
    // pair x and y in vector instructions this way.
    static void average_into(Vec3<T>& avg, const Vec3<T>& d, T a, bool clip) noexcept {
        T q[3];
        for (int i = 0; i < 3; ++i) q[i] = d[i] * d[i];
        if (clip) {
            T limit[3];
            for (int i = 0; i < 3; ++i) limit[i] = kClipLimit * avg[i] + kClipFloor;
            for (int i = 0; i < 3; ++i) q[i] = q[i] < limit[i] ? q[i] : limit[i];
        } else {
            for (int i = 0; i < 3; ++i) q[i] *= kClipMean;
        }
        for (int i = 0; i < 3; ++i) avg[i] += a * (q[i] - avg[i]);
    }

    // The first two samples (no second difference yet), the arithmetic mean that follows and,
    // when tau_samples < kMinSamples, the exponential average until kMinSamples are counted.
    void start(const Vec3<T>& d1) noexcept {
        if (pushed_ >= 2) {
            const int count = pushed_ - 1;
            const T a = count <= mean_phase_ ? T(1) / T(count) : alpha_min_;
            average_into(avg_, d1 - diff1_, a, count > kClipFrom);
        }
        ++pushed_;
    }
    // The average as on the fast path.
    void average(const Vec3<T>& d1) noexcept {
        if (pushed_ > counted_ + 1)
            average_into(avg_, d1 - diff1_, alpha_min_, true);
        else
            start(d1);
    }

    // Motion, the first sample after it, and the restart after a long motion (off the fast path).
    void disturbed(const Vec3<T>& d1, bool moving) noexcept {
        if (moving) {
            if (state_ != State::kHolding) {
                state_ = State::kHolding;
                held_ = 0;
            }
            if (held_ < hold_limit_) {
                ++held_;
                return;
            }
            state_ = State::kLongMotion;  // as long as the averaging time: the noise the angle sees
            restarting_ = false;
            average(d1);
            return;
        }
        if (state_ == State::kLongMotion) {
            restarting_ = true;
            fresh_samples_ = 0;
            fresh_ = Vec3<T>{};
        }
        if (!restarting_) {  // a short motion has ended: the average continues
            state_ = State::kQuiet;
            average(d1);
            return;
        }
        // Restart: the differences of the still samples after a long motion (the first two
        // reach back into it), averaged arithmetically; the average of the motion stays in use
        // until there are kMinSamples of them.
        state_ = State::kRestarting;
        const int n = ++fresh_samples_ - 2;
        if (n < 1) return;
        average_into(fresh_, d1 - diff1_, T(1) / T(n), n > kClipFrom);
        if (n < kMinSamples) return;
        avg_ = fresh_;
        pushed_ = kMinSamples + 2;  // later differences weigh in as the 201st, 202nd, ...
        restarting_ = false;
        state_ = State::kQuiet;
    }

    // kQuiet and kLongMotion are 0 and 1, the motion flags for which push() takes the fast path.
    enum class State : std::uint8_t { kQuiet = 0, kLongMotion = 1, kHolding = 2, kRestarting = 3 };

    T alpha_min_ = T(1);
    int mean_phase_ = 1;  // samples averaged arithmetically before the exponential phase
    int counted_ = kMinSamples;  // differences counted: max(mean_phase, kMinSamples)
    int hold_limit_ = 1;  // motion samples held before a motion counts as the noise
    Vec3<T> prev1_{};
    Vec3<T> diff1_{};  // prev1 - the sample before it
    Vec3<T> avg_{};    // mean of the (clipped) squared second differences: kClipMean * 6 sigma^2
    Vec3<T> fresh_{};  // the restart's mean after a long motion
    int pushed_ = 0;   // samples since the reset, up to counted + 2: count() + 2 once there are differences
    int held_ = 0;     // consecutive motion samples held
    int fresh_samples_ = 0;  // still samples since the restart began
    State state_ = State::kQuiet;
    bool restarting_ = false;  // a restart is under way (possibly interrupted by a short motion)
};

// Exponentially weighted mean and variance (West's update): numerically safe in float, where
// E[x^2] - E[x]^2 would cancel to nothing for a 1 g signal with micro-g scatter. The mean is
// kept as a reference (the first sample) plus a small shift: with a long time constant the step
// alpha * d of a 1 g mean falls below float's resolution at 1 and the mean would stall, while
// the shift, near zero, still moves. A shift beyond kRefoldG is folded into the reference; the
// test runs every kFoldPeriod samples, which lets the shift exceed kRefoldG by at most
// kFoldPeriod alpha |d| before it is folded (nothing, with the long time constants for which the
// fold matters). The per-axis variances are only read as their sum, which follows the same
// recursion: one variance is kept.
template <typename T>
class EwVariance3 {
public:
    void configure(T tau_samples) noexcept {
        alpha_ = tau_samples > T(1) ? T(1) / tau_samples : T(1);
        decay_ = T(1) - alpha_;
        reset();
    }
    void reset() noexcept {
        phase_ = -1;
        ref_ = Vec3<T>{};
        shift_ = Vec3<T>{};
        var_ = T(0);
    }
    void push(const Vec3<T>& x) noexcept {
        if (phase_ < 0) {  // the first sample since the reset
            ref_ = x;
            shift_ = Vec3<T>{};
            phase_ = 0;
            return;
        }
        // var = (1 - alpha) (var + sum_i alpha d_i^2), with alpha d_i the shift's step
        T add = T(0);
        for (int i = 0; i < 3; ++i) {
            const T d = (x[i] - ref_[i]) - shift_[i];
            const T step = alpha_ * d;
            shift_[i] += step;
            add = i == 0 ? step * d : add + step * d;
        }
        var_ = decay_ * (var_ + add);
        if (++phase_ == kFoldPeriod) {
            phase_ = 0;
            for (int i = 0; i < 3; ++i) {
                if (std::fabs(shift_[i]) > kRefoldG) {
                    ref_[i] += shift_[i];
                    shift_[i] = T(0);
                }
            }
        }
    }
    // Sum of the per-axis variances (g^2): the mean squared distance from the short-term mean.
    T total_variance() const noexcept { return var_; }
    Vec3<T> mean() const noexcept { return ref_ + shift_; }

private:
    // Beyond this shift (in the input's unit) the reference follows: the shift's resolution stays
    // 32 times finer than at 1 g, and a fold (rounding once by at most half an ulp of the
    // reference) happens only when the mean moves by as much.
    static constexpr T kRefoldG = T(1.0 / 32.0);
    static constexpr int kFoldPeriod = 8;  // samples between fold tests
    T alpha_ = T(1);
    T decay_ = T(0);  // 1 - alpha
    Vec3<T> ref_{};
    Vec3<T> shift_{};
    T var_ = T(0);
    int phase_ = -1;  // samples since the last fold test; -1 before the first sample
};

}  // namespace clino
