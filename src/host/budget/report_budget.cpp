#include <cmath>
#include <fmt/format.h>

#include "clino/host/budget/note_reference.hpp"
#include "clino/host/budget/report.hpp"
#include "report_util.hpp"

namespace clino::host::budget {

using detail::csv_number;
using detail::csv_row;
using detail::deg;
using detail::lpad;
using detail::pad;

namespace {

std::string note_model_description(const NoteRow& r, bool alternative) {
    const NoteModel m = alternative ? r.alternative : r.model;
    const double angle = alternative ? r.alternative_angle_deg : r.angle_deg;
    std::string text(note_model_text(m));
    if (m == NoteModel::asin_offset || m == NoteModel::atan2_offset_worst)
        text += fmt::format(", at {:g}°", angle);
    return text;
}

std::string missing_line(const Budget& b) {
    if (b.missing.empty()) return {};
    std::string s = "missing figures (left out, the totals are optimistic by them):";
    for (std::size_t i = 0; i < b.missing.size(); ++i)
        s += (i == 0 ? " " : ", ") + std::string(source_label(b.missing[i]));
    return s;
}

std::string removed_text(Source s) {
    if (s == Source::nonlinearity) return "factory (its linear part)";
    if (counted_from(s) != CalStep::none)
        return "— (counted from " + std::string(cal_step_id(counted_from(s))) + " on)";
    const CalStep by = removed_by(s);
    return by == CalStep::none ? std::string("—") : std::string(cal_step_id(by));
}

bool is_missing(const Budget& b, Source s) {
    for (Source m : b.missing)
        if (m == s) return true;
    return false;
}

std::string table(const Budget& b) {
    std::string out = fmt::format("# clino budget: {} ({} axes)\n", b.part.part, b.part.axes);
    out += detail::comment_lines(model_lines(b));
    if (!b.missing.empty()) out += "# " + missing_line(b) + "\n";
    bool any_typ = false;
    for (const Term& t : b.terms) any_typ = any_typ || t.typ_in_place_of_max;
    if (any_typ) out += "# (typ): the datasheet gives no max for this figure; its typ stands in\n";
    bool any_unverified = false;
    for (const Term& t : b.terms) any_unverified = any_unverified || !t.verified;
    if (any_unverified)
        out += "# (unverified): the sensor database does not mark this figure verified against the "
               "vendor's datasheet (data/sensors/ gives its source)\n";
    if (!b.assessed())
        out += "# " + cannot_assess_text(b) + ": the lines below do not add up to the part's error, so no "
               "total is given\n";
    constexpr std::size_t kSource = 28, kFigure = 40, kHead = kSource + kFigure;
    out += pad("", kHead) + lpad("uncalibrated", 20) + lpad("after every step", 20) + "\n";
    out += pad("source", kSource) + pad("figure", kFigure) + lpad("1σ [°]", 9) + lpad("worst [°]", 11) +
           lpad("1σ [°]", 9) + lpad("worst [°]", 11) + "  removed by\n";
    const std::size_t last = std::size_t(CalStep::runtime);
    std::size_t next = 0;
    for (Source s : kAllSources) {
        if (next < b.terms.size() && b.terms[next].source == s) {
            const Term& t = b.terms[next++];
            const TermValue& v = t.by_step[0];
            const TermValue& c = t.by_step[last];
            const std::string figure =
                t.figure + (t.typ_in_place_of_max ? " (typ)" : "") + (t.verified ? "" : " (unverified)");
            out += pad(source_label(s), kSource) + pad(figure, kFigure) +
                   lpad(deg(v.sigma_deg), 9) + lpad(deg(v.worst_deg), 11) + lpad(deg(c.sigma_deg), 9) +
                   lpad(deg(c.worst_deg), 11) + "  " + removed_text(s) + "\n";
        } else if (is_missing(b, s) &&
                   !(s == Source::nonlinearity_residual && is_missing(b, Source::nonlinearity))) {
            // Shown, not silently dropped: its totals lack it.
            out += pad(source_label(s), kSource) + pad("— no figure stored", kFigure) + lpad("—", 9) +
                   lpad("—", 11) + lpad("—", 9) + lpad("—", 11) + "  left out\n";
        }
    }
    out += "\n" + pad("total", kHead) + lpad("RSS [°]", 9) + lpad("worst [°]", 11) + "\n";
    for (CalStep s : kAllCalSteps) {
        const Totals& t = b.totals[std::size_t(s)];
        out += pad("  " + std::string(cal_step_label(s)), kHead) +
               lpad(b.assessed() ? deg(t.rss_deg) : "—", 9) + lpad(b.assessed() ? deg(t.worst_deg) : "—", 11) +
               "\n";
    }
    if (!b.assessed()) out += "  " + cannot_assess_text(b) + "\n";
    const std::vector<NoteRow> rows = note_rows(b.part.part);
    if (rows.empty()) return out;
    out += fmt::format("\n# the note's own figures for {} beside ours: ours is evaluated at the "
                       "note's figure under the model named; docs/error-budget.md explains "
                       "each difference\n",
                       b.part.part);
    out += pad("source", 28) + pad("where", 11) + pad("note figure", 25) +
           pad("note", 40) + lpad("ours [°]", 9) + "  model; status\n";
    for (const NoteRow& r : rows) {
        const bool given = !std::isnan(r.note_error_deg);
        out += pad(source_label(r.source), 28) + pad(r.where, 11) + pad(r.note_figure, 25) +
               pad(r.note_error, 40) +
               lpad(given ? deg(note_model_deg(r, false)) : std::string("—"), 9) + "  " +
               (given ? note_model_description(r, false) + "; " : std::string()) +
               std::string(r.status) + "\n";
        if (given && r.has_alternative)
            out += pad("", 104) + lpad(deg(note_model_deg(r, true)), 9) + "  " +
                   note_model_description(r, true) + "\n";
    }
    return out;
}

}  // namespace

namespace detail {
namespace {
std::string term_status(const Term& t) {
    std::string s = t.typ_in_place_of_max ? "typ: no max given" : "";
    if (!t.verified) s += (s.empty() ? "" : "; ") + std::string("unverified figure");
    return s;
}
}  // namespace

// The csv rows of one budget (shared with the comparison). A total row of a part that cannot
// be assessed says so in its status column.
std::string budget_csv_rows(const Budget& b) {
    std::string out;
    for (CalStep s : kAllCalSteps)
        for (const Term& t : b.terms) {
            const TermValue& v = t.by_step[std::size_t(s)];
            out += csv_row({"term", b.part.part, std::string(cal_step_id(s)),
                            std::string(source_id(t.source)), t.figure, csv_number(v.sigma_deg),
                            csv_number(v.mean_deg), csv_number(v.worst_deg),
                            std::string(cal_step_id(removed_by(t.source))), "", "", "",
                            term_status(t)});
        }
    for (CalStep s : kAllCalSteps) {
        const Totals& t = b.totals[std::size_t(s)];
        out += csv_row({"total", b.part.part, std::string(cal_step_id(s)), "total", "",
                        csv_number(t.rss_deg), csv_number(t.mean_deg), csv_number(t.worst_deg), "",
                        "", "", "", cannot_assess_text(b)});
    }
    for (const NoteRow& r : note_rows(b.part.part)) {
        const bool given = !std::isnan(r.note_error_deg);
        for (bool alt : {false, true}) {
            if (alt && !(given && r.has_alternative)) continue;
            out += csv_row({"note", b.part.part, std::string(r.where),
                            std::string(source_id(r.source)), std::string(r.note_figure), "", "",
                            "", "", std::string(r.note_error),
                            given ? csv_number(r.note_error_deg) : "",
                            given ? csv_number(note_model_deg(r, alt)) : "",
                            given ? note_model_description(r, alt) + "; " + std::string(r.status)
                                  : std::string(r.status)});
        }
    }
    return out;
}
}  // namespace detail

std::string render_budget(const Budget& b, Format format) {
    switch (format) {
        case Format::table: return table(b);
        case Format::csv:
            return detail::comment_lines(model_lines(b)) + kBudgetCsvHeader + std::string("\n") +
                   detail::budget_csv_rows(b);
        case Format::json: return detail::budget_json(b).dump(2) + "\n";
    }
    return {};
}

}  // namespace clino::host::budget
