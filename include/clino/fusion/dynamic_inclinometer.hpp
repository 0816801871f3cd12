// Dynamic inclinometer: tilt from an accelerometer and a gyroscope under motion, vibration and
// external acceleration (the note's §5, Fig. 15-17), with online gyro-bias estimation. The job
// of ST's MotionDI, from published methods (docs/fusion.md derives every step).
//
// An error-state Kalman filter on the direction of gravity:
//   nominal state  q (sensor -> Earth, heading free), gyro bias b (sensor frame, rad/s),
//                  horizontal velocity v (Earth frame, m/s)
//   error state    e = (e_x, e_y): the horizontal Earth-frame components of the true up vector
//                  seen through the estimate (rad, small); db (3); dv (2)
//   per sample     q <- q exp((w - b) dt); v <- v + g dt (R(q) a)_xy; the error transition
//                  e <- e + G db (G = dt [R_1; -R_0]), dv <- dv + h e (h = -g f_z dt) is
//                  accumulated over the filter period
//   per period     (filter_period_s, e.g. 100 Hz, as PX4 EKF2 does on IMU deltas) the
//                  covariance is propagated once and the measurements of the period applied:
//     accelerometer  mean of the horizontal part of R(q) a/|a| = e + noise + external
//                    acceleration; its variance adapts to | |a| - 1 g | and to the innovation,
//                    coloured (correlation time), gated
//     velocity       the pseudo-measurement v = 0: hand-held motion goes nowhere, so a tilt
//                    error shows as a drifting integral of the accelerometer; a vehicle's
//                    velocity violates it and is cut loose from the tilt by the gate; with a
//                    forward speed (odometer, GNSS) the velocity is measured instead
//     rest           gyro and accelerometer steady: mean rate = b (zero-rate update), v = 0
//   temperature    the bias follows a calibrated and/or learned slope as the die warms
// The heading is integrated but never corrected (a tilt sensor cannot observe it); it is not in
// the error state, because a rotation about the vertical leaves the up vector unchanged.
//
// Core rules: no heap, no exceptions, no globals, O(1) per sample; every parameter is in
// physical units independent of the sample rate (per-step coefficients follow from the time
// step, which comes from the time stamps). Copying the State is a checkpoint.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "clino/acc_calibration.hpp"
#include "clino/filters.hpp"
#include "clino/fusion/gyro_temperature.hpp"
#include "clino/fusion/quaternion.hpp"
#include "clino/scalar_traits.hpp"
#include "clino/tilt.hpp"
#include "clino/vec.hpp"

namespace clino {

// Status bits of a sample (the `flags` column of `clino fuse`; docs/fusion.md lists them).
inline constexpr std::uint16_t kFusionInvalid = 1u << 0;        // NaN/Inf/implausible input or time not increasing: skipped, the estimate untouched (a late stamp moves only the clock-restart count)
inline constexpr std::uint16_t kFusionAccSaturated = 1u << 1;   // an accelerometer axis near its full scale: not used
inline constexpr std::uint16_t kFusionGyroSaturated = 1u << 2;  // a gyro axis near its full scale: tilt uncertainty grows
inline constexpr std::uint16_t kFusionRest = 1u << 3;           // rest detected: zero-rate and zero-velocity update
inline constexpr std::uint16_t kFusionExternalAcc = 1u << 4;    // external acceleration detected (measurement noise raised)
inline constexpr std::uint16_t kFusionRejected = 1u << 5;       // accelerometer update rejected by the innovation gate
inline constexpr std::uint16_t kFusionReinitialised = 1u << 6;  // tilt (re)initialised from this sample: first sample, gap
inline constexpr std::uint16_t kFusionGap = 1u << 7;            // the time step exceeded max_gap_s
inline constexpr std::uint16_t kFusionNoEstimate = 1u << 8;     // no estimate yet: outputs are NaN
inline constexpr std::uint16_t kFusionSpeedRejected = 1u << 9;  // a speed reading disagreed with the integrated acceleration (slip): not used

enum class FusionConfigError : std::uint8_t {
    kNone = 0,
    kNegative,    // a parameter is negative, NaN or infinite
    kZero,        // a parameter that must be positive is zero
    kSampleRate,  // sample_rate_hz is negative, NaN or infinite
    kBiasSigma,   // gyro_bias_sigma_max_rads < gyro_bias_sigma_init_rads
    kSaturation,  // saturation_fraction outside [0.5, 1]
    kRange,       // a parameter outside its stated range (fusion_param_range())
    kSpeedAxis,   // the speed axis is not a unit vector
};

inline const char* describe(FusionConfigError e) noexcept {
    switch (e) {
        case FusionConfigError::kNone: return "ok";
        case FusionConfigError::kNegative: return "fusion parameters must be finite non-negative numbers";
        case FusionConfigError::kZero: return "noise densities, sigmas, time constants, the gate and the gap must be positive";
        case FusionConfigError::kSampleRate: return "sample rate must be 0 (from time stamps) or a positive number of Hz";
        case FusionConfigError::kBiasSigma: return "gyro_bias_sigma_max must be at least gyro_bias_sigma_init";
        case FusionConfigError::kSaturation: return "saturation fraction must lie in [0.5, 1]";
        case FusionConfigError::kRange: return "outside the stated range";
        case FusionConfigError::kSpeedAxis: return "the speed axis must be a unit vector";
    }
    return "unknown error";
}

// The error state: tilt e (2, rad), gyro bias error (3, rad/s), horizontal velocity error (2, m/s).
inline constexpr int kFusionStates = 7;
// Consecutive samples, each after the one before but all behind the last accepted time stamp,
// that make a clock restart (update() re-initialises on the last of them).
inline constexpr int kClockRestartSamples = 8;
inline constexpr int kFusionPacked = kFusionStates * (kFusionStates + 1) / 2;

// Index of element (i, j) of the packed upper triangle (row by row).
constexpr int fusion_index(int i, int j) noexcept {
    return i <= j ? i * kFusionStates - (i * (i - 1)) / 2 + (j - i) : fusion_index(j, i);
}

// Standard gravity, m/s^2: the velocity is the integral of g times the specific force in g.
template <typename T>
constexpr T kGravity_mps2 = T(9.80665);

// Every parameter: unit in the name, default, the range it was chosen for, and why the default
// (docs/fusion.md has the table). The range configure() accepts is fusion_param_range() below.
// None depends on the sample rate.
template <typename T>
struct DynamicInclinometerParams {
    // ---- gyroscope ----
    // White noise (angle random walk), rad/s/sqrt(Hz). Default 0.01 deg/s/sqrt(Hz): the upper end
    // of consumer and industrial MEMS IMUs (0.003-0.01). Range (0, 0.02 deg/s/sqrt(Hz)] typical.
    T gyro_noise_density_rads_per_rthz = T(0.01) * kRadPerDeg<T>;
    // Bias random walk (rate random walk plus slow unmodelled drift), rad/s/sqrt(s). Default
    // 0.002 deg/s/sqrt(s): the bias may move 0.02 deg/s in 100 s. Range [0, 0.1 deg/s/sqrt(s)].
    T gyro_bias_walk_rads_per_rts = T(0.002) * kRadPerDeg<T>;
    // Bias uncertainty before any information, 1 sigma, rad/s. Default 1 deg/s (an untrimmed
    // MEMS zero-rate level). Range (0, 10 deg/s].
    T gyro_bias_sigma_init_rads = T(1) * kRadPerDeg<T>;
    // Ceiling of the bias uncertainty (the part along the vertical is unobservable and would
    // grow for ever), rad/s; at least the initial one. Default 1 deg/s.
    T gyro_bias_sigma_max_rads = T(1) * kRadPerDeg<T>;
    // Rate-proportional error (scale factor, cross-axis, misalignment, g-sensitivity) as a noise
    // density per unit rate, 1/sqrt(Hz): the tilt variance grows by (k |w|)^2 dt. Default 0.001:
    // 0.1 % of the rate decorrelating within a second (MEMS gyros: 0.3-1 % scale and cross-axis
    // errors, which largely cancel when the motion turns back and forth; a factory-trimmed part
    // keeps well under 0.5 %). Range [0, 0.05].
    T gyro_scale_noise_per_rthz = T(0.001);
    // Latency of a reading behind its time stamp, in sample periods. MEMS gyroscopes low-pass and
    // decimate digitally, which delays the output by about one period; the integration treats a
    // reading as the mean rate over the period before its stamp (half a period late). The outputs
    // are the attitude extrapolated with the latest rate over (delay - 1/2) periods. Default 1,
    // range [0, 5].
    T gyro_delay_periods = T(1);
    // Full scale, rad/s: an axis at saturation_fraction of it flags over-range. 0: no check.
    T gyro_full_scale_rads = T(0);
    // 1 sigma of the unknown rate beyond the full scale while saturated, rad/s. Default 200 deg/s.
    T gyro_saturation_excess_rads = T(200) * kRadPerDeg<T>;
    // A rate that jumps by more than this from the last accepted sample, and that the next
    // sample does not repeat, is a spike (a bit error, a glitch on the bus): the sample is
    // refused (flag invalid). A real step in the rate is taken one sample later. Default 10 rad/s
    // (573 deg/s in one sample: a hand turns 500 rad/s^2 at most, 5 rad/s in a 100 Hz period).
    // 0: no check.
    T gyro_spike_rads = T(10);

    // ---- accelerometer ----
    // White noise density, g/sqrt(Hz). Default 300 ug/sqrt(Hz) (consumer IMUs: 70-400). Range (0, 0.01].
    T acc_noise_density_g_per_rthz = T(300e-6);
    // Full scale, g: an axis at saturation_fraction of it is not used. 0: no check.
    T acc_full_scale_g = T(0);
    // 1 sigma of the offset left after calibration, per axis, g. No filter removes it (it tilts
    // the reading at rest as much as in motion), so it is added to tilt_sigma_rad, not to the
    // filter. A calibration with offset_sigma_g (clino calibrate) replaces it. Default 0.005 g
    // (a factory- or user-calibrated part; untrimmed MEMS offsets are 0.02-0.05 g). Range [0, 0.1].
    T acc_offset_sigma_g = T(0.005);
    // 1 sigma of the sensitivity (gain) error per axis, relative (0.02 = 2 %), and of the
    // cross-axis sensitivity (the fraction of one axis's force read on another). Like the
    // offset they tilt the reading at rest as much as in motion, by an amount that depends on
    // the orientation (a gain error does nothing to a level sensor), so they enter
    // tilt_sigma_rad only. A calibration's gain_sigma replaces them (the cross-axis term only
    // when it fitted a full matrix). Default 0: the default offset sigma stands for the whole
    // calibration residual. clino fuse --sensor sets them from the part. Range [0, 0.1].
    T acc_sensitivity_sigma = T(0);
    T acc_cross_axis_sigma = T(0);
    // Fraction of a full scale that counts as saturated. Default 0.98, range [0.5, 1].
    T saturation_fraction = T(0.98);

    // ---- external acceleration ----
    // Floor of the modelled external acceleration, 1 sigma per horizontal axis, g: what is left
    // at rest (tremor, table vibration) and the accelerometer's calibration error. Default
    // 0.01 g. Range (0, 1].
    T ext_acc_floor_g = T(0.01);
    // Averaging time of the external-acceleration variance estimate, s. Default 1. Range (0, 100].
    T ext_acc_time_constant_s = T(1);
    // Correlation time of external acceleration, s: it is coloured (a hand, a vehicle), so
    // successive samples do not average it down as white noise. The measurement variance per
    // filter period is sigma_ext^2 * max(1, tau / period): the information per second does not
    // depend on the rates. Default 0.16 s = 1 / (2 pi 1 Hz), motion at the motion frequency below.
    // Range (0, 10].
    T ext_acc_correlation_time_s = T(0.16);
    // External acceleration above this (1 sigma, g) sets the flag. Default 0.05 g.
    T ext_acc_flag_g = T(0.05);
    // Innovation gate, sigma: an accelerometer update beyond it is rejected, a velocity
    // innovation beyond it cuts the velocity loose from the tilt. Default 4. Range (0, inf).
    T gate_sigma = T(4);
    // After this long of consecutive rejections the accelerometer update is taken again,
    // down-weighted to the gate (the tilt may be wrong, not the accelerometer), s. Default 5.
    T reject_timeout_s = T(5);

