#include "clino/host/fusion/fusion_params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "clino/host/errors.hpp"
#include "clino/host/io/text_file.hpp"

namespace clino::host {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// X(name in files, unit, field, factor to core units, help)
#define CLINO_FUSION_PARAMS(X)                                                                                       \
    X("gyro_noise_density_dps_per_rthz", "deg/s/sqrt(Hz)", gyro_noise_density_rads_per_rthz, kDeg,                   \
      "gyro white noise (angle random walk)")                                                                        \
    X("gyro_bias_walk_dps_per_rts", "deg/s/sqrt(s)", gyro_bias_walk_rads_per_rts, kDeg,                              \
      "gyro bias random walk (drift the filter follows)")                                                            \
    X("gyro_bias_sigma_init_dps", "deg/s", gyro_bias_sigma_init_rads, kDeg, "bias uncertainty at the start, 1 sigma") \
    X("gyro_bias_sigma_max_dps", "deg/s", gyro_bias_sigma_max_rads, kDeg, "ceiling of the bias uncertainty")         \
    X("gyro_scale_noise_per_rthz", "1/sqrt(Hz)", gyro_scale_noise_per_rthz, 1.0,                                      \
      "rate-proportional gyro error (scale, misalignment)")                                                          \
    X("gyro_delay_periods", "periods", gyro_delay_periods, 1.0, "latency of a gyro reading behind its time stamp")    \
    X("gyro_full_scale_dps", "deg/s", gyro_full_scale_rads, kDeg, "gyro full scale; 0: no over-range check")         \
    X("gyro_saturation_excess_dps", "deg/s", gyro_saturation_excess_rads, kDeg,                                       \
      "1 sigma of the unknown rate beyond the full scale")                                                           \
    X("gyro_spike_dps", "deg/s", gyro_spike_rads, kDeg, "rate jump that the next sample does not repeat: a spike; 0: no check") \
    X("acc_noise_density_ug_per_rthz", "ug/sqrt(Hz)", acc_noise_density_g_per_rthz, 1e-6,                            \
      "accelerometer white noise")                                                                                   \
    X("acc_full_scale_g", "g", acc_full_scale_g, 1.0, "accelerometer full scale; 0: no saturation check")           \
    X("acc_offset_sigma_g", "g", acc_offset_sigma_g, 1.0, "accelerometer offset left after calibration, 1 sigma")   \
    X("acc_sensitivity_sigma_pct", "%", acc_sensitivity_sigma, 0.01,                                                 \
      "accelerometer sensitivity error left, 1 sigma per axis (err_deg only)")                                       \
    X("acc_cross_axis_sigma_pct", "%", acc_cross_axis_sigma, 0.01,                                                   \
      "accelerometer cross-axis sensitivity left, 1 sigma (err_deg only)")                                           \
    X("saturation_fraction", "1", saturation_fraction, 1.0, "fraction of a full scale that counts as saturated")     \
    X("ext_acc_floor_g", "g", ext_acc_floor_g, 1.0, "smallest external acceleration assumed, 1 sigma per axis")      \
    X("ext_acc_time_constant_s", "s", ext_acc_time_constant_s, 1.0, "averaging time of the external-acceleration estimate") \
    X("ext_acc_correlation_time_s", "s", ext_acc_correlation_time_s, 1.0, "correlation time of external acceleration") \
    X("ext_acc_flag_g", "g", ext_acc_flag_g, 1.0, "external acceleration that sets flag 16")                         \
    X("gate_sigma", "sigma", gate_sigma, 1.0, "innovation gate")                                                     \
    X("reject_timeout_s", "s", reject_timeout_s, 1.0, "rejections after which the update is taken down-weighted")    \
    X("velocity_sigma_mps", "m/s", velocity_sigma_mps, 1.0, "bounded-velocity prior, 1 sigma (at least)")          \
    X("velocity_correlation_time_s", "s", velocity_correlation_time_s, 1.0, "correlation time of the velocity")      \
    X("velocity_time_constant_s", "s", velocity_time_constant_s, 1.0, "averaging time of the velocity estimate")    \
    X("motion_frequency_hz", "Hz", motion_frequency_hz, 1.0, "dominant frequency of the motion (velocity from acceleration)") \
    X("velocity_max_mps", "m/s", velocity_max_mps, 1.0, "velocity spread beyond which the prior is dropped")          \
    X("vehicle_detect_s", "s", vehicle_detect_s, 1.0, "a velocity beyond velocity_max this long is a vehicle")       \
    X("vehicle_memory_s", "s", vehicle_memory_s, 1.0, "a platform seen to be a vehicle stays one this long")         \
    X("vehicle_acc_correlation_time_s", "s", vehicle_acc_correlation_time_s, 1.0,                                     \
      "correlation time of a vehicle's external acceleration")                                                        \
    X("vehicle_rest_acc_drift_g", "g", vehicle_rest_acc_drift_g, 1.0, "rest in a vehicle: largest travel of the accelerometer mean") \
    X("rest_velocity_sigma_mps", "m/s", rest_velocity_sigma_mps, 1.0, "velocity at rest, 1 sigma")                  \
    X("speed_axis_x", "1", speed_axis_x, 1.0, "vehicle axis of the speed input, sensor frame, x component")            \
    X("speed_axis_y", "1", speed_axis_y, 1.0, "... y component")                                                     \
    X("speed_axis_z", "1", speed_axis_z, 1.0, "... z component")                                                     \
    X("speed_noise_mps", "m/s", speed_noise_mps, 1.0, "speed input noise, 1 sigma per reading")                       \
    X("rest_min_duration_s", "s", rest_min_duration_s, 1.0, "steady time before rest counts")                        \
    X("rest_filter_time_constant_s", "s", rest_filter_time_constant_s, 1.0, "time constant of the rest detector's means")         \
    X("rest_gyro_deviation_dps", "deg/s", rest_gyro_deviation_rads, kDeg, "rest: largest distance of a sample's rate from the bias") \
    X("rest_acc_deviation_g", "g", rest_acc_deviation_g, 1.0, "rest: largest accelerometer distance from its mean") \
    X("rest_acc_drift_g", "g", rest_acc_drift_g, 1.0, "rest: largest travel of the accelerometer mean")           \
    X("rest_rate_dps", "deg/s", rest_rate_rads, kDeg, "rest: largest mean rate beyond 3 sigma of the bias")   \
    X("rest_tilt_deg", "deg", rest_tilt_rad, kDeg, "rest: largest angle between accelerometer and tilt beyond 3 sigma") \
    X("tilt_reset_still_s", "s", tilt_reset_still_s, 1.0, "stillness after which the accelerometer's tilt is taken") \
    X("tilt_reset_rate_dps", "deg/s", tilt_reset_rate_rads, kDeg, "... if the mean rate is surely below this")     \
    X("temp_time_constant_s", "s", temp_time_constant_s, 1.0, "low-pass of the temperature reading")                 \
    X("tempco_sigma_dps_per_degc", "deg/s/degC", tempco_sigma_rads_per_degc, kDeg, "unmodelled bias change per degree") \
    X("tempco_memory_s", "s", tempco_memory_s, 1.0, "forgetting time of the tempco learner")                         \
    X("tempco_min_spread_degc", "degC", tempco_min_spread_degc, 1.0, "temperature spread before a learned slope counts") \
    X("tempco_sample_interval_s", "s", tempco_sample_interval_s, 1.0, "rest time per learner pair")                  \
    X("sample_rate_hz", "Hz", sample_rate_hz, 1.0, "nominal rate for rows without a time; 0: time stamps required")  \
    X("max_gap_s", "s", max_gap_s, 1.0, "a longer time step re-initialises the tilt")                               \
    X("filter_period_s", "s", filter_period_s, 1.0, "period of the covariance and measurement updates")             \
    X("init_tilt_sigma_deg", "deg", init_tilt_sigma_rad, kDeg, "tilt uncertainty after (re)initialisation")

std::vector<FusionParamInfo> make_table() {
    std::vector<FusionParamInfo> t;
#define CLINO_ROW(name, unit, field, factor, help) t.push_back({name, unit, help, &FusionParams::field, factor});
    CLINO_FUSION_PARAMS(CLINO_ROW)
#undef CLINO_ROW
    t.push_back({"learn_tempco", "0/1", "learn the bias-vs-temperature slope online", nullptr, 1.0});
    return t;
}

// " LO to HI UNIT[, or 0: off]" in the units of the files, from the core's table.
std::string range_text(const FusionParamInfo& info) {
    const FusionParams p{};
    const auto offset = static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(&(p.*info.field)) -
                                                 reinterpret_cast<const unsigned char*>(&p));
    for (int k = 0; k < kFusionParamRanges; ++k) {
        const FusionParamRange<double> r = fusion_param_range<double>(k);
        if (r.offset != offset) continue;
        const std::string unit = std::string(info.unit) == "1" ? "" : " " + std::string(info.unit);
        return fmt::format(" {:.6g} to {:.6g}{}{}", r.lo / info.to_core, r.hi / info.to_core, unit,
                           r.zero_is_off ? ", or 0: off" : "");
    }
    return "";
}

