#include "clino/host/sim/sensor_lookup.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "clino/host/errors.hpp"
#include "clino/host/sim/biquad.hpp"

namespace clino::host::sim {

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// The typical value of a figure; max (or the first listed value) when that is all there is,
// with a note, because a worst case read as 1 sigma overstates the part.
std::optional<double> typical(const SensorFigure* f, const std::string& key, std::vector<std::string>& notes) {
    if (f == nullptr) return std::nullopt;
    if (f->typ) return f->typ;
    if (f->max) {
        notes.push_back(key + ": only a max (" + num(*f->max) + ") is given, used as the typical value");
        return f->max;
    }
    if (!f->values.empty()) {
        if (f->values.size() > 1) notes.push_back(key + ": the first of its values (" + num(f->values.front()) + ")");
        return f->values.front();
    }
    return f->min;
}

std::vector<double> list_of(const SensorFigure* f) {
    if (f == nullptr) return {};
    if (!f->values.empty()) return f->values;
    if (f->typ) return {*f->typ};
    if (f->max) return {*f->max};
    return {};
}

// The "2.5 g RMS" of a condition such as "+-2 g, ODR 50 Hz, 2.5 g RMS random vibration".
std::optional<double> g_rms_in(const std::string& condition) {
    const std::size_t at = condition.find("g RMS");
    if (at == std::string::npos) return std::nullopt;
    std::size_t b = at;
    while (b > 0 && condition[b - 1] == ' ') --b;
    std::size_t a = b;
    while (a > 0 && (std::isdigit(static_cast<unsigned char>(condition[a - 1])) != 0 || condition[a - 1] == '.')) --a;
    if (a == b) return std::nullopt;
    return std::strtod(condition.substr(a, b - a).c_str(), nullptr);
}

}  // namespace

