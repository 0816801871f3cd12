#include "clino/host/fusion/part_params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "clino/host/sim/sensor_lookup.hpp"

namespace clino::host {

namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
constexpr double kRadPerDegPerHour = kRadPerDeg / 3600.0;

// A flicker bias instability B has the flat Allan deviation 0.664 B; a random walk K has
// K sqrt(tau / 3). The filter bridges the time between rests with a walk: the one that matches
// the flicker floor at 100 s (a few minutes of motion) moves the bias as much as the part does
// over the motions the filter is for, and less than the flicker over hours (which the rests
// then correct).
constexpr double kBiasMatchTime_s = 100.0;

// A rate-proportional error s (scale factor, couplings) tilts by s times the angle turned; it
// cancels when the motion turns back. As the filter's white noise k |w| it matches over one
// turn of duration T for k = s sqrt(T): a turn of a hand-held or machine motion lasts about 1 s.
constexpr double kTurnTime_s = 1.0;

std::optional<double> for_range(const std::vector<double>& v, int range) {
    if (v.empty()) return std::nullopt;
    if (v.size() == 1 || range < 0 || static_cast<std::size_t>(range) >= v.size()) return v.front();
    return v[static_cast<std::size_t>(range)];
}

}  // namespace

PartFusionParams fusion_params_from_figures(const sim::PartFigures& part, const FusionParams& base) {
    PartFusionParams r;
    r.params = base;
    r.description = part.description;
    FusionParams& p = r.params;
    std::vector<std::string>& notes = r.notes;
    const std::string& name = part.name;
    auto kept = [&](const char* figure, const char* param, double value, const char* unit) {
        notes.push_back(fmt::format("{} gives no {}: {} stays at {:g} {}", name, figure, param, value, unit));
    };

    // ---- accelerometer ----
    const int range = sim::part_range(part.acc_full_scales_g, std::nullopt, 2.0, "--sensor", "g");
    if (range >= 0) {
        p.acc_full_scale_g = part.acc_full_scales_g[static_cast<std::size_t>(range)];
        if (part.acc_full_scales_g.size() > 1)
            notes.push_back(fmt::format("acc_full_scale_g = {:g} g, the range clino simulate uses (--set "
                                        "acc_full_scale_g=G for the range the log was recorded in)",
                                        p.acc_full_scale_g));
    } else {
        kept("accelerometer full scale", "acc_full_scale_g", p.acc_full_scale_g, "g");
    }
    if (const auto nd = for_range(part.acc_noise_densities_ug_per_rthz, range))
        p.acc_noise_density_g_per_rthz = *nd * 1e-6;
    else
        kept("accelerometer noise density", "acc_noise_density_ug_per_rthz", p.acc_noise_density_g_per_rthz * 1e6, "ug/sqrt(Hz)");
    if (part.acc_offset_mg) {
        // A misalignment m (rad) tilts the reading by m x up: |m x up|^2 = 2 m^2 on average, as
        // an offset of m g does.
        const double m = part.acc_misalignment_deg.value_or(0.0) * kRadPerDeg;
        const double o = *part.acc_offset_mg * 1e-3;
        p.acc_offset_sigma_g = std::sqrt(o * o + m * m);
    } else {
        kept("zero-g offset", "acc_offset_sigma_g", p.acc_offset_sigma_g, "g");
    }
    if (part.acc_sensitivity_pct) p.acc_sensitivity_sigma = *part.acc_sensitivity_pct * 1e-2;
    else kept("sensitivity tolerance", "acc_sensitivity_sigma_pct", p.acc_sensitivity_sigma * 1e2, "%");
    if (part.acc_cross_axis_pct) p.acc_cross_axis_sigma = *part.acc_cross_axis_pct * 1e-2;
    else kept("cross-axis sensitivity", "acc_cross_axis_sigma_pct", p.acc_cross_axis_sigma * 1e2, "%");
    std::string outside;
    auto add_outside = [&outside](const std::optional<double>& f, const char* what) {
        if (f) outside += (outside.empty() ? "" : ", ") + std::string(what);
    };
    add_outside(part.acc_offset_tempco_mg_per_degc, "offset tempco");
    add_outside(part.acc_sensitivity_tempco_pct_per_degc, "sensitivity tempco");
    add_outside(part.acc_offset_life_mg, "offset change over life");
    add_outside(part.acc_nonlinearity_pct_fs, "nonlinearity");
    add_outside(part.acc_vre_mg, "VRE");
    if (!outside.empty())
        notes.push_back("err_deg is for a new part at 25 degC: the " + outside +
                        " of the part are not in it (a calibration file covers them)");

    // ---- gyroscope ----
    if (!part.has_gyro) {
        notes.push_back(name + " has no gyroscope: the gyro parameters stay at their values");
        return r;
    }
    const int grange = sim::part_range(part.gyr_full_scales_dps, std::nullopt, 250.0, "--sensor", "dps");
    if (grange >= 0) {
        const double fs = part.gyr_full_scales_dps[static_cast<std::size_t>(grange)];
        p.gyro_full_scale_rads = fs * kRadPerDeg;
        if (part.gyr_full_scales_dps.size() > 1)
            notes.push_back(fmt::format("gyro_full_scale_dps = {:g}, the range clino simulate uses (--set "
                                        "gyro_full_scale_dps=DPS for the range the log was recorded in)",
                                        fs));
    } else {
        kept("gyro full scale", "gyro_full_scale_dps", p.gyro_full_scale_rads / kRadPerDeg, "deg/s");
    }
    if (part.gyr_noise_density_mdps_per_rthz)
        p.gyro_noise_density_rads_per_rthz = *part.gyr_noise_density_mdps_per_rthz * 1e-3 * kRadPerDeg;
    else
        kept("gyro noise density", "gyro_noise_density_dps_per_rthz", p.gyro_noise_density_rads_per_rthz / kRadPerDeg,
             "deg/s/sqrt(Hz)");
    if (part.gyr_bias_dps) {
        p.gyro_bias_sigma_init_rads = *part.gyr_bias_dps * kRadPerDeg;
        if (p.gyro_bias_sigma_max_rads < p.gyro_bias_sigma_init_rads) p.gyro_bias_sigma_max_rads = p.gyro_bias_sigma_init_rads;
    } else {
        kept("zero-rate level", "gyro_bias_sigma_init_dps", p.gyro_bias_sigma_init_rads / kRadPerDeg, "deg/s");
    }
    if (part.gyr_bias_instability_dph || part.gyr_rate_random_walk_dph_per_rth) {
        const double b = part.gyr_bias_instability_dph.value_or(0.0) * kRadPerDegPerHour;
        const double k_flicker = 0.664 * b / std::sqrt(kBiasMatchTime_s / 3.0);
        // deg/h/sqrt(h) -> rad/s/sqrt(s): / 3600 for the rate, / 60 for sqrt(h).
        const double k_walk = part.gyr_rate_random_walk_dph_per_rth.value_or(0.0) * kRadPerDegPerHour / 60.0;
        p.gyro_bias_walk_rads_per_rts = std::sqrt(k_flicker * k_flicker + k_walk * k_walk);
    } else {
        kept("bias instability or rate random walk", "gyro_bias_walk_dps_per_rts",
             p.gyro_bias_walk_rads_per_rts / kRadPerDeg, "deg/s/sqrt(s)");
    }
    if (part.gyr_bias_tempco_dps_per_degc)
        p.tempco_sigma_rads_per_degc = *part.gyr_bias_tempco_dps_per_degc * kRadPerDeg;
    else
        kept("zero-rate tempco", "tempco_sigma_dps_per_degc", p.tempco_sigma_rads_per_degc / kRadPerDeg, "deg/s/degC");
    if (part.gyr_scale_pct || part.gyr_cross_axis_pct) {
        // The default stands for the integration's own rate-proportional error (any part has
        // it); the part's scale and couplings (two per axis) add to it.
        const double s = part.gyr_scale_pct.value_or(0.0) * 1e-2;
        const double c = part.gyr_cross_axis_pct.value_or(0.0) * 1e-2;
        const double k = std::sqrt((s * s + 2 * c * c) * kTurnTime_s);
        p.gyro_scale_noise_per_rthz = std::sqrt(p.gyro_scale_noise_per_rthz * p.gyro_scale_noise_per_rthz + k * k);
    } else {
        kept("gyro sensitivity tolerance or cross-axis", "gyro_scale_noise_per_rthz", p.gyro_scale_noise_per_rthz,
             "/sqrt(Hz)");
    }
    return r;
}

