#include "clino/host/budget/budget.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "clino/scalar_traits.hpp"

namespace clino::host::budget {

int parameter_count(Shape shape) {
    switch (shape) {
        case Shape::gain:
        case Shape::offset: return 3;
        case Shape::coupling: return 6;
        case Shape::rotation:
        case Shape::cubic: return 1;
    }
    return 0;
}

Deviation deviation_from(Shape shape, const double* p) {
    Deviation d;
    switch (shape) {
        case Shape::gain: d.gain_error = {p[0], p[1], p[2]}; break;
        case Shape::offset: d.offset_g = {p[0], p[1], p[2]}; break;
        case Shape::coupling: {
            int k = 0;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    if (i != j) d.coupling.m[i][j] = p[k++];
            break;
        }
        case Shape::rotation: d.misalignment_rad = p[0]; break;
        case Shape::cubic: d.cubic_residual_k3_per_g2 = p[0]; break;
    }
    return d;
}

TermValue evaluate_term(Shape shape, double magnitude, Estimator estimator, double phi_rad) {
    const int n = parameter_count(shape);
    const unsigned combos = 1u << unsigned(n);
    double sum = 0.0, sum_sq = 0.0, worst = 0.0;
    double p[6] = {};
    for (unsigned bits = 0; bits < combos; ++bits) {
        for (int i = 0; i < n; ++i) p[i] = ((bits >> unsigned(i)) & 1u) != 0 ? magnitude : -magnitude;
        const double e = tilt_error_rad(estimator, deviation_from(shape, p), phi_rad);
        sum += e;
        sum_sq += e * e;
        worst = std::max(worst, std::fabs(e));
    }
    const double count = double(combos);
    return {std::sqrt(sum_sq / count) * kDegPerRad<double>, sum / count * kDegPerRad<double>,
            worst * kDegPerRad<double>};
}

Budget compute_budget(const SensorFigures& part, const Conditions& conditions,
                      const CalibrationModel& calibration) {
    Budget b;
    b.part = part;
    b.op = resolve(part, conditions);
    b.calibration = calibration;
    const double phi_rad = b.op.angle_deg * kRadPerDeg<double>;
    for (Source s : kAllSources) {
        Term t;
        if (!source_term(part, b.op, s, t)) {
            b.missing.push_back(s);
            if (std::find(std::begin(kRequiredSources), std::end(kRequiredSources), s) != std::end(kRequiredSources))
                b.missing_required.push_back(s);
            continue;
        }
        t.verified = std::find(part.unverified.begin(), part.unverified.end(), s) == part.unverified.end();
        for (CalStep step : kAllCalSteps) {
            const double f = residual_factor(calibration, s, step);
            TermValue& v = t.by_step[std::size_t(step)];
            v = evaluate_term(source_shape(s), t.magnitude * f, b.op.estimator, phi_rad);
            if (t.worst_magnitude > 0.0)
                v.worst_deg = evaluate_term(source_shape(s), t.worst_magnitude * f, b.op.estimator,
                                            phi_rad).worst_deg;
        }
        b.terms.push_back(std::move(t));
    }
    for (CalStep step : kAllCalSteps) {
        Totals& tot = b.totals[std::size_t(step)];
        double sum_sq = 0.0;
        for (const Term& t : b.terms) {
            const TermValue& v = t.by_step[std::size_t(step)];
            sum_sq += v.sigma_deg * v.sigma_deg;
            tot.worst_deg += v.worst_deg;
            tot.mean_deg += v.mean_deg;
        }
        tot.rss_deg = std::sqrt(sum_sq);
    }
    return b;
}

std::string cannot_assess_text(const Budget& budget) {
    if (budget.assessed()) return {};
    std::string s = "cannot be assessed (missing:";
    for (std::size_t i = 0; i < budget.missing_required.size(); ++i)
        s += (i == 0 ? " " : ", ") + std::string(source_label(budget.missing_required[i]));
    return s + ")";
}

}  // namespace clino::host::budget
