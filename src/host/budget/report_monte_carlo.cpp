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

// |N(0, sigma^2)| quantiles: 0.674, 1.960 and 2.576 sigma.
constexpr double kZ50 = 0.6744897501960817;
constexpr double kZ95 = 1.959963984540054;
constexpr double kZ99 = 2.5758293035489004;

std::vector<std::string> mc_model_lines(const Budget& b, const MonteCarloResult& mc) {
    std::vector<std::string> lines = {
        fmt::format("monte carlo: {} simulated sensors, seed {} (draw k: its own seed from the seed and k; the same "
                    "numbers on any number of threads, here {})",
                    mc.draws, mc.seed, mc.threads),
        "monte carlo draws: every parameter of every compared line N(0, magnitude²) (typ = 1σ), independent per "
        "axis and axis pair; the same part at every step",
        fmt::format("monte carlo calibration: factory = the simulated {} sequence at 25 °C fitted by `{}`; "
                    "temperature = the same at {:g} °C, fitted by temp2 (eq. 11-12) on top; a fit sees (1 − residual) "
                    "of the lines it removes, so it leaves the budget's residual; runtime = not simulated, the life "
                    "lines scaled by its residual",
                    b.part.axes == 2 ? "4-point rolling" : "6-position", b.part.axes == 2 ? "rolling4" : "six",
                    mc.calibration_temp_degc),
        "monte carlo measurement: a static pose at the angle, temperature and ODR, the window's n samples through the "
        "step's calibration into the core's StaticInclinometer; error = the estimator's angle − the same estimator on "
        "the simulator's true up vector",
        fmt::format("monte carlo tolerance: |MC RMS − RSS| ≤ z·SE + curvature + noise model + calibration; z = {:.2f} "
                    "so that the run's {} comparisons (RMS and mean per step) fail by chance with 0.27 %; SE from the "
                    "sample (4th moment, delta method); the other parts are the stated model differences",
                    mc.z, mc.comparisons),
        "monte carlo percentiles: beside those of |N(0, RSS²)| (0.674, 1.960, 2.576·RSS); the 99th is also held "
        "against the worst-case total",
    };
    for (const ExcludedLine& e : mc.excluded)
        lines.push_back(fmt::format("monte carlo leaves out {}: {}", source_label(e.source), e.reason));
    if (mc.refused > 0)
        lines.push_back(fmt::format(
            "monte carlo refusals: the calibration fit refuses {} of {} drawn parts ({:.2f} %; first: draw {}: {}); "
            "the calibrated steps cover only the {} parts it accepts, which truncates the distribution's tails; "
            "above {:g} % refused they are not comparable; the uncalibrated step uses every draw",
            mc.refused, mc.draws, 100.0 * mc.refused_fraction, mc.first_refused_draw, mc.first_refusal,
            mc.draws - mc.refused, 100.0 * kMonteCarloMaxRefusedFraction));
    return lines;
}

// The run's one-line verdict.
std::string verdict(const MonteCarloResult& mc) {
    if (!mc.any_comparable) {
        bool nothing_compared = true;
        for (const StepStats& st : mc.steps) nothing_compared = nothing_compared && st.compared.empty();
        if (nothing_compared)
            return "has nothing to compare with the analytic budget: every line is left out (see \"monte carlo leaves "
                   "out\")";
        for (const StepStats& st : mc.steps)
            if (!st.not_comparable.empty()) return "has nothing comparable with the analytic budget: " + st.not_comparable;
        return "has nothing comparable with the analytic budget";
    }
    bool refused_out = false;
    for (const StepStats& st : mc.steps) refused_out = refused_out || (!st.comparable && st.step != CalStep::none);
    if (!mc.all_agree) return "DISAGREES with the analytic budget (see NO above)";
    if (mc.refused > 0 && refused_out)
        return fmt::format("agrees uncalibrated only; calibrated steps not comparable: {} of {} parts refused by the "
                           "calibration fit",
                           mc.refused, mc.draws);
    bool partial = false;
    for (const StepStats& st : mc.steps) partial = partial || !st.comparable;
    if (mc.refused > 0)
        return fmt::format("agrees with the analytic budget{} over the parts the calibration fit accepts ({} of {} "
                           "refused)",
                           partial ? " where comparable" : " everywhere", mc.refused, mc.draws);
    return partial ? "agrees with the analytic budget where comparable" : "agrees with the analytic budget everywhere";
}

