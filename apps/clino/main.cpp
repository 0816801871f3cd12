// clino — the command-line program. Thin: parsing and messages here, work in clino::host.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "messages.hpp"
#include "standard_streams.hpp"
#include "clino/host/errors.hpp"
#include "clino/host/io/printable.hpp"
#include "clino/version.hpp"

namespace {

int run(int argc, char** argv) {
    CLI::App app{"clino — precision tilt sensing with MEMS accelerometers and IMUs"};
    app.set_version_flag("--version", std::string("clino ") + clino::kVersion);
    app.require_subcommand(1);
    app.failure_message(clino::app::one_line_failure);
    clino::app::register_tilt(app);
    clino::app::register_demo(app);
    clino::app::register_budget(app);
    clino::app::register_noise(app);
    clino::app::register_simulate(app);
    clino::app::register_fuse(app);
    clino::app::register_calibrate(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version exit 0; every usage error exits 2, like every input error.
        return app.exit(e) == 0 ? 0 : 2;
    } catch (const clino::host::InputError& e) {
        return clino::app::report(e);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "clino: %s\n", clino::host::printable(e.what()).c_str());
        return 2;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    clino::app::hold_closed_standard_descriptors();
    const int status = run(argc, argv);
    // A report that did not reach standard output is a failure, whatever the command did.
    const int output = clino::app::finish_standard_output(status != 0);
    return status != 0 ? status : output;
}