    // ---- bounded velocity ----
    // Hand-held and in-place motion goes nowhere: the horizontal velocity, the integral of the
    // external acceleration, stays small and returns to zero. A tilt error e makes the integrated
    // velocity drift at g e, which this prior exposes long after the acceleration itself has
    // averaged away. The prior is the pseudo-measurement v = 0 with 1 sigma at least
    // velocity_sigma_mps, raised to the velocity the motion implies (external acceleration over
    // 2 pi motion_frequency_hz, and the observed velocity spread), with correlation time
    // velocity_correlation_time_s.
    T velocity_sigma_mps = T(0.2);           // m/s, default 0.2 (slow hand motion), range (0, 100]
    T velocity_correlation_time_s = T(0.16);  // s, default 1 / (2 pi 1 Hz), range (0, 100]
    T velocity_time_constant_s = T(3);       // averaging time of the velocity spread, s, default 3
    T motion_frequency_hz = T(2);            // dominant frequency of the motion, Hz, default 2 (hand-held)
    T rest_velocity_sigma_mps = T(0.01);     // velocity at rest, 1 sigma, m/s (zero-velocity update)
    // A velocity spread beyond this is no hand: a vehicle or a walk. The prior is then dropped
    // (the velocity is decorrelated from the tilt) until the spread falls again. m/s, default 3.
    T velocity_max_mps = T(3);
    // A velocity beyond velocity_max_mps for vehicle_detect_s is a vehicle (no hand keeps 3 m/s
    // for 2 s: 6 m), and the platform stays one for vehicle_memory_s (it stops and drives on). A vehicle's accelerations last seconds
    // (a speed-up, a curve): while in motion its external acceleration is modelled with
    // correlation time vehicle_acc_correlation_time_s, so that a sustained one does not average
    // down into the tilt and the bias. Rest needs a mean rate below tilt_reset_rate_rads (a
    // curve at speed is as quiet as a stop: 0.2 deg/s at 25 m/s is 0.009 g lateral) and the
    // accelerometer mean within vehicle_rest_acc_drift_g of the first quiet sample (a vehicle
    // starts off as smoothly as that: 0.005 g is reached 0.7 s into a 3 m/s^2 speed-up).
    T vehicle_detect_s = T(2);                           // s, default 2, range [0.01, 1e4]
    T vehicle_memory_s = T(60);                          // s, default 60, range [0.1, 1e6]
    T vehicle_acc_correlation_time_s = T(10);            // s, default 10 (a speed-up, a curve), range [0.001, 100]
    T vehicle_rest_acc_drift_g = T(0.005);               // g, default 0.005, range [1e-4, 1]

    // ---- speed aiding (FusionSample::speed_mps: odometer, wheel speed, GNSS) ----
    // The vehicle moves along this sensor-frame unit vector (|axis| within 0.1 % of 1): its velocity is
    // speed * axis, so its acceleration is d(speed)/dt * axis plus the centripetal
    // rate x velocity. Default +x.
    T speed_axis_x = T(1);
    T speed_axis_y = T(0);
    T speed_axis_z = T(0);
    T speed_noise_mps = T(0.1);   // 1 sigma of one speed reading, m/s. Default 0.1, range [0.001, 100]

    // ---- rest detection ----
    // Rest: for at least rest_min_duration_s every sample is quiet: the rate within
    // rest_gyro_deviation_rads of the bias (plus 3 sigma of the bias and of the noise), the
    // accelerometer within rest_acc_deviation_g of its mean since the quiet began (a low-pass
    // with rest_filter_time_constant_s), that mean within rest_acc_drift_g of the first quiet
    // sample (a slowly building acceleration, a slow turn, is not rest), and the accelerometer in
    // line with the tilt (rest_tilt_rad plus 3 sigma of the tilt: a vehicle in a steady
    // acceleration is as still as a table, but its accelerometer points elsewhere); and the mean
    // rate within rest_rate_rads of the bias (plus 3 sigma).
    T rest_min_duration_s = T(1.5);                     // s, default 1.5, range (0, 60]
    T rest_filter_time_constant_s = T(0.5);             // s, default 0.5, range (0, 10]
    T rest_gyro_deviation_rads = T(2) * kRadPerDeg<T>;  // rad/s, default 2 deg/s
    T rest_acc_deviation_g = T(0.05);                   // g, default 0.05 (noise, tremor)
    T rest_acc_drift_g = T(0.02);                       // g, default 0.02 (1.1 deg)
    T rest_rate_rads = T(2) * kRadPerDeg<T>;            // rad/s, default 2 deg/s (as VQF)
    T rest_tilt_rad = T(3) * kRadPerDeg<T>;             // rad, default 3 deg
    // A stillness that lasts tilt_reset_still_s, with the mean rate known (3 sigma of the bias
    // included) to be within tilt_reset_rate_rads of zero, is rest even when the accelerometer
    // disagrees with the tilt: a vehicle does not accelerate that steadily without turning (a
    // curve shows in the rate), so the disagreement is a tilt error the gyro did not see (a
    // clipped turn without gyro_full_scale_rads, a state restored after the device was moved).
    // The rest update then takes the accelerometer's tilt. Defaults 10 s and 0.2 deg/s (a
    // curve below 0.2 deg/s at 30 m/s pulls 0.6 deg).
    T tilt_reset_still_s = T(10);                       // s, default 10, range (0, inf)
    T tilt_reset_rate_rads = T(0.2) * kRadPerDeg<T>;    // rad/s, default 0.2 deg/s, range [0, inf)

    // ---- temperature ----
    // Learn the bias-vs-temperature slope online from the bias at rest (needs temp_degc).
    bool learn_tempco = true;
    T temp_time_constant_s = T(2);  // low-pass of the temperature reading, s. Default 2, range (0, 100].
    // Bias change per degree that no model covers, 1 sigma, rad/s/degC: the bias variance grows
    // by sigma^2 * |dT| * 1 degC as the temperature moves. Default 0.01 deg/s/degC.
    T tempco_sigma_rads_per_degc = T(0.01) * kRadPerDeg<T>;
    T tempco_memory_s = T(3600);        // forgetting time of the learner (rest time), s. Default 1 h.
    T tempco_min_spread_degc = T(2);    // rest temperatures must span this (1 sigma) before a slope counts
    T tempco_sample_interval_s = T(1);  // one learner pair per this much rest, s. Default 1.

    // ---- time ----
    // Nominal rate, Hz: the time step of samples without a time stamp. 0: time stamps required.
    T sample_rate_hz = T(0);
    // A time step beyond this re-initialises the tilt (the bias is kept), s. Default 0.25 s;
    // must exceed the sample period.
    T max_gap_s = T(0.25);
    // Covariance propagation and measurement updates run once per this period (at every sample
    // when samples are further apart); the attitude integrates every sample. Default 0.02 s (50 Hz).
    // Range (0, 0.05]: the error state changes little in 50 ms.
    T filter_period_s = T(0.02);

