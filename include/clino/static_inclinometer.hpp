// Static inclinometer: streaming tilt from a two- or three-axis accelerometer (note §1, §2,
// §4.1; the job of ST's MotionTL2).
//
// Data path per sample (one direction only):
//   raw (sensor frame, g) -> calibration -> axis remap (device frame) -> noise filter
//   -> [two-axis: synthesise z] -> zero reference -> angles, up vector, 1-sigma error.
// `update()` does the O(1) state update; `output()` derives every angle from the same
// filtered vector. Any number of instances; no heap, no globals; copy = checkpoint.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "clino/acc_calibration.hpp"
#include "clino/axis_remap.hpp"
#include "clino/filters.hpp"
#include "clino/noise_estimators.hpp"
#include "clino/scalar_traits.hpp"
#include "clino/tilt.hpp"
#include "clino/vec.hpp"

namespace clino {

// Status bits of a sample / an output (docs/conventions.md lists them).
inline constexpr std::uint16_t kTiltInvalid = 1u << 0;     // NaN/Inf or beyond +-255 g: skipped, state untouched
inline constexpr std::uint16_t kTiltSaturated = 1u << 1;   // a raw axis near full scale: reading clipped
inline constexpr std::uint16_t kTiltMotion = 1u << 2;      // |a| far from 1 g (3 axes) or scatter too high
inline constexpr std::uint16_t kTiltSettling = 1u << 3;    // filter or noise estimate not settled yet
inline constexpr std::uint16_t kTiltNoEstimate = 1u << 4;  // no valid sample yet: angles are NaN
inline constexpr std::uint16_t kTiltZeroed = 1u << 5;      // angles relative to a captured zero reference

enum class FilterKind : std::uint8_t { kNone, kMovingAverage, kLowPass };

enum class InclinometerConfigError : std::uint8_t {
    kNone = 0,
    kAxes,           // axes must be 2 or 3
    kSampleRate,     // sample_rate_hz must be finite and > 0
    kWindow,         // window_samples outside [1, capacity]
    kCutoff,         // lowpass_cutoff_hz outside (0, sample_rate_hz / 2)
    kRemapTwoAxis,   // a two-axis sensor cannot move its z axis into the plane
    kThreshold,      // a threshold is negative or NaN
};

inline const char* describe(InclinometerConfigError e) noexcept {
    switch (e) {
        case InclinometerConfigError::kNone: return "ok";
        case InclinometerConfigError::kAxes: return "axes must be 2 or 3";
        case InclinometerConfigError::kSampleRate: return "sample rate must be a positive number of Hz";
        case InclinometerConfigError::kWindow: return "moving-average window outside [1, capacity]";
        case InclinometerConfigError::kCutoff: return "low-pass cut-off must lie in (0, sample rate / 2)";
        case InclinometerConfigError::kRemapTwoAxis: return "a two-axis sensor's mounting must keep its z axis vertical (third letter u or d)";
        case InclinometerConfigError::kThreshold: return "thresholds must be non-negative numbers";
    }
    return "unknown error";
}

template <typename T>
struct StaticInclinometerParams {
    int axes = 3;                          // 2 or 3 measured axes
    T sample_rate_hz = T(50);              // nominal output data rate, Hz; (0, inf)
    FilterKind filter = FilterKind::kMovingAverage;
    int window_samples = 16;               // moving-average length n, [1, Capacity]
    T lowpass_cutoff_hz = T(1);            // first-order low-pass cut-off, Hz; (0, rate/2)
    T full_scale_g = T(2);                 // sensor full scale, g; 0 disables the check
    T saturation_fraction = T(0.98);       // |raw| >= fraction * full scale flags saturation
    T motion_magnitude_g = T(0.05);        // 3 axes: | |a| - 1 g | above this flags motion; 0 off
    T motion_std_g = T(0.005);             // short-term RMS scatter above this flags motion; 0 off
    T motion_time_constant_s = T(0.2);     // averaging time of that scatter, s
    T noise_time_constant_s = T(10);       // averaging time of the noise-level estimate, s
    AxisRemap remap = AxisRemap::identity();  // sensor -> device frame
};

template <typename T>
struct AccSample {
    Vec3<T> acc_g{};                                         // sensor frame, g; z unused with 2 axes
    T time_s = std::numeric_limits<T>::quiet_NaN();          // optional, carried through
    T temp_degc = std::numeric_limits<T>::quiet_NaN();       // optional, for the calibration
};

template <typename T>
struct TiltOutput {
    T theta_rad;    // eq. 4: X axis vs horizontal, [-pi/2, pi/2]
    T psi_rad;      // eq. 5: Y axis vs horizontal, [-pi/2, pi/2]
    T phi_rad;      // eq. 6: XY plane vs horizontal, [0, pi/2]
    T tilt_rad;     // z axis vs upward vertical, [0, pi]
    T pitch_rad;    // eq. 8, [-pi/2, pi/2]
    T roll_rad;     // eq. 8, (-pi, pi]
    T plane_rad;    // single plane atan2(X, Y), eq. 3, [0, 2 pi)
    Vec3<T> up;     // unit upward vertical in the (zeroed) device frame
    T theta_sigma_rad;  // estimated 1-sigma noise of theta_rad (err_deg in the CLI)
    std::uint16_t flags;
};

template <typename T, int WindowCapacity = 64>
class StaticInclinometer {
public:
    using Params = StaticInclinometerParams<T>;
    using Calibration = AccCalibration<T>;
    static constexpr int kWindowCapacity = WindowCapacity;

