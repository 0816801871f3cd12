// Monte Carlo against the analytic budget: simulated parts, calibrated by the project's fits,
// measured by the core's StaticInclinometer, agree with the budget within the derived
// tolerance; the tolerance is tight enough to catch a wrong budget; closed forms check the
// driver itself; the result does not depend on the thread count.
#include <gtest/gtest.h>

#include <cmath>

#include "clino/host/budget/monte_carlo.hpp"
#include "clino/host/errors.hpp"
#include "clino/scalar_traits.hpp"
#include "fixture_parts.hpp"

namespace cb = clino::host::budget;

namespace {

constexpr double kDegPerRad = clino::kDegPerRad<double>;

// A three-axis part with the ADXL355's data sheet figures, Rev. 0 Table 2 (typ where printed;
// 8 % is its max; 3.5 mg is the X/Y repeatability over life).
cb::SensorFigures triaxial_part() {
    cb::SensorFigures p;
    p.part = "ADXL355-LIKE";
    p.axes = 3;
    p.sensitivity_tolerance_pct = 8.0;
    p.sensitivity_tempco_pct_per_degc = 0.01;
    p.zero_g_offset_mg = 25.0;
    p.zero_g_life_mg = 3.5;
    p.zero_g_tempco_mg_per_degc = 0.02;
    p.noise_density_ug_per_sqrt_hz = 25.0;
    p.nonlinearity_pct_fs = 0.1;
    p.cross_axis_pct = 1.0;
    p.full_scale_g = 2.048;
    p.temp_min_degc = -40.0;
    p.temp_max_degc = 125.0;
    return p;
}

void expect_agreement(const cb::MonteCarloResult& mc) {
    for (const cb::StepStats& st : mc.steps) {
        const char* step = cb::cal_step_id(st.step).data();
        EXPECT_TRUE(st.rms.ok) << step << " rms " << st.rms_deg << " vs RSS " << st.analytic_rss_deg << " tol "
                               << st.rms.tolerance_deg;
        EXPECT_TRUE(st.mean.ok) << step << " mean " << st.mean_deg << " vs " << st.mean.analytic_deg << " tol "
                                << st.mean.tolerance_deg;
        // Where N(0, RSS^2) puts clearly less than 1 % beyond the worst case (here: < 0.5 %),
        // the worst case must cover the 99th percentile.
        if (st.analytic_rss_deg > 0.0 && st.gaussian_fraction_above_worst < 0.005) {
            EXPECT_TRUE(st.worst_covers_p99) << step << " worst " << st.analytic_worst_deg << " p99 "
                                             << st.p99_abs_deg;
        }
        // The draws beyond the worst case: binomial, 4 standard errors, + 0.5 % for the
        // departure of the total from a Gaussian.
        const double p = st.gaussian_fraction_above_worst;
        if (st.analytic_rss_deg > 0.0) {
            EXPECT_NEAR(st.fraction_above_worst, p, 4.0 * std::sqrt(p * (1.0 - p) / mc.draws) + 0.005) << step;
        }
        ::testing::Test::RecordProperty(std::string("rms_over_rss_") + step, std::to_string(st.rms_deg / st.analytic_rss_deg));
    }
    EXPECT_TRUE(mc.all_agree);
}

}  // namespace

// The note's IIS2ICLX at the defaults, 1000 draws: run once, read by two tests.
constexpr int kDraws = 1000;
const cb::MonteCarloResult& iis2iclx_run() {
    static const cb::MonteCarloResult mc =
        cb::run_monte_carlo(cb::compute_budget(fixture::note_iis2iclx(), {}), kDraws, 1);
    return mc;
}

TEST(MonteCarlo, SimulatedIis2iclxAgreesWithTheBudget) {
    const cb::MonteCarloResult& mc = iis2iclx_run();
    expect_agreement(mc);
    // VRE needs vibration; the uncalibrated nonlinearity is a bound, not the simulated curve.
    ASSERT_EQ(mc.excluded.size(), 2u);
    EXPECT_EQ(mc.excluded[0].source, cb::Source::nonlinearity);
    EXPECT_EQ(mc.excluded[1].source, cb::Source::vre);
}

TEST(MonteCarlo, SimulatedThreeAxisPartAgreesWithTheBudget) {
    cb::Conditions c;
    c.window_n = 4;
    c.angle_deg = 50.0;
    const cb::Budget b = cb::compute_budget(triaxial_part(), c);
    expect_agreement(cb::run_monte_carlo(b, 800, 2));
}