    // ---- initialisation ----
    // Tilt uncertainty right after initialisation from one accelerometer sample, 1 sigma, rad.
    // Default 10 deg (the first sample may be taken in motion).
    T init_tilt_sigma_rad = T(10) * kRadPerDeg<T>;
};

// The accepted range of a parameter, in the struct's units: lo <= value <= hi, or exactly 0 where
// zero_is_off (a check that 0 switches off). configure() refuses anything else; across these
// ranges, ends included, every output stays finite (tests/fuzz/estimators_fuzz_test.cpp draws
// the parameters from them). The ranges are wide: a value no part or motion needs, but no more
// than the arithmetic of the filter stands (1e200 squared is no longer a number).
template <typename T>
struct FusionParamRange {
    std::size_t offset;  // of the field in DynamicInclinometerParams<T> (fusion_param_value())
    T lo;
    T hi;
    bool zero_is_off;
};

inline constexpr int kFusionParamRanges = 50;

namespace detail {
// A range end in one byte (the table is flash on an MCU): 0 is zero, else m 10^e with m = 1, 2
// or 5 (bits 7-6: 1, 2, 3), e + 12 in bits 5-1, bit 0: in degrees (the value times pi/180).
constexpr std::uint8_t rc(int m, int e, bool degrees = false) {
    return static_cast<std::uint8_t>(((m == 1 ? 1 : m == 2 ? 2 : 3) << 6) | ((e + 12) << 1) | (degrees ? 1 : 0));
}

template <typename T>
T range_end(std::uint8_t c) noexcept {
    if (c == 0) return T(0);
    const int m = c >> 6;
    T v = m == 1 ? T(1) : (m == 2 ? T(2) : T(5));
    for (int e = ((c >> 1) & 31) - 12; e != 0; e += e > 0 ? -1 : 1) v = e > 0 ? v * T(10) : v / T(10);
    return (c & 1) != 0 ? v * kRadPerDeg<T> : v;
}

// An entry: the field's index in the struct (its offset / sizeof(T), bits 5-0; bit 7: zero
// switches the check off) and the two ends.
struct FusionRangeCode {
    std::uint8_t field, lo, hi;
};

constexpr std::uint8_t range_field(std::size_t offset, std::size_t size, bool zero_is_off) {
    return static_cast<std::uint8_t>(offset / size | (zero_is_off ? 0x80u : 0u));
}

template <typename T>
const FusionRangeCode* fusion_range_codes() noexcept {
    using P = DynamicInclinometerParams<T>;
    const auto f = [](std::size_t offset, bool zero_is_off) constexpr { return range_field(offset, sizeof(T), zero_is_off); };
    static constexpr FusionRangeCode r[kFusionParamRanges] = {
        {f(offsetof(P, gyro_noise_density_rads_per_rthz), false), rc(1, -5, true), rc(1, 0, true)},
        {f(offsetof(P, gyro_bias_walk_rads_per_rts), false), 0, rc(1, 0, true)},
        {f(offsetof(P, gyro_bias_sigma_init_rads), false), rc(1, -4, true), rc(1, 2, true)},
        {f(offsetof(P, gyro_bias_sigma_max_rads), false), rc(1, -4, true), rc(1, 2, true)},
        {f(offsetof(P, gyro_scale_noise_per_rthz), false), 0, rc(1, -1)},
        {f(offsetof(P, gyro_delay_periods), false), 0, rc(5, 0)},
        {f(offsetof(P, gyro_full_scale_rads), true), rc(1, 1, true), rc(1, 4)},
        {f(offsetof(P, gyro_saturation_excess_rads), false), 0, rc(1, 4, true)},
        {f(offsetof(P, gyro_spike_rads), true), rc(1, -1), rc(1, 4)},
        {f(offsetof(P, acc_noise_density_g_per_rthz), false), rc(1, -7), rc(1, -2)},
        {f(offsetof(P, acc_full_scale_g), true), rc(1, 0), rc(2, 2)},
        {f(offsetof(P, acc_offset_sigma_g), false), 0, rc(1, -1)},
        {f(offsetof(P, acc_sensitivity_sigma), false), 0, rc(1, -1)},
        {f(offsetof(P, acc_cross_axis_sigma), false), 0, rc(5, -2)},
        {f(offsetof(P, saturation_fraction), false), rc(5, -1), rc(1, 0)},
        {f(offsetof(P, ext_acc_floor_g), false), rc(1, -4), rc(1, 0)},
        {f(offsetof(P, ext_acc_time_constant_s), false), rc(1, -2), rc(1, 2)},
        {f(offsetof(P, ext_acc_correlation_time_s), false), rc(1, -3), rc(1, 1)},
        {f(offsetof(P, ext_acc_flag_g), false), 0, rc(1, 1)},
        {f(offsetof(P, gate_sigma), false), rc(1, 0), rc(1, 3)},
        {f(offsetof(P, reject_timeout_s), false), rc(1, -2), rc(1, 4)},
        {f(offsetof(P, velocity_sigma_mps), false), rc(1, -3), rc(1, 2)},
        {f(offsetof(P, velocity_correlation_time_s), false), rc(1, -3), rc(1, 2)},
        {f(offsetof(P, velocity_time_constant_s), false), rc(1, -2), rc(1, 3)},
        {f(offsetof(P, motion_frequency_hz), false), rc(1, -2), rc(1, 2)},
        {f(offsetof(P, rest_velocity_sigma_mps), false), rc(1, -4), rc(1, 0)},
        {f(offsetof(P, velocity_max_mps), false), rc(1, -2), rc(1, 3)},
        {f(offsetof(P, vehicle_detect_s), false), rc(1, -2), rc(1, 4)},
        {f(offsetof(P, vehicle_memory_s), false), rc(1, -1), rc(1, 6)},
        {f(offsetof(P, vehicle_acc_correlation_time_s), false), rc(1, -3), rc(1, 2)},
        {f(offsetof(P, vehicle_rest_acc_drift_g), false), rc(1, -4), rc(1, 0)},
        {f(offsetof(P, speed_noise_mps), false), rc(1, -3), rc(1, 2)},
        {f(offsetof(P, rest_min_duration_s), false), rc(5, -2), rc(5, 1)},
        {f(offsetof(P, rest_filter_time_constant_s), false), rc(1, -2), rc(1, 1)},
        {f(offsetof(P, rest_gyro_deviation_rads), false), 0, rc(1, 2, true)},
        {f(offsetof(P, rest_acc_deviation_g), false), 0, rc(1, 0)},
        {f(offsetof(P, rest_acc_drift_g), false), 0, rc(1, 0)},
        {f(offsetof(P, rest_rate_rads), false), 0, rc(1, 2, true)},
        {f(offsetof(P, rest_tilt_rad), false), 0, rc(5, 1, true)},
        {f(offsetof(P, tilt_reset_still_s), false), rc(1, -1), rc(1, 6)},
        {f(offsetof(P, tilt_reset_rate_rads), false), 0, rc(1, 1, true)},
        {f(offsetof(P, temp_time_constant_s), false), rc(1, -2), rc(1, 3)},
        {f(offsetof(P, tempco_sigma_rads_per_degc), false), 0, rc(1, 0, true)},
        {f(offsetof(P, tempco_memory_s), false), rc(1, 0), rc(1, 7)},
        {f(offsetof(P, tempco_min_spread_degc), false), 0, rc(1, 2)},
        {f(offsetof(P, tempco_sample_interval_s), false), rc(1, -2), rc(1, 4)},
        {f(offsetof(P, sample_rate_hz), true), rc(1, -1), rc(1, 5)},
        {f(offsetof(P, max_gap_s), false), rc(1, -4), rc(1, 4)},
        {f(offsetof(P, filter_period_s), false), rc(1, -4), rc(5, -2)},
        {f(offsetof(P, init_tilt_sigma_rad), false), rc(1, -1, true), rc(1, 2, true)},
    };
    return r;
}
}  // namespace detail

// Range i of kFusionParamRanges.
template <typename T>
FusionParamRange<T> fusion_param_range(int i) noexcept {
    const detail::FusionRangeCode& c = detail::fusion_range_codes<T>()[i];
    return {(c.field & 0x3fu) * sizeof(T), detail::range_end<T>(c.lo), detail::range_end<T>(c.hi), (c.field & 0x80u) != 0};
}

// The field a range is about (DynamicInclinometerParams is a standard-layout struct of T and one
// bool, so the offset addresses it).
template <typename T>
T& fusion_param_value(DynamicInclinometerParams<T>& p, const FusionParamRange<T>& r) noexcept {
    return *static_cast<T*>(static_cast<void*>(reinterpret_cast<unsigned char*>(&p) + r.offset));
}
template <typename T>
T fusion_param_value(const DynamicInclinometerParams<T>& p, const FusionParamRange<T>& r) noexcept {
    return *static_cast<const T*>(static_cast<const void*>(reinterpret_cast<const unsigned char*>(&p) + r.offset));
}

// One input sample. Sensor frame; the accelerometer reads +1 g on the axis pointing up.
template <typename T>
struct FusionSample {
    T time_s = std::numeric_limits<T>::quiet_NaN();     // NaN: one nominal period after the previous
    Vec3<T> acc_g{};                                     // raw accelerometer, g
    Vec3<T> gyr_rads{};                                  // raw gyroscope, rad/s
    T temp_degc = std::numeric_limits<T>::quiet_NaN();   // die temperature, degC; NaN: none
    // The time since the previous sample, s, when the caller knows it better than a difference of
    // time stamps (a float time stamp beyond ~1 h has too few digits for a 1 ms step; an MCU has
    // its timer). When finite it is used, and time_s is only carried (<= 0: the sample is not
    // after the last accepted one, as a late stamp).
    T dt_s = std::numeric_limits<T>::quiet_NaN();
    // Forward speed along params.speed_axis, m/s (odometer, wheel speed, GNSS), at any rate;
    // NaN: none with this sample.
    T speed_mps = std::numeric_limits<T>::quiet_NaN();
};

// What the last filter step did (the PX4 EKF2 innovation record).
template <typename T>
struct FusionDiagnostics {
    T innovation_rad[2] = {T(0), T(0)};  // horizontal up-vector innovation (before the update)
    T innovation_var_rad2 = T(0);        // its variance per axis (trace / 2 of S)
    T test_ratio = T(0);                 // normalised innovation squared / gate^2 (> 1: rejected)
    T ext_acc_sigma_g = T(0);            // external acceleration assumed, 1 sigma per axis
    T velocity_sigma_mps = T(0);         // spread of the velocity prior assumed
    bool fused = false;                  // the accelerometer update was applied
};

// What is gathered between filter steps.
template <typename T>
struct FusionInterval {
    T time_s = T(0);          // time since the last filter step
    T SG[2][3] = {};          // sum of G_k: de/db over the interval
    T Sh = T(0);              // sum of h_k: dv/de
    T K[2][3] = {};           // sum_k h_k sum_{j<k} G_j: dv/db
    T q_tilt = T(0);          // tilt variance added per axis, rad^2
    T q_tilt_h = T(0);        // covariance (v, e) from that noise, as it integrates into v
    T q_vel = T(0);           // velocity variance per axis (accelerometer noise, integrated tilt noise)
    Vec3<T> f{};              // sum of the specific force in the Earth frame, R(q) a, g
    T acc_time_s = T(0);      // time covered by those samples
    int acc_samples = 0;
    Vec3<T> gyr_rest{};       // sum of the raw rates of the samples at rest
    T rest_time_s = T(0);
    int rest_samples = 0;
    T speed_v[2] = {T(0), T(0)};  // sum of the speed readings' velocities minus the integrated ones
    int speed_samples = 0;
};

// Everything that changes per sample: copy it to checkpoint, set_state() to restore.
template <typename T>
struct DynamicInclinometerState {
    Quaternion<T> q{};                // sensor -> Earth, the integrated attitude
    Vec3<T> bias_rads{};              // gyro bias estimate, sensor frame
    T vel_mps[2] = {T(0), T(0)};      // horizontal velocity estimate, Earth frame, m/s
    // Error covariance, packed upper triangle of the 7 x 7 matrix over
    // (e_x, e_y, b_x, b_y, b_z, v_x, v_y); fusion_index(i, j) finds an element.
    T P[kFusionPacked] = {};
    Vec3<T> acc_g{};                  // last calibrated accelerometer reading
    Vec3<T> rate_rads{};              // last bias-corrected rate (the output extrapolation)
    T time_s = std::numeric_limits<T>::quiet_NaN();  // time of the last accepted sample
    FusionInterval<T> interval{};

    // Per-sample coefficients for the time step sample_dt_s, per-step ones for step_dt_s; each
    // set is recomputed when its step moves by more than 1/256 (time-stamp jitter of a steady
    // rate keeps them; the variances they scale are then off by at most 0.4 %).
    T sample_dt_s = T(0);
    T q_gyro = T(0);          // tilt variance per sample from gyro white noise, rad^2
    T q_scale = T(0);         // ... per (rad/s)^2 of rate
    T q_vel = T(0);           // velocity variance per sample from accelerometer noise, (m/s)^2
    T alpha_rest = T(1);      // low-pass coefficients per sample
    T alpha_temp = T(1);
    T step_dt_s = T(0);
    T q_bias = T(0);          // bias variance per filter step, (rad/s)^2
    T alpha_ext = T(1);       // per filter step
    T alpha_vel = T(1);
    T ext_per_step = T(1);    // max(1, ext_acc_correlation_time_s / step)
    T vel_per_step = T(1);    // max(1, velocity_correlation_time_s / step)
    T vehicle_per_step = T(1);  // max(1, vehicle_acc_correlation_time_s / step)

    Vec3<T> rest_gyro_lp{};   // rest detection: low-passes since the quiet began
    Vec3<T> rest_acc_lp{};
    Vec3<T> rest_acc_first{};  // the first quiet accelerometer sample
    T rest_time_s = T(0);     // how long the samples have been steady
    T rest_tilt_ok_s = T(0);  // ... and the accelerometer in line with the tilt
    T ext_var_g2 = T(0);      // external-acceleration variance estimate per axis
    T vel_var_m2s2 = T(0);    // velocity variance estimate per axis
    T vehicle_time_s = T(0);  // > 0: a vehicle was seen within vehicle_memory_s (time left)
    T vehicle_evidence_s = T(0);  // how long the velocity has been beyond velocity_max_mps
    T speed_reject_s = T(0);  // time since the last accepted speed reading (rejections, dropouts)
    bool speed_locked = false;  // the velocity follows the speed readings (speed aiding on)
    T reject_time_s = T(0);   // consecutive rejected accelerometer updates
    T rest_reject_time_s = T(0);  // consecutive rejected zero-rate updates
    T saturation_time_s = T(0);  // consecutive gyro over-range
    T temp_lp_degc = std::numeric_limits<T>::quiet_NaN();
    T tempco_timer_s = T(0);
    TempcoLearner<T> tempco{};
    FusionDiagnostics<T> diag{};
    std::uint16_t flags = kFusionNoEstimate;
    std::uint16_t step_flags = 0;  // flags of the last filter step, carried by the samples after it
    bool initialised = false;
    bool bias_initialised = false;
    // Samples in a row refused for a time stamp behind the last accepted one, and the newest of
    // them (the clock-restart rule of update()).
    std::uint8_t behind_count = 0;
    T behind_time_s = T(0);
    // Faults (docs/fusion.md, Time, gaps, bad samples): the raw readings of the last sample in,
    // a gyro jump held back as a possible spike, and a tilt re-initialised after a gap that no
    // rest has confirmed yet.
    Vec3<T> acc_in_g{};
    Vec3<T> gyr_in_rads{};
    bool noiseless_source = false;  // six axes repeated bit for bit while still: no noise at all
    Vec3<T> spike_rads{};
    bool spike_pending = false;
    bool missed_before = false;  // the last sample had samples missing before it
    bool tilt_unconfirmed = false;
    T unconfirmed_var_rad2 = T(0);  // what err_deg adds until then: the re-initialisation's own tilt variance
};

// Everything the user reads per sample.
template <typename T>
struct DynamicInclinometerOutput {
    Quaternion<T> q;          // sensor -> Earth (z up), heading arbitrary, scalar first
    Vec3<T> up;               // unit upward vertical in the sensor frame (third row of R(q))
    T pitch_rad;              // asin(up_x) (eq. 8), [-pi/2, pi/2]
    T roll_rad;               // atan2(up_y, up_z) (eq. 8), (-pi, pi]
    Vec3<T> gravity_g;        // what gravity alone makes the accelerometer read (= up, 1 g)
    Vec3<T> linear_acc_g;     // calibrated reading minus gravity, sensor frame, g
    Vec3<T> gyro_bias_rads;   // bias estimate, sensor frame
    T tilt_sigma_rad;         // predicted RMS tilt error: sqrt(P_ex + P_ey + accelerometer_tilt_variance_rad2(up) + 2 tilt noise since the last step), more while unconfirmed
    std::uint16_t flags;
};

// One filter step as the offline smoother (host/fusion/recording.hpp) needs it, filled by
// update() when asked for. `recorded`: this sample ended a filter step or (re)initialised the
// filter, so the state after update() is a smoother record. `chained`: the record follows from
// the previous one by the transition and prior below (false after a (re)initialisation).
// The record is what the step did, not the model's nominal step: whatever changed P in the step
// other than a measurement update (a variance raised, the velocity cut loose) is in the prior.
template <typename T>
struct FusionStep {
    bool recorded = false;
    bool chained = false;
    // The velocity was cut loose from the tilt and bias in this step (its correlations dropped,
    // its variance reset, at rest its value zeroed): it is drawn anew, so the rows of v in the
    // transition are zero, and P_prior and vel_prior hold the reset velocity.
    bool velocity_decoupled = false;
    T SG[2][3] = {};                 // de/db over the step
    T Sh = T(0);                     // dv/de
    T K[2][3] = {};                  // dv/db
    T P_prior[kFusionPacked] = {};   // covariance after the prediction
    Quaternion<T> q_prior{};         // nominal state after the prediction
    Vec3<T> bias_prior{};
    T vel_prior[2] = {};
};

template <typename T>
class DynamicInclinometer {
public:
    using Params = DynamicInclinometerParams<T>;
    using State = DynamicInclinometerState<T>;
    using Output = DynamicInclinometerOutput<T>;
    using Calibration = AccCalibration<T>;
    using TemperatureModel = GyroTemperatureModel<T>;