    // The default parameters, with the window shortened to the capacity when that is smaller.
    StaticInclinometer() noexcept {
        Params p{};
        if (p.window_samples > WindowCapacity) p.window_samples = WindowCapacity;
        configure(p);
    }

    // Validates and applies the parameters, then resets the state. On error nothing changes.
    InclinometerConfigError configure(const Params& p) noexcept {
        const InclinometerConfigError e = validate(p);
        if (e != InclinometerConfigError::kNone) return e;
        params_ = p;
        // Full-scale check off: a limit no finite reading reaches. Otherwise the same product
        // the check always used.
        saturation_limit_ = p.full_scale_g > T(0) ? p.saturation_fraction * p.full_scale_g
                                                  : std::numeric_limits<T>::infinity();
        prepare_transform();
        average_.configure(p.window_samples);
        lowpass_.configure(p.filter == FilterKind::kLowPass ? p.lowpass_cutoff_hz : p.sample_rate_hz,
                           p.sample_rate_hz);
        noise_.configure(p.noise_time_constant_s * p.sample_rate_hz);
        scatter_.configure(p.motion_time_constant_s * p.sample_rate_hz);
        // | |a| - 1 | > m  <=>  |a|^2 outside [(1 - m)^2, (1 + m)^2]: no square root per sample.
        // Switched off (two axes or m = 0): a band no finite |a|^2 leaves.
        const T inf = std::numeric_limits<T>::infinity();
        const T low = T(1) - p.motion_magnitude_g;
        const bool magnitude_on = p.axes == 3 && p.motion_magnitude_g > T(0);
        motion_norm2_low_ = !magnitude_on ? -inf : (low > T(0) ? low * low : T(0));
        motion_norm2_high_ = !magnitude_on ? inf : (T(1) + p.motion_magnitude_g) * (T(1) + p.motion_magnitude_g);
        // Scatter test off (0): a variance no sample reaches.
        motion_var_limit_ = p.motion_std_g > T(0) ? p.motion_std_g * p.motion_std_g : inf;
        reset();
        return InclinometerConfigError::kNone;
    }

