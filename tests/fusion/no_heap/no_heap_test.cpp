// The no-heap proof of the dynamic inclinometer on the host: construction, configuration and the
// hot loop allocate nothing (the Cortex-M4F link map shows the same for the embedded build).
//
// This executable replaces the C allocator (malloc, calloc, realloc, free, aligned_alloc,
// posix_memalign, memalign, valloc, pvalloc) and every replaceable operator new/delete with the
// counting trap of tests/support/heap_trap.hpp. Each replacement counts its call while the trap
// is armed. The first tests show that the trap fires,
// through the very loop the later tests run (a hook that allocates every 1000th sample is
// counted exactly); only then is the loop run armed and required to count zero.
//
// The loop builds the filters inside the armed region, then feeds a generated IMU record (about
// 67 s at 200 Hz, repeated) that walks every path of update(): the first sample and
// re-initialisation after a gap (its first sample unusable), rest (zero-rate and zero-velocity
// updates, the tilt uncertainty raised at rest, the accelerometer mean travelling during a slow
// turn), rotations, shaking, a shock and a long vehicle-like acceleration (external acceleration,
// the velocity prior dropped; a speed input, accepted, then rejected), jerks the gyro misses (rejected updates, the update taken after the
// rejection timeout), gyro over-range and accelerometer saturation, free fall, NaN/Inf,
// implausible readings and time not increasing, a temperature ramp (a loaded model and the
// learner), three ways of giving the step (time stamps, dt_s, the nominal rate), output() per
// sample and before the first one, smoother records, checkpoints moved into a second instance,
// reset() and configure(). It counts the flags it saw, so the test also shows that those paths
// ran (line coverage of dynamic_inclinometer.hpp under this test: everything but the argument
// halving of one_minus_exp_neg, which needs a step beyond three time constants).
#include <gtest/gtest.h>
#include <malloc.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "clino/fusion/dynamic_inclinometer.hpp"
#include "support/heap_trap.hpp"

using clino_test::ArmedScope;
using clino_test::escape;
using clino_test::g_trap;

// ---- The trap counts every kind of allocation ---------------------------------------------------

TEST(FusionHeapTrap, CountsEveryAllocationFunctionWhileArmed) {
    struct alignas(64) Wide {
        double v[8];
    };
    long after[12] = {};
    long released = 0;
    {
        ArmedScope armed;
        int* a = new int(42);
        escape(a);
        after[0] = g_trap.allocations;
        int* b = new int[16];
        escape(b);
        after[1] = g_trap.allocations;
        Wide* c = new Wide{};
        escape(c);
        after[2] = g_trap.allocations;
        double* d = new (std::nothrow) double(1.0);
        escape(d);
        after[3] = g_trap.allocations;
        void* m = std::malloc(64);
        escape(m);
        after[4] = g_trap.allocations;
        void* z = std::calloc(4, 16);
        escape(z);
        after[5] = g_trap.allocations;
        m = std::realloc(m, 4096);
        escape(m);
        after[6] = g_trap.allocations;
        void* al = aligned_alloc(64, 128);
        escape(al);
        after[7] = g_trap.allocations;
        void* pm = nullptr;
        const int pm_status = posix_memalign(&pm, 64, 128);
        escape(pm);
        after[8] = g_trap.allocations + (pm_status == 0 ? 0 : 1000);
        void* ma = memalign(32, 64);
        escape(ma);
        after[9] = g_trap.allocations;
        {
            std::vector<double> v(1000, 1.0);
            escape(v.data());
            after[10] = g_trap.allocations;
        }
        delete a;
        delete[] b;
        delete c;
        delete d;
        std::free(m);
        std::free(z);
        std::free(al);
        std::free(pm);
        std::free(ma);
        released = g_trap.releases;
    }
    for (long i = 0; i < 11; ++i) EXPECT_EQ(after[i], i + 1) << "allocation " << i;
    EXPECT_EQ(released, 10);  // the vector's buffer and the nine above
}

TEST(FusionHeapTrap, CountsNothingWhileDisarmed) {
    g_trap.allocations = 0;
    g_trap.releases = 0;
    std::vector<double> v(100, 1.0);
    escape(v.data());
    EXPECT_EQ(g_trap.allocations, 0);
    EXPECT_EQ(g_trap.releases, 0);
}

// ---- The record ---------------------------------------------------------------------------------

