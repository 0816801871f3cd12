// clino simulate: a named part on a named motion profile, measurements and truth as CSV
// (clino::host::sim::run_simulate does the work).
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clino/host/errors.hpp"
#include "clino/host/io/command_files.hpp"
#include "clino/host/sensors/sensor_database.hpp"
#include "clino/host/sim/profiles.hpp"
#include "clino/host/sim/sensor_lookup.hpp"
#include "clino/host/sim/simulate_csv.hpp"
#include "commands.hpp"
#include "flag_numbers.hpp"
#include "messages.hpp"

namespace clino::app {

namespace {

constexpr const char* kSimulateFooter = R"(Output, one row per sample at t = k / ODR
  time_s                      sample time
  acc_x_g, acc_y_g[, acc_z_g] the accelerometer (no z column for a two-axis part)
  gyr_x_dps, gyr_y_dps, gyr_z_dps   the gyroscope, deg/s (parts with one)
  temp_degc                   the temperature sensor
  true_qw..true_qz            orientation, sensor -> Earth (z up), Hamilton, scalar first
  true_up_x..true_up_z        the upward vertical in the sensor frame (unit)
  true_theta_deg, true_psi_deg, true_phi_deg, true_tilt_deg, true_pitch_deg, true_roll_deg,
  true_plane_deg              the angles of docs/conventions.md from the true up vector
  true_gyr_x_dps..            the true angular rate (sensor frame)
  true_lin_x_g..              the true non-gravity specific force: external, centripetal and
                              vibration acceleration (sensor frame); acc truth = up + lin
  true_temp_degc              the die temperature
  moving                      1 when rotating or accelerated, 0 at rest
  The truth is at the sample instant; the readings pass the part's anti-alias low-pass, so
  they lag it by the filter's delay.

Profiles (the flags each one reads; defaults in brackets)
  static               --pitch [0] --roll [0], 60 s
  sweep                base pose [--roll 90: XY plane vertical]; about --axis [z] from 0 to
                       --angle [90] and back at --rate-dps [1], in --steps [1] ramps, --rest-s [10]
  rolling4             base [--roll 90]; 0/90/180/270 deg about --axis [z]; --rest-s [10],
                       smooth turns of peak --rate-dps [30]
  six_position         +z, +x, -z, -x, +y, -y up; --rest-s [10], --rate-dps [30]
  random_rests         random orientations with tilt <= --max-tilt [180], --rest-s [5],
                       --rate-dps [30], 300 s
  vibration_sine       base pose; sine of --vib-g-rms [2.5] per axis at --vib-hz [60] on
                       --vib-axes [xyz] (phases 0/120/240 deg), 60 s
  vibration_broadband  base pose; random vibration, --vib-g-rms [2.5] per axis in
                       --vib-lo-hz [50] .. --vib-hi-hz [2000], 60 s
  vehicle              mount pose from --pitch/--roll; drives with --max-speed [25 m/s],
                       --max-accel [3 m/s^2] (forward and lateral), 600 s
  rotations            smooth turns about random axes (or --axis, back and forth) of up to
                       --angle [90] at peak --rate-dps [90], --rest-s [0], --lever-arm, 120 s
  temp_ramp            --temp-from [-40] -> --temp-to [85] at --temp-rate [1 degC/min],
                       --soak-s [600] at both ends
  temp_soak            --temp-levels [3] from --temp-from to --temp-to, --soak-s [1800] each
  temp_cycle           --temp [25] -> --temp-to -> --temp -> --temp-from -> --temp, --cycles [1],
                       --soak-s [600] at each
  Any profile: --vib-g-rms adds vibration (a sine with --vib-hz, else broadband); --temp sets
  a constant temperature [25], --temp-from with --temp-to a ramp over the record.
  --duration: the record's length; a sequence holds its last pose when the record is longer.

Sensors
  --sensor ideal is a perfect 3-axis accelerometer, gyroscope and temperature sensor
  [ODR 100 Hz]. Any other name is a part of the sensor database (data/sensors, or the folder
  $CLINO_SENSOR_DIR), or the path of one part's .json file. A part uses its typical figures:
  every per-axis error at its typical magnitude with signs +, -, + on x, y, z; --draw draws
  each from N(0, typ^2) with --seed. Its ODR is the listed one nearest 50 Hz (100 Hz when
  none is listed); figures it does not give are not simulated (-v lists them).
  --list prints the known sensors and profiles. The same --seed gives the same file.

Examples
  clino simulate --sensor iis2iclx --profile sweep --angle 60 -o sweep.csv
  clino simulate --sensor ism330dhcx --profile rotations --duration 600 --seed 7 -o rot.csv
  clino simulate --sensor iis2iclx --profile temp_ramp --draw --seed 3 -o ramp.csv)";

// Flags are read as text and converted here, so that a bad value is a one-line usage error
// (exit status 2) like every other error of the command.
struct SimulateFlags {
    host::sim::SimulateOptions options{};
    std::map<std::string, std::string> values;  // flag -> text as given
    std::string lever_arm;
    bool list = false;
    bool verbose = false;
};

void print_list() {
    fmt::print("sensors:\n");
    for (const std::string& n : host::sim::known_sensor_names()) fmt::print("  {}\n", n);
    fmt::print("profiles:\n");
    for (const host::sim::ProfileInfo& p : host::sim::profile_catalog()) fmt::print("  {:20} {}\n", p.name, p.summary);
}

void apply(SimulateFlags& f) {
    host::sim::SimulateOptions& o = f.options;
    host::sim::ProfileParams& p = o.params;
    for (const auto& [flag, text] : f.values)
        if (text.empty()) throw host::UsageError(flag + ": needs a value");
    auto has = [&f](const char* flag) { return f.values.count(flag) > 0; };
    auto num = [&f](const char* flag) { return flag_number(flag, f.values.at(flag)); };
    auto opt = [&](const char* flag, std::optional<double>& target) {
        if (has(flag)) target = num(flag);
    };
    auto val = [&](const char* flag, double& target) {
        if (has(flag)) target = num(flag);
    };
    auto count = [&](const char* flag, int& target) {
        if (!has(flag)) return;
        const long v = flag_integer(flag, f.values.at(flag));
        if (v < 1 || v > 1000000) throw host::UsageError(std::string(flag) + ": expected 1..1000000");
        target = static_cast<int>(v);
    };
    if (has("--sensor")) o.sensor = f.values.at("--sensor");
    if (has("--profile")) o.profile = f.values.at("--profile");
    if (has("--output")) o.output = f.values.at("--output");
    if (has("--lever-arm")) f.lever_arm = f.values.at("--lever-arm");
    if (has("--seed")) o.seed = flag_unsigned("--seed", f.values.at("--seed"));
    opt("--odr", o.odr_hz);
    opt("--bandwidth", o.bandwidth_hz);
    opt("--full-scale", o.full_scale_g);
    opt("--gyro-full-scale", o.gyro_full_scale_dps);
    val("--life", o.life_fraction);
    if (has("--oversample")) {
        const long v = flag_integer("--oversample", f.values.at("--oversample"));
        if (v < 0 || v > 4096) throw host::UsageError("--oversample: expected 0..4096");
        o.oversampling = static_cast<int>(v);
    }
    opt("--duration", p.duration_s);
    opt("--pitch", p.pitch_deg);
    opt("--roll", p.roll_deg);
    if (has("--axis")) {
        const std::string& a = f.values.at("--axis");
        if (a != "x" && a != "y" && a != "z") throw host::UsageError("--axis: expected x, y or z, got '" + a + "'");
        p.axis = a[0];
    }
    opt("--angle", p.angle_deg);
    count("--steps", p.steps);
    opt("--rate-dps", p.rate_dps);
    opt("--rest-s", p.rest_s);
    val("--max-tilt", p.max_tilt_deg);
    opt("--vib-g-rms", p.vib_g_rms);
    opt("--vib-hz", p.vib_hz);
    val("--vib-lo-hz", p.vib_lo_hz);
    val("--vib-hi-hz", p.vib_hi_hz);
    if (has("--vib-axes")) p.vib_axes = f.values.at("--vib-axes");
    val("--max-speed", p.max_speed_mps);
    val("--max-accel", p.max_accel_mps2);
    val("--temp", p.temp_degc);
    opt("--temp-from", p.temp_from_degc);
    opt("--temp-to", p.temp_to_degc);
    val("--temp-rate", p.temp_rate_degc_per_min);
    opt("--soak-s", p.soak_s);
    count("--temp-levels", p.temp_levels);
    count("--cycles", p.cycles);
    if (!f.lever_arm.empty()) {
        // "X,Y,Z" in metres.
        std::string rest = f.lever_arm;
        for (int i = 0; i < 3; ++i) {
            const std::size_t comma = rest.find(',');
            if ((i < 2) != (comma != std::string::npos))
                throw host::UsageError("--lever-arm: expected X,Y,Z in metres, got '" + f.lever_arm + "'");
            p.lever_arm_m[i] = flag_number("--lever-arm", rest.substr(0, comma));
            rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
        }
    }
}

}  // namespace