TEST(MonteCarlo, AgreesWithOtherResidualsEstimatorsAndSeeds) {
    // A factory fit that sees only 80 % of the errors leaves 20 %, as the budget says.
    const cb::CalibrationModel cal{0.2, 0.3, 0.1};
    cb::Conditions c;
    c.estimator = cb::Estimator::single_axis_asin;
    c.temp_degc = 0.0;
    expect_agreement(cb::run_monte_carlo(cb::compute_budget(fixture::fine_part(), c, cal), 400, 3));
    c.estimator = cb::Estimator::two_axis_atan2;
    expect_agreement(cb::run_monte_carlo(cb::compute_budget(triaxial_part(), c, cal), 400, 4));
}

TEST(MonteCarlo, OffsetOnlyPartMatchesTheClosedForm) {
    // Offsets b on x and y under atan2(X, Y) at phi: error = atan2(s + bx, c + by) - phi,
    // to first order bx c - by s, so RMS = sigma_b (rad per g). No noise: the factory fit
    // removes the offsets to rounding.
    cb::SensorFigures p;
    p.part = "OFFSET";
    p.axes = 2;
    p.zero_g_offset_mg = 5.0;
    const cb::Budget b = cb::compute_budget(p, {});
    const int n = 1000;
    const cb::MonteCarloResult mc = cb::run_monte_carlo(b, n, 5);
    const double sigma_deg = 5e-3 * kDegPerRad;
    // 4 standard errors of a Gaussian RMS + the curvature of atan2 (second order in b).
    EXPECT_NEAR(mc.steps[0].rms_deg, sigma_deg, 4.0 * sigma_deg / std::sqrt(2.0 * n) + sigma_deg * 5e-3);
    EXPECT_LT(mc.steps[1].max_abs_deg, 1e-5);  // 0.2 µg: what the fit of a noiseless log leaves
    expect_agreement(mc);
}

TEST(MonteCarlo, ToleranceIsDerivedAndCatchesAWrongBudget) {
    const cb::MonteCarloResult& mc = iis2iclx_run();
    // K = 8 comparisons (RMS and mean at 4 steps), P(|Z| > z) = 0.27 % / 8: z = 3.58.
    EXPECT_EQ(mc.comparisons, 8);
    EXPECT_NEAR(mc.z, 3.585, 0.005);
    for (const cb::StepStats& st : mc.steps) {
        // The sampling part is z SE, SE of a Gaussian RMS = RMS / sqrt(2 N), within 15 %.
        EXPECT_NEAR(st.rms_tolerance.sampling_deg / (mc.z * st.rms_deg / std::sqrt(2.0 * kDraws)), 1.0, 0.15);
        // The model parts are small beside it for this part.
        EXPECT_LT(st.rms_tolerance.curvature_deg + st.rms_tolerance.noise_model_deg +
                      st.rms_tolerance.calibration_deg,
                  0.2 * st.rms_tolerance.sampling_deg);
    }
    // z / sqrt(2 N) = 8 % at N = 1000: a budget 15 % high at one step (a line counted twice,
    // say) fails at that step only.
    cb::Budget b = cb::compute_budget(fixture::note_iis2iclx(), {});
    for (cb::Term& t : b.terms) t.by_step[0].sigma_deg *= 1.15;
    const cb::MonteCarloResult wrong = cb::run_monte_carlo(b, kDraws, 1);
    EXPECT_FALSE(wrong.steps[0].rms.ok);
    EXPECT_EQ(wrong.steps[0].rms.tolerance_deg, mc.steps[0].rms.tolerance_deg);  // not widened by the error
    EXPECT_TRUE(wrong.steps[1].rms.ok);
    EXPECT_FALSE(wrong.all_agree);
}

TEST(MonteCarlo, SameSeedSameResultOnAnyThreadCount) {
    const cb::Budget b = cb::compute_budget(fixture::note_iis2iclx(), {});
    cb::MonteCarloOptions o;
    o.draws = 200;
    o.seed = 42;
    o.threads = 1;
    const cb::MonteCarloResult one = cb::run_monte_carlo(b, o);
    o.threads = 2;
    const cb::MonteCarloResult two = cb::run_monte_carlo(b, o);
    o.seed = 43;
    const cb::MonteCarloResult other = cb::run_monte_carlo(b, o);
    for (std::size_t s = 0; s < one.steps.size(); ++s) {
        EXPECT_EQ(one.steps[s].rms_deg, two.steps[s].rms_deg);
        EXPECT_EQ(one.steps[s].max_abs_deg, two.steps[s].max_abs_deg);
        EXPECT_NE(one.steps[s].rms_deg, other.steps[s].rms_deg);
    }
}