    static InclinometerConfigError validate(const Params& p) noexcept {
        if (p.axes != 2 && p.axes != 3) return InclinometerConfigError::kAxes;
        if (!(p.sample_rate_hz > T(0)) || !std::isfinite(p.sample_rate_hz)) return InclinometerConfigError::kSampleRate;
        if (p.filter == FilterKind::kMovingAverage && (p.window_samples < 1 || p.window_samples > WindowCapacity))
            return InclinometerConfigError::kWindow;
        if (p.filter == FilterKind::kLowPass &&
            !(p.lowpass_cutoff_hz > T(0) && p.lowpass_cutoff_hz < p.sample_rate_hz / T(2)))
            return InclinometerConfigError::kCutoff;
        if (p.axes == 2 && !p.remap.keeps_z_axis()) return InclinometerConfigError::kRemapTwoAxis;
        const T thresholds[] = {p.full_scale_g, p.saturation_fraction, p.motion_magnitude_g, p.motion_std_g,
                                p.motion_time_constant_s, p.noise_time_constant_s};
        for (T t : thresholds)
            if (!(t >= T(0))) return InclinometerConfigError::kThreshold;
        return InclinometerConfigError::kNone;
    }

    void reset() noexcept {
        average_.reset();
        lowpass_.reset();
        noise_.reset();
        scatter_.reset();
        have_estimate_ = false;
        settled_ = false;
        last_flags_ = static_cast<std::uint16_t>(kTiltNoEstimate | kTiltSettling);
    }

    const Params& params() const noexcept { return params_; }
    void set_calibration(const Calibration& c) noexcept {
        calibration_ = c;
        prepare_transform();
    }
    const Calibration& calibration() const noexcept { return calibration_; }

    // Feeds one sample; returns its flags. An invalid sample changes nothing but the flags.
    std::uint16_t update(const AccSample<T>& s) noexcept {
        const bool three = params_.axes == 3;
        Vec3<T> raw = s.acc_g;
        if (!three) raw.z = T(0);
        // With the moving average, or the low-pass once started, the sign of a zero component
        // cannot reach any state (a zero is quantised to 0; the low-pass adds it to a difference,
        // the estimators square it), so the identity calibration may leave it as it came.
        const bool zero_sign_free = params_.filter == FilterKind::kMovingAverage ||
                                    (params_.filter == FilterKind::kLowPass && lowpass_.started());
        const Vec3<T> dev = device_g(raw, s.temp_degc, zero_sign_free);
        // A calibrated reading beyond +-kMaxReading_g is no acceleration a MEMS part reports but
        // a corrupted sample: squared in the noise and scatter estimators it would overflow to
        // inf and then NaN, for good (and a calibration can turn finite input into NaN). It is
        // skipped like NaN input. NaN or Inf in the raw reading needs no check of its own: every
        // path of device_g() carries it into the device vector (Inf times a zero coefficient is
        // NaN), where this test rejects it.
        if (!plausible(dev)) return reject();
        // Saturation on the raw reading (with two axes raw.z is 0, which reaches a limit <= 0
        // only when raw.x does too).
        std::uint16_t flags = 0;
        if (std::fabs(raw.x) >= saturation_limit_ || std::fabs(raw.y) >= saturation_limit_ ||
            std::fabs(raw.z) >= saturation_limit_)
            flags |= kTiltSaturated;

        scatter_.push(dev);
        const T n2 = norm_squared(dev);  // with two axes the band is (-inf, inf)
        const bool moving =
            n2 < motion_norm2_low_ || n2 > motion_norm2_high_ || scatter_.total_variance() > motion_var_limit_;
        if (moving) flags |= kTiltMotion;
        // The noise estimate holds during motion and clips outliers (noise_estimators.hpp): a
        // change of position, a knock or a spike does not inflate err_deg afterwards.
        noise_.push(dev, moving);
        // The filtered vector itself is formed when it is read (filtered()): output() may run at
        // a fraction of the sample rate.
        switch (params_.filter) {
            case FilterKind::kNone: break;  // filtered() is the noise estimator's last sample
            case FilterKind::kMovingAverage: average_.push_in_range(dev); break;
            case FilterKind::kLowPass: lowpass_.push(dev); break;
        }
        have_estimate_ = true;

        // settled() cannot turn false again before a reset (the window stays full, the
        // low-pass variance ratio only falls, the noise estimate once ready stays ready): once
        // seen, cached.
        if (!settled_) settled_ = settled();
        if (!settled_) flags |= kTiltSettling;
        last_flags_ = flags;
        return flags;
    }

