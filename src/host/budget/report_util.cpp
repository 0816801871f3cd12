#include "report_util.hpp"

#include <cmath>
#include <fmt/format.h>

#include "clino/host/budget/note_reference.hpp"
#include "clino/host/budget/report.hpp"

namespace clino::host::budget::detail {

std::string csv_field(std::string_view s) {
    if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
    std::string out = "\"";
    for (char ch : s) {
        if (ch == '"') out += '"';
        out += ch;
    }
    return out + "\"";
}

std::string csv_row(const std::vector<std::string>& fields) {
    std::string out;
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i != 0) out += ',';
        out += csv_field(fields[i]);
    }
    return out + "\n";
}

std::string csv_number(double v) { return fmt::format("{:.9g}", v); }

std::string deg(double v) { return fmt::format("{:.4f}", v); }

namespace {
std::size_t display_width(std::string_view s) {
    std::size_t n = 0;
    for (char ch : s)
        if ((static_cast<unsigned char>(ch) & 0xC0u) != 0x80u) ++n;  // not a continuation byte
    return n;
}
}  // namespace

std::string pad(std::string_view s, std::size_t width) {
    const std::size_t w = display_width(s);
    return std::string(s) + std::string(w < width ? width - w : 0, ' ');
}

std::string lpad(std::string_view s, std::size_t width) {
    const std::size_t w = display_width(s);
    return std::string(w < width ? width - w : 0, ' ') + std::string(s);
}

std::string comment_lines(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += "# " + l + "\n";
    return out;
}

nlohmann::json budget_json(const Budget& b) {
    using nlohmann::json;
    json j;
    j["part"] = b.part.part;
    j["axes"] = b.part.axes;
    j["figures"] = b.part.max_figures ? "max" : "typ";
    j["operating_point"] = {{"angle_deg", b.op.angle_deg},
                            {"temp_degc", b.op.temp_degc},
                            {"delta_t_degc", b.op.delta_t_degc},
                            {"temp_in_range", b.op.temp_in_range},
                            {"odr_hz", b.op.odr_hz},
                            {"bandwidth_hz", b.op.bandwidth_hz},
                            {"window_n", b.op.window_n},
                            {"estimator_axes", int(b.op.estimator)}};
    j["calibration"] = {{"factory_residual_fraction", b.calibration.factory_residual_fraction},
                        {"temperature_residual_fraction", b.calibration.temperature_residual_fraction},
                        {"runtime_residual_fraction", b.calibration.runtime_residual_fraction}};
    j["models"] = model_lines(b);
    json terms = json::array();
    for (const Term& t : b.terms) {
        json steps;
        for (CalStep s : kAllCalSteps) {
            const TermValue& v = t.by_step[std::size_t(s)];
            steps[std::string(cal_step_id(s))] = {
                {"sigma_deg", v.sigma_deg}, {"mean_deg", v.mean_deg}, {"worst_deg", v.worst_deg}};
        }
        terms.push_back({{"source", source_id(t.source)},
                         {"label", source_label(t.source)},
                         {"figure", t.figure},
                         {"magnitude", t.magnitude},
                         {"worst_magnitude", t.worst_magnitude > 0.0 ? t.worst_magnitude : t.magnitude},
                         {"typ_in_place_of_max", t.typ_in_place_of_max},
                         {"verified", t.verified},
                         {"removed_by", cal_step_id(removed_by(t.source))},
                         {"counted_from", cal_step_id(counted_from(t.source))},
                         {"steps", steps}});
    }
    j["terms"] = terms;
    json missing = json::array();
    for (Source s : b.missing) missing.push_back(source_id(s));
    j["missing"] = missing;
    // The totals below are partial when a required figure is missing: no verdict on them.
    json missing_required = json::array();
    for (Source s : b.missing_required) missing_required.push_back(source_id(s));
    j["missing_required"] = missing_required;
    j["assessed"] = b.assessed();
    json totals;
    for (CalStep s : kAllCalSteps) {
        const Totals& t = b.totals[std::size_t(s)];
        totals[std::string(cal_step_id(s))] = {
            {"rss_deg", t.rss_deg}, {"worst_deg", t.worst_deg}, {"mean_deg", t.mean_deg}};
    }
    j["totals"] = totals;
    json note = json::array();
    for (const NoteRow& r : note_rows(b.part.part)) {
        json row = {{"where", r.where},
                    {"source", source_id(r.source)},
                    {"note_figure", r.note_figure},
                    {"note_error", r.note_error},
                    {"reproduced", r.reproduced},
                    {"status", r.status}};
        row["note_deg"] = std::isnan(r.note_error_deg) ? json(nullptr) : json(r.note_error_deg);
        if (!std::isnan(r.note_error_deg)) {
            row["ours_deg"] = note_model_deg(r, false);
            row["ours_model"] = note_model_text(r.model);
            if (r.has_alternative) {
                row["alternative_deg"] = note_model_deg(r, true);
                row["alternative_model"] = note_model_text(r.alternative);
            }
        }
        note.push_back(row);
    }
    j["note"] = note;
    return j;
}

}  // namespace clino::host::budget::detail
