#include <fmt/format.h>

#include "clino/host/budget/report.hpp"
#include "report_util.hpp"

namespace clino::host::budget {

using detail::csv_number;
using detail::csv_row;
using detail::deg;
using detail::lpad;
using detail::pad;

namespace {

std::string criterion_id(Criterion c) { return c == Criterion::rss ? "rss" : "worst"; }

// After a part's name in the table: some of its figures are not verified.
constexpr const char* kUnverifiedMark = "†";

// The figures a part lacks beyond the required ones (its total leaves them out). The
// calibrated nonlinearity comes from the nonlinearity figure: one name for both.
std::vector<Source> optional_missing(const Ranked& r) {
    bool no_nonlinearity = false;
    for (Source m : r.missing) no_nonlinearity = no_nonlinearity || m == Source::nonlinearity;
    std::vector<Source> out;
    for (Source m : r.missing) {
        if (no_nonlinearity && m == Source::nonlinearity_residual) continue;
        bool required = false;
        for (Source q : r.missing_required) required = required || q == m;
        if (!required) out.push_back(m);
    }
    return out;
}

// Labels or ids, the calibrated nonlinearity left out where the nonlinearity it comes from is
// listed (labels only: the csv and json keep every id).
std::string joined(const std::vector<Source>& sources, bool labels, const char* separator) {
    bool has_nonlinearity = false;
    for (Source m : sources) has_nonlinearity = has_nonlinearity || m == Source::nonlinearity;
    std::string s;
    for (Source m : sources) {
        if (labels && has_nonlinearity && m == Source::nonlinearity_residual) continue;
        s += (s.empty() ? "" : separator) + std::string(labels ? source_label(m) : source_id(m));
    }
    return s;
}

// Every missing figure, ids: the csv column.
std::string missing_ids(const Ranked& r) {
    bool no_nonlinearity = false;
    for (Source m : r.missing) no_nonlinearity = no_nonlinearity || m == Source::nonlinearity;
    std::string s;
    for (Source m : r.missing) {
        if (no_nonlinearity && m == Source::nonlinearity_residual) continue;
        s += (s.empty() ? "" : "; ") + std::string(source_id(m));
    }
    return s;
}

std::string cannot_assess(const Ranked& r, bool labels) {
    return "cannot be assessed (missing: " + joined(r.missing_required, labels, labels ? ", " : "; ") + ")";
}

std::string needs_text(const Ranked& r) {
    if (!r.reason.empty()) return "not applicable";
    if (!r.complete) return "not assessed";
    if (!r.meets) return "does not meet";
    return r.needs == CalStep::none ? "no calibration" : std::string(cal_step_id(r.needs));
}

std::string header_lines(double requirement_deg, Criterion criterion, const Conditions& c) {
    std::string required;
    for (Source s : kRequiredSources) required += (required.empty() ? "" : ", ") + std::string(source_label(s));
    return fmt::format(
        "# requirement: {:g}° on the {} total\n"
        "# conditions: angle {:g}°, {}, ODR {:g} Hz, window n = {}, estimator {}\n"
        "# calibration steps are cumulative: factory, then temperature, then runtime; "
        "\"needs\" is the first that meets it\n"
        "# the term, totals and calibration models are those of `clino budget --sensor NAME`\n"
        "# cannot be assessed: no figure for a line every budget needs ({}); listed after the "
        "assessed parts, with no total and never as meeting the requirement\n"
        "# left out: lines the part gives no figure for beyond those; its total is optimistic by them\n"
        "# {}: the total rests on figures the sensor database does not mark verified against the "
        "vendor's datasheet (named in the notes; data/sensors/ gives each figure's source)\n",
        requirement_deg, criterion == Criterion::rss ? "RSS (1σ)" : "worst-case", c.angle_deg,
        c.temp_degc ? fmt::format("{:g} °C", *c.temp_degc)
                    : std::string("each part at its upper operating temperature"),
        c.odr_hz, c.window_n,
        c.estimator ? fmt::format("{} axes", int(*c.estimator)) : std::string("as many axes as the part has"),
        required, kUnverifiedMark);
}

}  // namespace

std::string render_ranking(const std::vector<Ranked>& ranked, double requirement_deg,
                           Criterion criterion, const Conditions& conditions, Format format) {
    switch (format) {
        case Format::table: {
            std::string out = header_lines(requirement_deg, criterion, conditions);
            out += lpad("rank", 4) + "  " + pad("part", 16) + pad("needs", 16) +
                   lpad("total [°]", 10) + "  notes\n";
            int rank = 0;
            for (const Ranked& r : ranked) {
                const std::string rank_text = r.meets ? std::to_string(++rank) : "—";
                std::vector<std::string> notes;
                if (!r.reason.empty()) notes.push_back(r.reason);
                else if (!r.complete) notes.push_back(cannot_assess(r, true));
                else if (!r.meets) notes.push_back("best after all calibration");
                const std::vector<Source> left_out = optional_missing(r);
                if (r.reason.empty() && !left_out.empty())
                    notes.push_back("left out: " + joined(left_out, true, ", "));
                if (!r.unverified.empty()) notes.push_back("unverified: " + joined(r.unverified, true, ", "));
                std::string note_text;
                for (const std::string& n : notes) note_text += (note_text.empty() ? "" : "; ") + n;
                const std::string name = r.part + (r.unverified.empty() ? "" : std::string(" ") + kUnverifiedMark);
                out += lpad(rank_text, 4) + "  " + pad(name, 16) + pad(needs_text(r), 16) +
                       lpad(r.assessed() ? deg(r.total_deg) : "—", 10) + "  " + note_text + "\n";
            }
            return out;
        }
        case Format::csv: {
            std::string out = header_lines(requirement_deg, criterion, conditions);
            out += kRankingCsvHeader + std::string("\n");
            int rank = 0;
            for (const Ranked& r : ranked)
                out += csv_row({r.meets ? std::to_string(++rank) : "", r.part,
                                r.meets ? "yes" : "no", r.complete ? "yes" : "no",
                                r.meets ? std::string(cal_step_id(r.needs)) : "",
                                criterion_id(criterion),
                                r.assessed() ? csv_number(r.total_deg) : "",
                                csv_number(requirement_deg), missing_ids(r),
                                !r.reason.empty() ? r.reason : !r.complete ? cannot_assess(r, false) : "",
                                joined(r.unverified, false, "; ")});
            return out;
        }
        case Format::json: {
            nlohmann::json list = nlohmann::json::array();
            int rank = 0;
            for (const Ranked& r : ranked) {
                auto ids = [](const std::vector<Source>& v) {
                    nlohmann::json a = nlohmann::json::array();
                    for (Source s : v) a.push_back(source_id(s));
                    return a;
                };
                nlohmann::json j = {{"part", r.part},
                                    {"meets", r.meets},
                                    {"assessed", r.assessed()},
                                    {"complete", r.complete},
                                    {"missing", ids(r.missing)},
                                    {"missing_required", ids(r.missing_required)},
                                    {"unverified", ids(r.unverified)}};
                if (r.meets) {
                    j["rank"] = ++rank;
                    j["needs"] = cal_step_id(r.needs);
                }
                if (r.assessed()) j["total_deg"] = r.total_deg;
                else j["reason"] = !r.reason.empty() ? r.reason : cannot_assess(r, false);
                list.push_back(j);
            }
            return nlohmann::json{{"requirement_deg", requirement_deg},
                                  {"criterion", criterion_id(criterion)},
                                  {"ranking", list}}
                       .dump(2) +
                   "\n";
        }
    }
    return {};
}

}  // namespace clino::host::budget