    // All angles from the current filtered vector. NaN angles before the first valid sample.
    TiltOutput<T> output() const noexcept {
        TiltOutput<T> o{};
        o.flags = static_cast<std::uint16_t>(last_flags_ | (zeroed_ ? kTiltZeroed : 0));
        if (!have_estimate_) {
            const T nan = std::numeric_limits<T>::quiet_NaN();
            o.theta_rad = o.psi_rad = o.phi_rad = o.tilt_rad = o.pitch_rad = o.roll_rad = o.plane_rad = nan;
            o.up = {nan, nan, nan};
            o.theta_sigma_rad = nan;
            o.flags = static_cast<std::uint16_t>(o.flags | kTiltNoEstimate);
            return o;
        }
        const Vec3<T> f = filtered();
        const Vec3<T> u = params_.axes == 3 ? f : up_from_two_axis(f.x, f.y);
        const Vec3<T> v = zeroed_ ? zero_rotation_ * u : u;
        o.theta_rad = theta_rad(v);
        o.psi_rad = psi_rad(v);
        o.phi_rad = phi_rad(v);
        // tilt = atan2(r, z) and phi = atan2(r, |z|) with r = |(x, y)| >= 0: tilt is phi for
        // z >= +0 and pi - phi below the horizon (z <= -0, so that atan2(0, -0) = pi holds).
        // One atan2 fewer per output; the subtraction adds at most half an ulp of pi, the
        // absolute accuracy atan2 itself has near pi, while phi keeps its relative accuracy.
        o.tilt_rad = std::signbit(v.z) ? kPi<T> - o.phi_rad : o.phi_rad;
        o.pitch_rad = o.theta_rad;
        o.roll_rad = roll_rad(v);
        o.plane_rad = plane_rad(v);
        o.up = up_vector(v);
        o.theta_sigma_rad = theta_sigma(f, u, v);
        return o;
    }

    // Tare: the current orientation becomes the zero reference. False without an estimate.
    bool zero() noexcept { return have_estimate_ && zero_to(filtered()); }

    // Tare to a given device-frame acceleration (g) instead of the filter's, e.g. the mean of
    // to_device_g() over a long still period: a longer average than the filter window gives
    // a reference with less noise. False (nothing changes) for NaN or a vector without
    // direction.
    bool zero_to(const Vec3<T>& device_acc_g) noexcept {
        if (!finite(device_acc_g)) return false;
        const Vec3<T> u = params_.axes == 3 ? device_acc_g : up_from_two_axis(device_acc_g.x, device_acc_g.y);
        const T n = norm(u);
        if (!(n * n >= ScalarTraits<T>::kTinyNormSquared)) return false;
        zero_rotation_ = rotation_to_up((T(1) / n) * u);
        zeroed_ = true;
        return true;
    }
    void clear_zero() noexcept {
        zeroed_ = false;
        zero_rotation_ = Mat3<T>::identity();
    }
    bool zeroed() const noexcept { return zeroed_; }

    // Filtered acceleration in the device frame (g), before two-axis synthesis and zeroing
    // (the zero vector before the first valid sample).
    Vec3<T> filtered_acc_g() const noexcept { return filtered(); }

    // A sample as the filters see it: calibrated, then remapped into the device frame (g).
    // With two axes z is 0 (it is synthesised after filtering). A NaN or Inf reading gives a
    // vector with NaN or Inf in it.
    Vec3<T> to_device_g(const AccSample<T>& s) const noexcept {
        Vec3<T> raw = s.acc_g;
        if (params_.axes != 3) raw.z = T(0);
        return device_g(raw, s.temp_degc, false);
    }
    // Estimated per-axis white-noise standard deviation of the input (g, device frame).
    Vec3<T> noise_std_g() const noexcept {
        const Vec3<T> v = noise_.variance();
        return {std::sqrt(v.x), std::sqrt(v.y), std::sqrt(v.z)};
    }
    // Factor by which the filter shrinks the noise variance now (eq. 10).
    T variance_ratio() const noexcept {
        switch (params_.filter) {
            case FilterKind::kMovingAverage: return average_.template variance_ratio<T>();
            case FilterKind::kLowPass: return lowpass_.variance_ratio();
            case FilterKind::kNone: break;
        }
        return T(1);
    }
    bool settled() const noexcept {
        if (!noise_.ready()) return false;
        switch (params_.filter) {
            case FilterKind::kMovingAverage: return average_.full();
            case FilterKind::kLowPass:
                // within 5 % of the steady state: err_deg then equals its long-run value
                return lowpass_.variance_ratio() <= T(1.05) * lowpass_.steady_variance_ratio();
            case FilterKind::kNone: break;
        }
        return true;
    }

private:
    // The largest plausible reading (g): the range of the moving average's grid.
    static constexpr T kMaxReading_g = static_cast<T>(MovingAverage3<WindowCapacity>::kLimit_g);