std::string names() {
    std::string s;
    for (const FusionParamInfo& i : fusion_param_table()) s += (s.empty() ? "" : ", ") + std::string(i.name);
    return s;
}

}  // namespace

const std::vector<FusionParamInfo>& fusion_param_table() {
    static const std::vector<FusionParamInfo> table = make_table();
    return table;
}

double get_fusion_param(const FusionParams& p, const FusionParamInfo& info) {
    if (info.field == nullptr) return p.learn_tempco ? 1.0 : 0.0;
    return p.*info.field / info.to_core;
}

void set_fusion_param(FusionParams& p, const std::string& name, double value) {
    for (const FusionParamInfo& i : fusion_param_table()) {
        if (name != i.name) continue;
        if (i.field == nullptr) p.learn_tempco = value != 0.0;
        else p.*i.field = value * i.to_core;
        return;
    }
    throw UsageError("unknown fusion parameter '" + name + "'; known: " + names());
}

void set_fusion_param(FusionParams& p, const std::string& assignment) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos) throw UsageError("'" + assignment + "': expected NAME=VALUE");
    const std::string value = assignment.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size())
        throw UsageError("'" + assignment + "': the value is not a number");
    set_fusion_param(p, assignment.substr(0, eq), v);
}

FusionParams load_fusion_params(const std::string& path, FusionParams p) {
    const std::string text = read_text_file(path, "parameter file");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path + ": not JSON (" + e.what() + ")");
    }
    if (!j.is_object()) throw InputError(path + ": expected a JSON object {\"name\": value, ...}");
    for (const auto& [key, value] : j.items()) {
        if (key.rfind("_", 0) == 0) continue;  // "_comment" and the like
        double v = 0;
        if (value.is_boolean()) v = value.get<bool>() ? 1.0 : 0.0;
        else if (value.is_number()) v = value.get<double>();
        else throw InputError(path + ": parameter '" + key + "' is not a number");
        set_fusion_param(p, key, v);
    }
    check_fusion_params(p);
    return p;
}

