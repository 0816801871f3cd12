// The simulator: a trajectory (the truth) through a part's sensor models, one output sample
// at a time, so a record of any length streams in constant memory.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "clino/host/sim/parts.hpp"
#include "clino/host/sim/trajectory.hpp"

namespace clino::host::sim {

struct SimulatorOptions {
    double odr_hz = 50.0;    // every sensor of the part outputs at this rate
    int oversampling = 0;    // internal steps per sample; 0: auto_oversampling()
    std::uint64_t seed = 1;  // the sensors' and the vibration's random numbers
};

struct SimulatedSample {
    long index = 0;
    TrueState truth;         // at the sample instant
    Vec3<double> acc_g{};    // z NaN for a two-axis part
    Vec3<double> gyr_rads{};     // zero without a gyroscope
    double temp_degc = 25.0;     // the temperature sensor's reading (the truth without one)
};

// The longest output delay a part may have (SensorSet::output_delay_samples), samples.
inline constexpr int kMaxOutputDelaySamples = 64;

// Internal steps per sample: 1 without vibration; otherwise enough for 8 internal samples
// per period of the highest vibration frequency, so that the anti-alias filter and the
// rectification see the vibration before it is sampled (at most kMaxOversampling).
int auto_oversampling(double max_vibration_hz, double odr_hz) noexcept;

class Simulator {
public:
    // Throws UsageError for models or options it cannot simulate.
    Simulator(TrajectoryParts trajectory, const SensorSet& sensors, const SimulatorOptions& options);

    // round(duration x ODR) samples at t = k / ODR.
    long sample_count() const noexcept { return samples_; }
    int oversampling() const noexcept { return oversampling_; }
    double odr_hz() const noexcept { return odr_hz_; }
    const SensorSet& sensors() const noexcept { return sensors_; }
    const Trajectory& trajectory() const noexcept { return trajectory_; }

    // The next sample; false after the last one.
    bool next(SimulatedSample& out);

private:
    SensorSet sensors_;
    Trajectory trajectory_;
    double odr_hz_;
    int oversampling_;
    long samples_;
    long next_index_ = 0;
    SimulatedAccelerometer acc_;
    std::optional<SimulatedGyroscope> gyro_;
    std::optional<SimulatedTemperatureSensor> temp_;
    // The internal steps of the last output_delay_samples + 1 samples, and their temperatures.
    std::vector<SpecificForce> force_steps_;
    std::vector<Vec3<double>> rate_steps_;
    std::vector<double> temp_steps_;
};

}  // namespace clino::host::sim
