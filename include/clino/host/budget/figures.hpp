// The input of the error budget: one sensor's datasheet figures and the operating point.
//
// Every figure is a typical value and is read as the 1-sigma of a zero-mean distribution,
// independent per axis (the note's Tables 1-2, footnote 1: "typ. = 1 sigma, room
// temperature"). A figure the source does not give stays empty; its term is left out of the
// budget and listed as missing, so an incomplete part never looks better than it is unseen.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "clino/host/budget/sources.hpp"

namespace clino::host::budget {

// Datasheet figures are quoted at 25 degC; temperature terms accumulate from here.
inline constexpr double kReferenceTempDegc = 25.0;

struct SensorFigures {
    std::string part;  // e.g. "IIS2ICLX"
    int axes = 3;      // sensing axes, 2 or 3

    std::optional<double> sensitivity_tolerance_pct;        // initial sensitivity error
    std::optional<double> sensitivity_life_pct;             // change over life
    std::optional<double> sensitivity_tempco_pct_per_degc;  // TCSo
    std::optional<double> zero_g_offset_mg;                 // initial zero-g level
    std::optional<double> zero_g_life_mg;                   // change over life
    std::optional<double> zero_g_tempco_mg_per_degc;        // TCOff
    std::optional<double> noise_density_ug_per_sqrt_hz;     // one-sided, as in ST datasheets
    std::optional<double> nonlinearity_pct_fs;              // of full_scale_g
    std::optional<double> cross_axis_pct;
    std::optional<double> vre_mg;             // vibration rectification, at the datasheet's test
    std::optional<double> misalignment_deg;   // package-to-die (or mounting) misalignment
    std::optional<double> hysteresis_mg;      // offset difference between the heating and
                                              // cooling branches of a temperature cycle
    std::optional<double> lsb_mg;             // ADC step at full_scale_g

    double full_scale_g = 2.0;  // the range nonlinearity and the LSB are taken at
    double temp_min_degc = -40.0;
    double temp_max_degc = 85.0;

    // How a figure was read from its source when not as a plain typ value ("zero-g offset:
    // max used as typ"); printed with the models.
    std::vector<std::string> caveats;

    // --figures max: the datasheet's max figures were taken; the sources listed had no max,
    // so their typ stands in (the tables mark those lines).
    bool max_figures = false;
    std::vector<Source> typ_in_place_of_max;

    // Lines whose figure the sensor database does not mark verified against the vendor's
    // document (its "verified": false, or a note value that differs from the verified typ);
    // the tables mark them. Parts built in code claim nothing and leave it empty.
    std::vector<Source> unverified;
};

// Which angle estimator the budget is for (--axes): the note's eq. 3a, eq. 3c, eq. 4 (3-axis
// stable form). Its value is the number of axes it reads.
enum class Estimator { single_axis_asin = 1, two_axis_atan2 = 2, three_axis = 3 };

// The operating point as the user gives it; empty means "the part's default".
struct Conditions {
    double angle_deg = 30.0;               // the note's tables quote offsets at 30 deg
    std::optional<double> temp_degc;       // empty: the part's upper operating temperature
    double odr_hz = 50.0;                  // the note's tables use ODR 50 Hz
    int window_n = 1;                      // n-sample mean after the sensor (eq. 10)
    std::optional<Estimator> estimator;    // empty: as many axes as the part has
};

// The operating point after defaults are applied for one part.
struct OperatingPoint {
    double angle_deg = 30.0;
    double temp_degc = 25.0;
    double delta_t_degc = 0.0;  // |temp - 25 degC|: drift accumulates either way
    double odr_hz = 50.0;
    double bandwidth_hz = 25.0;  // ODR / 2 (section 4.1)
    int window_n = 1;
    Estimator estimator = Estimator::two_axis_atan2;
    bool temp_in_range = true;
};

// Throws clino::host::UsageError when the conditions cannot apply to the part (more axes
// than it has, a window below 1, a non-positive ODR, a non-finite angle).
OperatingPoint resolve(const SensorFigures& part, const Conditions& conditions);

}  // namespace clino::host::budget