std::string row(const std::string& what, const std::string& analytic, const std::string& mc,
                const std::string& tolerance, const std::string& verdict) {
    return pad(what, 44) + lpad(analytic, 11) + lpad(mc, 13) + lpad(tolerance, 11) + "  " + verdict + "\n";
}

std::string compared_ids(const StepStats& st) {
    std::string s;
    for (Source src : st.compared) s += (s.empty() ? "" : ", ") + std::string(source_label(src));
    return s.empty() ? "none" : s;
}

void add_row(std::string& out, const std::string& part, const StepStats& st, const std::string& quantity,
             const std::string& source, double analytic, double mc, const std::string& tolerance,
             const std::string& agrees) {
    out += csv_row({part, std::string(cal_step_id(st.step)), quantity, source, csv_number(analytic), csv_number(mc),
                    tolerance, agrees});
}

}  // namespace

std::string render_monte_carlo(const Budget& b, const MonteCarloResult& mc, Format format) {
    switch (format) {
        case Format::table: {
            std::string out = render_budget(b, Format::table) + "\n";
            out += detail::comment_lines(mc_model_lines(b, mc));
            for (const StepStats& st : mc.steps) {
                const double r = st.analytic_rss_deg;
                out += "\n" + row(std::string(cal_step_label(st.step)), "analytic", "monte carlo", "tolerance",
                                  "agrees");
                if (!st.comparable) out += "  " + st.not_comparable + "\n";
                if (st.draws_used == 0) continue;
                if (st.draws_used < mc.draws)
                    out += fmt::format("  over the {} of {} parts the calibration fit accepts\n", st.draws_used,
                                       mc.draws);
                auto v = [&](bool ok) { return std::string(!st.comparable ? "n/a" : ok ? "yes" : "NO"); };
                out += row("  RMS [°] vs RSS", deg(r), deg(st.rms_deg), deg(st.rms.tolerance_deg), v(st.rms.ok));
                out += row("  mean [°]", deg(st.mean.analytic_deg), deg(st.mean_deg), deg(st.mean.tolerance_deg),
                           v(st.mean.ok));
                out += row("  median |error| [°] vs 0.674·RSS", deg(kZ50 * r), deg(st.p50_abs_deg), "—", "");
                out += row("  95th percentile [°] vs 1.960·RSS", deg(kZ95 * r), deg(st.p95_abs_deg), "—", "");
                out += row("  99th percentile [°] vs 2.576·RSS", deg(kZ99 * r), deg(st.p99_abs_deg), "—", "");
                out += row("  99th percentile [°] vs worst case", deg(st.analytic_worst_deg), deg(st.p99_abs_deg), "—",
                           st.worst_covers_p99 ? "covered" : "NOT covered");
                out += row("  max |error| [°]", "", deg(st.max_abs_deg), "", "");
                // The budget's own totals only where the part is assessed (budget.hpp).
                out += fmt::format("  {:.2f} % of the draws above the worst case ({:.2f} % for N(0, RSS²)); "
                                   "{}\n",
                                   100.0 * st.fraction_above_worst, 100.0 * st.gaussian_fraction_above_worst,
                                   b.assessed() ? fmt::format("every line: RSS {} °, worst {} °", deg(st.budget_rss_deg),
                                                              deg(st.budget_worst_deg))
                                                : "every line: no total, the part " + cannot_assess_text(b));
                const ToleranceParts& t = st.rms_tolerance;
                out += fmt::format("  RMS tolerance = sampling {} + curvature {} + noise model {} + calibration {} + "
                                   "resolution {} °\n",
                                   deg(t.sampling_deg), deg(t.curvature_deg), deg(t.noise_model_deg),
                                   deg(t.calibration_deg), deg(t.resolution_deg));
                out += "  compared: " + compared_ids(st) + "\n";
            }
            out += fmt::format("\n# monte carlo {} ({} draws in {:.1f} s on {} threads)\n", verdict(mc), mc.draws,
                               mc.elapsed_s, mc.threads);
            return out;
        }
        case Format::csv: {
            std::string out = detail::comment_lines(model_lines(b)) + detail::comment_lines(mc_model_lines(b, mc));
            out += kMonteCarloCsvHeader + std::string("\n");
            const std::string& p = b.part.part;
            for (const StepStats& st : mc.steps) {
                const double r = st.analytic_rss_deg;
                const auto v = [&](bool ok) { return std::string(!st.comparable ? "n/a" : ok ? "yes" : "no"); };
                // analytic: the draws; monte carlo: those the statistics cover.
                add_row(out, p, st, "draws_used", st.comparable ? "compared" : "not_comparable", double(mc.draws),
                        double(st.draws_used), "", "n/a");
                add_row(out, p, st, "rms", "compared", r, st.rms_deg, csv_number(st.rms.tolerance_deg), v(st.rms.ok));
                add_row(out, p, st, "mean", "compared", st.mean.analytic_deg, st.mean_deg,
                        csv_number(st.mean.tolerance_deg), v(st.mean.ok));
                add_row(out, p, st, "p50_abs", "compared", kZ50 * r, st.p50_abs_deg, "", "n/a");
                add_row(out, p, st, "p95_abs", "compared", kZ95 * r, st.p95_abs_deg, "", "n/a");
                add_row(out, p, st, "p99_abs", "compared", kZ99 * r, st.p99_abs_deg, "", "n/a");
                // analytic: the worst case; agrees: it covers the 99th percentile.
                add_row(out, p, st, "p99_abs_vs_worst", "compared", st.analytic_worst_deg, st.p99_abs_deg, "",
                        st.worst_covers_p99 ? "yes" : "no");
                add_row(out, p, st, "max_abs", "compared", st.analytic_worst_deg, st.max_abs_deg, "", "n/a");
                for (const ExcludedLine& e : mc.excluded)
                    add_row(out, p, st, "excluded", std::string(source_id(e.source)), 0.0, 0.0, "", "n/a");
            }
            return out;
        }
        case Format::json: {
            using nlohmann::json;
            auto aj = [](const Agreement& a) {
                return json{{"analytic_deg", a.analytic_deg},
                            {"monte_carlo_deg", a.monte_carlo_deg},
                            {"tolerance_deg", a.tolerance_deg},
                            {"agrees", a.ok}};
            };
            json steps = json::array();
            for (const StepStats& st : mc.steps) {
                json compared = json::array();
                for (Source s : st.compared) compared.push_back(source_id(s));
                const ToleranceParts& t = st.rms_tolerance;
                steps.push_back({{"step", cal_step_id(st.step)},
                                 {"compared", compared},
                                 {"draws_used", st.draws_used},
                                 {"comparable", st.comparable},
                                 {"not_comparable", st.not_comparable},
                                 {"analytic_rss_deg", st.analytic_rss_deg},
                                 {"analytic_worst_deg", st.analytic_worst_deg},
                                 {"analytic_mean_deg", st.analytic_mean_deg},
                                 {"budget_rss_deg", st.budget_rss_deg},
                                 {"budget_worst_deg", st.budget_worst_deg},
                                 {"mean_deg", st.mean_deg},
                                 {"rms_deg", st.rms_deg},
                                 {"p50_abs_deg", st.p50_abs_deg},
                                 {"p95_abs_deg", st.p95_abs_deg},
                                 {"p99_abs_deg", st.p99_abs_deg},
                                 {"max_abs_deg", st.max_abs_deg},
                                 {"fraction_above_worst", st.fraction_above_worst},
                                 {"gaussian_fraction_above_worst", st.gaussian_fraction_above_worst},
                                 {"worst_covers_p99", st.worst_covers_p99},
                                 {"rms", aj(st.rms)},
                                 {"mean", aj(st.mean)},
                                 {"rms_tolerance",
                                  {{"sampling_deg", t.sampling_deg},
                                   {"curvature_deg", t.curvature_deg},
                                   {"noise_model_deg", t.noise_model_deg},
                                   {"calibration_deg", t.calibration_deg},
                                   {"resolution_deg", t.resolution_deg}}}});
            }
            json excluded = json::array();
            for (const ExcludedLine& e : mc.excluded)
                excluded.push_back({{"source", source_id(e.source)}, {"reason", e.reason}});
            json j = detail::budget_json(b);
            j["monte_carlo"] = {{"draws", mc.draws},
                                {"seed", mc.seed},
                                {"threads", mc.threads},
                                {"comparisons", mc.comparisons},
                                {"z", mc.z},
                                {"calibration_temp_degc", mc.calibration_temp_degc},
                                {"models", mc_model_lines(b, mc)},
                                {"excluded", excluded},
                                {"refused", mc.refused},
                                {"refused_fraction", mc.refused_fraction},
                                {"first_refused_draw", mc.first_refused_draw},
                                {"first_refusal", mc.first_refusal},
                                {"all_agree", mc.all_agree},
                                {"any_comparable", mc.any_comparable},
                                {"verdict", verdict(mc)},
                                {"steps", steps}};
            return j.dump(2) + "\n";
        }
    }
    return {};
}

}  // namespace clino::host::budget