    DynamicInclinometer() noexcept { configure(Params{}); }

    // Validates and applies the parameters, then resets the state. On error nothing changes.
    FusionConfigError configure(const Params& p) noexcept {
        const FusionConfigError e = validate(p);
        if (e != FusionConfigError::kNone) return e;
        params_ = p;
        reset();
        return FusionConfigError::kNone;
    }

    static FusionConfigError validate(const Params& p) noexcept {
        if (!(p.sample_rate_hz >= T(0)) || !std::isfinite(p.sample_rate_hz)) return FusionConfigError::kSampleRate;
        if (!(p.saturation_fraction >= T(0.5) && p.saturation_fraction <= T(1))) return FusionConfigError::kSaturation;
        // The ranges (fusion_param_range()) hold every other check of a single value: what lies
        // outside is negative or not a number, zero where zero does not work, or too large.
        for (int i = 0; i < kFusionParamRanges; ++i) {
            const FusionParamRange<T> r = fusion_param_range<T>(i);
            const T v = fusion_param_value(p, r);
            if (r.zero_is_off && v == T(0)) continue;
            if (v >= r.lo && v <= r.hi) continue;
            if (!(v >= T(0)) || !std::isfinite(v)) return FusionConfigError::kNegative;
            return v == T(0) ? FusionConfigError::kZero : FusionConfigError::kRange;
        }
        if (p.gyro_bias_sigma_max_rads < p.gyro_bias_sigma_init_rads) return FusionConfigError::kBiasSigma;
        const T axis2 = p.speed_axis_x * p.speed_axis_x + p.speed_axis_y * p.speed_axis_y + p.speed_axis_z * p.speed_axis_z;
        if (!(std::fabs(axis2 - T(1)) < T(2e-3))) return FusionConfigError::kSpeedAxis;
        return FusionConfigError::kNone;
    }

    // Forgets everything learned (tilt, bias, rest, temperature slope); keeps the parameters,
    // the calibration and the temperature model.
    void reset() noexcept { s_ = State{}; }

    const Params& params() const noexcept { return params_; }
    void set_calibration(const Calibration& c) noexcept {
        calibration_ = c;
        calibrated_ = true;
    }
    const Calibration& calibration() const noexcept { return calibration_; }
    // A calibrated bias-vs-temperature model; with it the bias starts at the model's value
    // (uncertainty gyro_bias_sigma_init_rads / 10) and follows its slope.
    void set_temperature_model(const TemperatureModel& m) noexcept { temperature_model_ = m; }
    const TemperatureModel& temperature_model() const noexcept { return temperature_model_; }
    // The bias-vs-temperature model as it stands: the loaded one plus the slope learned at rest,
    // anchored at the current bias and (low-passed) temperature. Not valid (valid = false)
    // without a temperature reading. Save it to start the next run with it.
    TemperatureModel current_temperature_model() const noexcept {
        TemperatureModel m = temperature_model_;
        if (std::isnan(s_.temp_lp_degc) || !s_.initialised) return TemperatureModel{};
        const T t = s_.temp_lp_degc;
        if (!m.valid) {
            m = TemperatureModel{};
            m.ref_degc = t;
        }
        if (params_.learn_tempco) m.slope_rads_per_degc = m.slope_rads_per_degc + learned_slope();
        // b(T) = b_ref + slope d + curvature d^2 through the current estimate at d = t - ref.
        const T d = t - m.ref_degc;
        m.bias_at_ref_rads = s_.bias_rads - d * (m.slope_rads_per_degc + d * m.curvature_rads_per_degc2);
        m.valid = true;
        return m;
    }

    const State& state() const noexcept { return s_; }
    void set_state(const State& s) noexcept { s_ = s; }
    const FusionDiagnostics<T>& diagnostics() const noexcept { return s_.diag; }
    bool initialised() const noexcept { return s_.initialised; }

    // Feeds one sample; returns its flags. An invalid sample changes nothing but the flags (and,
    // for a late time stamp, the clock-restart count).
    std::uint16_t update(const FusionSample<T>& sample, FusionStep<T>* step = nullptr) noexcept {
        // A temperature no die reaches (a corrupted reading; 1e30 would overflow the temperature
        // terms into NaN) is no temperature: the sample is still good for tilt.
        FusionSample<T> in = sample;
        if (!(in.temp_degc >= T(-273.15) && in.temp_degc <= T(1000))) in.temp_degc = std::numeric_limits<T>::quiet_NaN();
        if (step != nullptr) {
            step->recorded = false;
            step->chained = false;
            step->velocity_decoupled = false;
        }
        if (!finite(in.acc_g) || !finite(in.gyr_rads) || std::isinf(in.time_s)) return reject();
        // Calibrated in the sensor frame (the gyro's): the mounting alignment of the
        // calibration maps to the device frame, which this filter does not use.
        const Vec3<T> a = calibrated_ ? calibration_.apply_sensor(in.acc_g, in.temp_degc) : in.acc_g;
        if (!plausible(a) || !plausible_rate(in.gyr_rads)) return reject();
        if (faulty(in)) return reject();

        // Time step: given, from the time stamps, else one nominal period.
        const bool stamped = !std::isnan(in.time_s);
        T dt = T(0);
        if (s_.initialised) {
            if (std::isfinite(in.dt_s)) dt = in.dt_s;
            else if (stamped && !std::isnan(s_.time_s)) dt = in.time_s - s_.time_s;
            else if (params_.sample_rate_hz > T(0)) dt = T(1) / params_.sample_rate_hz;
            else return reject();  // no way to know the step
            if (!(dt > T(0))) {
                // Time not increasing: a duplicate or late sample, refused. A clock that stays
                // behind for kClockRestartSamples samples in a row, each after the one before, has
                // restarted instead (a logger or device reset, or the last accepted stamp was
                // corrupt, e.g. 1e30, which would otherwise refuse every later sample): the tilt
                // re-initialises on it, as after a gap.
                if (!stamped) return reject();
                const bool run = s_.behind_count > 0 && in.time_s > s_.behind_time_s;
                s_.behind_count = run ? static_cast<std::uint8_t>(s_.behind_count + 1) : std::uint8_t{1};
                s_.behind_time_s = in.time_s;
                if (s_.behind_count < kClockRestartSamples) return reject();
                dt = std::numeric_limits<T>::infinity();  // unknown: at least a gap
            }
        }
        s_.behind_count = 0;
        const T new_time = stamped ? in.time_s : s_.time_s + dt;  // NaN stays NaN without stamps

        if (!s_.initialised || dt > params_.max_gap_s) {
            const bool gap = s_.initialised;
            if (gap) {  // the bias survives a gap; its uncertainty grows over it (a restart: as a gap)
                const T gap_s = std::isfinite(dt) ? dt : params_.max_gap_s;
                const T q = params_.gyro_bias_walk_rads_per_rts * params_.gyro_bias_walk_rads_per_rts * gap_s;
                for (int i = 2; i < 5; ++i) add_bias_variance(i, q);
            }
            const T ext_var_before = s_.ext_var_g2;
            if (!initialise(a, in)) return reject();
            s_.tilt_unconfirmed = gap;  // one sample after a gap may be taken in motion
            if (gap) widen_reinitialised_tilt(a, ext_var_before);
            s_.time_s = new_time;
            s_.flags = static_cast<std::uint16_t>(kFusionReinitialised | (gap ? kFusionGap : 0));
            if (step != nullptr) step->recorded = true;
            return s_.flags;
        }
        s_.time_s = new_time;
        const T nominal_dt = s_.sample_dt_s;
        // Samples missing before this one; twice in a row is a new rate instead.
        const bool missed = nominal_dt > T(0) && dt > T(1.5) * nominal_dt && !s_.missed_before;
        s_.missed_before = missed;
        // Missing samples keep the coefficients of the rate (the output's gyro lead among them):
        // what the gap adds to the tilt variance is missed_rotation_variance()'s.
        if (!missed && std::fabs(dt - s_.sample_dt_s) > s_.sample_dt_s * T(1.0 / 256.0)) update_sample_coefficients(dt);
        std::uint16_t flags = missed ? kFusionGap : std::uint16_t{0};

        // Saturation, on the raw readings (clipping happens in the sensor).
        const bool acc_sat = saturated(in.acc_g, params_.acc_full_scale_g);
        const bool gyr_sat = saturated(in.gyr_rads, params_.gyro_full_scale_rads);
        if (acc_sat) flags |= kFusionAccSaturated;
        if (gyr_sat) flags |= kFusionGyroSaturated;

        follow_temperature(in.temp_degc);

        // ---- nominal state: attitude and velocity ----
        const Vec3<T> w = in.gyr_rads - s_.bias_rads;
        const T missed_tilt_var = missed ? missed_rotation_variance(dt, nominal_dt, w) : T(0);
        if (missed) unconfirm_after_missed(missed_tilt_var);
        s_.rate_rads = w;
        s_.q = renormalized(s_.q * quaternion_from_rotation_vector(dt * w));
        const Mat3<T> R = rotation_matrix(s_.q);
        // The accelerometer comes out of the same digital chain as the gyro, as late; the
        // rectangle rule puts the integrated attitude half a period after the instant of the
        // rate, so the accelerometer meets the attitude of half a period before:
        // R(q exp(-w dt / 2)) a = R (a - dt / 2 w x a) to first order. Without it the tilt is
        // pulled towards where it was half a period ago (docs/fusion.md).
        const Vec3<T> f = R * (a - (T(0.5) * dt) * cross(w, a));  // specific force in the Earth frame, g
        s_.vel_mps[0] += kGravity_mps2<T> * dt * f.x;
        s_.vel_mps[1] += kGravity_mps2<T> * dt * f.y;
        s_.acc_g = a;
        FusionInterval<T>& iv = s_.interval;

        // ---- speed: the velocity it says, s (R u)_xy, minus the integrated one (the innovation:
        // the velocity integrates the same specific force until the step's end) ----
        if (std::fabs(in.speed_mps) < T(1000)) {  // false for NaN
            const Params& p = params_;
            for (int r = 0; r < 2; ++r)
                iv.speed_v[r] += in.speed_mps * (R.m[r][0] * p.speed_axis_x + R.m[r][1] * p.speed_axis_y +
                                                 R.m[r][2] * p.speed_axis_z) - s_.vel_mps[r];
            ++iv.speed_samples;
        }

        // ---- the error transition of this sample, accumulated ----
        T q_tilt = s_.q_gyro + s_.q_scale * norm_squared(w) + missed_tilt_var;
        if (gyr_sat) {
            // The rate beyond the full scale is unknown and persists: its angle grows
            // linearly, so the variance follows (excess * t_sat)^2. A railed reading may also
            // be wrong by as much as itself (a gyro railed at rest): its square joins the excess.
            const T t0 = s_.saturation_time_s;
            const T t1 = t0 + dt;
            const T ex = params_.gyro_saturation_excess_rads;
            q_tilt += (ex * ex + norm_squared(w)) * (t1 * t1 - t0 * t0);
            s_.saturation_time_s = t1;
        } else {
            s_.saturation_time_s = T(0);
        }
        // A tilt error e makes the integrated velocity drift: dv/de = -g f_z dt.
        const T h = -kGravity_mps2<T> * f.z * dt;
        // The noise of the interval as a process: E += n (tilt), V += h E (velocity), so
        // var V += 2 h cov(E, V) + h^2 var E, cov(E, V) += h var E, var E += q: exact, and positive
        // semi-definite by construction.
        iv.q_vel += s_.q_vel + h * (T(2) * iv.q_tilt_h + h * iv.q_tilt);
        iv.q_tilt_h += h * iv.q_tilt;
        iv.q_tilt += q_tilt;
        iv.Sh += h;
        for (int j = 0; j < 3; ++j) {
            iv.K[0][j] += h * iv.SG[0][j];
            iv.K[1][j] += h * iv.SG[1][j];
            iv.SG[0][j] += dt * R.m[1][j];  // e_x = -dtheta_y: d e/d db = dt [R_1; -R_0]
            iv.SG[1][j] -= dt * R.m[0][j];
        }
        iv.time_s += dt;

        // ---- accelerometer: the measured up vector, in the Earth frame ----
        const T n2 = norm_squared(a);
        T tilt_off2 = std::numeric_limits<T>::infinity();  // squared angle between it and the estimate
        if (!acc_sat && n2 >= ScalarTraits<T>::kTinyNormSquared) {
            const T inv = T(1) / std::sqrt(n2);
            tilt_off2 = f.z > T(0) ? inv * inv * (f.x * f.x + f.y * f.y) : T(4);  // beyond 90 deg: off
            const T m = n2 * inv - T(1);  // |a| - 1 g
            const T m2 = m * m;
            iv.f = iv.f + f;
            if (s_.speed_locked) {
                // Aided, the centripetal acceleration of the vehicle, (R w) x v with the measured
                // horizontal velocity, is no external one.
                const T wz = (R.m[2][0] * w.x + R.m[2][1] * w.y + R.m[2][2] * w.z) / kGravity_mps2<T>;
                iv.f.x += wz * s_.vel_mps[1];
                iv.f.y -= wz * s_.vel_mps[0];
            }
            iv.acc_time_s += dt;
            ++iv.acc_samples;
            if (m2 > params_.ext_acc_flag_g * params_.ext_acc_flag_g) flags |= kFusionExternalAcc;
        } else if (!acc_sat) {
            flags |= kFusionExternalAcc;  // free fall: no direction
        }

        // ---- rest ----
        const bool rest = detect_rest(in.gyr_rads, a, tilt_off2, acc_sat || gyr_sat, dt);
        if (rest) {
            flags |= kFusionRest;
            iv.gyr_rest = iv.gyr_rest + in.gyr_rads;
            iv.rest_time_s += dt;
            ++iv.rest_samples;
            learn_tempco(dt);
        }

        // ---- filter step: covariance and measurement updates, once per period ----
        if (iv.time_s >= params_.filter_period_s - T(0.5) * dt) {
            filter_step(rest, step);
            // A filter step at rest took the accelerometer's tilt, as far off as it was (the
            // update raises the tilt variance until the innovation fits): it confirms the tilt.
            if (rest) s_.tilt_unconfirmed = false;
        }
        flags |= s_.step_flags;
        s_.flags = flags;
        return flags;
    }

