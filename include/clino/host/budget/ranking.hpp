// Sensor selection (the note's section 6): which parts meet a tilt-accuracy requirement, and
// with how much calibration.
#pragma once

#include <string>
#include <vector>

#include "clino/host/budget/budget.hpp"

namespace clino::host::budget {

// Which total a requirement is checked against.
enum class Criterion { worst_case, rss };

struct Ranked {
    std::string part;
    bool meets = false;             // only ever true for an assessed part
    CalStep needs = CalStep::none;  // the first step whose total meets the requirement
    double total_deg = 0.0;         // that step's total (or, when it never meets, the best);
                                    // 0 and not printed for a part that cannot be assessed
    std::vector<Source> missing;    // figures the part does not give: its total is optimistic
    std::vector<Source> missing_required;  // of kRequiredSources (budget.hpp): not assessed
    bool complete = true;           // has every required figure (missing_required is empty)
    std::vector<Source> unverified; // its lines whose figures are not verified (figures.hpp)
    std::string reason;             // why it is not ranked ("2 axes", "outside -40..85 °C")

    // Has a budget the requirement can be checked on: applicable and complete.
    bool assessed() const { return reason.empty() && complete; }
};

// Parts that meet the requirement first: least calibration, then smallest total; then the
// assessed parts that do not meet it, by their best total; then the parts that cannot be
// assessed (a required figure missing: never said to meet, whatever their partial total);
// parts the conditions do not apply to last. Conditions as for compute_budget (an empty
// temperature means each part's upper operating temperature).
std::vector<Ranked> rank_for_requirement(const std::vector<SensorFigures>& parts,
                                         double requirement_deg, Criterion criterion,
                                         const Conditions& conditions,
                                         const CalibrationModel& calibration = {});

}  // namespace clino::host::budget
