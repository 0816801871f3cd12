// Every parameter of the dynamic inclinometer has a stated range (fusion_param_range()), and
// configure(), `--set` and `--params` enforce it: both ends are accepted, just beyond is refused
// with the range in the message, and the filter works at every end (finite outputs on a record
// with motion, rests and bad samples).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "clino/host/errors.hpp"
#include "clino/host/fusion/fusion_params.hpp"
#include "fusion_support.hpp"

namespace clino::fusion_test {
namespace {

template <typename T>
using Range = FusionParamRange<T>;

// The parameters with `field` at `value`, the bias sigmas kept in order (a property of the pair).
template <typename T>
DynamicInclinometerParams<T> with(const Range<T>& r, T value) {
    DynamicInclinometerParams<T> p;
    T& field = fusion_param_value(p, r);
    field = value;
    if (&field == &p.gyro_bias_sigma_max_rads && p.gyro_bias_sigma_init_rads > value) p.gyro_bias_sigma_init_rads = value;
    if (&field == &p.gyro_bias_sigma_init_rads && p.gyro_bias_sigma_max_rads < value) p.gyro_bias_sigma_max_rads = value;
    return p;
}

// The offset of a field of the double parameters, as the ranges hold it.
std::size_t offset_of(double DynamicInclinometerParams<double>::*field) {
    const DynamicInclinometerParams<double> p{};
    return static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(&(p.*field)) -
                                    reinterpret_cast<const unsigned char*>(&p));
}

TEST(FusionParamRanges, DefaultsLieInTheirRanges) {
    FusionParamRange<double> r[kFusionParamRanges];
    for (int k = 0; k < kFusionParamRanges; ++k) r[k] = fusion_param_range<double>(k);
    const DynamicInclinometerParams<double> d;
    for (int i = 0; i < kFusionParamRanges; ++i) {
        const double v = fusion_param_value(d, r[i]);
        EXPECT_TRUE((r[i].zero_is_off && v == 0) || (v >= r[i].lo && v <= r[i].hi)) << i;
        EXPECT_LT(r[i].lo, r[i].hi) << i;
    }
}

TEST(FusionParamRanges, EveryFileParameterHasOneRange) {
    FusionParamRange<double> r[kFusionParamRanges];
    for (int k = 0; k < kFusionParamRanges; ++k) r[k] = fusion_param_range<double>(k);
    std::set<int> used;
    for (const auto& info : host::fusion_param_table()) {
        if (info.field == nullptr) continue;  // learn_tempco: 0 or 1
        // The speed axis is one unit vector, checked as such (FusionVehicle.TheSpeedAxisIsAParameter).
        if (std::string(info.name).rfind("speed_axis_", 0) == 0) continue;
        int found = -1;
        for (int i = 0; i < kFusionParamRanges; ++i)
            if (r[i].offset == offset_of(info.field)) found = i;
        EXPECT_GE(found, 0) << info.name << " has no range";
        used.insert(found);
    }
    EXPECT_EQ(static_cast<int>(used.size()), kFusionParamRanges);
}

template <typename T>
void ends_are_accepted_and_beyond_refused() {
    FusionParamRange<T> r[kFusionParamRanges];
    for (int k = 0; k < kFusionParamRanges; ++k) r[k] = fusion_param_range<T>(k);
    for (int i = 0; i < kFusionParamRanges; ++i) {
        const T lo = r[i].lo, hi = r[i].hi;
        EXPECT_EQ(DynamicInclinometer<T>::validate(with(r[i], lo)), FusionConfigError::kNone) << i;
        EXPECT_EQ(DynamicInclinometer<T>::validate(with(r[i], hi)), FusionConfigError::kNone) << i;
        const T below = lo > T(0) ? lo * T(0.999) : T(-1e-6);
        EXPECT_NE(DynamicInclinometer<T>::validate(with(r[i], below)), FusionConfigError::kNone) << i;
        EXPECT_NE(DynamicInclinometer<T>::validate(with(r[i], hi * T(1.001))), FusionConfigError::kNone) << i;
        EXPECT_NE(DynamicInclinometer<T>::validate(with(r[i], std::numeric_limits<T>::quiet_NaN())),
                  FusionConfigError::kNone)
            << i;
        if (r[i].zero_is_off) {
            EXPECT_EQ(DynamicInclinometer<T>::validate(with(r[i], T(0))), FusionConfigError::kNone) << i;
        }
    }
}

TEST(FusionParamRanges, EndsAreAcceptedBeyondIsRefusedDouble) { ends_are_accepted_and_beyond_refused<double>(); }
TEST(FusionParamRanges, EndsAreAcceptedBeyondIsRefusedFloat) { ends_are_accepted_and_beyond_refused<float>(); }

// The values of the issue: each turned every estimate into NaN with flags 0.
TEST(FusionParamRanges, HugeValuesAreRefusedWithTheRange) {
    for (const char* a : {"gyro_noise_density_dps_per_rthz=1e200", "gyro_bias_walk_dps_per_rts=1e160",
                          "acc_noise_density_ug_per_rthz=1e160", "gate_sigma=1e160", "velocity_sigma_mps=1e160",
                          "ext_acc_floor_g=1e160", "gyro_delay_periods=1e20", "motion_frequency_hz=1e160"}) {
        host::FusionParams p;
        host::set_fusion_param(p, a);
        try {
            host::check_fusion_params(p);
            ADD_FAILURE() << a << " accepted";
        } catch (const host::UsageError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find("range"), std::string::npos) << m;
            EXPECT_NE(m.find(std::string(a).substr(0, std::string(a).find('='))), std::string::npos) << m;
        }
    }
}

