// err_deg after a disturbance: how far the static inclinometer's predicted 1-sigma of theta
// (theta_sigma_rad, err_deg in the CLI) lies from the real scatter of theta once the device is
// still again, after a change of position (one-sample step), a single outlier sample, a 50 ms
// knock and a ramp, for moving averages of every length, low-passes, two and three axes.
//
//   static_err_recovery [float|double] [seeds] [all]    (defaults: double 40; all: every window 1..64)
//
// 100 Hz, 1 mg of white noise per axis, 30 s still at orientation A (the noise estimate at its
// steady state), the disturbance at t0 = 30 s, then still at orientation B for 60 s. The real
// scatter is the closed form from the known noise, the filter's steady variance ratio (1/n for
// a moving average of n, a/(2 - a) for the low-pass with a = 1 - exp(-2 pi fc / fs)) and the
// Jacobian of theta: sigma for three axes with equal noise, sigma / cos(theta) for two (theta
// = asin(x) there); the scatter of theta over the seeds at each time index checks it (column
// mc/theory, pooled from t0 + 5 s). Per condition: the lowest and highest err_deg / scatter
// over all seeds and samples from 2 s after the motion flag last cleared (for the steps: the
// earlier of that and 3 s after the step; for the handling the end of the noise estimate's
// restart, 202 samples after the flag cleared, if that is later) to the end, the mean over the
// minute after the disturbance, and the latest time after t0 at which some seed is outside
// +-30 %.
//
// Only the core's public interface is used, so the same file builds against an older tree.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "clino/static_inclinometer.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRate_hz = 100.0;
constexpr double kSigma_g = 1e-3;
constexpr double kStill_s = 30.0;
constexpr double kAfter_s = 60.0;

double rad(double deg) { return deg * kPi / 180.0; }

struct Orientation {
    double pitch_deg, roll_deg;
};
struct Up {
    double x, y, z;
};
Up up_of(const Orientation& o) {
    const double p = rad(o.pitch_deg), r = rad(o.roll_deg);
    return {std::sin(p), std::cos(p) * std::sin(r), std::cos(p) * std::cos(r)};
}

enum class Kind { kStepSmall, kStepLarge, kSpike, kKnock, kRampFast, kRampSlow, kHandling };
const char* name_of(Kind k) {
    switch (k) {
        case Kind::kStepSmall: return "step 3 deg";
        case Kind::kStepLarge: return "step large";
        case Kind::kSpike: return "spike 0.5 g";
        case Kind::kKnock: return "knock 50 ms";
        case Kind::kRampFast: return "ramp 50 deg/3 s";
        case Kind::kRampSlow: return "ramp 1 deg/s";
        case Kind::kHandling: return "handling 20 s";
    }
    return "?";
}

struct Condition {
    Kind kind;
    int axes;
    clino::FilterKind filter;
    int window;
    double cutoff_hz;
};

std::string filter_name(const Condition& c) {
    char b[32];
    if (c.filter == clino::FilterKind::kLowPass)
        std::snprintf(b, sizeof b, "lowpass %g Hz", c.cutoff_hz);
    else
        std::snprintf(b, sizeof b, "window %d", c.window);
    return b;
}

// Orientation before and after, and the true up vector at time t (s from the start).
struct Scenario {
    Orientation a, b;
    double t0_s, end_s;  // disturbance from t0 to end (the ramp's duration; a sample otherwise)
    Up truth(double t) const {
        if (t < t0_s) return up_of(a);
        if (t >= end_s) return up_of(b);
        const double f = (t - t0_s) / (end_s - t0_s);
        return up_of({a.pitch_deg + f * (b.pitch_deg - a.pitch_deg), a.roll_deg + f * (b.roll_deg - a.roll_deg)});
    }
};

