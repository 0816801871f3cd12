// clino fuse: IMU CSV in, attitude (tilt) out (clino::host::run_fuse_csv does the work).
#include <cstdio>
#include <memory>

#include "clino/host/calib/calibration_json.hpp"
#include "clino/host/errors.hpp"
#include "clino/host/fusion/gyro_temperature_file.hpp"
#include "clino/host/io/command_files.hpp"
#include "clino/host/sensors/sensor_database.hpp"
#include "clino/host/fusion/fuse_csv.hpp"
#include "column_options.hpp"
#include "commands.hpp"
#include "flag_numbers.hpp"
#include "messages.hpp"
#include "standard_streams.hpp"

namespace clino::app {

namespace {

constexpr const char* kFuseFooter = R"(Input
  A CSV file with a header row; column names end in their unit:
    acceleration _g _mg _mps2, angular rate _rads _dps _mdps, time _s _ms _us, temperature _degc.
  Read by default: time_*, acc_x_* acc_y_* acc_z_*, gyr_x_* gyr_y_* gyr_z_*, temp_degc (optional),
  speed_mps (optional: a vehicle's forward speed along --speed-axis, at any rate; empty fields
  are rows without a speed); other columns are ignored (a BROAD trial file is read as it is). The time step comes from the
  time column; without one, give --odr. A row with an empty, nan or inf field is flagged and
  skipped (the estimate is held).

Output, one row per input row
  time_s              the input time (or row index / --odr)
  qw,qx,qy,qz         attitude, sensor -> Earth frame (z up), heading arbitrary, scalar first
  up_x,up_y,up_z      unit upward vertical in the sensor frame
  roll_deg,pitch_deg  atan2(up_y, up_z) and asin(up_x) (eq. 8)
  lin_x_g..lin_z_g    linear acceleration: calibrated reading minus gravity, sensor frame, g
  bias_x_dps..        gyro bias estimate, deg/s
  err_deg             predicted RMS tilt error (1 sigma of the tilt angle)
  flags               sum of: 1 invalid input (skipped), 2 accelerometer saturated,
                      4 gyro over-range, 8 rest, 16 external acceleration, 32 accelerometer
                      update rejected, 64 (re)initialised, 128 time gap, 256 no estimate yet,
                      512 speed reading rejected (slip)
  Values have 7 significant digits; rows with flag 256 have empty estimate fields.
  With -o the output goes to a temporary file renamed when complete.

Parameters
  --params FILE reads a JSON object {"name": value} (docs/fusion.md lists every name, unit,
  default and range); --set NAME=VALUE overrides one. --print-params writes the defaults.
  --sensor PART sets the parameters from the part's figures (noise densities, zero-rate level,
  bias instability, offset, sensitivity and cross-axis spread, full scales) and notes on
  standard error every figure the part lacks (its parameter keeps the default). Precedence:
  defaults < --sensor < --params < --set; a --cal file's offset_sigma_g and gain_sigma replace
  the offset, sensitivity and cross-axis figures in err_deg.

Examples
  clino fuse ../shared/data/broad/06_undisturbed_fast_rotation_A.csv -o attitude.csv
  clino fuse log.csv --offline -o smoothed.csv
  clino fuse log.csv --cal imu.cal.json -o attitude.csv
  clino fuse log.csv --sensor ism330dhcx -o attitude.csv
  clino fuse day1.csv --save-gyro-tempco gyro.json -o /dev/null; clino fuse day2.csv --gyro-tempco gyro.json
  clino fuse log.csv --set gyro_full_scale_dps=2000 --set acc_full_scale_g=16)";

}  // namespace

