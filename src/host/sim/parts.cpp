#include "clino/host/sim/parts.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "clino/host/errors.hpp"
#include "clino/host/sim/random.hpp"
#include "clino/scalar_traits.hpp"

namespace clino::host::sim {

namespace {

// Typical (1 sigma) per-axis errors: +, -, + on x, y, z, or a draw from N(0, typ^2).
class Spread {
public:
    Spread(bool draw, std::uint64_t seed) : draw_(draw), rng_(seed) {}

    Vec3<double> axes(double typ) {
        if (draw_) return {typ * rng_.normal(), typ * rng_.normal(), typ * rng_.normal()};
        return {typ, -typ, typ};
    }
    Mat3<double> couplings(double typ) {
        Mat3<double> c{};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                if (i == j) continue;
                c.m[i][j] = draw_ ? typ * rng_.normal() : (j > i ? typ : -typ);
            }
        return c;
    }

private:
    bool draw_;
    Rng rng_;
};

// The value of an optional figure (0 when absent, which is listed as missing).
double figure(const std::optional<double>& f, const char* name, std::vector<std::string>& missing) {
    if (!f) {
        missing.emplace_back(name);
        return 0.0;
    }
    return *f;
}

std::string fmt_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

constexpr double kDps = kRadPerDeg<double>;           // rad/s per deg/s
constexpr double kDph = kRadPerDeg<double> / 3600.0;  // rad/s per deg/h

// The range a simulation uses: the one asked for (it must exist), else the smallest at or
// above `preferred` (the note: >= 2 g for the full [-90, 90] deg; the finest resolution that
// still covers it), else the largest. Returns its index, or -1 when the part lists none.
int choose_range(const std::vector<double>& ranges, const std::optional<double>& asked, double preferred,
                 const char* flag, const char* unit) {
    if (ranges.empty()) {
        if (asked) throw UsageError(std::string(flag) + ": the part lists no ranges");
        return -1;
    }
    if (asked) {
        std::string known;
        for (std::size_t i = 0; i < ranges.size(); ++i) {
            if (std::fabs(ranges[i] - *asked) <= 1e-9 * ranges[i]) return static_cast<int>(i);
            known += (known.empty() ? "" : ", ") + fmt_number(ranges[i]);
        }
        throw UsageError(std::string(flag) + ": the part's ranges are " + known + " " + unit);
    }
    int best = -1;
    for (std::size_t i = 0; i < ranges.size(); ++i)
        if (ranges[i] >= preferred && (best < 0 || ranges[i] < ranges[static_cast<std::size_t>(best)]))
            best = static_cast<int>(i);
    if (best >= 0) return best;
    for (std::size_t i = 0; i < ranges.size(); ++i)
        if (best < 0 || ranges[i] > ranges[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
    return best;
}

double at_index(const std::vector<double>& v, int i) {
    return i >= 0 && static_cast<std::size_t>(i) < v.size() ? v[static_cast<std::size_t>(i)] : 0.0;
}

// A per-range figure for the chosen range: the one value given for all ranges, else the
// range's own; empty when the part gives none.
std::optional<double> for_range(const std::vector<double>& v, int range) {
    if (v.empty()) return std::nullopt;
    if (v.size() == 1 || range < 0 || static_cast<std::size_t>(range) >= v.size()) return v.front();
    return v[static_cast<std::size_t>(range)];
}

}  // namespace

int part_range(const std::vector<double>& ranges, const std::optional<double>& asked, double preferred,
               const char* flag, const char* unit) {
    return choose_range(ranges, asked, preferred, flag, unit);
}

SensorSet ideal_sensor(double odr_hz) {
    if (!(odr_hz > 0) || !std::isfinite(odr_hz)) throw UsageError("--odr: must be positive");
    SensorSet s;
    s.name = "ideal";
    s.description = "a perfect three-axis accelerometer, gyroscope and temperature sensor";
    s.acc.axes = 3;
    s.acc.odr_hz = odr_hz;
    GyroscopeModel g;
    g.odr_hz = odr_hz;
    s.gyro = g;
    s.temp = TemperatureSensorModel{};
    s.output_delay_samples = 1;  // perfect figures, the timing of a MEMS IMU
    s.temp_min_degc = -std::numeric_limits<double>::infinity();  // a perfect part works at any temperature
    s.temp_max_degc = std::numeric_limits<double>::infinity();
    return s;
}

SensorSet models_from_figures(const PartFigures& p, const PartOptions& o) {
    const double odr = o.odr_hz.value_or(p.odr_hz);
    if (!(odr > 0) || !std::isfinite(odr)) throw UsageError("--odr: must be positive");
    if (!(o.life_fraction >= 0 && o.life_fraction <= 1)) throw UsageError("--life: must lie in [0, 1]");
    SensorSet s;
    s.name = p.name;
    s.description = p.description + (o.draw ? " (a part drawn from the spread)" : " (typical part)");
    s.temp_min_degc = p.temp_min_degc;
    s.temp_max_degc = p.temp_max_degc;
    s.notes = p.notes;
    s.output_delay_samples = 1;  // no latency is printed: the one period of a decimation chain
    std::vector<std::string>& miss = s.missing;
    Spread spread(o.draw, derive_seed(o.seed, Stream::kPartDraw));

    AccelerometerModel& a = s.acc;
    a.axes = p.acc_axes;
    a.odr_hz = odr;
    const int range = choose_range(p.acc_full_scales_g, o.full_scale_g, 2.0, "--full-scale", "g");
    const std::optional<double> bandwidth = for_range(p.bandwidths_hz, range);
    a.bandwidth_hz = bandwidth && *bandwidth < 0.5 * odr ? *bandwidth : 0.0;
    if (a.bandwidth_hz > 0) s.notes.push_back("anti-alias low-pass at " + fmt_number(a.bandwidth_hz) + " Hz");
    a.full_scale_g = at_index(p.acc_full_scales_g, range);
    a.lsb_g = at_index(p.acc_lsbs_g, range);
    if (range >= 0) s.notes.push_back("range +-" + fmt_number(a.full_scale_g) + " g");
    a.noise_density_g_per_rthz = figure(for_range(p.acc_noise_densities_ug_per_rthz, range), "noise density", miss) * 1e-6;
    a.bias_instability_g = p.acc_bias_instability_ug.value_or(0.0) * 1e-6;
    a.offset_g = spread.axes(figure(p.acc_offset_mg, "zero-g offset", miss) * 1e-3);
    a.offset_life_g = o.life_fraction * spread.axes(figure(p.acc_offset_life_mg, "zero-g change over life", miss) * 1e-3);
    a.offset_tempco_g_per_degc = spread.axes(figure(p.acc_offset_tempco_mg_per_degc, "zero-g tempco", miss) * 1e-3);
    a.offset_tempco2_g_per_degc2 = spread.axes(p.acc_offset_tempco2_mg_per_degc2.value_or(0.0) * 1e-3);
    a.sensitivity_error = spread.axes(figure(p.acc_sensitivity_pct, "sensitivity tolerance", miss) * 1e-2);
    a.sensitivity_life =
        o.life_fraction * spread.axes(figure(p.acc_sensitivity_life_pct, "sensitivity change over life", miss) * 1e-2);
    a.sensitivity_tempco_per_degc =
        spread.axes(figure(p.acc_sensitivity_tempco_pct_per_degc, "sensitivity tempco", miss) * 1e-2);
    a.nonlinearity_fs = figure(p.acc_nonlinearity_pct_fs, "nonlinearity", miss) * 1e-2;
    a.cross_axis = spread.couplings(figure(p.acc_cross_axis_pct, "cross-axis sensitivity", miss) * 1e-2);
    a.misalignment_rad = spread.axes(p.acc_misalignment_deg.value_or(0.0) * kRadPerDeg<double>);
    const double vre_g = figure(p.acc_vre_mg, "VRE", miss) * 1e-3;
    a.vre_g_per_g2 = spread.axes(vre_g / (p.acc_vre_test_g_rms * p.acc_vre_test_g_rms));
    a.hysteresis_g = spread.axes(p.acc_hysteresis_mg.value_or(0.0) * 1e-3);
    for (int i = a.axes; i < 3; ++i) {
        // No such channel: keep its terms at zero so that nothing of it shows anywhere.
        a.offset_g[i] = a.offset_life_g[i] = a.offset_tempco_g_per_degc[i] = a.offset_tempco2_g_per_degc2[i] = 0;
        a.sensitivity_error[i] = a.sensitivity_life[i] = a.sensitivity_tempco_per_degc[i] = 0;
        a.vre_g_per_g2[i] = a.hysteresis_g[i] = 0;
    }

    if (p.has_gyro) {
        GyroscopeModel g;
        g.odr_hz = odr;
        g.bandwidth_hz = a.bandwidth_hz;
        const int grange = choose_range(p.gyr_full_scales_dps, o.full_scale_dps, 250.0, "--gyro-full-scale", "dps");
        g.full_scale_rads = at_index(p.gyr_full_scales_dps, grange) * kDps;
        g.lsb_rads = at_index(p.gyr_lsbs_dps, grange) * kDps;
        if (grange >= 0) s.notes.push_back("gyro range +-" + fmt_number(at_index(p.gyr_full_scales_dps, grange)) + " dps");
        g.noise_density_rads_per_rthz = figure(p.gyr_noise_density_mdps_per_rthz, "gyro noise density", miss) * 1e-3 * kDps;
        g.bias_rads = spread.axes(figure(p.gyr_bias_dps, "gyro zero-rate level", miss) * kDps);
        g.bias_instability_rads = figure(p.gyr_bias_instability_dph, "gyro bias instability", miss) * kDph;
        // deg/h/sqrt(h) -> (rad/s)/sqrt(s): / 3600 for the rate, / 60 for sqrt(h).
        g.rate_random_walk_rads_per_rts = p.gyr_rate_random_walk_dph_per_rth.value_or(0.0) * kDph / 60.0;
        g.bias_tempco_rads_per_degc = spread.axes(figure(p.gyr_bias_tempco_dps_per_degc, "gyro bias tempco", miss) * kDps);
        g.scale_error = spread.axes(figure(p.gyr_scale_pct, "gyro sensitivity tolerance", miss) * 1e-2);
        g.scale_tempco_per_degc = spread.axes(p.gyr_scale_tempco_pct_per_degc.value_or(0.0) * 1e-2);
        g.cross_axis = spread.couplings(figure(p.gyr_cross_axis_pct, "gyro cross-axis", miss) * 1e-2);
        s.gyro = g;
    }
    if (p.has_temp_sensor) {
        TemperatureSensorModel t;
        t.offset_degc = p.temp_offset_degc ? spread.axes(*p.temp_offset_degc).x : 0.0;
        t.noise_degc = p.temp_noise_degc.value_or(0.0);
        t.lsb_degc = p.temp_lsb_degc;
        s.temp = t;
    }
    return s;
}

}  // namespace clino::host::sim
