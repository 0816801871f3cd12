#include "clino/host/fusion/sim_honesty.hpp"

#include <cmath>

#include "clino/host/fusion/part_params.hpp"
#include "clino/host/fusion/recording.hpp"
#include "clino/host/sim/profiles.hpp"
#include "clino/host/sim/random.hpp"
#include "clino/host/sim/simulate_csv.hpp"
#include "clino/host/sim/simulator.hpp"

namespace clino::host {

namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// The angle between the true and the estimated up vector (the BROAD metric), deg.
double angle_deg(const Vec3<double>& a, const Vec3<double>& b) {
    return std::atan2(std::sqrt(norm_squared(cross(a, b))), dot(a, b)) * kDegPerRad;
}

void score(SimHonesty& h, const Vec3<double>& truth, const FusionEstimate& e) {
    if ((e.flags & kFusionNoEstimate) != 0) return;
    const double real = angle_deg(truth, e.up);
    const double predicted = e.tilt_sigma_rad * kDegPerRad;
    h.real_sq_deg2 += real * real;
    h.predicted_sq_deg2 += predicted * predicted;
    h.real_max_deg = std::fmax(h.real_max_deg, real);
    ++h.rows;
}

}  // namespace

double SimHonesty::real_rms_deg() const { return rows > 0 ? std::sqrt(real_sq_deg2 / static_cast<double>(rows)) : std::nan(""); }
double SimHonesty::predicted_rms_deg() const {
    return rows > 0 ? std::sqrt(predicted_sq_deg2 / static_cast<double>(rows)) : std::nan("");
}

SimHonesty& SimHonesty::operator+=(const SimHonesty& o) {
    real_sq_deg2 += o.real_sq_deg2;
    predicted_sq_deg2 += o.predicted_sq_deg2;
    rows += o.rows;
    real_max_deg = std::fmax(real_max_deg, o.real_max_deg);
    return *this;
}

SimHonestyResult run_sim_honesty(const SimHonestyCase& c, bool offline, bool keep_rows) {
    // clino simulate --sensor PART [--draw] --seed S --profile P [--duration D]
    sim::SimulateOptions so;
    so.sensor = c.sensor;
    so.profile = c.profile;
    so.draw = c.draw;
    so.seed = c.seed;
    if (c.duration_s > 0) so.params.duration_s = c.duration_s;
    const sim::SensorSet sensors = sim::resolve_sensors(so);
    sim::SimulatorOptions opts;
    opts.odr_hz = sensors.acc.odr_hz;
    opts.seed = c.seed;
    sim::Simulator simulator(sim::make_profile(c.profile, so.params, sim::derive_seed(c.seed, sim::Stream::kProfile)),
                             sensors, opts);
    std::vector<FusionSample<double>> samples;
    std::vector<Vec3<double>> truth;
    std::vector<double> time;
    samples.reserve(static_cast<std::size_t>(simulator.sample_count()) + 1);
    sim::SimulatedSample x;
    while (simulator.next(x)) {
        FusionSample<double> s;
        s.time_s = x.truth.time_s;
        s.acc_g = x.acc_g;
        s.gyr_rads = x.gyr_rads;
        s.temp_degc = x.temp_degc;
        samples.push_back(s);
        truth.push_back(x.truth.up_sensor);
        time.push_back(x.truth.time_s);
    }

    // clino fuse --sensor PART [--set ...] [--offline]
    FusionParams p = fusion_params_for_part(c.sensor, FusionParams{}).params;
    for (const std::string& s : c.set) set_fusion_param(p, s);
    check_fusion_params(p);
    SimHonestyResult r;
    const std::vector<FusionEstimate> on = filter_recording(samples, p);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (time[i] < c.settle_s) continue;
        score(r.online, truth[i], on[i]);
        if (keep_rows && (on[i].flags & kFusionNoEstimate) == 0) {
            r.time_s.push_back(time[i]);
            r.real_deg.push_back(angle_deg(truth[i], on[i].up));
            r.predicted_deg.push_back(on[i].tilt_sigma_rad * kDegPerRad);
        }
    }
    if (offline) {
        const std::vector<FusionEstimate> off = smooth_recording(samples, p);
        for (std::size_t i = 0; i < samples.size(); ++i)
            if (time[i] >= c.settle_s) score(r.offline, truth[i], off[i]);
    }
    return r;
}

}  // namespace clino::host
