#include "clino/host/demo/tilt_demo.hpp"

#include <fmt/format.h>

#include <cmath>

#include "clino/host/budget/budget.hpp"
#include "clino/host/budget/note_models.hpp"
#include "clino/host/errors.hpp"
#include "clino/static_inclinometer.hpp"

namespace clino::host {

namespace {

// Running mean and scatter (Welford), for the rest statistics.
struct Moments {
    long n = 0;
    double mean = 0, m2 = 0;
    void add(double x) {
        ++n;
        const double d = x - mean;
        mean += d / static_cast<double>(n);
        m2 += d * (x - mean);
    }
    double stddev() const { return n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0; }
};

struct ErrorStats {
    long n = 0;
    double sum2 = 0, max = 0;
    void add(double e) {
        ++n;
        sum2 += e * e;
        max = std::fmax(max, std::fabs(e));
    }
    double rms() const { return n > 0 ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0; }
};

// The budget's noise term (1 sigma, deg) for the demo's part at one angle and estimator.
double budget_noise_deg(const TiltDemoConfig& c, double angle_deg, budget::Estimator estimator) {
    budget::SensorFigures part;
    part.part = "IIS2ICLX-like";
    part.axes = 2;
    part.noise_density_ug_per_sqrt_hz = c.sensor.noise_density_g_per_rthz * 1e6;
    budget::Conditions cond;
    cond.angle_deg = angle_deg;
    cond.odr_hz = c.sensor.odr_hz;
    cond.window_n = c.window_samples;
    cond.estimator = estimator;
    const budget::Budget b = budget::compute_budget(part, cond);
    for (const budget::Term& t : b.terms)
        if (t.source == budget::Source::noise) return t.by_step[0].sigma_deg;
    return 0.0;  // no noise figure: a noiseless part
}

double wrap_deg(double a) { return a - 360.0 * std::round(a / 360.0); }  // to [-180, 180]

}  // namespace

TiltDemoReport run_tilt_demo(const TiltDemoConfig& c) {
    if (!(c.sensor.odr_hz > 0)) throw UsageError("the sample rate must be positive");
    const double samples = c.motion.duration_s() * c.sensor.odr_hz;
    if (!(samples <= kMaxDemoSamples))
        throw UsageError(fmt::format("--odr {:g} Hz over the demo's {:g} s is {:.3g} samples; clino demo simulates at "
                                     "most {:.0e} (--odr up to {:.0f} Hz)",
                                     c.sensor.odr_hz, c.motion.duration_s(), samples, kMaxDemoSamples,
                                     std::floor(kMaxDemoSamples / c.motion.duration_s())));
    if (c.table_rows < 1 || c.table_rows > kMaxDemoTableRows)
        throw UsageError(fmt::format("--rows: expected 1..{}", kMaxDemoTableRows));
    StaticInclinometerParams<double> p{};
    p.axes = c.sensor.axes == 2 ? 2 : 3;
    p.sample_rate_hz = c.sensor.odr_hz;
    p.window_samples = c.window_samples;
    p.full_scale_g = c.sensor.full_scale_g;
    StaticInclinometer<double> inc;
    const InclinometerConfigError e = inc.configure(p);
    if (e != InclinometerConfigError::kNone) throw UsageError(describe(e));

    sim::SimulatedAccelerometer sensor(c.sensor, c.seed);
    TiltDemoReport r;
    r.noise_sigma_g = c.sensor.noise_sigma_g();
    r.filtered_sigma_g = r.noise_sigma_g / std::sqrt(static_cast<double>(c.window_samples));
    if (c.sensor.noise_density_g_per_rthz > 0)
        r.budget_noise_g = budget::noise_rms_g(c.sensor.noise_density_g_per_rthz, c.sensor.odr_hz, c.window_samples);
    r.samples = std::lround(c.motion.duration_s() * c.sensor.odr_hz);

    const long table_every = std::max(1L, r.samples / std::max(1, c.table_rows));
    ErrorStats theta_all, plane_all, theta_rest, plane_rest;
    Moments theta_m, plane_m, err_m;
    int current_rest = -1;
    long rest_samples = 0;
    double rest_true_deg = 0;

    auto close_rest = [&] {
        if (current_rest < 0 || theta_m.n < 2) return;
        const double cos_a = std::cos(rest_true_deg * kRadPerDeg<double>);
        TiltDemoRest s{};
        s.true_deg = rest_true_deg;
        s.samples = static_cast<int>(theta_m.n);
        s.theta_mean_error_deg = theta_m.mean - rest_true_deg;
        s.theta_scatter_deg = theta_m.stddev();
        s.mean_err_deg = err_m.mean;
        s.plane_scatter_deg = plane_m.stddev();
        s.predicted_theta_deg = r.filtered_sigma_g / cos_a * kDegPerRad<double>;
        s.predicted_plane_deg = r.filtered_sigma_g * kDegPerRad<double>;
        s.budget_theta_deg = budget_noise_deg(c, rest_true_deg, budget::Estimator::single_axis_asin);
        s.budget_plane_deg = budget_noise_deg(c, rest_true_deg, budget::Estimator::two_axis_atan2);
        r.rests.push_back(s);
    };

    for (long k = 0; k < r.samples; ++k) {
        const double t = static_cast<double>(k) / c.sensor.odr_hz;
        const Vec3<double> up = c.motion.up_sensor(t);
        const Vec3<double> reading = sensor.read(up);
        if (c.on_sample) c.on_sample(t, reading, c.motion.angle_deg(t));
        inc.update({reading, t});
        const TiltOutput<double> o = inc.output();

        const double true_theta = theta_rad(up) * kDegPerRad<double>;
        const double true_plane = plane_rad(up) * kDegPerRad<double>;
        const double theta = o.theta_rad * kDegPerRad<double>;
        const double plane = o.plane_rad * kDegPerRad<double>;
        const double theta_err = theta - true_theta;
        const double plane_err = wrap_deg(plane - true_plane);
        const bool rest = c.motion.at_rest(t);

        if (k >= c.window_samples) {
            theta_all.add(theta_err);
            plane_all.add(plane_err);
        }
        // A rest counts once the moving average holds only samples of that rest.
        const int segment = c.motion.segment_at(t);
        if (rest) {
            if (segment != current_rest) {
                close_rest();
                current_rest = segment;
                rest_samples = 0;
                rest_true_deg = c.motion.angle_deg(t);
                theta_m = plane_m = err_m = Moments{};
            }
            if (++rest_samples > c.window_samples) {
                theta_rest.add(theta_err);
                plane_rest.add(plane_err);
                theta_m.add(theta);
                plane_m.add(plane_err);  // the error, not the angle: plane wraps at 0/360
                if (std::isfinite(o.theta_sigma_rad)) err_m.add(o.theta_sigma_rad * kDegPerRad<double>);  // NaN: not measured yet
            }
        }
        if (k % table_every == table_every / 2)  // the middle of each of table_rows intervals
            r.table.push_back({t, c.motion.angle_deg(t), theta, plane, o.theta_sigma_rad * kDegPerRad<double>,
                               o.flags, rest});
    }
    close_rest();
    r.theta_rms_deg = theta_all.rms();
    r.theta_max_deg = theta_all.max;
    r.plane_rms_deg = plane_all.rms();
    r.plane_max_deg = plane_all.max;
    r.rest_theta_rms_deg = theta_rest.rms();
    r.rest_plane_rms_deg = plane_rest.rms();
    return r;
}

}  // namespace clino::host
