// `clino fuse`: an IMU CSV in (accelerometer + gyroscope), one row of attitude per input row
// out, through the dynamic inclinometer (online) or the forward filter plus the RTS smoother
// (offline). The command-line layer only fills FuseCsvOptions.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "clino/host/fusion/fusion_params.hpp"
#include "clino/host/fusion/recording.hpp"
#include "clino/host/io/sensor_columns.hpp"

namespace clino::host {

struct FuseCsvOptions {
    std::string input = "-";   // path or "-" (standard input)
    std::string output = "-";  // path or "-" (standard output)
    SensorColumnsSpec columns{};
    bool offline = false;                 // forward filter + backward smoother over the whole file
    std::string sensor;                   // a part (part_params.hpp) whose figures set the parameters; empty: defaults
    std::string params_path;              // JSON parameter file (fusion_params.hpp), after the part
    std::vector<std::string> set;         // NAME=VALUE overrides, after the file
    AccCalibration<double> calibration{};  // accelerometer calibration (identity by default)
    GyroTemperatureModel<double> gyro_temperature{};  // loaded bias-vs-temperature model (valid = false: none)
    std::string save_gyro_temperature;    // write the model at the end of the run here (online only)
    double odr_hz = 0.0;                  // rate of a file without a time column, Hz
    std::string speed_axis;               // "+x", "-y", ...: the vehicle axis of the speed column; empty: the parameters'
    bool single_precision = false;        // run DynamicInclinometer<float> (online only)
    std::function<void(const std::string&)> warn;  // one-line warnings; may be empty
    std::function<void(const std::string&)> note;  // how the part set the parameters; may be empty
};

struct FuseCsvSummary {
    long rows = 0;
    long invalid_rows = 0;
    long rest_rows = 0;
    long reinitialised = 0;
    double final_tilt_sigma_deg = 0.0;
    Vec3<double> final_bias_dps{};
    GyroTemperatureModel<double> gyro_temperature{};  // as saved by save_gyro_temperature
};

// The output columns, in order.
const std::vector<std::string>& fuse_csv_columns();

// The parameters the options give (the part, then the file, then the overrides, then --odr);
// throws UsageError (InputError for a broken part file).
FusionParams fuse_params(const FuseCsvOptions& options);

// Runs the whole conversion. Throws UsageError / InputError; a named output file appears only
// when the run succeeds.
FuseCsvSummary run_fuse_csv(const FuseCsvOptions& options);

}  // namespace clino::host
