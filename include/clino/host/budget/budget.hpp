// The error budget of one sensor at one operating point: one term per error source, each
// with its 1-sigma, mean and worst-case tilt error, before and after every calibration step,
// and the root-sum-square and worst-case totals.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "clino/host/budget/calibration.hpp"
#include "clino/host/budget/figures.hpp"
#include "clino/host/budget/sensor_model.hpp"
#include "clino/host/budget/sources.hpp"

namespace clino::host::budget {

// One term's tilt error (degrees) under its model (docs/error-budget.md, "Models"):
//  * the term's per-axis parameters each take +-magnitude, every sign combination;
//  * sigma: RMS of the error over those combinations, i.e. the 1-sigma when each parameter
//    is an independent zero-mean variable of that 1-sigma (exact for a linear response);
//  * mean: their mean (non-zero only through the curvature of the estimator);
//  * worst: the largest |error| among them.
struct TermValue {
    double sigma_deg = 0.0;
    double mean_deg = 0.0;
    double worst_deg = 0.0;
};

struct Term {
    Source source = Source::sensitivity;
    // 1-sigma per parameter: fraction (gain, coupling), g (offset), rad (rotation) or 1/g^2
    // (cubic, the k3 of a_out = a + k3 a^3)
    double magnitude = 0.0;
    // The per-parameter value the worst case is taken at, where it is not the 1-sigma
    // (quantisation: LSB/2, beside a 1-sigma of LSB/sqrt(12)); 0: magnitude.
    double worst_magnitude = 0.0;
    std::string figure;      // as quoted, with the operating point applied ("0.01 %/°C × 80 °C")
    bool typ_in_place_of_max = false;  // --figures max, but the datasheet gives no max
    bool verified = true;              // false: its figure is in SensorFigures::unverified
    std::array<TermValue, kCalStepCount> by_step{};
};

struct Totals {
    double rss_deg = 0.0;    // sqrt(sum sigma^2): terms independent
    double worst_deg = 0.0;  // sum worst: every term at its figure, signs aligned
    double mean_deg = 0.0;   // sum mean
};

// The lines every budget needs a figure for: each is printed by every accelerometer
// datasheet's characteristics table and alone can exceed a tilt requirement many times over.
// A part without one of them cannot be assessed: its totals lack a dominant term, and no
// requirement is ever said to be met on them. The other lines (life, nonlinearity, cross-axis,
// VRE, misalignment, hysteresis, quantisation) are missing from many datasheets; a part without
// them is assessed, its totals optimistic by them, and says so.
inline constexpr Source kRequiredSources[] = {Source::sensitivity, Source::sensitivity_temp,
                                              Source::zero_g, Source::zero_g_temp, Source::noise};

struct Budget {
    SensorFigures part;
    OperatingPoint op;
    CalibrationModel calibration;
    std::vector<Term> terms;        // in kAllSources order, present figures only
    std::vector<Source> missing;    // figures the source does not give
    std::vector<Source> missing_required;  // those of kRequiredSources: cannot be assessed
    std::array<Totals, kCalStepCount> totals{};

    bool assessed() const { return missing_required.empty(); }
};

// "cannot be assessed (missing: sensitivity error, noise)": the verdict on a part whose budget
// lacks required figures (labels from source_label); empty when it is assessed.
std::string cannot_assess_text(const Budget& budget);

Budget compute_budget(const SensorFigures& part, const Conditions& conditions,
                      const CalibrationModel& calibration = {});

// How many independent parameters a shape has: gain and offset one per axis (3), coupling one
// per ordered axis pair (6), rotation 1.
int parameter_count(Shape shape);
// The deviation a shape makes from its parameters (in the shape's unit, sign included).
Deviation deviation_from(Shape shape, const double* parameters);

// The term model above, evaluated with the core's estimators at angle phi.
TermValue evaluate_term(Shape shape, double magnitude, Estimator estimator, double phi_rad);

// The 1-sigma magnitude of a source for a part at an operating point, and its quoted figure;
// false when the part has no figure for the source.
bool source_magnitude(const SensorFigures& part, const OperatingPoint& op, Source source,
                      double& magnitude, std::string& figure);
// The same with the worst-case magnitude where it differs (Term::worst_magnitude); fills
// term.source, magnitude, worst_magnitude, figure and typ_in_place_of_max.
bool source_term(const SensorFigures& part, const OperatingPoint& op, Source source, Term& term);

// The nonlinearity model (docs/error-budget.md): a cubic a_out = a + k3 a^3 per axis whose
// deviation from its best (minimax) straight line over +-FS peaks at NL FS, as the simulator's
// Chebyshev T3 does: k3 = 4 NL / FS^2 (1/g^2), NL as a fraction.
double nonlinearity_k3_per_g2(double nonlinearity_fraction_fs, double full_scale_g);

// Quantisation (docs/error-budget.md): rounding to the LSB is a uniform error of 1-sigma
// LSB/sqrt(12) per axis. It averages down like white noise (/sqrt(n)) only when the noise
// ahead of the ADC dithers it, sigma_noise >= LSB/2; a quieter static input rounds to the
// same code every sample. Per-axis 1-sigma in g.
inline constexpr double kDitherNoiseLsb = 0.5;  // sigma_noise / LSB at and above which it dithers
double quantisation_sigma_g(double lsb_g, double noise_sigma_g, int window_n);

}  // namespace clino::host::budget