    // All outputs from the current state. NaN before the first valid sample.
    Output output() const noexcept {
        Output o{};
        o.flags = s_.flags;
        if (!s_.initialised) {
            const T nan = std::numeric_limits<T>::quiet_NaN();
            o.q = {nan, nan, nan, nan};
            o.up = o.gravity_g = o.linear_acc_g = {nan, nan, nan};
            o.pitch_rad = o.roll_rad = o.tilt_sigma_rad = nan;
            o.gyro_bias_rads = s_.bias_rads;
            o.flags = static_cast<std::uint16_t>(o.flags | kFusionNoEstimate);
            return o;
        }
        o.q = quaternion();
        o.up = up_in_sensor(o.q);
        o.pitch_rad = pitch_rad(o.up);
        o.roll_rad = roll_rad(o.up);
        o.gravity_g = o.up;
        o.linear_acc_g = s_.acc_g - o.up;
        o.gyro_bias_rads = s_.bias_rads;
        o.tilt_sigma_rad = tilt_sigma_rad();
        return o;
    }

    // The attitude at the time stamp of the last sample: the state extrapolated over the gyro's
    // latency (gyro_delay_periods). state().q is the attitude the filter integrates.
    Quaternion<T> quaternion() const noexcept {
        const T lead = (params_.gyro_delay_periods - T(0.5)) * s_.sample_dt_s;
        return s_.q * quaternion_from_rotation_vector(lead * s_.rate_rads);
    }
    Vec3<T> up() const noexcept { return up_in_sensor(quaternion()); }
    const Vec3<T>& gyro_bias_rads() const noexcept { return s_.bias_rads; }
    // The predicted RMS tilt error: the filter's tilt covariance plus what the accelerometer's
    // own errors tilt its reading by, at the current attitude.
    T tilt_sigma_rad() const noexcept {
        // The tilt noise gathered since the last filter step counts too (a railed gyro spins the
        // attitude within a period).
        T v = s_.P[idx(0, 0)] + s_.P[idx(1, 1)] + accelerometer_tilt_variance_rad2(up_in_sensor(s_.q)) +
              T(2) * s_.interval.q_tilt;
        if (s_.tilt_unconfirmed) v += s_.unconfirmed_var_rad2;
        return v > T(0) ? std::sqrt(v) : T(0);
    }
    // The expected squared tilt of the accelerometer's reading by its offset, sensitivity and
    // cross-axis errors (1 sigma each, independent per axis; a calibration's residuals replace
    // the parameters) with the upward vertical `up` (unit, sensor frame): the part of the error
    // vector perpendicular to up, rad^2. An offset o tilts by |o_perp|^2 = 2 so^2 in any
    // attitude; a gain error e_i u_i by ss^2 (1 - sum u_i^4); a coupling C_ij u_j by
    // sc^2 (1 + sum u_i^4) (docs/fusion.md derives them). No filter removes them.
    T accelerometer_tilt_variance_rad2(const Vec3<T>& up) const noexcept {
        const bool cal = calibrated_;
        const T so = cal && calibration_.offset_sigma_g > T(0) ? calibration_.offset_sigma_g : params_.acc_offset_sigma_g;
        const bool gains = cal && calibration_.gain_sigma > T(0);
        const T ss = gains ? calibration_.gain_sigma : params_.acc_sensitivity_sigma;
        const T sc = gains && full_matrix(calibration_.gain) ? calibration_.gain_sigma : params_.acc_cross_axis_sigma;
        T v = T(2) * so * so;
        if (ss > T(0) || sc > T(0)) {
            const T x2 = up.x * up.x, y2 = up.y * up.y, z2 = up.z * up.z;
            const T n4 = x2 * x2 + y2 * y2 + z2 * z2;
            v += ss * ss * (T(1) - n4) + sc * sc * (T(1) + n4);
        }
        return v;
    }

    static constexpr int idx(int i, int j) noexcept { return fusion_index(i, j); }

private:
    // fusion_index as a table, for the loops over a column (a constant, 49 B).
    static constexpr std::int8_t kIndex[kFusionStates][kFusionStates] = {
        {0, 1, 2, 3, 4, 5, 6},          {1, 7, 8, 9, 10, 11, 12},      {2, 8, 13, 14, 15, 16, 17},
        {3, 9, 14, 18, 19, 20, 21},     {4, 10, 15, 19, 22, 23, 24},   {5, 11, 16, 20, 23, 25, 26},
        {6, 12, 17, 21, 24, 26, 27}};
    static_assert(kIndex[3][5] == fusion_index(3, 5) && kIndex[6][6] == kFusionPacked - 1, "index table");

    // A calibration matrix with off-diagonal terms fitted the cross-axis sensitivity too.
    static bool full_matrix(const Mat3<T>& m) noexcept {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (i != j && m.m[i][j] != T(0)) return true;
        return false;
    }
    static bool finite(const Vec3<T>& v) noexcept {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    }
    // A reading beyond +-255 g is a corrupted sample, not an acceleration (false for NaN).
    static bool plausible(const Vec3<T>& v) noexcept {
        const T lim = T(255);
        return std::fabs(v.x) <= lim && std::fabs(v.y) <= lim && std::fabs(v.z) <= lim;
    }
    // A rate beyond 10^4 rad/s (5.7e5 deg/s) is a corrupted sample too: the widest MEMS
    // gyroscopes reach +-4000 deg/s (70 rad/s). Without the limit a huge finite rate (1e30)
    // overflows the attitude update and leaves NaN in the state for good.
    static bool plausible_rate(const Vec3<T>& w) noexcept {
        const T lim = T(1e4);
        return std::fabs(w.x) <= lim && std::fabs(w.y) <= lim && std::fabs(w.z) <= lim;
    }
    bool saturated(const Vec3<T>& raw, T full_scale) const noexcept {
        if (!(full_scale > T(0))) return false;
        const T lim = params_.saturation_fraction * full_scale;
        return std::fabs(raw.x) >= lim || std::fabs(raw.y) >= lim || std::fabs(raw.z) >= lim;
    }
    std::uint16_t reject() noexcept {
        s_.flags = static_cast<std::uint16_t>(kFusionInvalid | (s_.initialised ? 0 : kFusionNoEstimate));
        return s_.flags;
    }

    // ---- faults (docs/fusion.md, Time, gaps, bad samples) ----
    // A sample that must not be used at all: a gyro spike, or a frozen reading. Remembers the
    // raw readings of every sample in.
    bool faulty(const FusionSample<T>& in) noexcept {
        const bool first = !s_.initialised;
        const bool repeated = !first && in.acc_g.x == s_.acc_in_g.x && in.acc_g.y == s_.acc_in_g.y &&
                              in.acc_g.z == s_.acc_in_g.z && in.gyr_rads.x == s_.gyr_in_rads.x &&
                              in.gyr_rads.y == s_.gyr_in_rads.y && in.gyr_rads.z == s_.gyr_in_rads.z;
        s_.acc_in_g = in.acc_g;
        s_.gyr_in_rads = in.gyr_rads;
        if (first) return false;
        // Frozen: both sensors bit for bit the previous sample while the gyro says the sensor
        // turns (a stalled bus or logger repeating its last sample; a noisy reading never
        // repeats on six axes). A still, noise-free reading repeats by nature and does no harm;
        // a source seen to do so (a simulation without noise) repeats in a steady turn as well,
        // so its repeats are never a freeze.
        const T dev = params_.rest_gyro_deviation_rads;
        const bool turning = norm_squared(s_.rate_rads) > dev * dev;  // the rate repeated, bias-corrected
        if (repeated && !turning) s_.noiseless_source = true;
        if (repeated && turning && !s_.noiseless_source) return true;
        return gyro_spike(in.gyr_rads);
    }

