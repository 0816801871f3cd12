// clino demo: the static inclinometer on a simulated two-axis part, truth beside estimate.
#include <fmt/format.h>

#include <memory>

#include "clino/host/demo/tilt_demo.hpp"
#include "clino/host/io/command_files.hpp"
#include "clino/host/io/csv_writer.hpp"
#include "clino/host/io/output_file.hpp"
#include "commands.hpp"
#include "flag_numbers.hpp"

namespace clino::app {

namespace {

struct DemoFlags {
    host::TiltDemoConfig config{};
    double noise_ug = 15.0;
    double offset_mg = 0.0;
    double sensitivity_pct = 0.0;
    std::string save;
};

void print_report(const DemoFlags& f, const host::TiltDemoReport& r) {
    const host::TiltDemoConfig& c = f.config;
    fmt::print("clino demo: the static inclinometer on a simulated two-axis accelerometer\n");
    fmt::print("  sensor   IIS2ICLX-like, 2 axes, ODR {:g} Hz, noise {:g} ug/sqrt(Hz) -> {:.1f} ug per sample "
               "(ND sqrt(ODR/2)), offset {:g} mg on X, sensitivity error {:g} % on X, seed {}\n",
               c.sensor.odr_hz, f.noise_ug, r.noise_sigma_g * 1e6, f.offset_mg, f.sensitivity_pct, c.seed);
    fmt::print("  motion   XY plane vertical (X = sin a, Y = cos a), turned 0 -> 60 deg in 15 deg ramps at 1 deg/s "
               "with 12 s rests, {:g} s\n",
               c.motion.duration_s());
    fmt::print("  estimate StaticInclinometer<double>, moving average of {} samples -> {:.1f} ug\n\n",
               c.window_samples, r.filtered_sigma_g * 1e6);
    fmt::print("  time_s  true_deg  theta_deg  theta_err   plane_deg  plane_err   err_deg  flags  phase\n");
    for (const host::TiltDemoPoint& p : r.table) {
        double plane_err = p.plane_deg - p.true_deg;
        plane_err -= 360.0 * std::round(plane_err / 360.0);
        fmt::print("  {:6.2f}  {:8.3f}  {:9.4f}  {:+9.4f}  {:10.4f}  {:+9.4f}  {:8.5f}  {:5}  {}\n", p.time_s,
                   p.true_deg, p.theta_deg, p.theta_deg - p.true_deg, p.plane_deg, plane_err, p.err_deg, p.flags,
                   p.rest ? "rest" : "ramp");
    }
    fmt::print("\nerrors after the first {} samples (ramps include the filter's lag of {:.2f} s)\n",
               c.window_samples, 0.5 * (c.window_samples - 1) / c.sensor.odr_hz);
    fmt::print("  theta (eq. 4, asin X)      RMS {:.4f} deg  max {:.4f} deg;  rests only: RMS {:.5f} deg\n",
               r.theta_rms_deg, r.theta_max_deg, r.rest_theta_rms_deg);
    fmt::print("  plane (eq. 3c, atan2 X Y)  RMS {:.4f} deg  max {:.4f} deg;  rests only: RMS {:.5f} deg\n",
               r.plane_rms_deg, r.plane_max_deg, r.rest_plane_rms_deg);
    fmt::print("\nrests: measured scatter vs the inclinometer's err_deg, the noise model and the error budget (deg)\n");
    fmt::print("  true_deg  samples  theta_bias  theta_scatter  mean_err_deg  model_theta  budget_theta  plane_scatter"
               "  model_plane  budget_plane\n");
    for (const host::TiltDemoRest& s : r.rests)
        fmt::print("  {:8.1f}  {:7}  {:+10.5f}  {:13.5f}  {:12.5f}  {:11.5f}  {:12.5f}  {:13.5f}  {:11.5f}  {:12.5f}\n",
                   s.true_deg, s.samples, s.theta_mean_error_deg, s.theta_scatter_deg, s.mean_err_deg,
                   s.predicted_theta_deg, s.budget_theta_deg, s.plane_scatter_deg, s.predicted_plane_deg,
                   s.budget_plane_deg);
    fmt::print("  (model: theta {:.1f} ug / cos(a) / 1 g, the asin form's loss of sensitivity; plane {:.1f} ug / 1 g "
               "at every angle)\n",
               r.filtered_sigma_g * 1e6, r.filtered_sigma_g * 1e6);
    // The budget quotes eq. 13, a first-order roll-off; the simulation is white up to ODR/2.
    fmt::print("  (budget: the noise term of clino budget, ND sqrt(1.6 BW) / sqrt({}) = {:.1f} ug (eq. 13), "
               "sqrt(1.6) = 1.26x the simulated noise)\n",
               c.window_samples, r.budget_noise_g * 1e6);
}

}  // namespace

void register_demo(CLI::App& app) {
    auto f = std::make_shared<DemoFlags>();
    CLI::App* cmd = app.add_subcommand("demo", "the static inclinometer on simulated data: true vs estimated angles");
    cmd->footer(
        "Simulates a two-axis IIS2ICLX-like accelerometer (white noise of one-sided density ND, sigma =\n"
        "ND sqrt(ODR/2); no offset or sensitivity error unless asked for) whose XY plane stands vertical on a\n"
        "platform turning 0 -> 60 deg, runs the static inclinometer on it and prints a table of true vs\n"
        "estimated angles, the RMS and maximum errors, and the measured scatter during rests beside the\n"
        "inclinometer's own estimate err_deg. Deterministic for a given --seed.");
    cmd->add_option("--seed", f->config.seed, "random seed of the noise (default 1)")
        ->check(non_negative_integer());
    cmd->add_option("--noise-density", f->noise_ug, "noise density, ug/sqrt(Hz) (default 15)")
        ->type_name("UG")
        ->check(finite_number());
    cmd->add_option("--odr", f->config.sensor.odr_hz, "output data rate, Hz (default 50)")
        ->type_name("HZ")
        ->check(finite_number());
    cmd->add_option("--offset-mg", f->offset_mg, "zero-g offset of the X axis, mg (default 0)")
        ->type_name("MG")
        ->check(finite_number());
    cmd->add_option("--sensitivity-error", f->sensitivity_pct, "sensitivity error of the X axis, % (default 0)")
        ->type_name("PCT")
        ->check(finite_number());
    cmd->add_option("--window", f->config.window_samples, "moving average of the inclinometer, samples (default 16)")
        ->type_name("N");
    cmd->add_option("--rows", f->config.table_rows, "time points in the table (default 16)")->type_name("N");
    cmd->add_option("--save", f->save, "also write the simulated log as CSV (time_s, acc_x_g, acc_y_g, true_deg)")
        ->type_name("FILE");
    cmd->callback([f] {
        host::CommandFiles().writes("--save", f->save).writes("standard output", "-").check();
        f->config.sensor.noise_density_g_per_rthz = f->noise_ug * 1e-6;
        f->config.sensor.offset_g.x = f->offset_mg * 1e-3;
        f->config.sensor.sensitivity_error.x = f->sensitivity_pct * 1e-2;
        if (f->save.empty()) {
            print_report(*f, host::run_tilt_demo(f->config));
            return;
        }
        // The log the demo runs on, for `clino tilt`: written from the same samples.
        host::OutputFile file(f->save);
        host::CsvWriter out(file);
        out.header({"time_s", "acc_x_g", "acc_y_g", "true_deg"});
        f->config.on_sample = [&out](double t, const Vec3<double>& a, double true_deg) {
            out.number(t, 15);
            out.number(a.x, 9);
            out.number(a.y, 9);
            out.number(true_deg, 9);
            out.end_row();
        };
        const host::TiltDemoReport report = host::run_tilt_demo(f->config);
        out.finish();
        print_report(*f, report);
    });
}

}  // namespace clino::app
