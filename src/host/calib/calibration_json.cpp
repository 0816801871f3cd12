#include "clino/host/calib/calibration_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "clino/host/errors.hpp"
#include "clino/host/io/output_file.hpp"
#include "clino/host/io/text_file.hpp"

namespace clino::host::calib {

namespace {

using json = nlohmann::ordered_json;

json vec(const Vec3<double>& v, int axes) {
    json a = json::array();
    for (int i = 0; i < axes; ++i) a.push_back(v[i]);
    return a;
}
json mat(const Mat3<double>& m, int axes) {
    json a = json::array();
    for (int i = 0; i < axes; ++i) {
        json row = json::array();
        for (int j = 0; j < axes; ++j) row.push_back(m.m[i][j]);
        a.push_back(row);
    }
    return a;
}

struct Reader {
    const std::string& name;
    [[noreturn]] void bad(const std::string& where, const std::string& what) const {
        throw InputError(name + ": " + where + ": " + what);
    }
    const json& field(const json& j, const char* key, const std::string& where) const {
        if (!j.is_object() || !j.contains(key)) bad(where + key, "is missing");
        return j[key];
    }
    double number(const json& j, const std::string& where) const {
        if (!j.is_number()) bad(where, "must be a number");
        const double v = j.get<double>();
        if (!std::isfinite(v)) bad(where, "must be finite");
        return v;
    }
    Vec3<double> vec(const json& j, int axes, const std::string& where) const {
        if (!j.is_array() || static_cast<int>(j.size()) != axes) bad(where, "must be an array of " + std::to_string(axes) + " numbers");
        Vec3<double> v{};
        for (int i = 0; i < axes; ++i) v[i] = number(j[static_cast<std::size_t>(i)], where + "[" + std::to_string(i) + "]");
        return v;
    }
    Mat3<double> mat(const json& j, int axes, const std::string& where, bool identity) const {
        if (!j.is_array() || static_cast<int>(j.size()) != axes) bad(where, "must be " + std::to_string(axes) + " rows");
        Mat3<double> m = identity ? Mat3<double>::identity() : Mat3<double>{};
        for (int i = 0; i < axes; ++i) {
            const Vec3<double> r = vec(j[static_cast<std::size_t>(i)], axes, where + "[" + std::to_string(i) + "]");
            for (int k = 0; k < axes; ++k) m.m[i][k] = r[k];
        }
        return m;
    }
};

}  // namespace

std::string calibration_to_json(const Calibration& c) {
    const int n = c.axes;
    const AccCalibration<double>& m = c.model;
    json j;
    j["schema"] = kCalibrationSchema;
    j["axes"] = n;
    json mx;
    mx["offset_g"] = vec(m.offset_g, n);
    mx["offset_sigma_g"] = vec(c.sigmas.offset_g, n);
    mx["gain"] = mat(m.gain, n);
    mx["gain_sigma"] = mat(c.sigmas.gain, n);
    mx["fit_temp_degc"] = std::isfinite(c.fit_temp_degc) ? json(c.fit_temp_degc) : json(nullptr);
    j["matrix"] = mx;
    if (m.has_temperature_model()) {
        json t;
        t["reference_degc"] = m.reference_temp_degc;
        t["min_degc"] = m.temp_min_degc;
        t["max_degc"] = m.temp_max_degc;
        json od = json::array(), os = json::array(), sd = json::array(), ss = json::array();
        for (int k = 0; k < m.offset_order; ++k) {
            od.push_back(vec(m.offset_drift[k], n));
            os.push_back(vec(c.sigmas.offset_drift[k], n));
        }
        for (int k = 0; k < m.sensitivity_order; ++k) {
            sd.push_back(vec(m.sensitivity_drift[k], n));
            ss.push_back(vec(c.sigmas.sensitivity_drift[k], n));
        }
        t["offset_drift_g_per_degc_k"] = od;
        t["offset_drift_sigma"] = os;
        t["sensitivity_drift_per_degc_k"] = sd;
        t["sensitivity_drift_sigma"] = ss;
        j["temperature"] = t;
    } else {
        j["temperature"] = nullptr;
    }
    json al;
    al["rotation"] = mat(m.alignment, 3);
    al["sigma_rad"] = vec(c.sigmas.alignment_rad, 3);
    j["alignment"] = al;
    if (m.has_zero) j["zero_reference"] = json{{"acc_g", vec(m.zero_acc_g, n)}};
    else j["zero_reference"] = nullptr;
    j["quality"] = json{{"level", describe(m.quality)}, {"offset_sigma_g", m.offset_sigma_g}, {"gain_sigma", m.gain_sigma}};
    json h = json::array();
    for (const Calibration::Record& r : c.history)
        h.push_back(json{{"method", r.method},
                         {"inputs", r.inputs},
                         {"residual_rms_mg", r.residual_rms_mg},
                         {"positions", r.positions},
                         {"parameters", r.parameters}});
    j["history"] = h;
    return j.dump(2) + "\n";
}

Calibration calibration_from_json(const std::string& text, const std::string& name) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        throw InputError(name + ": malformed JSON (" + std::string(e.what()) + ")");
    }
    const Reader rd{name};
    if (!j.is_object()) rd.bad("top level", "must be an object");
    const json& schema = rd.field(j, "schema", "");
    if (!schema.is_string() || schema.get<std::string>() != kCalibrationSchema)
        rd.bad("schema", std::string("must be \"") + kCalibrationSchema + "\" (not a clino calibration file, or another version)");
    Calibration c;
    const json& ax = rd.field(j, "axes", "");
    if (!ax.is_number_integer() || (ax.get<int>() != 2 && ax.get<int>() != 3)) rd.bad("axes", "must be 2 or 3");
    c.axes = ax.get<int>();
    const int n = c.axes;
    AccCalibration<double>& m = c.model;
    const json& mx = rd.field(j, "matrix", "");
    m.offset_g = rd.vec(rd.field(mx, "offset_g", "matrix."), n, "matrix.offset_g");
    m.gain = rd.mat(rd.field(mx, "gain", "matrix."), n, "matrix.gain", true);
    if (mx.contains("offset_sigma_g")) c.sigmas.offset_g = rd.vec(mx["offset_sigma_g"], n, "matrix.offset_sigma_g");
    if (mx.contains("gain_sigma")) c.sigmas.gain = rd.mat(mx["gain_sigma"], n, "matrix.gain_sigma", false);
    if (mx.contains("fit_temp_degc") && !mx["fit_temp_degc"].is_null())
        c.fit_temp_degc = rd.number(mx["fit_temp_degc"], "matrix.fit_temp_degc");
    if (j.contains("temperature") && !j["temperature"].is_null()) {
        const json& t = j["temperature"];
        m.reference_temp_degc = rd.number(rd.field(t, "reference_degc", "temperature."), "temperature.reference_degc");
        m.temp_min_degc = rd.number(rd.field(t, "min_degc", "temperature."), "temperature.min_degc");
        m.temp_max_degc = rd.number(rd.field(t, "max_degc", "temperature."), "temperature.max_degc");
        auto poly = [&](const char* key, const char* sig, Vec3<double>* out, Vec3<double>* sout, std::uint8_t& order) {
            const json& p = rd.field(t, key, "temperature.");
            const std::string w = std::string("temperature.") + key;
            if (!p.is_array() || p.size() > static_cast<std::size_t>(kMaxTempOrder)) rd.bad(w, "must be a list of at most 3 coefficient vectors");
            order = static_cast<std::uint8_t>(p.size());
            for (std::size_t k = 0; k < p.size(); ++k) out[k] = rd.vec(p[k], n, w + "[" + std::to_string(k) + "]");
            if (t.contains(sig) && t[sig].is_array() && t[sig].size() == p.size())
                for (std::size_t k = 0; k < p.size(); ++k)
                    sout[k] = rd.vec(t[sig][k], n, std::string("temperature.") + sig + "[" + std::to_string(k) + "]");
        };
        poly("offset_drift_g_per_degc_k", "offset_drift_sigma", m.offset_drift, c.sigmas.offset_drift, m.offset_order);
        poly("sensitivity_drift_per_degc_k", "sensitivity_drift_sigma", m.sensitivity_drift, c.sigmas.sensitivity_drift,
             m.sensitivity_order);
    }
    if (j.contains("alignment") && !j["alignment"].is_null()) {
        const json& al = j["alignment"];
        m.alignment = rd.mat(rd.field(al, "rotation", "alignment."), 3, "alignment.rotation", true);
        if (al.contains("sigma_rad")) c.sigmas.alignment_rad = rd.vec(al["sigma_rad"], 3, "alignment.sigma_rad");
    }
    if (j.contains("zero_reference") && !j["zero_reference"].is_null()) {
        m.zero_acc_g = rd.vec(rd.field(j["zero_reference"], "acc_g", "zero_reference."), n, "zero_reference.acc_g");
        m.has_zero = true;
    }
    if (j.contains("quality") && j["quality"].is_object()) {
        const json& q = j["quality"];
        if (q.contains("level") && q["level"].is_string()) {
            const std::string l = q["level"].get<std::string>();
            m.quality = l == "good" ? CalQuality::kGood : l == "ok" ? CalQuality::kOk : l == "poor" ? CalQuality::kPoor : CalQuality::kUnknown;
        }
        if (q.contains("offset_sigma_g")) m.offset_sigma_g = rd.number(q["offset_sigma_g"], "quality.offset_sigma_g");
        if (q.contains("gain_sigma")) m.gain_sigma = rd.number(q["gain_sigma"], "quality.gain_sigma");
    }
    if (j.contains("history") && j["history"].is_array())
        for (const json& h : j["history"]) {
            Calibration::Record r;
            if (h.contains("method") && h["method"].is_string()) r.method = h["method"].get<std::string>();
            if (h.contains("inputs") && h["inputs"].is_array())
                for (const json& s : h["inputs"])
                    if (s.is_string()) r.inputs.push_back(s.get<std::string>());
            if (h.contains("residual_rms_mg") && h["residual_rms_mg"].is_number()) r.residual_rms_mg = h["residual_rms_mg"].get<double>();
            if (h.contains("positions") && h["positions"].is_number_integer()) r.positions = h["positions"].get<int>();
            if (h.contains("parameters") && h["parameters"].is_number_integer()) r.parameters = h["parameters"].get<int>();
            c.history.push_back(r);
        }
    const CalibrationError e = validate_calibration(m, n);
    if (e != CalibrationError::kNone) throw InputError(name + ": " + describe(e));
    return c;
}

Calibration read_calibration_file(const std::string& path) {
    return calibration_from_json(read_text_file(path, "calibration file"), path);
}

void write_calibration_file(const Calibration& c, const std::string& path) {
    const std::string text = calibration_to_json(c);
    OutputFile f(path);
    f.write(text.data(), text.size());
    f.commit();
}

}  // namespace clino::host::calib