    // A rate more than gyro_spike_rads from the last accepted one is held back (refused); the
    // next sample near it makes the jump real (taken from then on), one back near the old rate
    // makes it a spike.
    bool gyro_spike(const Vec3<T>& w) noexcept {
        const T lim = params_.gyro_spike_rads;
        if (!(lim > T(0))) return false;
        const T lim2 = lim * lim;
        const bool pending = s_.spike_pending;
        s_.spike_pending = false;
        // The raw rate of the last accepted sample: its bias-corrected rate plus the bias.
        if (norm_squared(w - (s_.rate_rads + s_.bias_rads)) <= lim2) return false;
        if (pending && norm_squared(w - s_.spike_rads) <= lim2) return false;
        s_.spike_pending = true;
        s_.spike_rads = w;
        return true;
    }

    // Samples missing within a step (a short gap below max_gap_s, refused samples): the
    // integration holds this sample's rate over the whole step, but the rates of the missing
    // ones are unknown. Their angle error: the rotation itself times the part of a motion cycle the gap spans
    // (pi motion_frequency_hz times its length, at most 1: within a short gap a rate of the
    // motion's frequency changes little, over half a cycle it may reverse). Per horizontal
    // axis half of it.
    T missed_rotation_variance(T dt, T nominal_dt, const Vec3<T>& w) const noexcept {
        const T missed = dt - nominal_dt;
        // The larger rate squared is at most the sum of both squared.
        const T w2 = norm_squared(w) + norm_squared(s_.rate_rads);
        T cycle = kPi<T> * params_.motion_frequency_hz * missed;
        if (cycle > T(1)) cycle = T(1);
        return T(0.5) * w2 * missed * missed * cycle * cycle;
    }

    // Missing samples that may hide more tilt than a re-initialisation starts with leave the
    // tilt as unknown as one: unconfirmed until a rest, err_deg keeping that variance.
    void unconfirm_after_missed(T missed_tilt_var) noexcept {
        const T init2 = params_.init_tilt_sigma_rad * params_.init_tilt_sigma_rad;
        if (!(T(2) * missed_tilt_var > init2)) return;
        const T v = T(2) * missed_tilt_var + init2;
        if (!s_.tilt_unconfirmed || v > s_.unconfirmed_var_rad2) s_.unconfirmed_var_rad2 = v;
        s_.tilt_unconfirmed = true;
    }

    // Beyond 90 deg between the measured up vector and the estimate the horizontal part of the
    // unit vector (the sine of the angle) shrinks again: an estimate upside down would look
    // right. There the measurement keeps the horizontal direction and grows linearly in the
    // cosine from 1 at 90 deg to pi at 180 deg (within 0.3 rad of the angle; no libm on an MCU).
    static void far_tilt_measurement(const Vec3<T>& fm, T& z0, T& z1) noexcept {
        if (fm.z > T(0)) return;
        const T h2 = fm.x * fm.x + fm.y * fm.y;
        const T h = std::sqrt(h2);
        const T magnitude = T(1) - (kPi<T> - T(1)) * fm.z / std::sqrt(h2 + fm.z * fm.z);
        const T k = magnitude / (h > T(0) ? h : T(1));  // exactly upside down: no direction yet
        z0 = k * fm.x;
        z1 = k * fm.y;
    }

    // A tilt taken from one sample after a gap is off by the external acceleration of that
    // sample: at least | |a| - 1 g |, and in a motion as shaky as the one before the gap three
    // sigma of it. The tilt variance grows by the angle that acceleration can tilt the reading.
    // Until a rest confirms the tilt, err_deg keeps this variance and init_tilt_sigma_rad on top
    // of the filter's: in a motion that shakes the accelerometer so, its updates cannot find the
    // tilt either.
    void widen_reinitialised_tilt(const Vec3<T>& a, T ext_var_before) noexcept {
        // e = m + 3 sigma_ext, squared at most 2 m^2 + 18 sigma_ext^2, with m ~ (|a|^2 - 1) / 2;
        // the angle at most e pi / 2 (asin(e) <= e pi / 2), a quarter turn at e = 1.
        const T m2 = norm_squared(a) - T(1);
        T e2 = T(0.5) * m2 * m2 + T(18) * ext_var_before;
        if (!(e2 < T(1))) e2 = T(1);
        const T v = T(0.5) * (kPi<T> * kPi<T> / T(4)) * e2;
        s_.P[idx(0, 0)] += v;
        s_.P[idx(1, 1)] += v;
        s_.unconfirmed_var_rad2 = T(2) * v + params_.init_tilt_sigma_rad * params_.init_tilt_sigma_rad;
    }

    // 1 - exp(-w) for any w >= 0 without libm: halve w into [0, 3], then square back.
    static T one_minus_exp_neg(T w) noexcept {
        int halvings = 0;
        while (w > T(3) && halvings < 16) {
            w *= T(0.5);
            ++halvings;
        }
        T a = detail::one_minus_exp_neg(w);
        for (int i = 0; i < halvings; ++i) {
            const T e = T(1) - a;
            a = T(1) - e * e;
        }
        return a;
    }

    void update_sample_coefficients(T dt) noexcept {
        const Params& p = params_;
        s_.sample_dt_s = dt;
        s_.q_gyro = p.gyro_noise_density_rads_per_rthz * p.gyro_noise_density_rads_per_rthz * dt;
        s_.q_scale = p.gyro_scale_noise_per_rthz * p.gyro_scale_noise_per_rthz * dt;
        const T gn = kGravity_mps2<T> * p.acc_noise_density_g_per_rthz;
        s_.q_vel = gn * gn * dt;
        s_.alpha_rest = one_minus_exp_neg(dt / p.rest_filter_time_constant_s);
        s_.alpha_temp = one_minus_exp_neg(dt / p.temp_time_constant_s);
    }

    void update_step_coefficients(T step) noexcept {
        const Params& p = params_;
        s_.step_dt_s = step;
        s_.q_bias = p.gyro_bias_walk_rads_per_rts * p.gyro_bias_walk_rads_per_rts * step;
        s_.alpha_ext = one_minus_exp_neg(step / p.ext_acc_time_constant_s);
        s_.alpha_vel = one_minus_exp_neg(step / p.velocity_time_constant_s);
        const T e = p.ext_acc_correlation_time_s / step;
        s_.ext_per_step = e > T(1) ? e : T(1);
        const T v = p.velocity_correlation_time_s / step;
        s_.vel_per_step = v > T(1) ? v : T(1);
        const T c = p.vehicle_acc_correlation_time_s / step;
        s_.vehicle_per_step = c > T(1) ? c : T(1);
    }

    // Tilt from one accelerometer reading; the bias (and its uncertainty) is kept if known.
    bool initialise(const Vec3<T>& a, const FusionSample<T>& in) noexcept {
        if (!(norm_squared(a) >= ScalarTraits<T>::kTinyNormSquared)) return false;
        const T sb2 = params_.gyro_bias_sigma_init_rads * params_.gyro_bias_sigma_init_rads;
        if (!s_.bias_initialised) {
            for (int i = 0; i < kFusionPacked; ++i) s_.P[i] = T(0);
            const bool model = temperature_model_.valid && std::isfinite(in.temp_degc);
            s_.bias_rads = model ? temperature_model_.bias_at(in.temp_degc) : Vec3<T>{};
            for (int i = 2; i < 5; ++i) s_.P[idx(i, i)] = model ? T(0.01) * sb2 : sb2;
            s_.bias_initialised = true;
        }
        // The tilt is new: no correlation with the bias; the velocity starts at rest.
        const T st2 = params_.init_tilt_sigma_rad * params_.init_tilt_sigma_rad;
        s_.P[idx(0, 0)] = st2;
        s_.P[idx(0, 1)] = T(0);
        s_.P[idx(1, 1)] = st2;
        for (int i = 0; i < 2; ++i)
            for (int j = 2; j < kFusionStates; ++j) s_.P[idx(i, j)] = T(0);
        reset_velocity(s_.P);
        s_.vel_mps[0] = s_.vel_mps[1] = T(0);
        s_.vel_var_m2s2 = T(0);
        s_.speed_locked = false;
        s_.q = quaternion_from_up(a);
        s_.acc_g = a;
        s_.rate_rads = Vec3<T>{};
        s_.interval = FusionInterval<T>{};
        s_.rest_gyro_lp = in.gyr_rads;
        s_.rest_acc_lp = a;
        s_.rest_time_s = s_.rest_tilt_ok_s = T(0);
        s_.ext_var_g2 = T(0);
        s_.reject_time_s = T(0);
        s_.saturation_time_s = T(0);
        if (std::isfinite(in.temp_degc)) s_.temp_lp_degc = in.temp_degc;
        s_.diag = FusionDiagnostics<T>{};
        s_.step_flags = 0;
        s_.initialised = true;
        return true;
    }

    void add_bias_variance(int i, T q) noexcept {
        // The ceiling keeps the unobservable part bounded; adding less noise keeps P positive.
        const T cap = params_.gyro_bias_sigma_max_rads * params_.gyro_bias_sigma_max_rads;
        T& v = s_.P[idx(i, i)];
        if (v + q <= cap) v += q;
        else if (v < cap) v = cap;
    }

