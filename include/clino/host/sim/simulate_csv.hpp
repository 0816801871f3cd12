// `clino simulate`: a named part on a named profile, written as CSV in the project's column
// convention (measurements, then the truth). The command-line layer only fills the options.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clino/host/sim/parts.hpp"
#include "clino/host/sim/profiles.hpp"

namespace clino::host::sim {

// The speed input a vehicle's odometer, wheel-speed sensor or GNSS gives (profiles with a
// vehicle): the true forward speed times the slip factor plus white noise, at its own rate.
struct SpeedWindow {
    double start_s = 0.0;
    double duration_s = 0.0;
    double factor = 1.0;  // slips: the reading is the true speed times this
};
struct SpeedSensorOptions {
    double noise_mps = 0.1;              // 1 sigma per reading
    std::optional<double> rate_hz;       // readings per second, at most the ODR; empty: 20 Hz (the ODR if lower)
    std::vector<SpeedWindow> dropouts;   // no reading within these windows
    std::vector<SpeedWindow> slips;      // wheel slip: the reading scaled by factor
};

struct SimulateOptions {
    std::string sensor = "ideal";
    std::string profile = "static";
    ProfileParams params{};
    std::optional<double> odr_hz;          // empty: the part's ODR
    std::optional<double> bandwidth_hz;    // empty: the part's anti-alias cut-off
    std::optional<double> full_scale_g;    // one of the part's ranges; empty: the smallest >= 2 g
    std::optional<double> gyro_full_scale_dps;  // empty: the smallest >= 250 dps
    bool draw = false;                     // a part drawn from the spread (seeded)
    double life_fraction = 0.0;            // share of the lifetime drifts applied
    std::uint64_t seed = 1;
    int oversampling = 0;                  // 0: automatic
    SpeedSensorOptions speed{};            // the speed columns of a vehicle profile
    std::string output = "-";              // path or "-" (standard output)
};

struct SimulateSummary {
    long rows = 0;
    double odr_hz = 0.0;
    int oversampling = 1;
    std::string sensor_description;
    std::vector<std::string> missing;      // figures the part does not give
    std::vector<std::string> notes;        // how figures were read, ranges chosen
    std::vector<std::string> warnings;     // e.g. temperatures outside the part's operating range
    std::vector<std::string> columns;
};

// The sensor models the options select (the part at the ODR, with the overrides).
SensorSet resolve_sensors(const SimulateOptions& options);

// The column names for a part, in output order.
std::vector<std::string> simulate_columns(const SensorSet& sensors, bool vehicle = false);

// The most rows one run writes (duration x ODR): a guard against a mistyped --duration or --odr.
inline constexpr double kMaxSimulatedRows = 1e9;

// Writes the whole record. Throws UsageError / InputError (also for more than
// kMaxSimulatedRows rows, before anything is written); a named output file appears only when
// the run succeeds.
SimulateSummary run_simulate(const SimulateOptions& options);

}  // namespace clino::host::sim
