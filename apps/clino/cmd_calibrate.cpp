// clino calibrate: calibration logs in, a report and a calibration file out
// (clino::host::calib::run_calibrate does the work).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>

#include "clino/host/errors.hpp"

#include "clino/host/calib/calibrate_command.hpp"
#include "clino/host/calib/calibration_json.hpp"
#include "clino/host/io/command_files.hpp"
#include "column_options.hpp"
#include "commands.hpp"
#include "flag_numbers.hpp"
#include "messages.hpp"
#include "standard_streams.hpp"

namespace clino::app {

namespace {

constexpr const char* kCalibrateFooter = R"(Methods
  rolling4   two axes, the XY plane vertical, rolled through 0, 90, 180, 270 deg: offset, gain
             and cross-coupling of x and y
  six        three axes, each axis up and down (+-x, +-y, +-z; repeats allowed, e.g. 24 positions):
             offset and the full 3x3 matrix (sensitivity, cross-axis, misalignment)
  ellipsoid  three axes, N free orientations: |M (r - b)| = 1 with --params 6 (diagonal), 9
             (symmetric) or 12 (full; positions on the device axes fix the rotation); default:
             12 when every position lies on a device axis, else 9 or 6 by an F-test
  temp2      eq. 11-12: two temperatures >= 10 degC apart; one fixed orientation (offset slope)
             or a rolling4 / six set at each temperature (offset and gain slopes)
  temppoly   offset polynomial of --order 1..3 (default: by an F-test) over a sweep or soak log;
             one fixed orientation (drift), or several orientations at several temperatures
             (absolute offset, matrix, offset and gain drift fitted together)
  align      three axes: the mounting rotation from positions with a device axis up
  zero       the zero reference (tare): the calibrated mean of one still log
  runtime    the run-time calibration of the core (offset and gain from still periods) over a
             usage log, starting from --base

Input
  CSV logs as for `clino tilt` (time_*, acc_x_*, acc_y_*[, acc_z_*], temp_degc). One continuous
  log per run is enough: the still positions are found automatically (a 1 s window's scatter
  below 3x the log's noise, at least --min-rest s after cutting --trim s at both ends), and
  samples far from a position's median are rejected. Several logs are pooled.

Output
  The report on standard output: the model, every parameter +- 1 sigma, the calibration,
  residuals before and after, one row per detected position (and per 5 degC band for the
  temperature methods), and what the data cannot determine. With -o the calibration file
  (JSON, docs/calibration.md), written to a temporary file and renamed when complete; an input
  is never overwritten. --base adds to an existing calibration: one file then holds the matrix
  model and the temperature model. When the data do not determine the model, a one-line
  reason and exit status 2.

Examples
  clino calibrate --method rolling4 roll.csv -o cal.json
  clino calibrate --method temppoly sweep.csv --base cal.json -o cal_temp.json
  clino tilt log.csv --cal cal_temp.json)";

// Numeric flags are read as text and converted here, so that a bad value is a one-line usage
// error with exit status 2 like every other error of the command.
struct CalibrateFlags {
    host::calib::CalibrateOptions options{};
    std::map<std::string, std::string> values;  // flag -> text as given
    bool quiet = false;
};

int to_choice(const std::string& flag, const std::string& text, std::initializer_list<int> allowed) {
    const double v = flag_number(flag, text);
    for (int a : allowed)
        if (v == a) return a;
    std::string list;
    for (int a : allowed) list += (list.empty() ? "" : ", ") + std::to_string(a);
    throw host::UsageError(flag + ": expected one of " + list + ", got '" + text + "'");
}

void apply(CalibrateFlags& f) {
    host::calib::CalibrateOptions& o = f.options;
    auto has = [&f](const char* flag) { return f.values.count(flag) > 0; };
    auto num = [&f](const char* flag) { return flag_number(flag, f.values.at(flag)); };
    auto positive = [&](const char* flag, double& target) {
        if (!has(flag)) return;
        target = num(flag);
        if (!(target > 0)) throw host::UsageError(std::string(flag) + ": must be positive");
    };
    auto non_negative = [&](const char* flag, double& target) {
        if (!has(flag)) return;
        target = num(flag);
        if (!(target >= 0)) throw host::UsageError(std::string(flag) + ": must not be negative");
    };
    bool known = false;
    for (const std::string& m : host::calib::calibration_methods()) known = known || m == o.fit.method;
    if (!known) {
        std::string list;
        for (const std::string& m : host::calib::calibration_methods()) list += (list.empty() ? "" : ", ") + m;
        throw host::UsageError("--method '" + o.fit.method + "': expected one of " + list);
    }
    if (has("--params")) o.fit.ellipsoid_parameters = to_choice("--params", f.values.at("--params"), {6, 9, 12});
    if (has("--order")) o.fit.temp_order = to_choice("--order", f.values.at("--order"), {1, 2, 3});
    if (has("--axes")) o.columns.acc_axes = to_choice("--axes", f.values.at("--axes"), {2, 3});
    if (has("--ref-temp")) o.fit.reference_temp_degc = num("--ref-temp");
    non_negative("--min-span", o.fit.min_temp_span_degc);
    positive("--min-rest", o.fit.segments.min_duration_s);
    non_negative("--trim", o.fit.segments.trim_s);
    positive("--still-window", o.fit.segments.window_s);
    positive("--still-factor", o.fit.segments.still_factor);
    positive("--tolerance", o.fit.position_tolerance_deg);
    positive("--odr", o.odr_hz);
}

}  // namespace

void register_calibrate(CLI::App& app) {
    auto flags = std::make_shared<CalibrateFlags>();
    host::calib::CalibrateOptions& opts = flags->options;
    CLI::App* cmd = app.add_subcommand("calibrate", "fit a calibration (offset, matrix, temperature model) from logs");
    cmd->footer(kCalibrateFooter);
    cmd->add_option("--method", opts.fit.method, "rolling4, six, ellipsoid, temp2, temppoly, align, zero or runtime")
        ->required()
        ->type_name("NAME");
    cmd->add_option("input", opts.inputs, "input CSV logs (- for standard input)")->required();
    cmd->add_option("-o,--output", opts.output, "calibration file to write (JSON; - for standard output)")->type_name("FILE");
    cmd->add_option("--base", opts.base, "calibration file to start from (kept where the method fits nothing)")
        ->type_name("FILE");
    auto value = [&](const char* flag, const char* help, const char* type) {
        const std::string key = std::string(flag).substr(0, std::string(flag).find(','));
        cmd->add_option_function<std::string>(
               flag, [flags, key](const std::string& v) { flags->values[key] = v; }, help)
            ->type_name(type);
    };
    value("--params", "ellipsoid: 6, 9 or 12 parameters (default: from the data)", "N");
    value("--order", "temppoly: polynomial order 1, 2 or 3 (default: by an F-test)", "N");
    value("--ref-temp",
          "temperature models: reference temperature (default: the base's fit temperature, else 25; temp2 with one "
          "orientation: T1)",
          "DEGC");
    value("--min-span", "temperature span the temperature methods need (default 10)", "DEGC");
    value("--min-rest", "shortest still period that counts as a position, after trimming (default 3)", "S");
    value("--trim", "cut from both ends of a still period (default 0.5)", "S");
    value("--still-window", "window of the stillness test (default 1)", "S");
    value("--still-factor", "still: window scatter below this multiple of the noise level (default 3)", "K");
    value("--tolerance", "a position within this of a nominal one (rolling angle, axis up) counts as it (default 15)",
          "DEG");
    value("--odr", "sample rate (default: 1 / the median time step)", "HZ");
    value("--axes", "2 or 3: force the axis count (2 ignores acc_z)", "N");
    cmd->add_flag("-q,--quiet", flags->quiet, "no report");
    add_column_options(*cmd, opts.columns, false);

    cmd->callback([flags] {
        apply(*flags);
        host::calib::CalibrateOptions& o = flags->options;
        host::CommandFiles files;
        for (const std::string& in : o.inputs) files.reads("input", in);
        files.reads("--base", o.base).writes("-o", o.output);
        if (!flags->quiet && o.output != "-") files.writes("standard output", "-");  // the report
        files.check();
        o.fit.warn = warn;
        // The file is written after the report has reached standard output: a report that
        // cannot be written fails the command before it leaves a calibration behind.
        const std::string output = o.output;
        o.output.clear();
        const host::calib::CalibrateOutcome out = host::calib::run_calibrate(o);
        o.output = output;
        if (!flags->quiet) {
            // The report goes where the calibration file does not.
            if (output == "-") std::fputs(out.report.c_str(), stderr);
            else print(out.report);
        }
        if (!output.empty()) host::calib::write_calibration_file(out.result.calibration, output);
    });
}

}  // namespace clino::app