    // One filter step over the interval gathered since the last.
    void filter_step(bool rest, FusionStep<T>* step) noexcept {
        FusionInterval<T>& iv = s_.interval;
        if (std::fabs(iv.time_s - s_.step_dt_s) > s_.step_dt_s * T(1.0 / 256.0)) update_step_coefficients(iv.time_s);
        predict_covariance(iv);
        for (int i = 2; i < 5; ++i) add_bias_variance(i, s_.q_bias);
        // A velocity beyond any hand's for vehicle_detect_s: a vehicle, for vehicle_memory_s. Not
        // when still for tilt_reset_still_s with the accelerometer out of line (no vehicle
        // accelerates that steadily): the velocity then is the drift of a tilt error.
        const T vmax2 = params_.velocity_max_mps * params_.velocity_max_mps;
        const bool drift = s_.rest_time_s >= params_.tilt_reset_still_s && s_.rest_tilt_ok_s < params_.rest_min_duration_s;
        const bool fast = s_.vel_mps[0] * s_.vel_mps[0] + s_.vel_mps[1] * s_.vel_mps[1] > vmax2 && !drift;
        s_.vehicle_evidence_s = fast ? s_.vehicle_evidence_s + iv.time_s : T(0);
        if (s_.vehicle_evidence_s >= params_.vehicle_detect_s) s_.vehicle_time_s = params_.vehicle_memory_s;
        else if (drift) s_.vehicle_time_s = T(0);
        else if (s_.vehicle_time_s > T(0)) s_.vehicle_time_s -= iv.time_s;
        if (step != nullptr) {
            step->recorded = true;
            step->chained = true;
            for (int r = 0; r < 2; ++r)
                for (int j = 0; j < 3; ++j) {
                    step->SG[r][j] = iv.SG[r][j];
                    step->K[r][j] = iv.K[r][j];
                }
            step->Sh = iv.Sh;
            for (int i = 0; i < kFusionPacked; ++i) step->P_prior[i] = s_.P[i];
            step->q_prior = s_.q;
            step->bias_prior = s_.bias_rads;
            step->vel_prior[0] = s_.vel_mps[0];
            step->vel_prior[1] = s_.vel_mps[1];
        }

        T dx[kFusionStates] = {};
        std::uint16_t flags = 0;
        if (rest && iv.rest_samples > 0) {
            // Zero-rate update with the mean rate at rest: white noise averaged over the rest
            // time has variance ND^2 / (2 t). Gated: the first tenths of a second of a motion
            // still look like rest (the rate has not yet left the rest thresholds) and must not
            // go into the bias; a gate failure that lasts rest_min_duration_s at rest is a bias
            // change, and the bias uncertainty is raised to take it.
            const T n = T(1) / static_cast<T>(iv.rest_samples);
            const T nd = params_.gyro_noise_density_rads_per_rthz;
            const T r = nd * nd / (T(2) * iv.rest_time_s);
            const Vec3<T> nu = n * iv.gyr_rest - s_.bias_rads;
            T* P = s_.P;
            const T s2 = P[idx(2, 2)] + r, s3 = P[idx(3, 3)] + r, s4 = P[idx(4, 4)] + r;
            const T nis = nu.x * nu.x / s2 + nu.y * nu.y / s3 + nu.z * nu.z / s4;
            bool take = true;
            if (nis > params_.gate_sigma * params_.gate_sigma) {
                s_.rest_reject_time_s += iv.time_s;
                take = s_.rest_reject_time_s >= params_.rest_min_duration_s;
                if (take) {
                    const T e[3] = {nu.x * nu.x - s2, nu.y * nu.y - s3, nu.z * nu.z - s4};
                    for (int i = 0; i < 3; ++i)
                        if (e[i] > T(0)) raise_variance(2 + i, e[i], step);
                }
            } else {
                s_.rest_reject_time_s = T(0);
            }
            if (take) {
                scalar_update(2, nu.x - dx[2], r, dx);
                scalar_update(3, nu.y - dx[3], r, dx);
                scalar_update(4, nu.z - dx[4], r, dx);
            }
            // Zero velocity. A velocity far from zero was integrated from an acceleration the
            // prior had already let go (a vehicle that stopped): reset it without touching the tilt.
            // With the speed the velocity is measured (a vehicle cruising straight is as quiet as a
            // stop): no zero velocity.
            const T rv = params_.rest_velocity_sigma_mps * params_.rest_velocity_sigma_mps;
            const T v0 = s_.vel_mps[0] + dx[5], v1 = s_.vel_mps[1] + dx[6];
            const T sv = s_.P[idx(5, 5)] + s_.P[idx(6, 6)] + T(2) * rv;
            if (s_.speed_locked || iv.speed_samples > 0) {
            } else if (v0 * v0 + v1 * v1 > params_.gate_sigma * params_.gate_sigma * sv) {
                decouple_velocity(step);
                s_.vel_mps[0] = s_.vel_mps[1] = T(0);
                if (step != nullptr) step->vel_prior[0] = step->vel_prior[1] = T(0);
                dx[5] = dx[6] = T(0);
            } else {
                scalar_update(5, -v0, rv, dx);
                scalar_update(6, -s_.vel_mps[1] - dx[6], rv, dx);
            }
            s_.vel_var_m2s2 = T(0);
            s_.diag.velocity_sigma_mps = params_.rest_velocity_sigma_mps;
        } else if (!s_.speed_locked && iv.speed_samples == 0) {
            update_velocity(dx, flags, step);
        }
        if (s_.speed_locked || iv.speed_samples > 0) update_speed(dx, flags, step);
        if (iv.acc_samples > 0) update_accelerometer(dx, rest, flags, step);

        // ---- inject the error estimate into the nominal state ----
        // e = (-dtheta_y, dtheta_x): the Earth-frame rotation dtheta = (e_y, -e_x, 0). To first
        // order exp(dtheta / 2) = (1, dtheta / 2): a step's correction is small (its third-order
        // term is below 1e-12 rad for 1e-4 rad); a large one (right after initialisation) is
        // renormalised exactly.
        if (dx[0] != T(0) || dx[1] != T(0)) {
            const Quaternion<T> c{T(1), T(0.5) * dx[1], T(-0.5) * dx[0], T(0)};
            const T big = dx[0] * dx[0] + dx[1] * dx[1];
            s_.q = big < T(1e-6) ? renormalized(c * s_.q)
                                 : normalized(quaternion_from_rotation_vector(Vec3<T>{dx[1], -dx[0], T(0)}) * s_.q);
        }
        s_.bias_rads = s_.bias_rads + Vec3<T>{dx[2], dx[3], dx[4]};
        s_.vel_mps[0] += dx[5];
        s_.vel_mps[1] += dx[6];
        s_.step_flags = flags;
        iv = FusionInterval<T>{};
    }

    // P <- F P F^T + Q over the interval, with e <- e + SG db, db <- db, dv <- dv + Sh e + K db.
    // F differs from the identity only in the rows (and, on the right, the columns) of e and v.
    void predict_covariance(const FusionInterval<T>& iv) noexcept {
        T M[kFusionStates][kFusionStates];
        const T* src = s_.P;  // the packed triangle in storage order
        for (int i = 0; i < kFusionStates; ++i)
            for (int j = i; j < kFusionStates; ++j) M[i][j] = M[j][i] = *src++;
        // Rows: M <- F M (v first: it reads the old e rows).
        for (int j = 0; j < kFusionStates; ++j) {
            for (int r = 0; r < 2; ++r) {
                M[5 + r][j] += iv.Sh * M[r][j] + iv.K[r][0] * M[2][j] + iv.K[r][1] * M[3][j] + iv.K[r][2] * M[4][j];
                M[r][j] += iv.SG[r][0] * M[2][j] + iv.SG[r][1] * M[3][j] + iv.SG[r][2] * M[4][j];
            }
        }
        // Columns: M <- M F^T.
        for (int i = 0; i < kFusionStates; ++i) {
            for (int r = 0; r < 2; ++r) {
                M[i][5 + r] += iv.Sh * M[i][r] + iv.K[r][0] * M[i][2] + iv.K[r][1] * M[i][3] + iv.K[r][2] * M[i][4];
                M[i][r] += iv.SG[r][0] * M[i][2] + iv.SG[r][1] * M[i][3] + iv.SG[r][2] * M[i][4];
            }
        }
        // Q: tilt noise, its integral in the velocity, accelerometer noise in the velocity.
        M[0][0] += iv.q_tilt;
        M[1][1] += iv.q_tilt;
        M[0][5] += iv.q_tilt_h;
        M[1][6] += iv.q_tilt_h;
        M[5][5] += iv.q_vel;
        M[6][6] += iv.q_vel;
        T* dst = s_.P;
        for (int i = 0; i < kFusionStates; ++i)
            for (int j = i; j < kFusionStates; ++j) *dst++ = M[i][j];
    }

    // The velocity prior v = 0 (coloured, adaptive); a vehicle's velocity is cut loose.
    void update_velocity(T (&dx)[kFusionStates], std::uint16_t& flags, FusionStep<T>* step) noexcept {
        const T* P = s_.P;
        const T n0 = -s_.vel_mps[0] - dx[5];
        const T n1 = -s_.vel_mps[1] - dx[6];
        const T p55 = P[idx(5, 5)], p66 = P[idx(6, 6)];
        // The spread of the true velocity: what the innovation holds beyond P, at least the
        // floor, and at least what the external acceleration implies at the motion frequency.
        const T inst = T(0.5) * (n0 * n0 + n1 * n1 - p55 - p66);
        s_.vel_var_m2s2 += s_.alpha_vel * (inst - s_.vel_var_m2s2);
        const T vmax2 = params_.velocity_max_mps * params_.velocity_max_mps;
        if (s_.vehicle_time_s > T(0)) {  // a vehicle's velocity is not bounded: no prior
            decouple_velocity(step);
            return;
        }
        if (s_.vel_var_m2s2 > vmax2) {
            decouple_velocity(step);  // no hand moves like this: the prior does not hold
            flags |= kFusionExternalAcc;
            return;
        }
        const T floor2 = params_.velocity_sigma_mps * params_.velocity_sigma_mps;
        T var = s_.vel_var_m2s2 > floor2 ? s_.vel_var_m2s2 : floor2;
        const T k = kGravity_mps2<T> / (T(2) * kPi<T> * params_.motion_frequency_hz);
        const T from_acc = k * k * s_.ext_var_g2;
        if (from_acc > var) var = from_acc;
        s_.diag.velocity_sigma_mps = std::sqrt(var);
        if (!fuse_velocity(T(0), T(0), var * s_.vel_per_step, dx)) {
            decouple_velocity(step);
            flags |= kFusionExternalAcc;
        }
    }

    // The velocity measured as (z0, z1), variance r per axis; false, and nothing done, beyond
    // the gate.
    bool fuse_velocity(T z0, T z1, T r, T (&dx)[kFusionStates]) noexcept {
        const T* P = s_.P;
        const T n0 = z0 - s_.vel_mps[0] - dx[5];
        const T n1 = z1 - s_.vel_mps[1] - dx[6];
        const T s00 = P[idx(5, 5)] + r, s11 = P[idx(6, 6)] + r, s01 = P[idx(5, 6)];
        const T nis = (s11 * n0 * n0 - T(2) * s01 * n0 * n1 + s00 * n1 * n1) / (s00 * s11 - s01 * s01);
        if (nis > params_.gate_sigma * params_.gate_sigma) return false;
        scalar_update(5, n0, r, dx);
        scalar_update(6, z1 - s_.vel_mps[1] - dx[6], r, dx);
        return true;
    }

    // The velocity no longer says anything about tilt or bias: drop its correlations and make it
    // as uncertain as the prior (in the covariance P, packed).
    void reset_velocity(T* P) const noexcept {
        for (int i = 0; i < 5; ++i) {
            P[idx(i, 5)] = T(0);
            P[idx(i, 6)] = T(0);
        }
        const T v = params_.velocity_sigma_mps * params_.velocity_sigma_mps;
        P[idx(5, 5)] = v;
        P[idx(6, 6)] = v;
        P[idx(5, 6)] = T(0);
    }

    // Every change of P within a filter step other than a measurement update goes through one of
    // these two, which make the step record say it (FusionStep): the smoother takes the change
    // as part of the prediction. That gives the posterior the filter has: raising a variance
    // commutes with the scalar updates of the other states, and the velocity reset with those of
    // the tilt and bias (neither reads the variance raised or the velocity's correlations).
    void raise_variance(int i, T v, FusionStep<T>* step) noexcept {
        s_.P[idx(i, i)] += v;
        if (step != nullptr) step->P_prior[idx(i, i)] += v;
    }
    void decouple_velocity(FusionStep<T>* step) noexcept {
        reset_velocity(s_.P);
        if (step == nullptr) return;
        reset_velocity(step->P_prior);
        step->velocity_decoupled = true;
    }

    // Speed aiding: the velocity the speed readings of the step say, s (R u)_xy (their mean,
    // each against the velocity integrated up to its sample), against the integrated velocity.
    // A tilt error makes that velocity drift at g e: the speed removes the vehicle's
    // longitudinal acceleration in integrated form (a differentiated 0.1 m/s at 20 Hz would be
    // 3 m/s^2 of noise), and its cross part (zero: a vehicle does not slide) the lateral one. A
    // reading beyond the gate (wheel slip, a wrong reading) is rejected and flagged. No accepted
    // reading for reject_timeout_s (rejections, a dropout) ends the aiding; the next reading
    // restarts the velocity from the speed without touching the tilt.
    void update_speed(T (&dx)[kFusionStates], std::uint16_t& flags, FusionStep<T>* step) noexcept {
        FusionInterval<T>& iv = s_.interval;
        s_.speed_reject_s += iv.time_s;
        if (s_.speed_reject_s >= params_.reject_timeout_s) s_.speed_locked = false;
        if (iv.speed_samples == 0) return;
        const T n = static_cast<T>(iv.speed_samples);
        const T z0 = iv.speed_v[0] / n + s_.vel_mps[0], z1 = iv.speed_v[1] / n + s_.vel_mps[1];
        const T r = params_.speed_noise_mps * params_.speed_noise_mps / n;
        if (!s_.speed_locked) {  // the velocity starts from the speed: no tilt information yet
            decouple_velocity(step);
            const T wide = T(1e4) - params_.velocity_sigma_mps * params_.velocity_sigma_mps;  // (100 m/s)^2
            raise_variance(5, wide, step);
            raise_variance(6, wide, step);
            s_.speed_locked = true;
            s_.speed_reject_s = T(0);
        }
        if (!fuse_velocity(z0, z1, r, dx)) {
            flags |= kFusionSpeedRejected;
            return;
        }
        s_.speed_reject_s = T(0);
    }