    // How device_g() maps a reading, chosen when the calibration or the mounting is set.
    enum class Transform : std::uint8_t {
        kCopy,       // identity calibration, identity mounting
        kRemap,      // identity calibration: the mounting alone
        kMatrix,     // drift terms, then one product with P R M (P: the mounting)
    };

    // The remap's signed permutation folded into R M: row i of P R M is sign_i times row
    // source_i of R M (exact), so a general calibration costs one 3x3 product per sample
    // instead of two plus the remap.
    void prepare_transform() noexcept {
        const AxisRemap& m = params_.remap;
        const bool identity_remap = m.source[0] == 0 && m.source[1] == 1 && m.source[2] == 2 && m.sign[0] == 1 &&
                                    m.sign[1] == 1 && m.sign[2] == 1;
        device_matrix_ = Mat3<T>::identity();
        if (calibration_.is_identity()) {
            transform_ = identity_remap ? Transform::kCopy : Transform::kRemap;
            return;
        }
        // A NaN or Inf coefficient in R or M makes the full product NaN or Inf in every
        // component whatever the reading (0 times NaN is NaN), and so does P R M: both reject
        // every sample, so one path serves.
        const Mat3<T> c = calibration_.combined_matrix();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) device_matrix_.m[i][j] = T(m.sign[i]) * c.m[m.source[i]][j];
        transform_ = Transform::kMatrix;
    }

    // Calibration and remap of a raw reading whose z is already 0 for two axes. With
    // zero_sign_free the identity calibration may return -0 where apply() gives +0, or Inf
    // where it gives NaN (both rejected alike).
    Vec3<T> device_g(const Vec3<T>& raw, T temp_degc, bool zero_sign_free) const noexcept {
        Vec3<T> dev;
        switch (transform_) {
            case Transform::kCopy:  // z stays +0 for two axes
                return zero_sign_free ? raw : Calibration::identity_applied(raw);
            case Transform::kRemap:
                dev = params_.remap.apply(zero_sign_free ? raw : Calibration::identity_applied(raw));
                break;
            case Transform::kMatrix:
            default: dev = device_matrix_ * calibration_.apply_drift(raw, temp_degc); break;
        }
        if (params_.axes != 3) dev.z = T(0);
        return dev;
    }

    Vec3<T> filtered() const noexcept {
        switch (params_.filter) {
            case FilterKind::kMovingAverage: return average_.template mean<T>();
            case FilterKind::kLowPass: return lowpass_.mean();  // zero before the first sample
            case FilterKind::kNone: break;
        }
        return noise_.last();  // the last valid sample
    }

    static bool finite(const Vec3<T>& v) noexcept {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    }
    static bool plausible(const Vec3<T>& v) noexcept {  // false for NaN too
        return std::fabs(v.x) <= kMaxReading_g && std::fabs(v.y) <= kMaxReading_g && std::fabs(v.z) <= kMaxReading_g;
    }
    // An invalid sample: only the flags change.
    std::uint16_t reject() noexcept {
        last_flags_ = static_cast<std::uint16_t>(kTiltInvalid | (have_estimate_ ? 0 : kTiltNoEstimate) |
                                                 (settled() ? 0 : kTiltSettling));
        return last_flags_;
    }