void register_simulate(CLI::App& app) {
    auto f = std::make_shared<SimulateFlags>();
    CLI::App* cmd = app.add_subcommand("simulate", "simulated sensor data with the truth: a part on a motion profile");
    cmd->footer(kSimulateFooter);
    cmd->allow_extras();  // unknown flags become our own one-line error below
    cmd->add_flag("--draw", f->options.draw, "draw a part from the datasheet spread with --seed (default: the typical part)");
    cmd->add_flag("--list", f->list, "print the known sensors and profiles, and exit");
    cmd->add_flag("-v,--verbose", f->verbose, "print a summary on standard error");

    struct Flag {
        const char* name;
        const char* type;
        const char* help;
    };
    static const Flag kFlags[] = {
        {"--sensor", "NAME", "part: ideal, a part of the sensor database, or a part's .json file (--list) [ideal]"},
        {"--profile", "NAME", "motion profile (below; --list) [static]"},
        {"-o,--output", "FILE", "output CSV file [standard output]"},
        {"--lever-arm", "X,Y,Z", "sensor position from the rotation centre, sensor frame, m [0,0,0]"},
        {"--duration", "S", "record length, s [the profile's]"},
        {"--odr", "HZ", "output data rate [the part's]"},
        {"--seed", "N", "random seed [1]"},
        {"--full-scale", "G", "accelerometer range, one of the part's [the smallest >= 2 g]"},
        {"--gyro-full-scale", "DPS", "gyroscope range, one of the part's [the smallest >= 250 dps]"},
        {"--bandwidth", "HZ", "anti-alias low-pass cut-off [the part's; ideal: ODR/2, none]"},
        {"--life", "F", "share of the lifetime offset/sensitivity changes applied, 0..1 [0: a new part]"},
        {"--oversample", "N", "internal steps per sample [0: automatic, 8 per period of the vibration]"},
        {"--pitch", "DEG", "base pose: pitch = asin(up_x) [per profile]"},
        {"--roll", "DEG", "base pose: roll = atan2(up_y, up_z) [per profile]"},
        {"--axis", "x|y|z", "sensor axis of sweeps, rolling4 and rotations"},
        {"--angle", "DEG", "sweep end angle; largest rotation"},
        {"--steps", "N", "sweep ramps [1]"},
        {"--rate-dps", "DPS", "sweep rate; peak rate of smooth turns"},
        {"--rest-s", "S", "rest length"},
        {"--max-tilt", "DEG", "random_rests: largest tilt of z from up [180]"},
        {"--vib-g-rms", "G", "vibration RMS per axis"},
        {"--vib-hz", "HZ", "sine vibration frequency [60]"},
        {"--vib-lo-hz", "HZ", "broadband vibration lower band edge [50]"},
        {"--vib-hi-hz", "HZ", "broadband vibration upper band edge [2000]"},
        {"--vib-axes", "AXES", "sensor axes that vibrate, e.g. z or xy [xyz]"},
        {"--max-speed", "MPS", "vehicle: top speed, m/s [25]"},
        {"--max-accel", "MPS2", "vehicle: largest forward/lateral acceleration, m/s^2 [3]"},
        {"--temp", "DEGC", "constant temperature; temp_cycle's middle [25]"},
        {"--temp-from", "DEGC", "temperature programme start [-40]"},
        {"--temp-to", "DEGC", "temperature programme end [85]"},
        {"--temp-rate", "DEGC/MIN", "temperature ramp rate [1]"},
        {"--soak-s", "S", "soak length of the temperature programmes"},
        {"--temp-levels", "N", "temp_soak: number of levels [3]"},
        {"--cycles", "N", "temp_cycle: number of cycles [1]"},
    };
    for (const Flag& flag : kFlags) {
        const std::string spelling = flag.name;
        const std::string name = spelling.substr(spelling.rfind(',') + 1);  // "--output" of "-o,--output"
        // expected(0, 1): a flag given without a value reaches apply() as "", which reports it
        // in the command's own one-line form.
        cmd->add_option_function<std::string>(
               spelling, [f, name](const std::string& v) { f->values[name] = v; }, flag.help)
            ->type_name(flag.type)
            ->expected(0, 1);
    }

    cmd->callback([f, cmd] {
        const std::vector<std::string> extra = cmd->remaining();
        if (!extra.empty()) throw host::UsageError("simulate: unknown option or argument '" + extra.front() + "'");
        if (f->list) {
            print_list();
            return;
        }
        apply(*f);
        host::CommandFiles files;
        const std::string& sensor = f->options.sensor;
        if (host::names_part_file(sensor)) files.reads("--sensor", sensor);
        else if (sensor != "ideal") files.reads_folder("sensor database", host::default_sensor_dir(), ".json");
        files.writes("-o", f->options.output).check();
        const host::sim::SimulateSummary s = host::sim::run_simulate(f->options);
        for (const std::string& w : s.warnings) warn(w);
        if (f->verbose) {
            std::string missing;
            for (const std::string& m : s.missing) missing += (missing.empty() ? "" : ", ") + m;
            say(fmt::format("{} rows at {:.6g} Hz ({} internal steps per sample), {}", s.rows, s.odr_hz,
                            s.oversampling, s.sensor_description));
            for (const std::string& note : s.notes) say("note: " + note);
            if (!missing.empty()) say("not simulated (no figure): " + missing);
        }
    });
}

}  // namespace clino::app
