#include "clino/host/budget/ranking.hpp"

#include <algorithm>
#include <tuple>
#include <fmt/format.h>

#include "clino/host/errors.hpp"

namespace clino::host::budget {

std::vector<Ranked> rank_for_requirement(const std::vector<SensorFigures>& parts,
                                         double requirement_deg, Criterion criterion,
                                         const Conditions& conditions,
                                         const CalibrationModel& calibration) {
    if (!(requirement_deg > 0.0))
        throw UsageError(fmt::format("--requirement {} must be a positive angle in degrees",
                                     requirement_deg));
    std::vector<Ranked> out;
    for (const SensorFigures& part : parts) {
        Ranked r;
        r.part = part.part;
        Budget b;
        try {
            b = compute_budget(part, conditions, calibration);
        } catch (const UsageError& e) {
            r.reason = e.what();  // e.g. more axes asked for than the part has
            out.push_back(r);
            continue;
        }
        if (!b.op.temp_in_range) {
            r.reason = fmt::format("{} °C is outside its {}..{} °C", b.op.temp_degc,
                                   part.temp_min_degc, part.temp_max_degc);
            out.push_back(r);
            continue;
        }
        r.missing = b.missing;
        r.missing_required = b.missing_required;
        r.complete = b.assessed();
        for (const Term& t : b.terms)
            if (!t.verified) r.unverified.push_back(t.source);
        if (!r.complete) {
            // Its partial total says nothing about the part: no verdict, no total.
            out.push_back(r);
            continue;
        }
        double best = 0.0;
        for (CalStep step : kAllCalSteps) {
            const Totals& t = b.totals[std::size_t(step)];
            const double total = criterion == Criterion::rss ? t.rss_deg : t.worst_deg;
            if (step == CalStep::none || total < best) best = total;
            if (!r.meets && total <= requirement_deg) {
                r.meets = true;
                r.needs = step;
                r.total_deg = total;
            }
        }
        if (!r.meets) r.total_deg = best;
        out.push_back(r);
    }
    auto rank_key = [](const Ranked& r) {
        const int group = !r.reason.empty() ? 3 : !r.complete ? 2 : r.meets ? 0 : 1;
        return std::make_tuple(group, r.meets ? int(r.needs) : 0, r.total_deg, r.part);
    };
    std::stable_sort(out.begin(), out.end(),
                     [&](const Ranked& a, const Ranked& b) { return rank_key(a) < rank_key(b); });
    return out;
}

}  // namespace clino::host::budget
