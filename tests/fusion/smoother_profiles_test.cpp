// The offline smoother is never less accurate than the online filter, on every motion profile of
// the simulator, for the ideal part and two database IMUs, each with two seeds. The smoother
// combines the filter's steps: where a step record misdescribes what the filter did (a velocity
// cut loose from the tilt on a vehicle, a variance raised at rest), the backward pass carries
// the wrong information into the tilt and the smoothed error exceeds the filter's by degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "clino/host/fusion/recording.hpp"
#include "clino/host/sim/profiles.hpp"
#include "clino/host/sim/simulate_csv.hpp"
#include "fusion_support.hpp"

namespace clino::fusion_test {
namespace {

// RMS tilt error over the rows with an estimate, degrees.
double rms_tilt_error_deg(const std::vector<SimulatedSample>& rec, const std::vector<host::FusionEstimate>& est) {
    double s = 0;
    long n = 0;
    for (std::size_t i = 0; i < rec.size(); ++i) {
        if ((est[i].flags & kFusionNoEstimate) != 0) continue;
        const double e = angle_deg(rec[i].truth.up_sensor, est[i].up);
        s += e * e;
        ++n;
    }
    return n > 0 ? std::sqrt(s / static_cast<double>(n)) : 0.0;
}

// The part with its accelerometer calibrated (what `clino calibrate` and `--cal` remove: the
// offsets, gains, cross-axis terms, misalignment, nonlinearity and their drifts); its noise and
// every gyroscope error stay. An uncalibrated accelerometer tilts each rest by an angle that
// depends on the pose, which neither estimate models: the smoother carries the rest after a
// motion back into it, the filter the rest before, and either may be the closer one (the
// typical ISM330DHCX, 0.8-1.9 deg off at its rests, does either in a minute of random rests).
SensorSet calibrated(SensorSet s) {
    host::sim::AccelerometerModel& a = s.acc;
    a.offset_g = a.offset_life_g = a.offset_tempco_g_per_degc = a.offset_tempco2_g_per_degc2 = {};
    a.sensitivity_error = a.sensitivity_life = a.sensitivity_tempco_per_degc = {};
    a.cross_axis = {};
    a.misalignment_rad = {};
    a.nonlinearity_fs = 0.0;
    a.hysteresis_g = {};
    return s;
}

class SmootherOnProfile : public ::testing::TestWithParam<std::string> {};

TEST_P(SmootherOnProfile, IsNeverWorseThanTheFilter) {
    const std::string profile = GetParam();
    for (const char* part : {"ideal", "ISM330DHCX", "ASM330LHH"}) {
        for (std::uint64_t seed : {1u, 2u}) {
            host::sim::ProfileParams params;
            params.duration_s = 60.0;  // long enough for a vehicle's speed to be cut loose
            host::sim::SimulateOptions o;
            o.sensor = part;
            o.seed = seed;
            const SensorSet sensors = calibrated(host::sim::resolve_sensors(o));
            const auto rec = sim_test::run(host::sim::make_profile(profile, params, seed), sensors, sensors.acc.odr_hz, seed);
            std::vector<FusionSample<double>> in;
            in.reserve(rec.size());
            for (const auto& r : rec) in.push_back(sample_of<double>(r, true));  // as `clino fuse` reads a simulated file
            const double online = rms_tilt_error_deg(rec, host::filter_recording(in, host::FusionParams{}));
            const double offline = rms_tilt_error_deg(rec, host::smooth_recording(in, host::FusionParams{}));
            sim_test::report(std::string(part) + "_seed" + std::to_string(seed) + "_online_rms_deg", online);
            sim_test::report(std::string(part) + "_seed" + std::to_string(seed) + "_offline_rms_deg", offline);
            EXPECT_LE(offline, online + 1e-6) << part << " seed " << seed;
        }
    }
}

// Offline the output needs no extrapolation over the gyro's latency: the rows after it read the
// rate of that interval. On exact readings what is left online is that extrapolation (the rate
// changes within the lead); offline it is a tenth of it.
TEST(FusionSmoother, LeadsOverTheLatencyWithTheLaterRates) {
    host::sim::ProfileParams params;
    params.duration_s = 30.0;
    host::sim::SimulateOptions o;
    const SensorSet sensors = host::sim::resolve_sensors(o);  // the ideal part
    const auto rec = sim_test::run(host::sim::make_profile("rotations", params, 3), sensors, sensors.acc.odr_hz, 3);
    std::vector<FusionSample<double>> in;
    for (const auto& r : rec) in.push_back(sample_of<double>(r, true));
    const double online = rms_tilt_error_deg(rec, host::filter_recording(in, host::FusionParams{}));
    const double offline = rms_tilt_error_deg(rec, host::smooth_recording(in, host::FusionParams{}));
    sim_test::report("online_rms_deg", online);
    sim_test::report("offline_rms_deg", offline);
    EXPECT_GT(online, 0.002);  // the extrapolation is there to remove
    EXPECT_LT(offline, 0.3 * online);
}

std::vector<std::string> profile_names_of_catalog() {
    std::vector<std::string> names;
    for (const auto& p : host::sim::profile_catalog()) names.emplace_back(p.name);
    return names;
}

INSTANTIATE_TEST_SUITE_P(EveryProfile, SmootherOnProfile, ::testing::ValuesIn(profile_names_of_catalog()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace clino::fusion_test
