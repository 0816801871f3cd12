// The simulator's random numbers: one generator and one normal algorithm of our own, so that
// a seed gives the same output with every compiler and standard library (std::normal_
// distribution's algorithm is the library's choice), and fast enough for millions of rows.
#pragma once

#include <cstdint>

namespace clino::host::sim {

// One step of SplitMix64: a good 64-bit mix, used to expand seeds.
std::uint64_t splitmix64(std::uint64_t& state) noexcept;

// An independent seed for one consumer (accelerometer noise, the profile, a part draw, ...)
// from the user's seed: different streams of one seed, and one stream of different seeds,
// give unrelated sequences.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) noexcept;

// Stream numbers of derive_seed, one per consumer; fixed so that adding a consumer does
// not change the numbers the others draw.
enum class Stream : std::uint64_t {
    kAccelerometer = 1,
    kGyroscope = 2,
    kTemperatureSensor = 3,
    kProfile = 4,
    kVibration = 5,
    kPartDraw = 6,
    kSpeedSensor = 7,
};
std::uint64_t derive_seed(std::uint64_t seed, Stream stream) noexcept;

// xoshiro256** (Blackman and Vigna): 256 bits of state, period 2^256 - 1.
class Rng {
public:
    explicit Rng(std::uint64_t seed) noexcept;

    std::uint64_t next_u64() noexcept {
        const std::uint64_t r = rotl(s_[1] * 5u, 7) * 9u;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return r;
    }

    // Uniform on [0, 1) with 53 random bits.
    double uniform() noexcept { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
    // Uniform on (0, 1]: safe under a logarithm.
    double uniform_open0() noexcept { return (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53; }

    // Standard normal (ziggurat of Marsaglia and Tsang, 128 layers, 56-bit abscissae).
    double normal() noexcept;

private:
    static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
    double normal_slow(std::int64_t j, unsigned layer) noexcept;

    std::uint64_t s_[4];
};

}  // namespace clino::host::sim