PartFusionParams ideal_fusion_params(const FusionParams& base) {
    PartFusionParams r;
    r.params = base;
    r.description = "ideal: a perfect accelerometer and gyroscope";
    FusionParams& p = r.params;
    // Errors it does not have are zero; the noise densities must be positive: far below any
    // MEMS part (1 ug/sqrt(Hz), 0.1 mdps/sqrt(Hz)), as is the bias it may have.
    p.acc_offset_sigma_g = 0;
    p.acc_sensitivity_sigma = 0;
    p.acc_cross_axis_sigma = 0;
    p.acc_noise_density_g_per_rthz = 1e-6;
    p.gyro_noise_density_rads_per_rthz = 1e-4 * kRadPerDeg;
    p.gyro_bias_sigma_init_rads = 0.01 * kRadPerDeg;
    p.gyro_bias_walk_rads_per_rts = 0;
    p.tempco_sigma_rads_per_degc = 0;
    p.acc_full_scale_g = 0;
    p.gyro_full_scale_rads = 0;
    return r;
}

PartFusionParams fusion_params_for_part(const std::string& name, const FusionParams& base) {
    if (sim::names_ideal_sensor(name)) return ideal_fusion_params(base);
    return fusion_params_from_figures(sim::find_part_figures(name), base);
}

}  // namespace clino::host
