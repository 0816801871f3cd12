#include <fmt/format.h>

#include "clino/host/budget/report.hpp"
#include "report_util.hpp"

namespace clino::host::budget {

using detail::deg;
using detail::lpad;
using detail::pad;

namespace {

const Term* find_term(const Budget& b, Source s) {
    for (const Term& t : b.terms)
        if (t.source == s) return &t;
    return nullptr;
}

std::string table(const std::vector<Budget>& budgets) {
    std::string out = "# clino budget --compare: 1σ and worst-case tilt error of each source, "
                      "uncalibrated; totals after each calibration step\n";
    // The first part's models in full, then only the lines in which another part differs.
    const std::vector<std::string> first =
        budgets.empty() ? std::vector<std::string>{} : model_lines(budgets.front());
    for (std::size_t k = 0; k < budgets.size(); ++k) {
        out += fmt::format("# {}{}\n", budgets[k].part.part, k == 0 ? "" : " (where it differs)");
        const std::vector<std::string> lines = model_lines(budgets[k]);
        for (std::size_t i = 0; i < lines.size(); ++i)
            if (k == 0 || i >= first.size() || lines[i] != first[i]) out += "#   " + lines[i] + "\n";
    }
    out += pad("source", 34);
    for (const Budget& b : budgets) out += lpad(b.part.part + " 1σ", 16) + lpad("worst", 9);
    out += "\n";
    for (Source s : kAllSources) {
        std::string line = pad(source_label(s), 34);
        bool any = false;
        for (const Budget& b : budgets) {
            const Term* t = find_term(b, s);
            any = any || t != nullptr;
            // A term counted only after a calibration step shows its value there.
            const std::size_t at = std::size_t(counted_from(s));
            line += t ? lpad(deg(t->by_step[at].sigma_deg) + (t->typ_in_place_of_max ? "ᵗ" : "") +
                                 (t->verified ? "" : "ᵘ"),
                             16) +
                            lpad(deg(t->by_step[at].worst_deg), 9)
                      : lpad("—", 16) + lpad("—", 9);
        }
        if (any) out += line + "\n";
    }
    out += "\n" + pad("total (RSS / worst)", 34) + "\n";
    for (CalStep step : kAllCalSteps) {
        out += pad("  " + std::string(cal_step_label(step)), 34);
        for (const Budget& b : budgets) {
            const Totals& t = b.totals[std::size_t(step)];
            out += lpad(b.assessed() ? deg(t.rss_deg) : "—", 16) + lpad(b.assessed() ? deg(t.worst_deg) : "—", 9);
        }
        out += "\n";
    }
    for (const Budget& b : budgets)
        if (!b.assessed()) out += "# " + b.part.part + ": " + cannot_assess_text(b) + ": no totals\n";
    out += "# — : the part's source gives no figure (left out of its totals)\n";
    out += "# nonlinearity, calibrated: after factory calibration (uncalibrated, the nonlinearity "
           "line covers it)\n";
    bool any_typ = false;
    for (const Budget& b : budgets)
        for (const Term& t : b.terms) any_typ = any_typ || t.typ_in_place_of_max;
    if (any_typ) out += "# ᵗ : --figures max, but the datasheet gives no max: its typ stands in\n";
    bool any_unverified = false;
    for (const Budget& b : budgets)
        for (const Term& t : b.terms) any_unverified = any_unverified || !t.verified;
    if (any_unverified)
        out += "# ᵘ : the sensor database does not mark the figure verified against the vendor's "
               "datasheet\n";
    return out;
}

}  // namespace

std::string render_comparison(const std::vector<Budget>& budgets, Format format) {
    switch (format) {
        case Format::table: return table(budgets);
        case Format::csv: {
            std::string out;
            for (const Budget& b : budgets) out += detail::comment_lines(model_lines(b));
            out += kBudgetCsvHeader + std::string("\n");
            for (const Budget& b : budgets) out += detail::budget_csv_rows(b);
            return out;
        }
        case Format::json: {
            nlohmann::json j = nlohmann::json::array();
            for (const Budget& b : budgets) j.push_back(detail::budget_json(b));
            return nlohmann::json{{"compare", j}}.dump(2) + "\n";
        }
    }
    return {};
}

}  // namespace clino::host::budget