// The filter at each end of each range, the others at their defaults: rest, turns with a lever
// arm, a NaN burst, a gap, rest. Every output finite, the quaternion a unit one.
template <typename T>
void works_at_every_end() {
    static const auto rec = [] {
        TrajectoryParts parts = turning(3.0, 3, 90.0, 1.0, 0.3, 3.0);
        parts.lever_arm_m = {0.08, -0.05, 0.03};
        return simulate(parts, consumer_imu(100.0), 100.0, 61);
    }();
    FusionParamRange<T> r[kFusionParamRanges];
    for (int k = 0; k < kFusionParamRanges; ++k) r[k] = fusion_param_range<T>(k);
    for (int i = 0; i < kFusionParamRanges; ++i) {
        for (T v : {r[i].lo, r[i].hi}) {
            DynamicInclinometer<T> f;
            ASSERT_EQ(f.configure(with(r[i], v)), FusionConfigError::kNone) << i;
            std::uint16_t seen = 0;
            for (std::size_t k = 0; k < rec.size(); ++k) {
                if (k >= 400 && k < 420) continue;  // a 0.2 s gap
                FusionSample<T> s = sample_of<T>(rec[k], true);
                if (k >= 500 && k < 510) s.acc_g.x = std::numeric_limits<T>::quiet_NaN();
                seen = static_cast<std::uint16_t>(seen | f.update(s));
                const auto o = f.output();
                ASSERT_TRUE(std::isfinite(o.up.x) && std::isfinite(o.up.y) && std::isfinite(o.up.z) &&
                            std::isfinite(o.tilt_sigma_rad) && std::isfinite(o.q.w))
                    << "parameter " << i << " = " << v << ", sample " << k;
                const double qn = double(o.q.w) * double(o.q.w) + double(o.q.x) * double(o.q.x) +
                                  double(o.q.y) * double(o.q.y) + double(o.q.z) * double(o.q.z);
                ASSERT_NEAR(qn, 1.0, 1e-3) << "parameter " << i << " = " << v << ", sample " << k;
            }
            for (T p : f.state().P) ASSERT_TRUE(std::isfinite(p)) << i;
            EXPECT_NE(seen & kFusionInvalid, 0) << i;  // the NaN rows said so
        }
    }
}

TEST(FusionParamRanges, TheFilterWorksAtEveryEndDouble) { works_at_every_end<double>(); }
TEST(FusionParamRanges, TheFilterWorksAtEveryEndFloat) { works_at_every_end<float>(); }

}  // namespace
}  // namespace clino::fusion_test
