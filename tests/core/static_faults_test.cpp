// The static inclinometer (`clino tilt`) under the fault kinds of the dynamic one: NaN bursts,
// missing rows, stuck and railed readings, spikes, time jumps, temperature jumps, at rest and
// during a slow tilt. Each run against the same stream undisturbed: no NaN output, the rows a
// check can see flagged, and back within 0.5 deg of the undisturbed run 2 s after the fault.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "clino/static_inclinometer.hpp"

namespace clino {
namespace {

constexpr double kRate_hz = 100.0;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

struct Row {
    AccSample<double> s;
    double t_s;  // the stream's own time (the sample may carry a corrupted one)
};

// 60 s: at rest at (20, -10) deg, from 20 s to 30 s a slow tilt of 1 deg/s in pitch, then rest.
std::vector<Row> stream() {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 1e-3);
    std::vector<Row> rows;
    for (int k = 0; k < 60 * static_cast<int>(kRate_hz); ++k) {
        const double t = k / kRate_hz;
        const double pitch = (20.0 + std::fmin(std::fmax(t - 20.0, 0.0), 10.0)) / kDeg;
        const double roll = -10.0 / kDeg;
        Row r;
        r.t_s = t;
        r.s.time_s = t;
        r.s.temp_degc = 25.0;
        r.s.acc_g = {std::sin(pitch) + noise(rng), std::cos(pitch) * std::sin(roll) + noise(rng),
                     std::cos(pitch) * std::cos(roll) + noise(rng)};
        rows.push_back(r);
    }
    return rows;
}

Vec3<double> up_of(const TiltOutput<double>& o) { return o.up; }

double angle_deg(const Vec3<double>& a, const Vec3<double>& b) {
    const Vec3<double> c = cross(a, b);
    return std::atan2(std::sqrt(norm_squared(c)), dot(a, b)) * kDeg;
}

struct Fault {
    std::string name;
    double t0_s, t1_s;
    std::function<void(std::vector<Row>&)> inject;
    std::uint16_t expected;  // every corrupted row carries one of these; 0: nothing can tell
};

void check(const Fault& f) {
    const std::vector<Row> clean = stream();
    std::vector<Row> bad = clean;
    f.inject(bad);
    StaticInclinometer<double> ref, inc;
    StaticInclinometerParams<double> p;
    p.sample_rate_hz = kRate_hz;
    p.full_scale_g = 2.0;
    ASSERT_EQ(ref.configure(p), InclinometerConfigError::kNone);
    ASSERT_EQ(inc.configure(p), InclinometerConfigError::kNone);
    std::vector<Vec3<double>> ref_up;
    for (const Row& r : clean) {
        ref.update(r.s);
        ref_up.push_back(up_of(ref.output()));
    }
    double last_off = f.t1_s, max_off = 0;
    long unflagged = 0;
    std::size_t k = 0;
    for (const Row& r : bad) {
        const std::uint16_t flags = inc.update(r.s);
        const TiltOutput<double> o = inc.output();
        ASSERT_TRUE(std::isfinite(o.theta_rad) && std::isfinite(o.psi_rad)) << f.name << " at " << r.t_s;
        // The noise estimate needs a few samples first (NaN while it has none: flag settling).
        ASSERT_TRUE(r.t_s < 1.0 || std::isfinite(o.theta_sigma_rad)) << f.name << " at " << r.t_s;
        while (clean[k].t_s < r.t_s) ++k;
        const double off = angle_deg(ref_up[k], up_of(o));
        if (r.t_s >= f.t0_s) max_off = std::fmax(max_off, off);
        if (r.t_s >= f.t0_s && off > 0.5) last_off = std::fmax(last_off, r.t_s);
        const AccSample<double>& c = clean[k].s;
        const bool changed = !(c.acc_g.x == r.s.acc_g.x && c.acc_g.y == r.s.acc_g.y && c.acc_g.z == r.s.acc_g.z);
        if (f.expected != 0 && changed && (flags & f.expected) == 0) ++unflagged;
    }
    std::printf("[ fault ] tilt: %-36s recovery %5.2f s  max off %7.2f deg  unflagged %ld\n", f.name.c_str(),
                last_off - f.t1_s, max_off, unflagged);
    EXPECT_EQ(unflagged, 0) << f.name;
    EXPECT_LE(last_off - f.t1_s, 2.0) << f.name;
}

template <typename Fn>
void rows_in(std::vector<Row>& rows, double t0, double t1, Fn fn) {
    for (Row& r : rows)
        if (r.t_s >= t0 && r.t_s < t1) fn(r.s);
}

TEST(StaticInclinometerFaults, EveryKindRecovers) {
    for (double t0 : {10.0, 24.0}) {  // at rest, during the slow tilt
        const std::string where = t0 < 20 ? " at rest" : " in motion";
        check({"NaN burst 2 s" + where, t0, t0 + 2,
               [t0](std::vector<Row>& r) { rows_in(r, t0, t0 + 2, [](AccSample<double>& s) { s.acc_g.y = std::nan(""); }); },
               kTiltInvalid});
        for (double len : {0.1, 5.0})
            check({"missing rows " + std::to_string(len) + " s" + where, t0, t0 + len,
                   [t0, len](std::vector<Row>& r) {
                       std::vector<Row> kept;
                       for (const Row& x : r)
                           if (x.t_s < t0 || x.t_s >= t0 + len) kept.push_back(x);
                       r = kept;
                   },
                   0});
        check({"stuck reading 2 s" + where, t0, t0 + 2,
               [t0](std::vector<Row>& r) {
                   Vec3<double> held{};
                   bool have = false;
                   rows_in(r, t0, t0 + 2, [&](AccSample<double>& s) {
                       if (!have) held = s.acc_g;
                       have = true;
                       s.acc_g = held;
                   });
               },
               0});  // a still part reads the same: no check can tell
        check({"railed x axis 1 s" + where, t0, t0 + 1,
               [t0](std::vector<Row>& r) { rows_in(r, t0, t0 + 1, [](AccSample<double>& s) { s.acc_g.x = 2.0; }); },
               kTiltSaturated});
        check({"spikes of 8 g" + where, t0, t0 + 1,
               [t0](std::vector<Row>& r) {
                   int k = 0;
                   rows_in(r, t0, t0 + 1, [&](AccSample<double>& s) {
                       if (k++ % 10 == 0) s.acc_g.z += 8.0;
                   });
               },
               kTiltSaturated | kTiltMotion});
        check({"time jump +-100 s" + where, t0, t0,
               [t0](std::vector<Row>& r) {
                   rows_in(r, t0, 1e9, [](AccSample<double>& s) { s.time_s += 100.0; });
                   rows_in(r, t0 + 5, 1e9, [](AccSample<double>& s) { s.time_s -= 200.0; });
               },
               0});
        check({"temperature +60 degC 1 s" + where, t0, t0 + 1,
               [t0](std::vector<Row>& r) { rows_in(r, t0, t0 + 1, [](AccSample<double>& s) { s.temp_degc += 60.0; }); },
               0});
    }
}

}  // namespace
}  // namespace clino
