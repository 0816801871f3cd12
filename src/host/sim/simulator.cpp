#include "clino/host/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "clino/host/errors.hpp"

namespace clino::host::sim {

namespace {

SensorSet at_rate(SensorSet s, double odr_hz) {
    if (!(odr_hz > 0) || !std::isfinite(odr_hz)) throw UsageError("--odr: must be positive");
    s.acc.odr_hz = odr_hz;
    if (s.gyro) s.gyro->odr_hz = odr_hz;
    return s;
}

int choose_oversampling(const SimulatorOptions& o, const TrajectoryParts& t) {
    if (o.oversampling < 0 || o.oversampling > kMaxOversampling)
        throw UsageError("--oversample: must lie in 0.." + std::to_string(kMaxOversampling));
    return o.oversampling > 0 ? o.oversampling : auto_oversampling(t.vibration.max_freq_hz(), o.odr_hz);
}

}  // namespace

int auto_oversampling(double max_vibration_hz, double odr_hz) noexcept {
    if (!(max_vibration_hz > 0) || !(odr_hz > 0)) return 1;
    const double m = std::ceil(8.0 * max_vibration_hz / odr_hz);
    return m < 1 ? 1 : (m > kMaxOversampling ? kMaxOversampling : static_cast<int>(m));
}

Simulator::Simulator(TrajectoryParts trajectory, const SensorSet& sensors, const SimulatorOptions& o)
    : sensors_(at_rate(sensors, o.odr_hz)),
      trajectory_(std::move(trajectory)),
      odr_hz_(o.odr_hz),
      oversampling_(choose_oversampling(o, trajectory_.parts())),
      samples_(std::lround(trajectory_.duration_s() * o.odr_hz)),
      acc_(sensors_.acc, derive_seed(o.seed, Stream::kAccelerometer), oversampling_) {
    if (sensors_.gyro) gyro_.emplace(*sensors_.gyro, derive_seed(o.seed, Stream::kGyroscope), oversampling_);
    if (sensors_.temp) temp_.emplace(*sensors_.temp, derive_seed(o.seed, Stream::kTemperatureSensor));
    trajectory_.start(odr_hz_ * oversampling_, derive_seed(o.seed, Stream::kVibration));
    if (sensors_.output_delay_samples < 0 || sensors_.output_delay_samples > kMaxOutputDelaySamples)
        throw UsageError("output delay: must lie in 0.." + std::to_string(kMaxOutputDelaySamples) + " samples");
    const auto slots = static_cast<std::size_t>(sensors_.output_delay_samples + 1);
    force_steps_.resize(slots * static_cast<std::size_t>(oversampling_));
    rate_steps_.resize(slots * static_cast<std::size_t>(oversampling_));
    temp_steps_.resize(slots);
}

bool Simulator::next(SimulatedSample& out) {
    if (next_index_ >= samples_) return false;
    const long k = next_index_++;
    const double internal_rate = odr_hz_ * oversampling_;
    // Internal steps end at the sample instant: n = k M - (M - 1) .. k M.
    const long m = oversampling_;
    // The steps of sample k go into slot k mod (delay + 1); the sensors read those of sample
    // k - delay (before the record, the part sat in its first state).
    const long slots = sensors_.output_delay_samples + 1;
    const auto slot = static_cast<std::size_t>(k % slots);
    const auto first = slot * static_cast<std::size_t>(m);
    TrueState s;
    for (long j = 0; j < m; ++j) {
        const long n = k * m - (m - 1) + j;
        s = j == m - 1 ? trajectory_.at(static_cast<double>(k) / odr_hz_)
                       : trajectory_.at(static_cast<double>(n) / internal_rate);
        const auto u = first + static_cast<std::size_t>(j);
        force_steps_[u] = {s.specific_force_g(), s.nongravity_g};
        rate_steps_[u] = s.rate_rads;
    }
    temp_steps_[slot] = s.temp_degc;
    if (k == 0)
        for (long c = 1; c < slots; ++c) {
            std::copy_n(force_steps_.begin(), m, force_steps_.begin() + c * m);
            std::copy_n(rate_steps_.begin(), m, rate_steps_.begin() + c * m);
            temp_steps_[static_cast<std::size_t>(c)] = s.temp_degc;
        }
    const auto read = static_cast<std::size_t>((k + 1) % slots);  // = (k - delay) mod slots
    const auto from = read * static_cast<std::size_t>(m);
    const double temp_read = temp_steps_[read];
    out.index = k;
    out.truth = s;
    out.acc_g = acc_.read(force_steps_.data() + from, temp_read);
    out.gyr_rads = gyro_ ? gyro_->read(rate_steps_.data() + from, temp_read) : Vec3<double>{};
    out.temp_degc = temp_ ? temp_->read(s.temp_degc) : s.temp_degc;
    return true;
}

}  // namespace clino::host::sim