Scenario scenario_of(const Condition& c) {
    const Orientation a{10, 5};
    const double dt = 1.0 / kRate_hz;
    switch (c.kind) {
        case Kind::kStepSmall: return {a, {13, 5}, kStill_s, kStill_s};
        case Kind::kStepLarge:
            // three axes: from nearly flat to past the vertical; two axes cannot leave the upper half
            return {a, c.axes == 3 ? Orientation{-50, 120} : Orientation{-40, 30}, kStill_s, kStill_s};
        case Kind::kSpike:
        case Kind::kKnock: return {a, a, kStill_s, kStill_s + (c.kind == Kind::kKnock ? 0.05 : dt)};
        case Kind::kRampFast: return {a, {-40, 5}, kStill_s, kStill_s + 3};
        case Kind::kRampSlow: return {a, {20, 5}, kStill_s, kStill_s + 10};
        case Kind::kHandling: return {a, {-30, 20}, kStill_s, kStill_s + 20};
    }
    return {a, a, kStill_s, kStill_s};
}

struct Result {
    double low = 1e300, high = 0, mean_sum = 0, mc_var_sum = 0, theory_var_sum = 0, late_s = 0;
    long mean_n = 0;
};

template <typename T>
Result run(const Condition& c, int seeds) {
    const Scenario sc = scenario_of(c);
    const long n = static_cast<long>(std::lround((kStill_s + kAfter_s) * kRate_hz));
    const long i0 = static_cast<long>(std::lround(sc.t0_s * kRate_hz));
    const long i_end = static_cast<long>(std::lround(sc.end_s * kRate_hz));
    // filter's steady variance ratio, by hand
    double ratio = 1;
    if (c.filter == clino::FilterKind::kMovingAverage) ratio = 1.0 / c.window;
    if (c.filter == clino::FilterKind::kLowPass) {
        const double a = 1 - std::exp(-2 * kPi * c.cutoff_hz / kRate_hz);
        ratio = a / (2 - a);
    }
    const Up ub = up_of(sc.b);
    const double theory =
        kSigma_g * std::sqrt(ratio) / (c.axes == 3 ? 1.0 : std::sqrt(1 - ub.x * ub.x));  // rad, at B
    std::vector<double> sum(static_cast<std::size_t>(n)), sum2(static_cast<std::size_t>(n));
    std::vector<double> ratio_k(static_cast<std::size_t>(n));
    std::vector<char> motion_k(static_cast<std::size_t>(n));
    Result r;
    for (int seed = 0; seed < seeds; ++seed) {
        typename clino::StaticInclinometer<T>::Params p;
        p.axes = c.axes;
        p.sample_rate_hz = T(kRate_hz);
        p.filter = c.window == 1 && c.filter == clino::FilterKind::kMovingAverage ? clino::FilterKind::kNone : c.filter;
        p.window_samples = c.window;
        p.lowpass_cutoff_hz = T(c.cutoff_hz);
        clino::StaticInclinometer<T> inc;
        if (inc.configure(p) != clino::InclinometerConfigError::kNone) std::abort();
        std::mt19937_64 rng(static_cast<std::uint64_t>(1000 + seed));
        std::normal_distribution<double> gauss;
        for (long k = 0; k < n; ++k) {
            const double t = static_cast<double>(k) / kRate_hz;
            Up u = sc.truth(t);
            if (c.kind == Kind::kSpike && k == i0) {
                u.x += 0.5;
                u.y -= 0.3;
            }
            if (c.kind == Kind::kHandling && k >= i0 && k < i_end) {  // carried: 0.05 g of shaking
                u.x += 0.05 * gauss(rng);
                u.y += 0.05 * gauss(rng);
                u.z += 0.05 * gauss(rng);
            }
            if (c.kind == Kind::kKnock && k >= i0 && k < i_end) {  // a knock: 0.3 g of random shaking
                u.x += 0.3 * gauss(rng);
                u.y += 0.3 * gauss(rng);
                u.z += 0.3 * gauss(rng);
            }
            clino::AccSample<T> s;
            s.acc_g = {static_cast<T>(u.x + kSigma_g * gauss(rng)), static_cast<T>(u.y + kSigma_g * gauss(rng)),
                       static_cast<T>(u.z + kSigma_g * gauss(rng))};
            const std::uint16_t f = inc.update(s);
            const clino::TiltOutput<T> o = inc.output();
            const double theta = static_cast<double>(o.theta_rad);
            sum[static_cast<std::size_t>(k)] += theta;
            sum2[static_cast<std::size_t>(k)] += theta * theta;
            ratio_k[static_cast<std::size_t>(k)] = static_cast<double>(o.theta_sigma_rad) / theory;
            motion_k[static_cast<std::size_t>(k)] = (f & clino::kTiltMotion) != 0;
        }
        // the evaluation starts 2 s after the last motion-flagged sample from t0 on (or after the
        // disturbance's end when nothing was flagged); for a step no later than t0 + 3 s
        long clear = i_end;
        for (long k = i0; k < n; ++k)
            if (motion_k[static_cast<std::size_t>(k)]) clear = k + 1 > clear ? k + 1 : clear;
        long start = clear + static_cast<long>(2 * kRate_hz);
        if (c.kind == Kind::kHandling) {
            // a motion longer than the noise time constant: from the end of the restart on
            // (kMinSamples still differences after the two that reach into the motion)
            const long restart = clear + clino::DifferenceNoiseEstimator<T>::kMinSamples + 2;
            start = restart > start ? restart : start;
        }
        if (c.kind == Kind::kStepSmall || c.kind == Kind::kStepLarge) {
            const long step3 = i0 + static_cast<long>(3 * kRate_hz);
            start = step3 < start ? step3 : start;
        }
        for (long k = start; k < n; ++k) {
            const double q = ratio_k[static_cast<std::size_t>(k)];
            r.low = q < r.low ? q : r.low;
            r.high = q > r.high ? q : r.high;
        }
        for (long k = i0; k < n; ++k) {
            const double q = ratio_k[static_cast<std::size_t>(k)];
            r.mean_sum += q;
            ++r.mean_n;
            if (!(q >= 0.7 && q <= 1.3)) {
                const double late = static_cast<double>(k - i0 + 1) / kRate_hz;
                r.late_s = late > r.late_s ? late : r.late_s;
            }
        }
    }
    for (long k = i_end + static_cast<long>(5 * kRate_hz); k < n; ++k) {
        const double m = sum[static_cast<std::size_t>(k)] / seeds;
        r.mc_var_sum += (sum2[static_cast<std::size_t>(k)] / seeds - m * m) * seeds / (seeds - 1.0);
        r.theory_var_sum += theory * theory;
    }
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    const bool use_float = argc > 1 && std::strcmp(argv[1], "float") == 0;
    const int seeds = argc > 2 ? std::atoi(argv[2]) : 40;
    const bool all_windows = argc > 3 && std::strcmp(argv[3], "all") == 0;
    if (seeds < 2) {
        std::fprintf(stderr, "static_err_recovery: seeds must be at least 2\n");
        return 2;
    }
    std::vector<int> windows;
    if (all_windows)
        for (int w = 1; w <= 64; ++w) windows.push_back(w);
    else
        windows = {1, 2, 4, 8, 16, 32, 64};
    std::printf("%-16s %-4s %-14s %7s %7s %7s %9s %9s\n", "disturbance", "axes", "filter", "low", "high", "mean",
                "late_s", "mc/theory");
    double worst_low = 1e300, worst_high = 0;
    for (const Kind kind : {Kind::kStepSmall, Kind::kStepLarge, Kind::kSpike, Kind::kKnock, Kind::kRampFast,
                            Kind::kRampSlow, Kind::kHandling})
        for (const int axes : {3, 2}) {
            std::vector<Condition> cs;
            for (const int w : windows) cs.push_back({kind, axes, clino::FilterKind::kMovingAverage, w, 1.0});
            for (const double fc : {0.5, 1.0, 5.0}) cs.push_back({kind, axes, clino::FilterKind::kLowPass, 16, fc});
            for (const Condition& c : cs) {
                const Result r = use_float ? run<float>(c, seeds) : run<double>(c, seeds);
                std::printf("%-16s %-4d %-14s %7.3f %7.3f %7.3f %9.2f %9.3f\n", name_of(kind), axes,
                            filter_name(c).c_str(), r.low, r.high, r.mean_sum / static_cast<double>(r.mean_n),
                            r.late_s, std::sqrt(r.mc_var_sum / r.theory_var_sum));
                worst_low = r.low < worst_low ? r.low : worst_low;
                worst_high = r.high > worst_high ? r.high : worst_high;
            }
        }
    std::printf("worst over all conditions: low %.3f high %.3f\n", worst_low, worst_high);
    return 0;
}
