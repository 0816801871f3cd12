#include "clino/host/fusion/gyro_temperature_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "clino/host/errors.hpp"
#include "clino/host/io/output_file.hpp"
#include "clino/host/io/text_file.hpp"

namespace clino::host {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

Vec3<double> vec3(const nlohmann::json& j, const char* key, const std::string& path, bool required) {
    if (!j.contains(key) || j[key].is_null()) {
        if (required) throw InputError(path + ": no '" + key + "'");
        return {};
    }
    const nlohmann::json& a = j[key];
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
        throw InputError(path + ": '" + key + "' must be an array of three numbers");
    return {a[0].get<double>() / kDeg, a[1].get<double>() / kDeg, a[2].get<double>() / kDeg};
}

}  // namespace

GyroTemperatureModel<double> read_gyro_temperature_file(const std::string& path) {
    const std::string text = read_text_file(path, "gyro temperature file");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path + ": not JSON (" + e.what() + ")");
    }
    bool schema = j.is_object() && j.contains("schema");
    if (schema) {
        const nlohmann::json& sc = j["schema"];
        schema = sc.is_string() && sc.get<std::string>() == kGyroTemperatureSchema;
    }
    if (!schema)
        throw InputError(path + ": not a gyro temperature model (schema '" + std::string(kGyroTemperatureSchema) + "')");
    GyroTemperatureModel<double> m;
    if (!j.contains("reference_degc") || !j["reference_degc"].is_number())
        throw InputError(path + ": no 'reference_degc'");
    m.ref_degc = j["reference_degc"].get<double>();
    m.bias_at_ref_rads = vec3(j, "bias_at_ref_dps", path, true);
    m.slope_rads_per_degc = vec3(j, "slope_dps_per_degc", path, true);
    m.curvature_rads_per_degc2 = vec3(j, "curvature_dps_per_degc2", path, false);
    if (!std::isfinite(m.ref_degc)) throw InputError(path + ": 'reference_degc' must be a number");
    m.valid = true;
    return m;
}

void write_gyro_temperature_file(const GyroTemperatureModel<double>& m, const std::string& path) {
    auto v = [](const Vec3<double>& x) {
        return fmt::format("[{:.9g}, {:.9g}, {:.9g}]", x.x * kDeg, x.y * kDeg, x.z * kDeg);
    };
    const std::string text =
        fmt::format("{{\n  \"schema\": \"{}\",\n  \"reference_degc\": {:.9g},\n  \"bias_at_ref_dps\": {},\n"
                    "  \"slope_dps_per_degc\": {},\n  \"curvature_dps_per_degc2\": {}\n}}\n",
                    kGyroTemperatureSchema, m.ref_degc, v(m.bias_at_ref_rads), v(m.slope_rads_per_degc),
                    v(m.curvature_rads_per_degc2));
    OutputFile out(path);
    out.write(text.data(), text.size());
    out.commit();
}

}  // namespace clino::host
