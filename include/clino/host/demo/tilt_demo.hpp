// `clino demo`: the static inclinometer on simulated data with a known truth.
//
// A simulated accelerometer (sim/accelerometer_model.hpp) on a slowly turning platform
// (sim/motion_profile.hpp) feeds StaticInclinometer<double>; the report compares its angles
// with the truth and its own error estimate with the scatter it actually shows.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "clino/host/sim/accelerometer_model.hpp"
#include "clino/host/sim/motion_profile.hpp"

namespace clino::host {

struct TiltDemoConfig {
    sim::AccelerometerModel sensor = sim::AccelerometerModel::iis2iclx();
    sim::MotionProfile motion = sim::MotionProfile::single_plane_sweep();
    std::uint64_t seed = 1;
    int window_samples = 16;  // the inclinometer's moving average
    int table_rows = 16;      // time points in the table
    // Called with every simulated sample (time, reading in g, true angle in deg), e.g. to save
    // the log the demo ran on. May be empty.
    std::function<void(double time_s, const Vec3<double>& acc_g, double true_deg)> on_sample;
};

// One time point of the table.
struct TiltDemoPoint {
    double time_s;
    double true_deg;   // the platform angle: the true theta and the true plane angle
    double theta_deg;  // eq. 4, asin(X)
    double plane_deg;  // eq. 3c, atan2(X, Y)
    double err_deg;    // the inclinometer's own 1-sigma estimate for theta
    std::uint16_t flags;
    bool rest;
};

// Statistics over one rest, after the filter has refilled.
struct TiltDemoRest {
    double true_deg;
    int samples;
    double theta_mean_error_deg;
    double theta_scatter_deg;    // standard deviation of theta over the rest
    double mean_err_deg;         // the mean of the reported err_deg
    double plane_scatter_deg;
    double predicted_theta_deg;  // model: filtered sigma / cos(angle), the asin form (eq. 4)
    double predicted_plane_deg;  // model: filtered sigma / 1 g, the atan2 form
    // The error budget's noise term (budget/budget.hpp) for the demo's part, ODR, window and
    // this angle: eq. 13's sqrt(1.6 BW), so sqrt(1.6) = 1.26x the simulated white noise.
    double budget_theta_deg;     // single-axis asin estimator
    double budget_plane_deg;     // two-axis atan2 estimator
};

struct TiltDemoReport {
    std::vector<TiltDemoPoint> table;
    std::vector<TiltDemoRest> rests;
    long samples = 0;
    double noise_sigma_g = 0;     // per sample, ND sqrt(ODR / 2)
    double filtered_sigma_g = 0;  // after the moving average: sigma / sqrt(window)
    double budget_noise_g = 0;    // the budget's: ND sqrt(1.6 ODR / 2) / sqrt(window)
    // Over every sample after the first window (ramps include the filter's lag).
    double theta_rms_deg = 0, theta_max_deg = 0;
    double plane_rms_deg = 0, plane_max_deg = 0;
    // Over the rests only (noise, offset and sensitivity errors; no lag).
    double rest_theta_rms_deg = 0, rest_plane_rms_deg = 0;
};

// The most samples one demo simulates: 1e7, 23 h at the default 50 Hz, --odr up to about
// 83 kHz on the default motion; a mistyped rate (1e9) is refused at once rather than run for
// hours. The table holds at most kMaxDemoTableRows rows.
inline constexpr double kMaxDemoSamples = 1e7;
inline constexpr int kMaxDemoTableRows = 100000;

// Throws UsageError before anything runs when the sample count exceeds kMaxDemoSamples or the
// table rows are outside 1..kMaxDemoTableRows.
TiltDemoReport run_tilt_demo(const TiltDemoConfig& config);

}  // namespace clino::host
