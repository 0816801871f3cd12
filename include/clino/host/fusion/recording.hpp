// A whole recording through the dynamic inclinometer, online (causal) or offline: the forward
// filter plus a Rauch-Tung-Striebel smoother over its error state (docs/fusion.md).
#pragma once

#include <cstdint>
#include <vector>

#include "clino/acc_calibration.hpp"
#include "clino/fusion/dynamic_inclinometer.hpp"
#include "clino/host/fusion/fusion_params.hpp"

namespace clino::host {

// The estimate at one input row. Rows the filter skipped (flag invalid) repeat the estimate of
// the row before; rows before the first valid sample have NaN estimates.
struct FusionEstimate {
    Quaternion<double> q{};     // sensor -> Earth
    Vec3<double> up{};          // in the sensor frame
    Vec3<double> bias_rads{};
    Vec3<double> acc_g{};       // calibrated accelerometer of the last accepted sample
    double tilt_sigma_rad = 0;  // predicted RMS tilt error
    Vec3<double> rate_rads{};   // bias-corrected rate the output was extrapolated with
    std::uint16_t flags = 0;
};

struct FusionSetup {
    FusionParams params{};
    AccCalibration<double> calibration{};
    GyroTemperatureModel<double> temperature{};
};

// The online filter, sample by sample (what `clino fuse` writes without --offline).
std::vector<FusionEstimate> filter_recording(const std::vector<FusionSample<double>>& samples, const FusionSetup& setup);
inline std::vector<FusionEstimate> filter_recording(const std::vector<FusionSample<double>>& samples,
                                                    const FusionParams& params) {
    return filter_recording(samples, FusionSetup{params, {}, {}});
}

// Forward filter, then the RTS smoother backwards over every chained step: each estimate uses
// the whole recording. The smoothed tilt_sigma_rad is the smoother's covariance.
std::vector<FusionEstimate> smooth_recording(const std::vector<FusionSample<double>>& samples, const FusionSetup& setup);
inline std::vector<FusionEstimate> smooth_recording(const std::vector<FusionSample<double>>& samples,
                                                    const FusionParams& params) {
    return smooth_recording(samples, FusionSetup{params, {}, {}});
}

}  // namespace clino::host