    // 1-sigma of theta from the measured noise, the filter's variance ratio and the Jacobian
    // at the current angle: sigma^2 = ratio * sum_i (d theta / d a_i)^2 sigma_i^2.
    T theta_sigma(const Vec3<T>& f, const Vec3<T>& u, const Vec3<T>& v) const noexcept {
        // No direction (three-axis free fall): theta carries no information. The Jacobian is the
        // zero vector there, which would claim a perfect angle; report the ceiling instead.
        if (norm_squared(v) < ScalarTraits<T>::kTinyNormSquared) return kPi<T>;
        // Before the third valid sample there is no noise measurement at all: unknown, not 0.
        if (noise_.count() == 0) return std::numeric_limits<T>::quiet_NaN();
        Vec3<T> g = theta_gradient_rad_per_g(v);
        if (zeroed_) g = row_times(g, zero_rotation_);  // d theta/d u = (d theta/d v) R
        if (params_.axes == 2) {
            if (u.z == T(0)) {
                // Past the horizon (x^2 + y^2 >= 1) up_from_two_axis normalises p = (x, y, 0):
                // du/dp = (I - u u^T) / |p| and z stays 0. (Folding dz/dx = -x/z in would
                // divide by zero here although theta is well defined: a two-axis part whose
                // XY plane is vertical sits at this point half of the time.)
                const T r = std::sqrt(f.x * f.x + f.y * f.y);
                if (r * r < ScalarTraits<T>::kTinyNormSquared) return kPi<T>;
                const T along = g.x * u.x + g.y * u.y;
                g.x = (g.x - along * u.x) / r;
                g.y = (g.y - along * u.y) / r;
            } else {
                // z = sqrt(1 - x^2 - y^2) is not measured: fold dz/dx = -x/z, dz/dy = -y/z in.
                if (u.z * u.z < ScalarTraits<T>::kTinyNormSquared) return kPi<T>;
                g.x -= g.z * u.x / u.z;
                g.y -= g.z * u.y / u.z;
            }
            g.z = T(0);
        }
        const Vec3<T> var = noise_.variance();
        const T s2 = variance_ratio() * (g.x * g.x * var.x + g.y * g.y * var.y + g.z * g.z * var.z);
        const T s = std::sqrt(s2);
        return s < kPi<T> ? s : kPi<T>;
    }

    // The rotation R with R * up_unit = +z, by the shortest arc (Rodrigues).
    static Mat3<T> rotation_to_up(const Vec3<T>& up_unit) noexcept {
        const Vec3<T> z{T(0), T(0), T(1)};
        const Vec3<T> k = cross(up_unit, z);
        const T s = norm(k);
        const T c = up_unit.z;
        if (s * s < ScalarTraits<T>::kTinyNormSquared) {
            if (c > T(0)) return Mat3<T>::identity();
            Mat3<T> flip{};  // upside down: half turn about x
            flip.m[0][0] = T(1);
            flip.m[1][1] = T(-1);
            flip.m[2][2] = T(-1);
            return flip;
        }
        return rotation_about_axis((T(1) / s) * k, s, c);
    }

    T motion_norm2_low_ = T(0);   // squared-magnitude band outside which a 3-axis sample is motion
    T motion_norm2_high_ = T(0);
    T motion_var_limit_ = T(0);   // short-term scatter variance above which a sample is motion
    T saturation_limit_ = T(0);   // raw |a_i| at or above this flags saturation (+inf: check off)
    Params params_{};
    Calibration calibration_{};
    Mat3<T> device_matrix_ = Mat3<T>::identity();  // P R M for Transform::kMatrix
    MovingAverage3<WindowCapacity> average_{};
    LowPass3<T> lowpass_{};
    DifferenceNoiseEstimator<T> noise_{};
    EwVariance3<T> scatter_{};
    Mat3<T> zero_rotation_ = Mat3<T>::identity();
    std::uint16_t last_flags_ = static_cast<std::uint16_t>(kTiltNoEstimate | kTiltSettling);
    bool have_estimate_ = false;
    bool zeroed_ = false;
    bool settled_ = false;  // settled() was true since the last reset
    Transform transform_ = Transform::kCopy;
};

}  // namespace clino
