// The honesty of err_deg in simulation: a simulator profile with a part (`clino simulate
// --sensor PART [--draw] --seed S --profile P`), the dynamic inclinometer with the same part's
// parameters (`clino fuse --sensor PART`, online and offline), and the real tilt error beside
// the predicted one. The ctest check (tests/fusion) and the full table (bench/fusion_honesty)
// run it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "clino/host/fusion/fusion_params.hpp"

namespace clino::host {

struct SimHonestyCase {
    std::string profile = "static";
    std::string sensor = "ideal";  // as clino simulate --sensor and clino fuse --sensor
    bool draw = false;             // a part drawn from the spread (clino simulate --draw)
    std::uint64_t seed = 1;
    double duration_s = 0;         // 0: the profile's
    double settle_s = 5;           // rows before this are not scored (the start from one sample)
    std::vector<std::string> set;  // NAME=VALUE after the part's parameters (clino fuse --set)
};

// Sums over the scored rows, so that runs pool (several seeds of a drawn part).
struct SimHonesty {
    double real_sq_deg2 = 0;       // sum of the squared real tilt error
    double predicted_sq_deg2 = 0;  // sum of the squared err_deg
    long rows = 0;
    double real_max_deg = 0;

    double real_rms_deg() const;
    double predicted_rms_deg() const;
    double ratio() const { return real_rms_deg() / predicted_rms_deg(); }  // real / predicted
    SimHonesty& operator+=(const SimHonesty& o);
};

struct SimHonestyResult {
    SimHonesty online, offline;
    // Per row, for figures: time, real error and err_deg of the online filter (deg).
    std::vector<double> time_s, real_deg, predicted_deg;
};

// Simulates the case and runs the filter on it (offline too when `offline`). Throws as
// clino simulate and clino fuse do for a bad part, profile or parameter.
SimHonestyResult run_sim_honesty(const SimHonestyCase& c, bool offline = true, bool keep_rows = false);

}  // namespace clino::host
