// `clino fuse --sensor PART`: the dynamic inclinometer's parameters from a part's datasheet
// figures (a database part, a part file, or "ideal"), so that err_deg can be honest about the
// part (docs/fusion.md, "Parameters from the part"). Each figure maps by its physics: a typical
// value is the 1 sigma of the spread over parts (the simulator's reading, host/sim/parts.hpp),
// noise densities are noise densities, the zero-rate level is the initial bias uncertainty, the
// bias instability becomes the bias walk that matches its Allan deviation at 100 s. A figure the
// part does not give leaves its parameter at the value it had, with a note.
#pragma once

#include <string>
#include <vector>

#include "clino/host/fusion/fusion_params.hpp"
#include "clino/host/sim/parts.hpp"

namespace clino::host {

struct PartFusionParams {
    FusionParams params;
    std::string description;         // the part, one line
    std::vector<std::string> notes;  // figures the part lacks (parameter kept) and choices made
};

// The parameters for a part's figures, starting from `base`.
PartFusionParams fusion_params_from_figures(const sim::PartFigures& part, const FusionParams& base);

// The ideal part of `clino simulate --sensor ideal`: no offset, sensitivity or cross-axis
// error, noise far below any MEMS part, no bias, no full scale; its readings are one period
// late like any digital part's (the simulator's convention), so gyro_delay_periods stays.
PartFusionParams ideal_fusion_params(const FusionParams& base);

// By name, as `clino simulate --sensor` takes it: "ideal", a database part (case-insensitive)
// or the path of a part's .json file. Throws the simulator's UsageError / InputError.
PartFusionParams fusion_params_for_part(const std::string& name, const FusionParams& base);

}  // namespace clino::host
