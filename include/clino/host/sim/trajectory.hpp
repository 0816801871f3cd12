// The true state of a simulated platform over time, built from independent parts: an
// attitude track (rests and rotations), an optional vehicle (forward and centripetal
// acceleration), a lever arm, vibration and a temperature track. profiles.hpp assembles
// them into the named profiles of `clino simulate`.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "clino/host/sim/biquad.hpp"
#include "clino/host/sim/quaternion.hpp"
#include "clino/host/sim/random.hpp"
#include "clino/vec.hpp"

namespace clino::host::sim {

// What the platform truly does at one instant.
struct TrueState {
    double time_s = 0.0;
    Quat q_earth_from_sensor{};  // sensor -> Earth (z up), scalar first
    Vec3<double> up_sensor{0, 0, 1};    // Earth z in the sensor frame (unit)
    Vec3<double> rate_rads{};           // angular rate, sensor frame, rad/s
    Vec3<double> nongravity_g{};        // specific force minus up: external, centripetal, vibration (sensor frame, g)
    double temp_degc = 25.0;            // die temperature
    double speed_mps = 0.0;             // vehicle: forward speed along the heading (0 without a vehicle)
    bool moving = false;                // rotating or accelerated: a non-zero rate or non-gravity force, or vibration on

    // What a perfect accelerometer reads (g).
    Vec3<double> specific_force_g() const noexcept { return up_sensor + nongravity_g; }
};

// ---- attitude --------------------------------------------------------------------------

enum class RateShape : std::uint8_t {
    kConstant,  // constant rate over the segment (sweeps)
    kSmooth,    // rate 2 (angle / T) sin^2(pi t / T): zero rate and angular acceleration at both ends
};

struct AttitudeSegment {
    double duration_s = 0.0;
    Vec3<double> axis_sensor{0, 0, 1};  // unit rotation axis in the sensor frame (fixed in the body)
    double angle_rad = 0.0;             // right-hand rule about the axis; 0: a rest
    RateShape shape = RateShape::kSmooth;
};

// Angle, rate and angular acceleration of a shaped turn at the fraction s of its duration.
struct TurnPoint {
    double angle_rad, rate_rads, accel_rads2;
};
TurnPoint turn_at(const AttitudeSegment& seg, double s) noexcept;

class AttitudeTrack {
public:
    AttitudeTrack() = default;
    // Throws UsageError for a non-positive duration or a zero axis.
    AttitudeTrack(const Quat& start, std::vector<AttitudeSegment> segments);

    double duration_s() const noexcept { return duration_s_; }
    const std::vector<AttitudeSegment>& segments() const noexcept { return segments_; }
    const std::vector<double>& start_times_s() const noexcept { return starts_s_; }
    // Before 0 the start attitude holds, after the end the final one (at rest).
    void evaluate(double t_s, Quat& q, Vec3<double>& rate_rads, Vec3<double>& accel_rads2) noexcept;

private:
    Quat start_{};
    std::vector<AttitudeSegment> segments_;
    std::vector<double> starts_s_;
    std::vector<Quat> start_q_;  // orientation at the start of each segment, and at the end
    double duration_s_ = 0.0;
    std::size_t cursor_ = 0;
};

// ---- vehicle ---------------------------------------------------------------------------

// Forward acceleration of a vehicle as a list of pulses a(t) = A sin^2(pi s), each changing
// the speed by delta_v; yaw comes from the attitude track (turns about the vertical), and
// the centripetal part is speed x yaw rate.
struct SpeedSegment {
    double duration_s = 0.0;
    double delta_v_mps = 0.0;
};

class VehicleTrack {
public:
    VehicleTrack() = default;
    explicit VehicleTrack(std::vector<SpeedSegment> segments);
    // Speed (m/s) and forward acceleration (m/s^2) at t.
    void evaluate(double t_s, double& speed_mps, double& accel_mps2) noexcept;
    bool empty() const noexcept { return segments_.empty(); }

private:
    std::vector<SpeedSegment> segments_;
    std::vector<double> starts_s_;
    std::vector<double> start_speed_;
    std::size_t cursor_ = 0;
};

// ---- vibration -------------------------------------------------------------------------

enum class VibrationKind : std::uint8_t { kNone, kSine, kBroadband };

struct VibrationSpec {
    VibrationKind kind = VibrationKind::kNone;
    double g_rms = 0.0;     // per vibrated axis
    double freq_hz = 50.0;  // sine
    double lo_hz = 50.0;    // broadband band edges (Butterworth, 2nd order each side)
    double hi_hz = 2000.0;
    bool axes[3] = {true, true, true};  // sensor axes that vibrate (sine: phases 0, 120, 240 deg)
    double start_s = 0.0;   // vibration on over [start_s, end_s)
    double end_s = 1e300;

    // The highest frequency the vibration holds (0 for none): sets the internal rate.
    double max_freq_hz() const noexcept;
};

class Vibration {
public:
    Vibration() = default;
    // internal_rate_hz: the rate at which next() will be called. Throws UsageError when the
    // band does not fit below the internal Nyquist frequency.
    Vibration(const VibrationSpec& spec, double internal_rate_hz, std::uint64_t seed);

    // The vibration acceleration (sensor frame, g) at the next internal step, time t_s.
    Vec3<double> next(double t_s) noexcept;
    bool active() const noexcept { return spec_.kind != VibrationKind::kNone && spec_.g_rms > 0; }
    // True while the vibration is on (the platform is accelerated even where a sine crosses 0).
    bool on(double t_s) const noexcept { return active() && t_s >= spec_.start_s && t_s < spec_.end_s; }

private:
    VibrationSpec spec_{};
    Biquad3 high_{};
    Biquad3 low_{};
    double scale_ = 0.0;  // white sigma giving g_rms after the band-pass
    Rng rng_{0};
};

// ---- temperature -----------------------------------------------------------------------

// Piecewise linear in time through (t, T) points; constant before the first and after the last.
class TemperatureTrack {
public:
    TemperatureTrack() = default;
    explicit TemperatureTrack(double constant_degc) : times_s_{0.0}, temps_degc_{constant_degc} {}
    void add(double t_s, double temp_degc);
    double at(double t_s) const noexcept;
    double end_s() const noexcept { return times_s_.empty() ? 0.0 : times_s_.back(); }
    const std::vector<double>& times_s() const noexcept { return times_s_; }
    const std::vector<double>& temps_degc() const noexcept { return temps_degc_; }

private:
    std::vector<double> times_s_;
    std::vector<double> temps_degc_;
    mutable std::size_t cursor_ = 0;
};

// ---- the whole platform ----------------------------------------------------------------

struct TrajectoryParts {
    AttitudeTrack attitude;
    VehicleTrack vehicle;         // empty: no translation
    Vec3<double> lever_arm_m{};   // sensor position from the rotation centre, sensor frame, m
    VibrationSpec vibration{};
    TemperatureTrack temperature{25.0};
    double duration_s = 0.0;      // the length of the record
};

class Trajectory {
public:
    explicit Trajectory(TrajectoryParts parts);

    double duration_s() const noexcept { return parts_.duration_s; }
    const TrajectoryParts& parts() const noexcept { return parts_; }

    // Prepares for evaluation at a fixed internal rate (the vibration's filters run at it).
    void start(double internal_rate_hz, std::uint64_t vibration_seed);
    // The true state at t. Call with t increasing by one internal step each time (the
    // broadband vibration is a sequential process); a smooth profile allows any t.
    TrueState at(double t_s) noexcept;

private:
    TrajectoryParts parts_;
    Vibration vibration_{};
};

}  // namespace clino::host::sim
