// Text, CSV and JSON renderings of budgets, comparisons, rankings and Monte Carlo results.
// Every rendering starts with the models it uses (one line each): a number in clino's output
// is never without the assumption that produced it.
#pragma once

#include <string>
#include <vector>

#include "clino/host/budget/budget.hpp"
#include "clino/host/budget/monte_carlo.hpp"
#include "clino/host/budget/ranking.hpp"

namespace clino::host::budget {

enum class Format { table, csv, json };

// One line per model behind the budget's numbers (estimator, term models, totals, calibration).
std::vector<std::string> model_lines(const Budget& budget);

// One budget. csv: one row per term and step, one per total and step, and one per note row;
// columns kBudgetCsvHeader.
std::string render_budget(const Budget& budget, Format format);
inline constexpr const char* kBudgetCsvHeader =
    "kind,part,step,source,figure,sigma_deg,mean_deg,worst_deg,removed_by,note,note_deg,"
    "ours_note_model_deg,status";

// Several budgets side by side (csv: the budget rows of each part, same columns).
std::string render_comparison(const std::vector<Budget>& budgets, Format format);

// A requirement ranking.
std::string render_ranking(const std::vector<Ranked>& ranked, double requirement_deg,
                           Criterion criterion, const Conditions& conditions, Format format);
inline constexpr const char* kRankingCsvHeader =
    "rank,part,meets,complete,needs,criterion,total_deg,requirement_deg,missing,reason,unverified";

// A Monte Carlo result; table and json include the budget it checks, csv is the
// comparison alone (columns kMonteCarloCsvHeader).
std::string render_monte_carlo(const Budget& budget, const MonteCarloResult& mc, Format format);
inline constexpr const char* kMonteCarloCsvHeader =
    "part,step,quantity,source,analytic_deg,monte_carlo_deg,tolerance_deg,agrees";

}  // namespace clino::host::budget