void register_fuse(CLI::App& app) {
    auto opts = std::make_shared<host::FuseCsvOptions>();
    auto verbose = std::make_shared<bool>(false);
    auto print_params = std::make_shared<bool>(false);
    auto cal_file = std::make_shared<std::string>();
    auto tempco_file = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("fuse", "tilt from an accelerometer + gyroscope CSV (dynamic inclinometer)");
    cmd->footer(kFuseFooter);
    opts->input.clear();  // required unless --print-params: checked in the callback
    cmd->add_option("input", opts->input, "input CSV file, or - for standard input");
    cmd->add_option("-o,--output", opts->output, "output CSV file (default: standard output)")->type_name("FILE");
    cmd->add_flag("--offline", opts->offline,
                  "forward filter and backward smoother over the whole file (non-causal, more accurate)");
    cmd->add_option("--sensor", opts->sensor,
                    "the part the log comes from: ideal, a part of the sensor database, or a part's .json file (as "
                    "clino simulate --sensor); its figures set the noise, bias, offset and full-scale parameters, "
                    "before --params and --set")
        ->type_name("PART");
    cmd->add_option("--params", opts->params_path, "parameter file (JSON object of name: value)")->type_name("FILE");
    cmd->add_option("--set", opts->set, "one parameter, NAME=VALUE (repeatable; after --params)")->type_name("NAME=VALUE");
    cmd->add_flag("--print-params", *print_params, "print the parameters in effect as JSON and exit");
    cmd->add_option("--cal", *cal_file,
                    "accelerometer calibration file from `clino calibrate` (offset, matrix, temperature model), "
                    "applied to every sample in the sensor frame")
        ->type_name("FILE");
    cmd->add_option("--gyro-tempco", *tempco_file,
                    "gyro bias-vs-temperature model (JSON, as --save-gyro-tempco writes): the bias starts at it and "
                    "follows its slope")
        ->type_name("FILE");
    cmd->add_option("--save-gyro-tempco", opts->save_gyro_temperature,
                    "at the end, write the bias-vs-temperature model learned online (needs temp_degc; online only)")
        ->type_name("FILE");
    cmd->add_option("--odr", opts->odr_hz, "sample rate of a file without a time column")
        ->type_name("HZ")
        ->check(finite_number());
    cmd->add_flag("--float", opts->single_precision,
                  "compute in single precision, as the embedded build does (online only)");
    cmd->add_flag("-v,--verbose", *verbose, "print a summary line on standard error");
    add_column_options(*cmd, opts->columns, true);
    cmd->add_option_function<std::string>(
           "--speed-col", [opts](const std::string& name) { opts->columns.speed.names = {name}; },
           "forward-speed column for speed aiding, m/s unless --speed-unit (default: speed_mps when present; "
           "an empty field: no speed in that row)")
        ->type_name("NAME")
        ->group("Columns");
    cmd->add_option("--speed-unit", opts->columns.speed.unit, "unit of the speed column (mps, kmh)")
        ->type_name("UNIT")
        ->group("Columns");
    cmd->add_option("--speed-axis", opts->speed_axis,
                    "sensor axis the vehicle moves along, for the speed column: +x (default), -x, +y, -y, +z, -z")
        ->type_name("AXIS");

    cmd->callback([opts, verbose, print_params, cal_file, tempco_file] {
        opts->note = [](const std::string& n) { std::fprintf(stderr, "clino: note: %s\n", n.c_str()); };
        if (*print_params) {
            print(host::fusion_params_json(host::fuse_params(*opts)));
            return;
        }
        if (opts->input.empty()) throw host::UsageError("input is required (see --help)");
        host::CommandFiles files;
        files.reads("input", opts->input)
            .reads("--params", opts->params_path)
            .reads("--cal", *cal_file)
            .reads("--gyro-tempco", *tempco_file);
        if (host::names_part_file(opts->sensor)) files.reads("--sensor", opts->sensor);
        else if (!opts->sensor.empty() && opts->sensor != "ideal")
            files.reads_folder("sensor database", host::default_sensor_dir(), ".json");
        files.writes("-o", opts->output).writes("--save-gyro-tempco", opts->save_gyro_temperature).check();
        if (!cal_file->empty()) {
            const host::calib::Calibration c = host::calib::read_calibration_file(*cal_file);
            if (c.axes != 3)
                throw host::UsageError("--cal " + *cal_file + ": a two-axis calibration cannot calibrate a three-axis IMU");
            opts->calibration = c.model;
        }
        if (!tempco_file->empty()) opts->gyro_temperature = host::read_gyro_temperature_file(*tempco_file);
        opts->warn = warn;
        const host::FuseCsvSummary s = host::run_fuse_csv(*opts);
        if (*verbose)
            std::fprintf(stderr,
                         "clino: %ld rows (%ld invalid, %ld at rest, %ld re-initialisations)%s; final err %.3g deg, "
                         "bias %.3g %.3g %.3g deg/s\n",
                         s.rows, s.invalid_rows, s.rest_rows, s.reinitialised, opts->offline ? ", offline" : "",
                         s.final_tilt_sigma_deg, s.final_bias_dps.x, s.final_bias_dps.y, s.final_bias_dps.z);
    });
}

}  // namespace clino::app
