// Helpers of the dynamic-inclinometer tests: simulated IMU records with truth (the project's
// simulator), running the filter over them, and error statistics.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "clino/fusion/dynamic_inclinometer.hpp"
#include "clino/host/sim/simulator.hpp"
#include "../sim/sim_support.hpp"

namespace clino::fusion_test {

using host::sim::AttitudeSegment;
using host::sim::Quat;
using host::sim::RateShape;
using host::sim::SensorSet;
using host::sim::SimulatedSample;
using host::sim::TrajectoryParts;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
constexpr double rad(double deg) { return deg / kDeg; }

// Angle between two directions, degrees (the BROAD metric per sample).
inline double angle_deg(const Vec3<double>& a, const Vec3<double>& b) {
    const Vec3<double> c = cross(a, b);
    return std::atan2(std::sqrt(norm_squared(c)), dot(a, b)) * kDeg;
}

// A consumer-grade IMU: gyro 7 mdps/sqrt(Hz) with a bias of (0.3, -0.2, 0.5) deg/s and 0.3 %
// scale errors, accelerometer 150 ug/sqrt(Hz) with 2 mg offsets; both low-pass filtered at a
// quarter of the output rate, as MEMS parts do (a group delay of about one period).
inline SensorSet consumer_imu(double odr_hz) {
    SensorSet s = host::sim::ideal_sensor(odr_hz);
    s.name = "consumer";
    s.output_delay_samples = 0;  // its latency is its low-pass's (0.9 periods at a quarter of the rate)
    s.acc.noise_density_g_per_rthz = 150e-6;
    s.acc.offset_g = {0.002, -0.002, 0.002};
    s.acc.bandwidth_hz = odr_hz / 4;
    host::sim::GyroscopeModel& g = *s.gyro;
    g.bandwidth_hz = odr_hz / 4;
    g.noise_density_rads_per_rthz = rad(0.007);
    g.bias_rads = {rad(0.3), rad(-0.2), rad(0.5)};
    g.scale_error = {0.003, -0.003, 0.003};
    return s;
}

// Every sample of a simulation (the simulator tests' helper).
inline std::vector<SimulatedSample> simulate(TrajectoryParts parts, const SensorSet& sensors, double odr_hz,
                                             std::uint64_t seed = 1) {
    return sim_test::run(std::move(parts), sensors, odr_hz, seed);
}

// Rest, then `turns` smooth turns of `angle_deg` about axes that cycle through a fixed set of
// tilted directions (each `turn_s` long, `pause_s` between), then rest.
inline TrajectoryParts turning(double rest_s, int turns, double angle_deg, double turn_s, double pause_s,
                               double end_rest_s, Quat start = {}) {
    const Vec3<double> axes[] = {{1, 0, 0}, {0, 1, 0}, {0.6, 0.8, 0}, {0, 0, 1}, {0.8, 0, 0.6}, {0, -0.6, 0.8}};
    std::vector<AttitudeSegment> segs;
    segs.push_back({rest_s, {0, 0, 1}, 0.0, RateShape::kSmooth});
    for (int i = 0; i < turns; ++i) {
        const double sign = (i / 6) % 2 == 0 ? 1.0 : -1.0;
        segs.push_back({turn_s, axes[i % 6], sign * rad(angle_deg), RateShape::kSmooth});
        if (pause_s > 0) segs.push_back({pause_s, {0, 0, 1}, 0.0, RateShape::kSmooth});
    }
    segs.push_back({end_rest_s, {0, 0, 1}, 0.0, RateShape::kSmooth});
    TrajectoryParts p;
    p.attitude = host::sim::AttitudeTrack(start, segs);
    p.duration_s = p.attitude.duration_s();
    return p;
}

template <typename T>
FusionSample<T> sample_of(const SimulatedSample& s, bool with_temperature = false) {
    FusionSample<T> f;
    f.time_s = static_cast<T>(s.truth.time_s);
    f.acc_g = {static_cast<T>(s.acc_g.x), static_cast<T>(s.acc_g.y), static_cast<T>(s.acc_g.z)};
    f.gyr_rads = {static_cast<T>(s.gyr_rads.x), static_cast<T>(s.gyr_rads.y), static_cast<T>(s.gyr_rads.z)};
    if (with_temperature) f.temp_degc = static_cast<T>(s.temp_degc);
    return f;
}

// Per sample: the tilt error (deg), the predicted RMS error (deg) and the flags.
struct Trace {
    std::vector<double> t_s, err_deg, sigma_deg;
    std::vector<std::uint16_t> flags;
    std::vector<Vec3<double>> bias_rads;

    // RMS of the error over [t0, t1).
    double rms(double t0 = -1e300, double t1 = 1e300) const { return rms_of(err_deg, t0, t1); }
    // RMS of the predicted error over [t0, t1).
    double sigma_rms(double t0 = -1e300, double t1 = 1e300) const { return rms_of(sigma_deg, t0, t1); }
    double max(double t0 = -1e300, double t1 = 1e300) const {
        double m = 0;
        for (std::size_t i = 0; i < t_s.size(); ++i)
            if (t_s[i] >= t0 && t_s[i] < t1) m = std::fmax(m, err_deg[i]);
        return m;
    }

private:
    double rms_of(const std::vector<double>& x, double t0, double t1) const {
        double s = 0;
        long n = 0;
        for (std::size_t i = 0; i < t_s.size(); ++i)
            if (t_s[i] >= t0 && t_s[i] < t1) {
                s += x[i] * x[i];
                ++n;
            }
        return n ? std::sqrt(s / static_cast<double>(n)) : std::nan("");
    }
};

template <typename T>
Trace run_filter(const std::vector<SimulatedSample>& rec, const DynamicInclinometerParams<T>& p = {},
                 bool with_temperature = false) {
    DynamicInclinometer<T> f;
    f.configure(p);
    Trace tr;
    for (const SimulatedSample& s : rec) {
        const std::uint16_t flags = f.update(sample_of<T>(s, with_temperature));
        const Vec3<T> u = f.up();
        tr.t_s.push_back(s.truth.time_s);
        tr.err_deg.push_back(angle_deg(s.truth.up_sensor, {static_cast<double>(u.x), static_cast<double>(u.y),
                                                           static_cast<double>(u.z)}));
        tr.sigma_deg.push_back(static_cast<double>(f.tilt_sigma_rad()) * kDeg);
        tr.flags.push_back(flags);
        const Vec3<T> b = f.gyro_bias_rads();
        tr.bias_rads.push_back({static_cast<double>(b.x), static_cast<double>(b.y), static_cast<double>(b.z)});
    }
    return tr;
}

}  // namespace clino::fusion_test
