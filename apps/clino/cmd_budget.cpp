// clino budget: the error budget of a sensor, side-by-side comparisons, the ranking of the
// database's sensors against a requirement, and a Monte Carlo check of the budget
// (clino::host::budget does the work).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "clino/host/budget/database.hpp"
#include "clino/host/budget/report.hpp"
#include "clino/host/errors.hpp"
#include "clino/host/io/command_files.hpp"
#include "clino/host/sensors/sensor_database.hpp"
#include "commands.hpp"
#include "flag_numbers.hpp"
#include "standard_streams.hpp"

namespace clino::app {

namespace {

namespace hb = clino::host::budget;

struct BudgetOptions {
    std::string sensor;
    std::vector<std::string> compare;
    double requirement_deg = 0.0;
    std::string criterion = "worst";
    double angle_deg = 30.0;
    double temp_degc = 0.0;
    double odr_hz = 50.0;
    int window_n = 1;
    int axes = 0;
    std::string format = "table";
    std::string figures = "typ";
    int monte_carlo_draws = 0;
    unsigned long long seed = 1;
    hb::CalibrationModel calibration;
    bool temp_given = false;
    bool requirement_given = false;
};

constexpr const char* kBudgetFooter = R"(Modes (exactly one)
  --sensor NAME        the budget of one part: every error source of the note's Tables 1-2
                       and sections 4 and 6 with its 1-sigma and worst-case tilt error, the
                       RSS and worst-case totals uncalibrated and after each calibration step;
                       for IIS2ICLX and IIS3DHHC the note's own figures beside ours.
                       NAME is a database part or a part file PART.json (data/sensors/ shows
                       the format)
  --compare A,B,...    parts side by side (names or part files)
  --requirement DEG    the database's parts that meet DEG, ranked, with the calibration each
                       needs (--criterion worst|rss picks the total); a part without a
                       figure every budget needs follows the assessed parts as "cannot be
                       assessed"; † marks figures not verified against the datasheet
  --monte-carlo N      (with --sensor) draw N sensors from the datasheet distributions,
                       measure their tilt errors, compare with the budget

Every model behind the numbers is stated in the output's header, one line each; see
docs/error-budget.md. Defaults follow the note's tables: 30 deg, the part's upper operating
temperature, ODR 50 Hz, no averaging, as many axes as the part has.

Examples
  clino budget --sensor IIS2ICLX
  clino budget --sensor IIS3DHHC --angle 45 --temp 60 --format json
  clino budget --sensor IIS2ICLX --figures note   (the note's Table 2 inputs)
  clino budget --sensor IIS2ICLX --figures max    (the datasheet's max figures)
  clino budget --compare IIS2ICLX,IIS3DHHC --window 16
  clino budget --requirement 0.1 --temp 70
  clino budget --sensor IIS2ICLX --monte-carlo 20000)";

// Each draw simulates a log: a million take hours, and more would only exhaust memory.
constexpr int kMaxMonteCarloDraws = 1000000;

hb::Format parse_format(const std::string& f) {
    if (f == "csv") return hb::Format::csv;
    if (f == "json") return hb::Format::json;
    return hb::Format::table;
}

hb::Conditions conditions_of(const BudgetOptions& o) {
    hb::Conditions c;
    c.angle_deg = o.angle_deg;
    if (o.temp_given) c.temp_degc = o.temp_degc;
    c.odr_hz = o.odr_hz;
    c.window_n = o.window_n;
    if (o.axes != 0) c.estimator = static_cast<hb::Estimator>(o.axes);
    return c;
}

void run(const BudgetOptions& o) {
    const int modes = int(!o.sensor.empty()) + int(!o.compare.empty()) + int(o.requirement_given);
    if (modes != 1)
        throw host::UsageError("budget: give exactly one of --sensor, --compare, --requirement");
    if (o.monte_carlo_draws != 0 && o.sensor.empty())
        throw host::UsageError("budget: --monte-carlo needs --sensor");
    if (o.monte_carlo_draws > kMaxMonteCarloDraws)
        throw host::UsageError("--monte-carlo " + std::to_string(o.monte_carlo_draws) + ": at most " +
                               std::to_string(kMaxMonteCarloDraws) + " draws");
    host::CommandFiles files;
    if (host::names_part_file(o.sensor)) files.reads("--sensor", o.sensor);
    for (const std::string& name : o.compare)
        if (host::names_part_file(name)) files.reads("--compare", name);
    files.reads_folder("sensor database", host::default_sensor_dir(), ".json");
    files.writes("standard output", "-").check();
    const hb::FigureSet set = o.figures == "note" ? hb::FigureSet::note
                              : o.figures == "max" ? hb::FigureSet::max
                                                   : hb::FigureSet::typ;
    const std::vector<hb::SensorFigures> parts = hb::database_parts(set);
    const hb::Conditions c = conditions_of(o);
    const hb::Format format = parse_format(o.format);
    std::string out;
    if (!o.sensor.empty()) {
        const hb::Budget b = hb::compute_budget(hb::resolve_part(parts, o.sensor, set), c, o.calibration);
        if (o.monte_carlo_draws != 0)
            out = hb::render_monte_carlo(b, hb::run_monte_carlo(b, o.monte_carlo_draws, o.seed), format);
        else
            out = hb::render_budget(b, format);
    } else if (!o.compare.empty()) {
        std::vector<hb::Budget> budgets;
        for (const std::string& name : o.compare)
            budgets.push_back(hb::compute_budget(hb::resolve_part(parts, name, set), c, o.calibration));
        out = hb::render_comparison(budgets, format);
    } else {
        const hb::Criterion crit = o.criterion == "rss" ? hb::Criterion::rss : hb::Criterion::worst_case;
        out = hb::render_ranking(hb::rank_for_requirement(parts, o.requirement_deg, crit, c, o.calibration),
                                 o.requirement_deg, crit, c, format);
    }
    print(out);
}

}  // namespace

void register_budget(CLI::App& app) {
    auto o = std::make_shared<BudgetOptions>();
    CLI::App* cmd = app.add_subcommand("budget", "tilt error budget and sensor selection (the note's Tables 1-2, section 6)");
    cmd->footer(kBudgetFooter);
    cmd->add_option("--sensor", o->sensor, "part name from the sensor database, or a part file (PART.json)")->type_name("NAME");
    cmd->add_option("--compare", o->compare, "parts side by side, comma-separated")
        ->delimiter(',')
        ->type_name("A,B,...");
    cmd->add_option_function<double>(
           "--requirement",
           [o](double v) {
               o->requirement_deg = v;
               o->requirement_given = true;
           },
           "rank the database's parts that meet this tilt accuracy")
        ->type_name("DEG")
        ->check(finite_number());
    cmd->add_option("--criterion", o->criterion, "total a requirement is checked on: worst (default) or rss")
        ->check(CLI::IsMember({"worst", "rss"}));
    cmd->add_option("--angle", o->angle_deg, "tilt angle the errors are evaluated at (default 30)")
        ->type_name("DEG")
        ->check(finite_number());
    cmd->add_option_function<double>(
           "--temp",
           [o](double v) {
               o->temp_degc = v;
               o->temp_given = true;
           },
           "operating temperature; drift accumulates from 25 degC (default: the part's maximum)")
        ->type_name("DEGC")
        ->check(finite_number());
    cmd->add_option("--odr", o->odr_hz, "output data rate; noise bandwidth ODR/2 (default 50)")
        ->type_name("HZ")
        ->check(finite_number());
    cmd->add_option("--window", o->window_n, "n-sample mean after the sensor, noise / sqrt(n) (default 1)")
        ->type_name("N");
    cmd->add_option("--axes", o->axes, "estimator: 1 asin(X), 2 atan2(X, Y), 3 three-axis (default: the part's)")
        ->check(CLI::IsMember({1, 2, 3}));
    cmd->add_option("--format", o->format, "table (default), csv or json")
        ->check(CLI::IsMember({"table", "csv", "json"}));
    cmd->add_option("--figures", o->figures,
                    "typ (default: typ, else max; 'datasheet' is the same), max (max, else typ: "
                    "such lines are marked) or note (the note's Table 1/2 inputs where it quotes the part)")
        ->check(CLI::IsMember({"typ", "max", "note", "datasheet"}));
    cmd->add_option("--monte-carlo", o->monte_carlo_draws, "draw N sensors and check the budget (with --sensor)")
        ->type_name("N");
    cmd->add_option("--seed", o->seed, "Monte Carlo seed (default 1)")->check(non_negative_integer());
    cmd->add_option("--factory-residual", o->calibration.factory_residual_fraction,
                    "fraction of sensitivity, zero-g, cross-axis, misalignment left by factory calibration (default 0)")
        ->check(finite_number())
        ->check(CLI::Range(0.0, 1.0))
        ->type_name("F");
    cmd->add_option("--temp-residual", o->calibration.temperature_residual_fraction,
                    "fraction of the temperature terms left by temperature compensation (default 0.1)")
        ->check(finite_number())
        ->check(CLI::Range(0.0, 1.0))
        ->type_name("F");
    cmd->add_option("--runtime-residual", o->calibration.runtime_residual_fraction,
                    "fraction of the life terms left by runtime calibration (default 0.1)")
        ->check(finite_number())
        ->check(CLI::Range(0.0, 1.0))
        ->type_name("F");
    cmd->callback([o]() { run(*o); });
}

}  // namespace clino::app
