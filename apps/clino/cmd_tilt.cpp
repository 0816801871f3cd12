// clino tilt: accelerometer CSV in, angles out (clino::host::run_tilt_csv does the work).
#include <cstdio>
#include <memory>

#include "clino/host/calib/calibration_json.hpp"
#include "clino/host/io/command_files.hpp"
#include "clino/host/tilt/tilt_csv.hpp"
#include "column_options.hpp"
#include "commands.hpp"
#include "flag_numbers.hpp"
#include "messages.hpp"

namespace clino::app {

namespace {

constexpr const char* kTiltFooter = R"(Input
  A CSV file with a header row; column names end in their unit:
    acceleration _g _mg _mps2 (1 g = 9.80665 m/s^2), time _s _ms _us, temperature _degc.
  Read by default: time_*, acc_x_*, acc_y_*, acc_z_* (optional), temp_degc (optional);
  other columns are ignored. Without acc_z the sensor has two axes, and the vertical
  component is taken as z = +sqrt(1 - x^2 - y^2): the sensor is assumed upright (z up), since
  two axes cannot tell up from down; when noise gives x^2 + y^2 > 1, (x, y) is normalised and
  z = 0. An empty field or nan marks a row invalid; a malformed row (wrong number of fields,
  text that is not a number) stops the command with FILE:LINE: reason and exit status 2.

Output, one row per input row
  time_s     the input time (or row index / --odr without a time column)
  theta_deg  X axis vs the horizontal plane, eq. 4, [-90, 90]
  psi_deg    Y axis vs the horizontal plane, eq. 5, [-90, 90]
  phi_deg    XY plane vs the horizontal plane, eq. 6, [0, 90]
  tilt_deg   angle between the z axis and the upward vertical, [0, 180]
  pitch_deg  eq. 8, asin(X), [-90, 90];  roll_deg  eq. 8, atan2(Y, Z), (-180, 180]
  plane_deg  single-plane angle atan2(X, Y), [0, 360)
  up_x,up_y,up_z  unit upward vertical in the (zeroed) device frame
  err_deg    estimated 1-sigma noise of theta_deg (measured noise, filter, geometry);
             empty until the input noise has been measured; the noise is measured on
             still rows (flag 4 rows left out, outliers clipped)
  flags      sum of: 1 invalid input (NaN/empty/inf), 2 saturated (--full-scale),
             4 motion, 8 settling (filter or noise estimate not yet full),
             16 no estimate yet, 32 zeroed (angles relative to --zero-first)
  Values have 7 significant digits. Rows with flag 1 or 16 have empty angle, up and
  err_deg fields (the flags say why); the filter state is kept across invalid rows.
  With -o the output goes to a temporary file in the same folder, renamed when complete:
  a failed run leaves no file behind; -o naming the input file is refused.

Examples
  clino tilt log.csv -o angles.csv
  clino tilt - --acc-cols ax,ay,az --acc-unit mg --time-col t --time-unit ms < log.csv
  clino tilt log.csv --lowpass 0.5 --zero-first 10 --orientation seu)";

}  // namespace

void register_tilt(CLI::App& app) {
    auto opts = std::make_shared<host::TiltCsvOptions>();
    auto verbose = std::make_shared<bool>(false);
    auto cal_file = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("tilt", "tilt angles from an accelerometer CSV (static inclinometer)");
    cmd->footer(kTiltFooter);
    cmd->add_option("input", opts->input, "input CSV file, or - for standard input")->required();
    cmd->add_option("-o,--output", opts->output, "output CSV file (default: standard output)")->type_name("FILE");
    CLI::Option* window = cmd->add_option("--window", opts->window_samples,
                                          "moving-average filter over N samples, 1..64 (default 16)")
                              ->type_name("N");
    CLI::Option* lowpass =
        cmd->add_option("--lowpass", opts->lowpass_hz, "first-order low-pass filter with this cut-off instead")
            ->type_name("HZ")
            ->check(finite_number());
    window->excludes(lowpass);
    cmd->add_option("--odr", opts->odr_hz,
                    "sample rate (default: 1 / the median time step of the first 4096 rows)")
        ->type_name("HZ")
        ->check(finite_number());
    cmd->add_option("--orientation", opts->orientation,
                    "mounting, sensor to device frame: where sensor x, y, z point as e/w/n/s/u/d letters "
                    "(enu = as is, seu, ...) or signed axes feeding device x, y, z (+y-x+z)")
        ->type_name("STR");
    cmd->add_option("--zero-first", opts->zero_first_s,
                    "tare: the mean of the first S seconds of valid samples (round(S x rate) samples) becomes "
                    "zero; angles from then on are relative (flag 32)")
        ->type_name("S")
        ->check(finite_number());
    cmd->add_option("--axes", opts->columns.acc_axes, "2 or 3: force the axis count (2 ignores acc_z)")
        ->check(CLI::IsMember({2, 3}))
        ->type_name("N");
    cmd->add_option("--full-scale", opts->full_scale_g,
                    "sensor full scale; an axis at 98 % of it sets flag 2 (default 0: no check)")
        ->type_name("G")
        ->check(finite_number());
    cmd->add_option("--motion-g", opts->motion_magnitude_g,
                    "three axes: flag 4 when | |a| - 1 g | exceeds this (default 0.05; 0 off)")
        ->type_name("G")
        ->check(finite_number());
    cmd->add_option("--motion-std-g", opts->motion_std_g,
                    "flag 4 when the scatter over 0.2 s exceeds this (default 0.005; 0 off)")
        ->type_name("G")
        ->check(finite_number());
    cmd->add_option("--cal", *cal_file, "calibration file from `clino calibrate` (offset, matrix, temperature model, "
                                        "alignment, zero reference), applied to every sample")
        ->type_name("FILE");
    cmd->add_flag("--float", opts->single_precision,
                  "compute in single precision, as the embedded build does (default: double)");
    cmd->add_flag("-v,--verbose", *verbose, "print a summary line on standard error");
    add_column_options(*cmd, opts->columns, false);

    cmd->callback([opts, verbose, lowpass, cal_file] {
        host::CommandFiles().reads("input", opts->input).reads("--cal", *cal_file).writes("-o", opts->output).check();
        if (lowpass->count() > 0) opts->filter = FilterKind::kLowPass;
        if (!cal_file->empty()) {
            const host::calib::Calibration c = host::calib::read_calibration_file(*cal_file);
            opts->calibration = c.model;
            opts->calibration_axes = c.axes;
        }
        opts->warn = warn;
        const host::TiltCsvSummary s = host::run_tilt_csv(*opts);
        if (*verbose)
            std::fprintf(stderr, "clino: %ld rows (%ld invalid), %d axes, %.6g Hz%s%s\n", s.rows, s.invalid_rows,
                         s.axes, s.sample_rate_hz, s.rate_from_time ? " from the time column" : " (--odr)",
                         s.zeroed ? ", zeroed" : "");
    });
}

}  // namespace clino::app
