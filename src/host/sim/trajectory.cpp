#include "clino/host/sim/trajectory.hpp"

#include <cmath>
#include <utility>

#include "clino/host/errors.hpp"
#include "clino/scalar_traits.hpp"

namespace clino::host::sim {

namespace {

constexpr double kTwoPi = 2.0 * kPi<double>;

bool is_unit(const Vec3<double>& v) { return std::fabs(norm(v) - 1.0) < 1e-9; }

// Index of the segment holding t among segments starting at starts (t >= starts[0]),
// starting the search at the cursor because evaluation runs forward in time.
std::size_t find_segment(const std::vector<double>& starts, double t, std::size_t& cursor) {
    if (cursor >= starts.size() || starts[cursor] > t) cursor = 0;
    while (cursor + 1 < starts.size() && starts[cursor + 1] <= t) ++cursor;
    return cursor;
}

}  // namespace

TurnPoint turn_at(const AttitudeSegment& seg, double s) noexcept {
    s = std::fmin(1.0, std::fmax(0.0, s));
    const double a = seg.angle_rad;
    const double d = seg.duration_s;
    if (seg.shape == RateShape::kConstant) return {a * s, a / d, 0.0};
    const double w = kTwoPi * s;
    return {a * (s - std::sin(w) / kTwoPi), a / d * (1.0 - std::cos(w)), a / (d * d) * kTwoPi * std::sin(w)};
}

// ---- attitude ----------------------------------------------------------------------------

AttitudeTrack::AttitudeTrack(const Quat& start, std::vector<AttitudeSegment> segments)
    : start_(normalized(start)), segments_(std::move(segments)) {
    Quat q = start_;
    for (const AttitudeSegment& s : segments_) {
        if (!(s.duration_s > 0) || !std::isfinite(s.duration_s))
            throw UsageError("motion profile: a segment must last a positive time");
        if (!is_unit(s.axis_sensor)) throw UsageError("motion profile: a rotation axis must be a unit vector");
        starts_s_.push_back(duration_s_);
        start_q_.push_back(q);
        duration_s_ += s.duration_s;
        q = normalized(q * quat_from_axis_angle(s.axis_sensor, s.angle_rad));
    }
    start_q_.push_back(q);
}

void AttitudeTrack::evaluate(double t, Quat& q, Vec3<double>& rate, Vec3<double>& accel) noexcept {
    rate = {0, 0, 0};
    accel = {0, 0, 0};
    if (segments_.empty() || t < 0) {
        q = start_;
        return;
    }
    if (t >= duration_s_) {
        q = start_q_.back();
        return;
    }
    const std::size_t k = find_segment(starts_s_, t, cursor_);
    const AttitudeSegment& seg = segments_[k];
    if (seg.angle_rad == 0.0) {
        q = start_q_[k];
        return;
    }
    const TurnPoint p = turn_at(seg, (t - starts_s_[k]) / seg.duration_s);
    q = start_q_[k] * quat_from_axis_angle(seg.axis_sensor, p.angle_rad);
    rate = p.rate_rads * seg.axis_sensor;
    accel = p.accel_rads2 * seg.axis_sensor;
}

// ---- vehicle -----------------------------------------------------------------------------

VehicleTrack::VehicleTrack(std::vector<SpeedSegment> segments) : segments_(std::move(segments)) {
    double t = 0;
    double v = 0;
    for (const SpeedSegment& s : segments_) {
        if (!(s.duration_s > 0)) throw UsageError("vehicle: a segment must last a positive time");
        starts_s_.push_back(t);
        start_speed_.push_back(v);
        t += s.duration_s;
        v += s.delta_v_mps;
    }
}

void VehicleTrack::evaluate(double t, double& speed, double& accel) noexcept {
    speed = 0;
    accel = 0;
    if (segments_.empty() || t < 0) return;
    const std::size_t k = find_segment(starts_s_, t, cursor_);
    const SpeedSegment& seg = segments_[k];
    const double s = std::fmin(1.0, (t - starts_s_[k]) / seg.duration_s);
    const double peak = 2.0 * seg.delta_v_mps / seg.duration_s;  // A: the pulse's area is delta_v
    const double sn = std::sin(kPi<double> * s);
    accel = s < 1.0 ? peak * sn * sn : 0.0;
    speed = start_speed_[k] + peak * seg.duration_s * (0.5 * s - std::sin(kTwoPi * s) / (2.0 * kTwoPi));
}

// ---- vibration ---------------------------------------------------------------------------

double VibrationSpec::max_freq_hz() const noexcept {
    if (kind == VibrationKind::kNone || !(g_rms > 0)) return 0.0;
    return kind == VibrationKind::kSine ? freq_hz : hi_hz;
}

Vibration::Vibration(const VibrationSpec& spec, double rate_hz, std::uint64_t seed) : spec_(spec), rng_(seed) {
    if (!active()) return;
    if (!(spec_.g_rms >= 0) || !std::isfinite(spec_.g_rms)) throw UsageError("vibration: the g RMS must be finite and >= 0");
    if (spec_.kind == VibrationKind::kSine) {
        if (!(spec_.freq_hz > 0) || !(spec_.freq_hz < 0.5 * rate_hz))
            throw UsageError("vibration: the frequency must lie between 0 and half the internal rate");
        return;
    }
    if (!(spec_.lo_hz > 0) || !(spec_.hi_hz > spec_.lo_hz) || !(spec_.hi_hz < kMaxCutoffFraction * rate_hz))
        throw UsageError("vibration: the band must satisfy 0 < low < high < 0.45 x the internal rate");
    high_ = Biquad3(BiquadCoefficients::butterworth_high_pass(spec_.lo_hz, rate_hz));
    low_ = Biquad3(BiquadCoefficients::butterworth_low_pass(spec_.hi_hz, rate_hz));
    // Variance gain of the band-pass for unit white input, from its impulse response.
    {
        Biquad3 h = high_;
        Biquad3 l = low_;
        double sum = 0;
        Vec3<double> x{1, 0, 0};
        const long max_n = std::lround(200.0 * rate_hz / spec_.lo_hz) + 1000;
        for (long n = 0; n < max_n; ++n) {
            const double y = l.step(h.step(x)).x;
            x = {0, 0, 0};
            sum += y * y;
        }
        scale_ = spec_.g_rms / std::sqrt(sum);
    }
    // Run into the stationary state (the high-pass settles slowest, ~ 1 / lo).
    const long warm = std::lround(20.0 * rate_hz / spec_.lo_hz) + 100;
    for (long n = 0; n < warm; ++n) {
        const Vec3<double> w{scale_ * rng_.normal(), scale_ * rng_.normal(), scale_ * rng_.normal()};
        low_.step(high_.step(w));
    }
}

Vec3<double> Vibration::next(double t) noexcept {
    if (!active() || t < spec_.start_s || t >= spec_.end_s) return {0, 0, 0};
    Vec3<double> a{};
    if (spec_.kind == VibrationKind::kSine) {
        const double amp = std::sqrt(2.0) * spec_.g_rms;
        const double w = kTwoPi * spec_.freq_hz * t;
        for (int i = 0; i < 3; ++i)
            if (spec_.axes[i]) a[i] = amp * std::sin(w + kTwoPi * i / 3.0);
        return a;
    }
    const Vec3<double> w{scale_ * rng_.normal(), scale_ * rng_.normal(), scale_ * rng_.normal()};
    const Vec3<double> b = low_.step(high_.step(w));
    for (int i = 0; i < 3; ++i)
        if (spec_.axes[i]) a[i] = b[i];
    return a;
}

// ---- temperature -------------------------------------------------------------------------

void TemperatureTrack::add(double t, double temp) {
    if (!std::isfinite(t) || !std::isfinite(temp)) throw UsageError("temperature: times and temperatures must be finite");
    if (!times_s_.empty() && t < times_s_.back()) throw UsageError("temperature: points must come in time order");
    times_s_.push_back(t);
    temps_degc_.push_back(temp);
}

double TemperatureTrack::at(double t) const noexcept {
    if (times_s_.empty()) return 25.0;
    if (t <= times_s_.front()) return temps_degc_.front();
    if (t >= times_s_.back()) return temps_degc_.back();
    const std::size_t k = find_segment(times_s_, t, cursor_);
    const double span = times_s_[k + 1] - times_s_[k];
    if (!(span > 0)) return temps_degc_[k + 1];
    const double f = (t - times_s_[k]) / span;
    return temps_degc_[k] + f * (temps_degc_[k + 1] - temps_degc_[k]);
}

// ---- trajectory --------------------------------------------------------------------------

Trajectory::Trajectory(TrajectoryParts parts) : parts_(std::move(parts)) {
    if (!(parts_.duration_s > 0) || !std::isfinite(parts_.duration_s))
        throw UsageError("the duration must be positive");
}

void Trajectory::start(double internal_rate_hz, std::uint64_t vibration_seed) {
    vibration_ = Vibration(parts_.vibration, internal_rate_hz, vibration_seed);
}

TrueState Trajectory::at(double t) noexcept {
    TrueState s;
    s.time_s = t;
    Vec3<double> accel{};
    parts_.attitude.evaluate(t, s.q_earth_from_sensor, s.rate_rads, accel);
    s.up_sensor = up_in_sensor(s.q_earth_from_sensor);
    Vec3<double> f{};
    if (!parts_.vehicle.empty()) {
        double v = 0, a = 0;
        parts_.vehicle.evaluate(t, v, a);
        s.speed_mps = v;
        // Heading: the sensor x axis projected on the horizontal (y when x is near vertical).
        Vec3<double> h = rotate(s.q_earth_from_sensor, {1, 0, 0});
        h.z = 0;
        if (norm_squared(h) < 1e-6) {
            h = rotate(s.q_earth_from_sensor, {0, 1, 0});
            h.z = 0;
        }
        h = (1.0 / norm(h)) * h;
        const double yaw_rate = dot(s.rate_rads, s.up_sensor);  // turn about the vertical
        const Vec3<double> left{-h.y, h.x, 0.0};
        const Vec3<double> a_earth = a * h + (v * yaw_rate) * left;
        f = (1.0 / kStandardGravity_mps2) * rotate_inverse(s.q_earth_from_sensor, a_earth);
    }
    const Vec3<double>& r = parts_.lever_arm_m;
    if (norm_squared(r) > 0) {
        const Vec3<double>& w = s.rate_rads;
        f = f + (1.0 / kStandardGravity_mps2) * (cross(accel, r) + cross(w, cross(w, r)));
    }
    f = f + vibration_.next(t);
    s.nongravity_g = f;
    s.temp_degc = parts_.temperature.at(t);
    s.moving = norm_squared(s.rate_rads) > 0 || norm_squared(f) > 0 || vibration_.on(t);
    return s;
}

}  // namespace clino::host::sim