namespace {

using clino::FusionSample;
using clino::Quaternion;
using clino::Vec3;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kRateHz = 200.0;
constexpr double kStep = 1.0 / kRateHz;
constexpr double kGyroFullScale = 250.0 * kDeg;  // rad/s
constexpr double kAccFullScale = 4.0;            // g

// One stretch of the record: a constant body rate (sensor frame) and an external acceleration
// (Earth frame, g), both optionally oscillating.
struct Segment {
    double duration_s;
    Vec3<double> rate_rads;
    Vec3<double> ext_g;
    double shake_hz;  // 0: constant; else rate and acceleration times sin(2 pi f t)
    bool gyro_blind = false;  // the gyro reads its bias only: the accelerometer disagrees
    bool gap_before = false;  // 1 s without samples before the segment
    bool speed = false;       // a forward speed at 20 Hz (the integral of ext_g.x), held after
};

struct Record {
    std::vector<FusionSample<double>> samples;  // time_s from 0, dt_s NaN
    std::vector<char> gap_before;               // a 1 s gap before this sample
    double duration_s = 0;                      // of one lap, the gap included
};

double clip(double v, double lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

// About 67 s at 200 Hz (the gap included): every situation the filter handles.
Record make_record() {
    const Vec3<double> zero{};
    const Segment segments[] = {
        {4.0, zero, zero, 0},                              // rest at the starting tilt: rest, bias
        {2.0, {45 * kDeg, 0, 0}, zero, 0},                 // a turn about x
        {3.0, zero, zero, 0},                              // rest
        {2.0, {0, 0, 90 * kDeg}, zero, 0},                 // about the vertical-ish z axis
        {2.0, {0, -30 * kDeg, 20 * kDeg}, zero, 0},        // a skew turn
        {3.0, {20 * kDeg, 10 * kDeg, 0}, {0.3, 0.2, 0}, 2.0},  // shaking: external acceleration
        {0.2, zero, {2.0, 0, 0}, 0},                       // a shock: |a| far from 1 g
        {2.0, zero, zero, 0},
        {9.0, zero, {0.25, 0, 0}, 0, false, false, true},  // a vehicle: sustained acceleration, a speed
        {2.0, zero, zero, 0},
        {0.4, {0, 300 * kDeg, 0}, zero, 0},                // beyond the gyro's full scale
        {3.0, zero, zero, 0},                              // rest: the tilt recovered
        {0.05, zero, {12.0, 0, 0}, 0},                     // beyond the accelerometer's full scale
        {3.0, zero, zero, 0},
        {2.0, {-45 * kDeg, 0, 0}, zero, 0},
        {6.0, zero, zero, 0},                              // long rest: the temperature learner
        {2.0, {0, 20 * kDeg, 0}, zero, 0},
        {6.0, zero, zero, 0},
        {0.02, {125 * kDeg, 0, 0}, zero, 0, true},         // a jerk of 2.5 deg the gyro misses, just
        {4.0, zero, zero, 0},                              //   before rest: the tilt uncertainty raised
        {4.0, {1.5 * kDeg, 0, 0}, zero, 0},                // a turn as slow as rest: the mean travels
        {2.0, zero, zero, 0},
        {0.05, {600 * kDeg, 0, 0}, zero, 0, true},         // a jerk of 30 deg the gyro misses: rejected,
        {1.0, zero, zero, 0},                              //   then taken after the timeout
        {3.0, zero, zero, 0, false, true},                 // a gap of 1 s: re-initialised
    };
    const Vec3<double> bias{0.3 * kDeg, -0.2 * kDeg, 0.4 * kDeg};
    std::uint32_t state = 20240611u;
    auto noise = [&state]() {  // uniform in [-1, 1) * sqrt(3): unit variance
        state = state * 1664525u + 1013904223u;
        return (static_cast<double>(state >> 8) / 8388608.0 - 1.0) * 1.7320508075688772;
    };
    const double gyro_sigma = 0.005 * kDeg * std::sqrt(kRateHz / 2);  // 5 mdps/sqrt(Hz)
    const double acc_sigma = 150e-6 * std::sqrt(kRateHz / 2);        // 150 ug/sqrt(Hz)

    Record r;
    std::size_t gap = 0;
    Quaternion<double> q = clino::quaternion_from_up(Vec3<double>{0.17, -0.34, 0.92});
    double t = 0;
    double speed_mps = 0;
    bool speed_on = false;  // from the vehicle on: speed readings (then disagreeing: rejected)
    for (const Segment& seg : segments) {
        speed_on = speed_on || seg.speed;
        const long n = std::lround(seg.duration_s * kRateHz);
        if (seg.gap_before) gap = r.samples.size();
        for (long k = 0; k < n; ++k) {
            const double shake = seg.shake_hz > 0 ? std::sin(2 * 3.14159265358979323846 * seg.shake_hz * t) : 1.0;
            const Vec3<double> w = shake * seg.rate_rads;
            q = clino::normalized(q * clino::quaternion_from_rotation_vector(kStep * w));
            const clino::Mat3<double> R = clino::rotation_matrix(q);
            const Vec3<double> ext = clino::transpose(R) * (shake * seg.ext_g);  // into the sensor frame
            const Vec3<double> a = clino::up_in_sensor(q) + ext;
            FusionSample<double> s;
            t += kStep;
            s.time_s = t;
            for (int i = 0; i < 3; ++i) {
                s.acc_g[i] = clip(a[i] + acc_sigma * noise(), kAccFullScale);
                s.gyr_rads[i] = clip((seg.gyro_blind ? 0.0 : w[i]) + bias[i] + gyro_sigma * noise(), kGyroFullScale);
            }
            s.temp_degc = 25.0 + 10.0 * t / 60.0;
            if (seg.speed) speed_mps += 9.80665 * seg.ext_g.x * kStep;
            if (speed_on && r.samples.size() % 10 == 0) s.speed_mps = speed_mps;
            r.samples.push_back(s);
        }
    }
    const std::size_t n = r.samples.size();
    r.gap_before.assign(n, 0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    // Bad samples in motion and at rest.
    r.samples[n / 10].acc_g.y = nan;
    r.samples[n / 7].gyr_rads.z = inf;
    r.samples[n / 5].acc_g.x = 300.0;  // finite, implausible
    r.samples[n / 3].time_s = r.samples[n / 3 - 1].time_s;  // time not increasing
    r.samples[n / 3].dt_s = 0;                               // (and no usable step in dt mode)
    // Free fall: no direction for a few samples.
    for (std::size_t i = n / 2; i < n / 2 + 5; ++i) r.samples[i].acc_g = {0, 0, 0};
    // No temperature at first (the reading is optional): the low-pass starts later.
    for (std::size_t i = 0; i < 10; ++i) r.samples[i].temp_degc = nan;
    // The gap, whose first sample is a free fall (initialisation fails, the next succeeds).
    r.samples[gap].acc_g = {0, 0, 0};
    for (std::size_t i = gap; i < n; ++i) r.samples[i].time_s += 1.0;
    r.gap_before[gap] = 1;
    r.gap_before[gap + 1] = 1;  // the step from the last accepted sample is still the gap
    r.duration_s = r.samples.back().time_s;
    return r;
}

const Record& record() {
    static const Record r = make_record();
    return r;
}

// How the time step reaches the filter.
enum class Timing { kStamps, kDt, kNominalRate };

template <typename T>
std::vector<FusionSample<T>> samples_for(Timing timing) {
    const Record& r = record();
    std::vector<FusionSample<T>> out(r.samples.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const FusionSample<double>& s = r.samples[i];
        FusionSample<T>& o = out[i];
        o.acc_g = {static_cast<T>(s.acc_g.x), static_cast<T>(s.acc_g.y), static_cast<T>(s.acc_g.z)};
        o.gyr_rads = {static_cast<T>(s.gyr_rads.x), static_cast<T>(s.gyr_rads.y), static_cast<T>(s.gyr_rads.z)};
        o.temp_degc = static_cast<T>(s.temp_degc);
        o.speed_mps = static_cast<T>(s.speed_mps);
        if (timing == Timing::kStamps) o.time_s = static_cast<T>(s.time_s);  // the lap offset is added in the loop
        if (timing == Timing::kDt) {
            // The step since the last accepted sample: the second sample of the gap follows the
            // refused first one.
            double dt = kStep;
            if (r.gap_before[i]) dt = r.gap_before[i - 1] ? 1.0 + 2 * kStep : 1.0 + kStep;
            if (s.dt_s == 0.0) dt = 0.0;  // no usable step: refused
            o.dt_s = static_cast<T>(dt);
        }
    }
    return out;
}

struct LoopResult {
    long allocations = 0;
    long releases = 0;
    long iterations = 0;
    std::uint16_t flags_seen = 0;  // OR of every sample's flags
    long reinitialised = 0;
    long rest = 0;
    long fused = 0;
    long recorded = 0;
    long checkpoints = 0;
    long no_estimate = 0;  // outputs before the first sample
    long config_errors = 0;
    int tempco_pairs = 0;  // most pairs the learner held
    bool model_valid = false;  // current_temperature_model() was valid at some point
    double checksum = 0;
};

// Builds two filters inside the armed region and runs `laps` laps of the record through them,
// calling hook(i) every sample (the self-check's deliberate allocation; a no-op otherwise).
template <typename T, typename Hook>
LoopResult run_hot_loop(Timing timing, bool full_featured, int laps, Hook hook) {
    using Filter = clino::DynamicInclinometer<T>;
    const std::vector<FusionSample<T>> samples = samples_for<T>(timing);  // before arming
    const T lap_s = static_cast<T>(record().duration_s);

    LoopResult r;
    {
        ArmedScope armed;
        typename Filter::Params p;
        p.gyro_full_scale_rads = static_cast<T>(kGyroFullScale);
        p.acc_full_scale_g = static_cast<T>(kAccFullScale);
        p.gyro_noise_density_rads_per_rthz = static_cast<T>(0.005 * kDeg);
        p.acc_noise_density_g_per_rthz = T(150e-6);
        p.learn_tempco = full_featured;
        if (full_featured) {
            // External acceleration correlated over less than a filter period and a tighter gate:
            // a jerk the gyro misses is rejected (with the defaults the adaptive noise takes it
            // at once); a short rejection timeout and a short rest make the paths after them run.
            p.ext_acc_correlation_time_s = T(0.01);
            p.gate_sigma = T(3);
            p.reject_timeout_s = T(0.1);
            p.rest_min_duration_s = T(0.1);
        }
        if (timing == Timing::kNominalRate) p.sample_rate_hz = static_cast<T>(kRateHz);
        clino::AccCalibration<T> cal;
        cal.offset_g = {T(0.002), T(-0.001), T(0.003)};
        cal.gain.m[0][1] = T(0.001);
        cal.offset_drift[0] = {T(1e-5), T(0), T(-1e-5)};
        cal.offset_order = 1;
        cal.offset_sigma_g = T(0.002);
        clino::GyroTemperatureModel<T> model;
        model.valid = true;
        model.ref_degc = T(25);
        model.bias_at_ref_rads = {static_cast<T>(0.3 * kDeg), static_cast<T>(-0.2 * kDeg), static_cast<T>(0.4 * kDeg)};
        model.slope_rads_per_degc = {static_cast<T>(0.001 * kDeg), T(0), T(0)};

        Filter a;
        Filter b;
        Filter* f = &a;
        Filter* spare = &b;
        for (Filter* g : {&a, &b}) {
            if (g->configure(p) != clino::FusionConfigError::kNone) ++r.config_errors;
            if (full_featured) {
                g->set_calibration(cal);
                g->set_temperature_model(model);
            }
        }
        clino::FusionStep<T> step;
        long i = 0;
        for (int lap = 0; lap < laps; ++lap) {
            if (lap % 3 == 1) {  // the first sample again, bias unknown
                f->reset();
                if ((f->output().flags & clino::kFusionNoEstimate) != 0) ++r.no_estimate;
            }
            if (lap % 3 == 2 && f->configure(p) != clino::FusionConfigError::kNone) ++r.config_errors;
            const T offset = static_cast<T>(lap) * lap_s;  // the laps follow each other at the rate
            for (std::size_t k = 0; k < samples.size(); ++k, ++i) {
                FusionSample<T> s = samples[k];
                if (timing == Timing::kStamps) s.time_s += offset;
                const bool with_step = ((i / 7) & 1) != 0;  // with and without a smoother record
                const std::uint16_t flags = f->update(s, with_step ? &step : nullptr);
                r.flags_seen = static_cast<std::uint16_t>(r.flags_seen | flags);
                if ((flags & clino::kFusionReinitialised) != 0) ++r.reinitialised;
                if ((flags & clino::kFusionRest) != 0) ++r.rest;
                if (with_step && step.recorded) ++r.recorded;
                if (f->diagnostics().fused) ++r.fused;
                const typename Filter::Output o = f->output();
                if (!std::isnan(o.tilt_sigma_rad))
                    r.checksum += static_cast<double>(o.pitch_rad + o.roll_rad + o.linear_acc_g.x + o.tilt_sigma_rad);
                const int pairs = f->state().tempco.count();
                if (pairs > r.tempco_pairs) r.tempco_pairs = pairs;
                if (k % 1000 == 500) r.model_valid = r.model_valid || f->current_temperature_model().valid;
                if (i % 3001 == 3000) {  // a checkpoint, restored into the other instance
                    const typename Filter::State saved = f->state();
                    spare->set_state(saved);
                    Filter* t = f;
                    f = spare;
                    spare = t;
                    ++r.checkpoints;
                }
                hook(i);
            }
        }
        r.iterations = i;
        r.allocations = g_trap.allocations;
        r.releases = g_trap.releases;
    }
    return r;
}

constexpr int kLaps = 12;  // 12 x 13 144 = 157 728 samples per run

template <typename T>
void expect_no_heap(Timing timing, bool full_featured) {
    const LoopResult r = run_hot_loop<T>(timing, full_featured, kLaps, [](long) {});
    EXPECT_GT(r.iterations, 100000);
    EXPECT_EQ(r.config_errors, 0);
    EXPECT_EQ(r.allocations, 0) << "heap allocations in " << r.iterations << " samples";
    EXPECT_EQ(r.releases, 0) << "heap releases in " << r.iterations << " samples";
    // The loop ran the paths it claims to.
    using namespace clino;
    for (const std::uint16_t bit : {kFusionInvalid, kFusionAccSaturated, kFusionGyroSaturated, kFusionRest,
                                    kFusionExternalAcc, kFusionReinitialised})
        EXPECT_NE(r.flags_seen & bit, 0) << "flag " << bit << " never seen";
    if (timing != Timing::kNominalRate) {  // no gap without a clock
        EXPECT_NE(r.flags_seen & kFusionGap, 0);
    }
    EXPECT_GT(r.rest, 1000);
    EXPECT_GT(r.fused, 1000);
    EXPECT_GT(r.recorded, 1000);
    EXPECT_GT(r.checkpoints, 40);
    EXPECT_EQ(r.no_estimate, kLaps / 3);
    ::testing::Test::RecordProperty("samples", std::to_string(r.iterations));
    ::testing::Test::RecordProperty("flags_seen", std::to_string(r.flags_seen));
    if (full_featured) {
        EXPECT_NE(r.flags_seen & kFusionRejected, 0) << "no accelerometer update rejected";
        EXPECT_GT(r.tempco_pairs, 0);
        EXPECT_TRUE(r.model_valid);
    }
    EXPECT_TRUE(std::isfinite(r.checksum));
}

}  // namespace

// The trap catches an allocation in the very loop the proofs below run.
TEST(FusionHeapTrap, CountsADeliberateAllocationInTheHotLoop) {
    const LoopResult r = run_hot_loop<float>(Timing::kStamps, true, 1, [](long i) {
        if (i % 1000 == 0) {
            double* p = new double(static_cast<double>(i));
            escape(p);
            delete p;
        }
    });
    ASSERT_GT(r.iterations, 1000);
    EXPECT_EQ(r.allocations, (r.iterations + 999) / 1000);
    EXPECT_EQ(r.releases, (r.iterations + 999) / 1000);
    const LoopResult m = run_hot_loop<double>(Timing::kDt, false, 1, [](long i) {
        if (i == 777) {
            void* p = std::malloc(16);
            escape(p);
            std::free(p);
        }
    });
    EXPECT_EQ(m.allocations, 1);
    EXPECT_EQ(m.releases, 1);
}

TEST(FusionNoHeap, FloatTimeStampsCalibrationAndTemperature) { expect_no_heap<float>(Timing::kStamps, true); }
TEST(FusionNoHeap, FloatStepGivenAsDt) { expect_no_heap<float>(Timing::kDt, false); }
TEST(FusionNoHeap, FloatNominalRate) { expect_no_heap<float>(Timing::kNominalRate, true); }
TEST(FusionNoHeap, DoubleTimeStampsCalibrationAndTemperature) { expect_no_heap<double>(Timing::kStamps, true); }
TEST(FusionNoHeap, DoubleStepGivenAsDt) { expect_no_heap<double>(Timing::kDt, false); }
TEST(FusionNoHeap, DoubleNominalRate) { expect_no_heap<double>(Timing::kNominalRate, true); }