PartFigures figures_from_database(const SensorPart& part) {
    PartFigures p;
    p.name = part.part;
    p.description = part.vendor + " " + part.part + " (" + part.kind + ")";
    std::vector<std::string>& n = p.notes;
    auto acc = [&](const char* key) { return typical(part.acc(key), key, n); };
    auto gyr = [&](const char* key) { return typical(part.gyr(key), std::string("gyro ") + key, n); };

    p.acc_axes = part.axes;

    const std::vector<double> odrs = list_of(part.acc("odr_hz"));
    if (odrs.empty()) {
        p.odr_hz = 100.0;
        n.emplace_back("no ODR in the database: 100 Hz");
    } else {
        p.odr_hz = odrs.front();
        for (double o : odrs)
            if (std::fabs(std::log(o / 50.0)) < std::fabs(std::log(p.odr_hz / 50.0))) p.odr_hz = o;
    }
    // Bandwidth and noise may be printed per range (SCL3300: per mode, in the order of the
    // ranges): models_from_figures() takes the chosen range's.
    p.bandwidths_hz = list_of(part.acc("bandwidth_hz"));

    p.acc_full_scales_g = list_of(part.acc("full_scale_g"));
    if (const SensorFigure* s = part.acc("sensitivity_mg_per_lsb"))
        for (double v : list_of(s)) p.acc_lsbs_g.push_back(v * 1e-3);
    else if (const SensorFigure* c = part.acc("sensitivity_lsb_per_g"))
        for (double v : list_of(c)) p.acc_lsbs_g.push_back(1.0 / v);
    if (p.acc_lsbs_g.size() < p.acc_full_scales_g.size()) {
        if (!p.acc_lsbs_g.empty()) n.emplace_back("fewer LSB figures than ranges: no rounding");
        p.acc_lsbs_g.clear();
    }

    if (const std::optional<double> nd = acc("noise_density_ug_per_rthz")) {
        p.acc_noise_densities_ug_per_rthz = {*nd};
    } else if (!p.bandwidths_hz.empty()) {
        const std::vector<double> rms = list_of(part.acc("noise_rms_mg"));
        for (std::size_t i = 0; i < rms.size(); ++i) {
            // sigma = ND sqrt(ENBW) through the simulator's second-order low-pass.
            const double bw = p.bandwidths_hz[std::min(i, p.bandwidths_hz.size() - 1)];
            p.acc_noise_densities_ug_per_rthz.push_back(rms[i] * 1e3 / std::sqrt(kButterworth2Enbw * bw));
        }
        if (!rms.empty())
            n.emplace_back("noise density from the noise RMS in the bandwidth of each range (second-order low-pass)");
    }
    p.acc_offset_mg = acc("zero_g_offset_mg");
    p.acc_offset_life_mg = acc("zero_g_life_mg");
    p.acc_offset_tempco_mg_per_degc = acc("zero_g_tempco_mg_per_degc");
    // The curvature of the offset drift, coefficient of (T - 25 degC)^2; no datasheet in the
    // database prints one yet, so it is optional and never listed as missing.
    p.acc_offset_tempco2_mg_per_degc2 = acc("zero_g_tempco_quadratic_mg_per_degc2");
    p.acc_sensitivity_pct = acc("sensitivity_tolerance_pct");
    p.acc_sensitivity_life_pct = acc("sensitivity_life_pct");
    p.acc_sensitivity_tempco_pct_per_degc = acc("sensitivity_tempco_pct_per_degc");
    p.acc_nonlinearity_pct_fs = acc("nonlinearity_pct_fs");
    p.acc_cross_axis_pct = acc("cross_axis_pct");
    p.acc_misalignment_deg = acc("misalignment_deg");
    p.acc_hysteresis_mg = acc("hysteresis_mg");
    if (const SensorFigure* vre = part.acc("vre_mg")) {
        p.acc_vre_mg = typical(vre, "vre_mg", n);
        if (const std::optional<double> level = g_rms_in(vre->condition)) {
            p.acc_vre_test_g_rms = *level;
        } else {
            n.emplace_back("vre_mg: no test level in its condition, taken at 2.5 g RMS");
        }
    }
    if (const SensorFigure* t = part.acc("operating_temp_degc")) {
        if (t->min) p.temp_min_degc = *t->min;
        if (t->max) p.temp_max_degc = *t->max;
    }

    p.has_gyro = !part.gyroscope.empty() || part.kind.find("imu") != std::string::npos;
    if (p.has_gyro) {
        p.gyr_full_scales_dps = list_of(part.gyr("full_scale_dps"));
        if (const SensorFigure* s = part.gyr("sensitivity_mdps_per_lsb"))
            for (double v : list_of(s)) p.gyr_lsbs_dps.push_back(v * 1e-3);
        if (p.gyr_lsbs_dps.size() < p.gyr_full_scales_dps.size()) p.gyr_lsbs_dps.clear();
        p.gyr_noise_density_mdps_per_rthz = gyr("noise_density_mdps_per_rthz");
        if (!p.gyr_noise_density_mdps_per_rthz) {
            if (const std::optional<double> arw = gyr("arw_deg_per_rth")) {
                // ARW [deg/sqrt(h)] = ND [deg/s/sqrt(Hz)] 60 / sqrt(2).
                p.gyr_noise_density_mdps_per_rthz = *arw * std::sqrt(2.0) / 60.0 * 1e3;
                n.emplace_back("gyro noise density from the ARW");
            }
        }
        p.gyr_bias_dps = gyr("zero_rate_level_dps");
        p.gyr_bias_instability_dph = gyr("bias_instability_deg_per_h");
        p.gyr_bias_tempco_dps_per_degc = gyr("zero_rate_tempco_dps_per_degc");
        p.gyr_scale_pct = gyr("sensitivity_tolerance_pct");
        p.gyr_scale_tempco_pct_per_degc = gyr("sensitivity_tempco_pct_per_degc");
        p.gyr_cross_axis_pct = gyr("cross_axis_pct");
    }
    // The database has no temperature-sensor figures yet: the die temperature is read exactly.
    p.has_temp_sensor = true;
    return p;
}

std::vector<std::string> known_sensor_names() {
    std::vector<std::string> names{"ideal"};
    for (const std::string& n : SensorDatabase::load(default_sensor_dir()).names()) names.push_back(n);
    return names;
}

bool names_ideal_sensor(const std::string& name) { return lower(name) == "ideal"; }

PartFigures find_part_figures(const std::string& name) {
    if (names_part_file(name)) return figures_from_database(SensorDatabase::load_part_file(name));
    const SensorDatabase db = SensorDatabase::load(default_sensor_dir());
    for (const SensorPart& p : db.parts())
        if (lower(p.part) == lower(name)) return figures_from_database(p);
    std::string known = "ideal";
    for (const std::string& n : db.names()) known += ", " + n;
    throw UsageError("unknown sensor '" + name + "' (known: " + known + ")");
}

SensorSet find_sensor(const std::string& name, const PartOptions& options) {
    if (names_ideal_sensor(name)) return ideal_sensor(options.odr_hz.value_or(100.0));
    return models_from_figures(find_part_figures(name), options);
}

}  // namespace clino::host::sim
