// From a part's datasheet figures to the simulator's sensor models.
//
// A figure is a typical value, read as the 1-sigma of a zero-mean spread over parts (the
// note's Tables 1-2: "typ. = 1 sigma"). The typical part has every per-axis error at its
// typical magnitude with the signs +, -, + on x, y, z (off-diagonal couplings + above the
// diagonal, - below), so that equal relative errors do not cancel in atan2; a drawn part
// (--draw) has every per-axis error drawn from N(0, typ^2) with the seed. A figure the part
// does not give is simulated as zero and listed in SensorSet::missing.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clino/host/sim/accelerometer_model.hpp"
#include "clino/host/sim/gyroscope_model.hpp"

namespace clino::host::sim {

struct PartFigures {
    std::string name;         // as the database names the part, e.g. "IIS2ICLX"
    std::string description;  // one line: maker, part, kind
    std::vector<std::string> notes;  // how a figure was read where it was not a plain typ

    // Accelerometer.
    int acc_axes = 3;
    double odr_hz = 100.0;             // default output data rate
    // Per range (the order of acc_full_scales_g) or one value for all; empty: none given.
    std::vector<double> bandwidths_hz;                 // anti-alias cut-off; none: ODR / 2
    std::vector<double> acc_full_scales_g;  // the ranges; empty: no clipping
    std::vector<double> acc_lsbs_g;         // LSB per range, same order; empty: no rounding
    std::vector<double> acc_noise_densities_ug_per_rthz;  // one-sided
    std::optional<double> acc_bias_instability_ug;
    std::optional<double> acc_offset_mg;
    std::optional<double> acc_offset_life_mg;
    std::optional<double> acc_offset_tempco_mg_per_degc;
    std::optional<double> acc_offset_tempco2_mg_per_degc2;  // part file: zero_g_tempco_quadratic_mg_per_degc2
    std::optional<double> acc_sensitivity_pct;
    std::optional<double> acc_sensitivity_life_pct;
    std::optional<double> acc_sensitivity_tempco_pct_per_degc;
    std::optional<double> acc_nonlinearity_pct_fs;
    std::optional<double> acc_cross_axis_pct;
    std::optional<double> acc_misalignment_deg;
    std::optional<double> acc_vre_mg;          // at acc_vre_test_g_rms of vibration
    double acc_vre_test_g_rms = 2.5;
    std::optional<double> acc_hysteresis_mg;   // between the heating and cooling branches

    // Gyroscope (has_gyro false: an accelerometer only).
    bool has_gyro = false;
    std::vector<double> gyr_full_scales_dps;
    std::vector<double> gyr_lsbs_dps;
    std::optional<double> gyr_noise_density_mdps_per_rthz;
    std::optional<double> gyr_bias_dps;
    std::optional<double> gyr_bias_instability_dph;
    std::optional<double> gyr_rate_random_walk_dph_per_rth;  // deg/h/sqrt(h)
    std::optional<double> gyr_bias_tempco_dps_per_degc;
    std::optional<double> gyr_scale_pct;
    std::optional<double> gyr_scale_tempco_pct_per_degc;
    std::optional<double> gyr_cross_axis_pct;

    // Die-temperature sensor (has_temp_sensor false: no temp_degc column).
    bool has_temp_sensor = true;
    std::optional<double> temp_offset_degc;
    std::optional<double> temp_noise_degc;
    double temp_lsb_degc = 0.0;

    double temp_min_degc = -40.0;
    double temp_max_degc = 85.0;
};

// The models of one simulated part.
struct SensorSet {
    std::string name;
    std::string description;
    AccelerometerModel acc{};
    std::optional<GyroscopeModel> gyro;
    std::optional<TemperatureSensorModel> temp;
    double temp_min_degc = -40.0;
    double temp_max_degc = 85.0;
    // Output periods between the instant a reading describes and its time stamp, accelerometer
    // and gyroscope alike: the latency of a digital part's decimation, beyond its anti-alias
    // low-pass. The ideal and the database parts have the one period of a MEMS decimation chain
    // (the database prints no latency; the dynamic inclinometer's gyro_delay_periods assumes it).
    int output_delay_samples = 0;
    std::vector<std::string> missing;  // figures the part does not give (simulated as zero)
    std::vector<std::string> notes;    // how figures were read (PartFigures::notes) and ranges chosen
};

struct PartOptions {
    bool draw = false;              // draw a part from the spread instead of the typical part
    std::uint64_t seed = 1;         // for the draw
    std::optional<double> odr_hz;   // empty: the part's default ODR
    double life_fraction = 0.0;     // share of the lifetime changes applied (0: a new part, 1: end of life)
    std::optional<double> full_scale_g;    // one of the part's ranges; empty: the smallest >= 2 g
    std::optional<double> full_scale_dps;  // gyroscope; empty: the smallest >= 250 dps
};

// The range a simulation uses: the one asked for (it must exist, else UsageError naming `flag`
// and the part's ranges in `unit`), else the smallest at or above `preferred` (the note: >= 2 g
// for the full [-90, 90] deg; the finest resolution that still covers it), else the largest.
// Returns its index, or -1 when the part lists none.
int part_range(const std::vector<double>& ranges, const std::optional<double>& asked, double preferred,
               const char* flag, const char* unit);

// Throws UsageError for a non-positive ODR, a life fraction outside [0, 1] or a full scale
// the part does not have.
SensorSet models_from_figures(const PartFigures& part, const PartOptions& options);

// A perfect three-axis accelerometer, gyroscope and temperature sensor at the ODR.
SensorSet ideal_sensor(double odr_hz);

}  // namespace clino::host::sim