TEST(MonteCarlo, RefusesTooFewDraws) {
    const cb::Budget b = cb::compute_budget(fixture::note_iis2iclx(), {});
    EXPECT_THROW(cb::run_monte_carlo(b, 50, 1), clino::host::UsageError);
}

TEST(MonteCarlo, CountsDrawsTheCalibrationFitRefuses) {
    // The note's IIS3DHHC at 85 degC: 0.7 %/degC over 60 degC is a 42 % 1-sigma gain change at
    // the second calibration temperature; a few % of the drawn gains come near zero there and
    // the still-position classifier of temp2 cannot find the positions.
    cb::Conditions c;
    c.temp_degc = 85.0;
    const cb::Budget b = cb::compute_budget(fixture::note_iis3dhhc(), c);
    cb::MonteCarloOptions o;
    o.draws = 400;
    o.seed = 1;
    o.threads = 1;
    cb::MonteCarloResult mc;
    ASSERT_NO_THROW(mc = cb::run_monte_carlo(b, o));
    // P(|1 + 0.42 Z| small on one of 3 axes): a few %, far above the 1 % limit, far below half.
    EXPECT_GT(mc.refused_fraction, cb::kMonteCarloMaxRefusedFraction);
    EXPECT_LT(mc.refused_fraction, 0.3);
    EXPECT_DOUBLE_EQ(mc.refused_fraction, double(mc.refused) / o.draws);
    EXPECT_GE(mc.first_refused_draw, 0);
    EXPECT_NE(mc.first_refusal.find("temp2"), std::string::npos) << mc.first_refusal;
    ASSERT_EQ(mc.steps.size(), 4u);
    EXPECT_EQ(mc.steps[0].draws_used, o.draws);  // uncalibrated: every draw
    EXPECT_TRUE(mc.steps[0].comparable);
    for (std::size_t s = 1; s < mc.steps.size(); ++s) {
        EXPECT_EQ(mc.steps[s].draws_used, o.draws - mc.refused);
        EXPECT_FALSE(mc.steps[s].comparable);
        EXPECT_NE(mc.steps[s].not_comparable.find("parts refused by the calibration fit"), std::string::npos);
    }
    // The same refusals on any thread count.
    o.threads = 2;
    const cb::MonteCarloResult two = cb::run_monte_carlo(b, o);
    EXPECT_EQ(two.refused, mc.refused);
    EXPECT_EQ(two.first_refused_draw, mc.first_refused_draw);
    EXPECT_EQ(two.steps[1].rms_deg, mc.steps[1].rms_deg);
}

TEST(MonteCarlo, UnditheredQuantisationIsLeftOut) {
    // No noise ahead of the ADC: the rounding of a static input is one fixed number on every
    // part, not the uniform LSB/sqrt(12) of the line. Nothing else is left to compare.
    const cb::Budget b = cb::compute_budget(fixture::lsb_only_part(), {});
    const cb::MonteCarloResult mc = cb::run_monte_carlo(b, 100, 1);
    bool quantisation_excluded = false;
    for (const cb::ExcludedLine& e : mc.excluded)
        if (e.source == cb::Source::quantisation) {
            quantisation_excluded = true;
            EXPECT_NE(e.reason.find("does not dither"), std::string::npos) << e.reason;
        }
    EXPECT_TRUE(quantisation_excluded);
    EXPECT_FALSE(mc.any_comparable);
    for (const cb::StepStats& st : mc.steps) {
        EXPECT_TRUE(st.compared.empty());
        EXPECT_FALSE(st.comparable);
    }
    // With noise that dithers it the line is compared again.
    cb::SensorFigures noisy = fixture::lsb_only_part();
    noisy.noise_density_ug_per_sqrt_hz = 100.0;  // 632 ug at 50 Hz ODR (eq. 13) > LSB/2
    EXPECT_TRUE(cb::exclusion_reason(cb::Source::quantisation, cb::CalStep::none,
                                     cb::compute_budget(noisy, {}))
                    .empty());
}