    // The mean specific force of the interval in the Earth frame (vibration and noise average
    // out within the period) against the tilt: its horizontal direction is e plus the external
    // acceleration.
    void update_accelerometer(T (&dx)[kFusionStates], bool rest, std::uint16_t& flags, FusionStep<T>* step) noexcept {
        const FusionInterval<T>& iv = s_.interval;
        const Vec3<T> fm = (T(1) / static_cast<T>(iv.acc_samples)) * iv.f;
        const T n2 = norm_squared(fm);
        if (!(n2 >= ScalarTraits<T>::kTinyNormSquared)) return;  // a free fall: no direction
        const T inv = T(1) / std::sqrt(n2);
        const T m = n2 * inv - T(1);  // |mean a| - 1 g
        T z0 = inv * fm.x;
        T z1 = inv * fm.y;
        far_tilt_measurement(fm, z0, z1);
        const T r0 = z0 - dx[0];
        const T r1 = z1 - dx[1];
        const T& p00 = s_.P[idx(0, 0)];
        const T& p11 = s_.P[idx(1, 1)];
        const T p01 = s_.P[idx(0, 1)];
        // White accelerometer noise averaged over the interval: ND^2 / (2 t).
        const T nd = params_.acc_noise_density_g_per_rthz;
        const T r_white = nd * nd / (T(2) * iv.acc_time_s);
        // External acceleration per horizontal axis: what the innovation holds beyond the tilt
        // uncertainty and the noise, and at least (|a| - 1 g)^2 for a sudden shock. At rest there
        // is none beyond the floor: a large innovation there is a tilt error.
        const T m2 = m * m;
        const T from_innovation = T(0.5) * (r0 * r0 + r1 * r1 - p00 - p11) - r_white;
        // An unconfirmed tilt (after a gap) may be off by anything: its innovation is no
        // measure of the external acceleration, |a| - 1 g alone is.
        const T v_inst = rest ? T(0) : (from_innovation > m2 && !s_.tilt_unconfirmed ? from_innovation : m2);
        s_.ext_var_g2 += s_.alpha_ext * (v_inst - s_.ext_var_g2);
        const T floor2 = params_.ext_acc_floor_g * params_.ext_acc_floor_g;
        T v_ext = s_.ext_var_g2 > floor2 ? s_.ext_var_g2 : floor2;
        if (m2 > v_ext) v_ext = m2;
        if (v_ext > params_.ext_acc_flag_g * params_.ext_acc_flag_g) flags |= kFusionExternalAcc;
        // A vehicle's acceleration lasts (a speed-up, a curve); at a stop there is none.
        T r_meas = r_white + v_ext * (s_.vehicle_time_s > T(0) && !rest ? s_.vehicle_per_step : s_.ext_per_step);

        // Gate on the normalised innovation squared, S = P_ee + r I.
        const T gate2 = params_.gate_sigma * params_.gate_sigma;
        T s00 = p00 + r_meas, s11 = p11 + r_meas;
        T nis = (s11 * r0 * r0 - T(2) * p01 * r0 * r1 + s00 * r1 * r1) / (s00 * s11 - p01 * p01);
        const bool tilt_suspect = rest || s_.tilt_unconfirmed;
        if (tilt_suspect && nis > gate2) {
            // At rest the accelerometer is right: the tilt is off by more than P says. Raise
            // P_ee until the innovation is consistent, then update. So after a gap until a
            // rest confirms the tilt: one sample, perhaps shaken, is no better a tilt.
            const T excess = T(0.5) * (r0 * r0 + r1 * r1) - T(0.5) * (s00 + s11);
            if (excess > T(0)) {
                raise_variance(0, excess, step);
                raise_variance(1, excess, step);
                s00 += excess;
                s11 += excess;
                nis = (s11 * r0 * r0 - T(2) * p01 * r0 * r1 + s00 * r1 * r1) / (s00 * s11 - p01 * p01);
            }
        }
        FusionDiagnostics<T>& d = s_.diag;
        d.innovation_rad[0] = r0;
        d.innovation_rad[1] = r1;
        d.innovation_var_rad2 = T(0.5) * (s00 + s11);
        d.test_ratio = nis / gate2;
        d.ext_acc_sigma_g = std::sqrt(v_ext);
        d.fused = false;
        if (nis > gate2 && !tilt_suspect) {
            s_.reject_time_s += iv.time_s;
            if (s_.reject_time_s < params_.reject_timeout_s) {
                flags |= kFusionRejected;
                return;
            }
            // Persistent disagreement: take the update, with the noise raised until the
            // innovation sits on the gate.
            r_meas *= nis / gate2;
        } else {
            s_.reject_time_s = T(0);
        }
        scalar_update(0, z0 - dx[0], r_meas, dx);
        scalar_update(1, z1 - dx[1], r_meas, dx);
        d.fused = true;
    }

    // Kalman update with the scalar measurement z = x_c + noise(r); `nu` is z minus the current
    // estimate of x_c (including dx). Accumulates the correction in dx. The packed triangle is
    // walked in storage order: one loop, no index arithmetic (small on an MCU, and fast).
    void scalar_update(int c, T nu, T r, T (&dx)[kFusionStates]) noexcept {
        T* P = s_.P;
        T col[kFusionStates];
        for (int i = 0; i < kFusionStates; ++i) col[i] = P[kIndex[i][c]];
        const T inv = T(1) / (col[c] + r);
        T k[kFusionStates];
        for (int i = 0; i < kFusionStates; ++i) {
            k[i] = col[i] * inv;
            dx[i] += k[i] * nu;
        }
        T* p = P;
        for (int i = 0; i < kFusionStates; ++i)
            for (int j = i; j < kFusionStates; ++j) *p++ -= k[i] * col[j];
    }

    // Rest: every sample quiet (rate near the bias, accelerometer near its recent mean and in
    // line with the tilt) for rest_min_duration_s, and the mean rate since the quiet began
    // consistent with zero. The low-passes restart when the quiet does, so that they hold the
    // mean of the quiet samples and do not remember the motion before.
    bool detect_rest(const Vec3<T>& gyr, const Vec3<T>& a, T tilt_off2, bool saturated_now, T dt) noexcept {
        const Params& p = params_;
        const T tr_bias = s_.P[idx(2, 2)] + s_.P[idx(3, 3)] + s_.P[idx(4, 4)];
        const T tr_tilt = s_.P[idx(0, 0)] + s_.P[idx(1, 1)];
        const T nd = p.gyro_noise_density_rads_per_rthz;
        const T noise = T(3) * nd * nd / (T(2) * dt);  // white noise of one sample, three axes
        const bool quiet =
            !saturated_now &&
            norm_squared(gyr - s_.bias_rads) <
                p.rest_gyro_deviation_rads * p.rest_gyro_deviation_rads + T(9) * (tr_bias + noise) &&
            (s_.rest_time_s == T(0) || norm_squared(a - s_.rest_acc_lp) < p.rest_acc_deviation_g * p.rest_acc_deviation_g);
        if (!quiet) {
            s_.rest_time_s = s_.rest_tilt_ok_s = T(0);
            return false;
        }
        if (s_.rest_time_s == T(0)) {
            s_.rest_gyro_lp = gyr;
            s_.rest_acc_lp = a;
            s_.rest_acc_first = a;
        } else {
            const T al = s_.alpha_rest;
            s_.rest_gyro_lp = s_.rest_gyro_lp + al * (gyr - s_.rest_gyro_lp);
            s_.rest_acc_lp = s_.rest_acc_lp + al * (a - s_.rest_acc_lp);
            const T drift = s_.vehicle_time_s > T(0) ? p.vehicle_rest_acc_drift_g : p.rest_acc_drift_g;
            if (norm_squared(s_.rest_acc_lp - s_.rest_acc_first) > drift * drift) {
                s_.rest_time_s = s_.rest_tilt_ok_s = T(0);  // the mean moves: start again from here
                return false;
            }
        }
        s_.rest_time_s += dt;
        const bool in_line = tilt_off2 < p.rest_tilt_rad * p.rest_tilt_rad + T(9) * tr_tilt;
        s_.rest_tilt_ok_s = in_line ? s_.rest_tilt_ok_s + dt : T(0);
        const T rate2 = norm_squared(s_.rest_gyro_lp - s_.bias_rads);
        const T rate_max = s_.vehicle_time_s > T(0) ? p.tilt_reset_rate_rads : p.rest_rate_rads;
        if (s_.rest_time_s < p.rest_min_duration_s || !(rate2 < rate_max * rate_max + T(9) * tr_bias))
            return false;
        if (s_.rest_tilt_ok_s >= p.rest_min_duration_s || s_.tilt_unconfirmed) return true;
        // Still for long, and the rate surely near zero: the accelerometer is right (above).
        return s_.rest_time_s >= p.tilt_reset_still_s &&
               rate2 + T(9) * tr_bias < p.tilt_reset_rate_rads * p.tilt_reset_rate_rads;
    }

    // Low-passes the temperature and shifts the bias by the model's slope times the change.
    void follow_temperature(T temp_degc) noexcept {
        if (!std::isfinite(temp_degc)) return;
        if (std::isnan(s_.temp_lp_degc)) {
            s_.temp_lp_degc = temp_degc;
            return;
        }
        const T before = s_.temp_lp_degc;
        s_.temp_lp_degc += s_.alpha_temp * (temp_degc - before);
        const T dT = s_.temp_lp_degc - before;
        if (dT == T(0)) return;
        Vec3<T> slope{};
        if (temperature_model_.valid) {
            const T mid = T(0.5) * (before + s_.temp_lp_degc) - temperature_model_.ref_degc;
            slope = temperature_model_.slope_rads_per_degc + (T(2) * mid) * temperature_model_.curvature_rads_per_degc2;
        }
        if (params_.learn_tempco) slope = slope + learned_slope();
        s_.bias_rads = s_.bias_rads + dT * slope;
        const T sc = params_.tempco_sigma_rads_per_degc;
        const T q = sc * sc * std::fabs(dT);  // per degree moved (1 degC correlation)
        for (int i = 2; i < 5; ++i) add_bias_variance(i, q);
    }

    Vec3<T> learned_slope() const noexcept {
        Vec3<T> s = s_.tempco.slope(8, params_.tempco_min_spread_degc);
        // A slope beyond 0.1 deg/s/degC is no MEMS gyro: a fit to too little data.
        const T lim = T(0.1) * kRadPerDeg<T>;
        for (int i = 0; i < 3; ++i) s[i] = s[i] > lim ? lim : (s[i] < -lim ? -lim : s[i]);
        return s;
    }

    // At rest, one (temperature, bias) pair per tempco_sample_interval_s into the learner, once
    // the bias is known to better than 0.05 deg/s.
    void learn_tempco(T dt) noexcept {
        if (!params_.learn_tempco || std::isnan(s_.temp_lp_degc)) return;
        s_.tempco_timer_s += dt;
        if (s_.tempco_timer_s < params_.tempco_sample_interval_s) return;
        s_.tempco_timer_s = T(0);
        const T known = T(0.05) * kRadPerDeg<T>;
        const T tr = s_.P[idx(2, 2)] + s_.P[idx(3, 3)] + s_.P[idx(4, 4)];
        if (tr > T(3) * known * known) return;
        const Vec3<T> residual = temperature_model_.valid
                                     ? s_.bias_rads - temperature_model_.bias_at(s_.temp_lp_degc)
                                     : s_.bias_rads;
        const T keep = T(1) - params_.tempco_sample_interval_s / params_.tempco_memory_s;
        s_.tempco.add(s_.temp_lp_degc, residual, keep > T(0) ? keep : T(0));
    }

    Params params_{};
    Calibration calibration_{};
    bool calibrated_ = false;  // set_calibration() was called (the default is the identity)
    TemperatureModel temperature_model_{};
    State s_{};
};

}  // namespace clino