std::string fusion_params_json(const FusionParams& p) {
    std::string s = "{\n";
    const auto& t = fusion_param_table();
    for (std::size_t k = 0; k < t.size(); ++k)
        s += fmt::format("  \"{}\": {:.9g}{}\n", t[k].name, get_fusion_param(p, t[k]), k + 1 < t.size() ? "," : "");
    return s + "}\n";
}

DynamicInclinometerParams<float> to_float(const FusionParams& p) {
    DynamicInclinometerParams<float> f;
#define CLINO_CAST(name, unit, field, factor, help) f.field = static_cast<float>(p.field);
    CLINO_FUSION_PARAMS(CLINO_CAST)
#undef CLINO_CAST
    f.learn_tempco = p.learn_tempco;
    return f;
}

void check_fusion_params(const FusionParams& p) {
    const FusionConfigError e = DynamicInclinometer<double>::validate(p);
    if (e == FusionConfigError::kNone) return;
    // Name the culprit: the first parameter that alone, on the defaults, is refused (the bias
    // sigmas' order is a property of the pair, reported as such below).
    for (const FusionParamInfo& i : fusion_param_table()) {
        if (i.field == nullptr) continue;
        FusionParams one;
        one.*i.field = p.*i.field;
        const FusionConfigError ei = DynamicInclinometer<double>::validate(one);
        if (ei != FusionConfigError::kNone && ei != FusionConfigError::kBiasSigma)  // that one is a pair
            throw UsageError(fmt::format("fusion parameter {} = {:.9g}: {}{}", i.name, get_fusion_param(p, i),
                                         describe(ei),
                                         ei == FusionConfigError::kRange        ? range_text(i)
                                         : ei == FusionConfigError::kSaturation ? std::string()
                                                                                : " (range" + range_text(i) + ")"));
    }
    throw UsageError(std::string("fusion parameters: ") + describe(e));  // a combination, e.g. max < init
}

}  // namespace clino::host
