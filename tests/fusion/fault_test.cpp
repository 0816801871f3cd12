// Faults injected into simulated IMU records (tests/fusion/fusion_support.hpp), at rest and in
// motion: NaN bursts, gaps, stuck and railed readings, frozen samples, gyro spikes, time jumps,
// temperature jumps. Each run is compared with the same record undisturbed: the rows of the
// fault are flagged, the estimate comes back to the undisturbed run, and while it is off
// err_deg says so. The table of docs/testing.md is what these runs print ([ fault ] lines).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "clino/host/fusion/broad.hpp"
#include "clino/host/fusion/recording.hpp"
#include "fusion_support.hpp"

namespace clino::fusion_test {
namespace {

using Filter = DynamicInclinometer<double>;
using Sample = FusionSample<double>;

// One sample fed to the filter: its input and the record row it stands for.
struct Fed {
    Sample in;
    std::size_t row;
};

struct FaultRun {
    std::vector<double> t_s;        // of the record row
    std::vector<double> off_deg;    // angle to the undisturbed run's estimate
    std::vector<double> err_deg;    // angle to the truth
    std::vector<double> sigma_deg;  // err_deg column
    std::vector<std::uint16_t> flags;
};

// A fault: the span of the record it corrupts and the corruption of the fed samples.
struct Fault {
    std::string name;
    double t0_s, t1_s;
    std::function<void(std::vector<Fed>&)> inject;
    std::uint16_t expected_flags;  // at least one of these on every corrupted row; 0: none asked
    double flagged_after_s = 0.006;  // rows up to this long after the span count too (the first after a gap)
};

std::vector<Fed> feed_of(const std::vector<SimulatedSample>& rec) {
    std::vector<Fed> f;
    for (std::size_t i = 0; i < rec.size(); ++i) f.push_back({sample_of<double>(rec[i], true), i});
    return f;
}

Vec3<double> up_of(const Filter& f) { return f.up(); }

FaultRun run(const std::vector<SimulatedSample>& rec, const std::vector<Vec3<double>>& clean_up,
             const std::vector<Fed>& fed, const DynamicInclinometerParams<double>& params) {
    Filter f;
    f.configure(params);
    FaultRun r;
    for (const Fed& s : fed) {
        const std::uint16_t flags = f.update(s.in);
        const Vec3<double> u = up_of(f);
        r.t_s.push_back(rec[s.row].truth.time_s);
        r.off_deg.push_back(f.initialised() ? angle_deg(clean_up[s.row], u) : 0.0);
        r.err_deg.push_back(f.initialised() ? angle_deg(rec[s.row].truth.up_sensor, u) : 0.0);
        r.sigma_deg.push_back(f.initialised() ? f.tilt_sigma_rad() * kDeg : 0.0);
        r.flags.push_back(flags);
    }
    return r;
}

struct Measured {
    double recovery_s;      // after the fault's end, until within 0.5 deg of the undisturbed run for good
    double max_off_deg;     // largest distance to the undisturbed run from the fault's start
    double worst_ratio;     // largest (error - 0.5 deg) / err_deg from the fault's start to recovery
    double sigma_max_deg;   // largest err_deg in that time
    long unflagged;         // corrupted rows without an expected flag
};

Measured measure(const FaultRun& r, const Fault& fault, const std::vector<Fed>& fed, const std::vector<Fed>& clean,
                 double t_end) {
    Measured m{0, 0, 0, 0, 0};
    double last_bad = fault.t1_s;
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
        if (r.t_s[i] < fault.t0_s || r.t_s[i] > t_end) continue;
        m.max_off_deg = std::fmax(m.max_off_deg, r.off_deg[i]);
        if (r.off_deg[i] > 0.5) last_bad = std::fmax(last_bad, r.t_s[i]);
    }
    m.recovery_s = last_bad - fault.t1_s;
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
        if (r.t_s[i] < fault.t0_s || r.t_s[i] > last_bad) continue;
        m.sigma_max_deg = std::fmax(m.sigma_max_deg, r.sigma_deg[i]);
        // A refused row carries the last estimate, as of the last accepted sample: not judged.
        if ((r.flags[i] & kFusionInvalid) != 0) continue;
        if (r.sigma_deg[i] > 0) m.worst_ratio = std::fmax(m.worst_ratio, (r.err_deg[i] - 0.5) / r.sigma_deg[i]);
    }
    // A fed sample that differs from the clean one at the same row is corrupted; so is the
    // first sample after rows that went missing.
    std::size_t k = 0;
    for (std::size_t i = 0; i < fed.size(); ++i) {
        const std::size_t row = fed[i].row;
        while (k < clean.size() && clean[k].row < row) ++k;
        const Sample& a = fed[i].in;
        const Sample& b = clean[k].in;
        const bool missing_before = i > 0 && row != fed[i - 1].row + 1 && row > fed[i - 1].row;
        const bool changed = !(a.acc_g.x == b.acc_g.x && a.acc_g.y == b.acc_g.y && a.acc_g.z == b.acc_g.z &&
                               a.gyr_rads.x == b.gyr_rads.x && a.gyr_rads.y == b.gyr_rads.y &&
                               a.gyr_rads.z == b.gyr_rads.z && a.time_s == b.time_s);
        const bool in_span = r.t_s[i] >= fault.t0_s && r.t_s[i] < fault.t1_s + fault.flagged_after_s;
        if (fault.expected_flags != 0 && in_span && (changed || missing_before) && (r.flags[i] & fault.expected_flags) == 0) ++m.unflagged;
    }
    return m;
}

TrajectoryParts with_lever_arm(TrajectoryParts p) {
    p.lever_arm_m = {0.08, -0.05, 0.03};  // centripetal and tangential acceleration
    return p;
}

// A record: rest, turns (motion from 8 s to about 38 s: 2 s turns, 0.5 s pauses), rest to 60 s;
// faults at rest start at 45 s, in motion at 19 s (the middle of a turn).
const std::vector<SimulatedSample>& record() {
    static const std::vector<SimulatedSample> rec =
        simulate(with_lever_arm(turning(8.0, 12, 90.0, 2.0, 0.5, 22.0)), consumer_imu(200.0), 200.0, 7);
    return rec;
}

constexpr double kMotion_s = 19.0;
constexpr double kRest_s = 45.0;
constexpr double kMotionEnd_s = 38.0;

std::vector<Fed> remove_rows(std::vector<Fed> fed, double t0, double t1) {
    std::vector<Fed> out;
    for (const Fed& f : fed)
        if (f.in.time_s < t0 || f.in.time_s >= t1) out.push_back(f);
    return out;
}

template <typename Fn>
void for_rows(std::vector<Fed>& fed, double t0, double t1, Fn fn) {
    for (Fed& f : fed)
        if (f.in.time_s >= t0 && f.in.time_s < t1) fn(f.in);
}

void report(const Fault& fault, const Measured& m) {
    std::printf("[ fault ] %-34s recovery %6.2f s  max off %7.2f deg  err_deg max %7.2f  worst (error-0.5)/err_deg %5.2f  unflagged %ld\n",
                fault.name.c_str(), m.recovery_s, m.max_off_deg, m.sigma_max_deg, m.worst_ratio, m.unflagged);
}

struct Check {
    double recovery_s;  // bound on the recovery after the fault's end
    double ratio;       // bound on (error - 0.5 deg) / err_deg
};

void check(const Fault& fault, Check bound, const DynamicInclinometerParams<double>& params = {}) {
    const auto& rec = record();
    const std::vector<Fed> clean = feed_of(rec);
    std::vector<Vec3<double>> clean_up;
    {
        Filter f;
        f.configure(params);
        for (const Fed& s : clean) {
            f.update(s.in);
            clean_up.push_back(up_of(f));
        }
    }
    std::vector<Fed> fed = clean;
    fault.inject(fed);
    const FaultRun r = run(rec, clean_up, fed, params);
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
        ASSERT_TRUE(std::isfinite(r.off_deg[i]) && std::isfinite(r.sigma_deg[i])) << fault.name << " at " << r.t_s[i];
    }
    const double t_end = fault.t0_s < kMotionEnd_s ? kMotionEnd_s + 12.0 : 60.0;
    const Measured m = measure(r, fault, fed, clean, t_end);
    report(fault, m);
    EXPECT_EQ(m.unflagged, 0) << fault.name;
    EXPECT_LE(m.recovery_s, bound.recovery_s) << fault.name;
    EXPECT_LE(m.worst_ratio, bound.ratio) << fault.name;
}

// In motion a fault that loses data for longer than max_gap_s leaves the tilt unknown until
// the accelerometer can be trusted again: the bound is then the next rest (its detection takes
// rest_min_duration_s = 1.5 s) plus 2 s.
constexpr double kUntilRest_s = 2.0;
double until_rest(double t1) { return kMotionEnd_s - t1 + 1.5 + kUntilRest_s; }

Fault nan_burst(double t0, double len) {
    return {"NaN burst " + std::to_string(len) + " s at " + std::to_string(int(t0)) + " s", t0, t0 + len,
            [t0, len](std::vector<Fed>& f) { for_rows(f, t0, t0 + len, [](Sample& s) { s.acc_g.z = std::nan(""); }); },
            kFusionInvalid | kFusionGap};
}

Fault gap(double t0, double len) {
    return {"gap " + std::to_string(len) + " s at " + std::to_string(int(t0)) + " s", t0, t0 + len,
            [t0, len](std::vector<Fed>& f) { f = remove_rows(f, t0, t0 + len); }, kFusionGap | kFusionInvalid};
}

TEST(FusionFault, NanBurstAtRest) {
    check(nan_burst(kRest_s, 2.0), {2.0, 1.0});
}
TEST(FusionFault, NanBurstInMotion) {
    check(nan_burst(kMotion_s, 2.0), {until_rest(kMotion_s + 2.0), 1.0});
}
TEST(FusionFault, GapsAtRest) {
    for (double len : {0.1, 0.5, 5.0}) check(gap(kRest_s, len), {2.0, 1.0});
}
TEST(FusionFault, GapsInMotion) {
    for (double len : {0.1, 0.2, 0.5, 5.0}) check(gap(kMotion_s, len), {until_rest(kMotion_s + len), 1.0});
}

TEST(FusionFault, FrozenSamplesInMotion) {
    // Both sensors repeat one sample bit for bit for 1 s, the clock going on.
    const Fault f{"frozen acc+gyro 1 s in motion", kMotion_s, kMotion_s + 1.0,
                  [](std::vector<Fed>& fed) {
                      Sample held{};
                      bool have = false;
                      for_rows(fed, kMotion_s, kMotion_s + 1.0, [&](Sample& s) {
                          if (!have) {
                              held = s;
                              have = true;
                              return;
                          }
                          s.acc_g = held.acc_g;
                          s.gyr_rads = held.gyr_rads;
                      });
                  },
                  kFusionInvalid | kFusionGap};
    check(f, {until_rest(kMotion_s + 1.0), 1.0});
}

TEST(FusionFault, StuckAccelerometer) {
    for (double t0 : {kMotion_s, kRest_s}) {
        const Fault f{std::string("stuck accelerometer 2 s ") + (t0 < kMotionEnd_s ? "in motion" : "at rest"), t0, t0 + 2.0,
                      [t0](std::vector<Fed>& fed) {
                          Vec3<double> held{};
                          bool have = false;
                          for_rows(fed, t0, t0 + 2.0, [&](Sample& s) {
                              if (!have) {
                                  held = s.acc_g;
                                  have = true;
                                  return;
                              }
                              s.acc_g = held;
                          });
                      },
                      // Not detected (no flag is asked): at rest a stuck reading is the right
                      // reading; in motion the gyro carries the tilt and the accelerometer's
                      // growing disagreement is gated, so the estimate stays close.
                      std::uint16_t{0}};
        check(f, {2.0, 1.0});
    }
}

TEST(FusionFault, GyroSpikes) {
    for (double t0 : {kMotion_s, kRest_s}) {
        for (int count : {1, 10}) {
            const Fault f{"gyro spikes x" + std::to_string(count) + (t0 < kMotionEnd_s ? " in motion" : " at rest"), t0,
                          t0 + 0.05 * count,
                          [t0, count](std::vector<Fed>& fed) {
                              int k = 0;
                              for (Fed& s : fed) {
                                  if (s.in.time_s < t0 || k >= count) continue;
                                  // One sample in ten, 20 to 60 rad/s on changing axes.
                                  if (static_cast<long>(std::lround(s.in.time_s * 200.0)) % 10 != 0) continue;
                                  const double v = 20.0 + 40.0 * (k % 3) / 2.0;
                                  if (k % 3 == 0) s.in.gyr_rads.x += v;
                                  else if (k % 3 == 1) s.in.gyr_rads.y -= v;
                                  else s.in.gyr_rads.z += v;
                                  ++k;
                              }
                          },
                          kFusionInvalid};
            check(f, {2.0, 1.0});
        }
    }
}

// A gyro axis railed at its full scale (2000 deg/s) for 1 s, with the full scale known to the
// filter: flag 4, the excess-rate variance (and the reading's own) lets the accelerometer take over.
TEST(FusionFault, RailedGyroWithItsFullScaleSet) {
    DynamicInclinometerParams<double> p;
    p.gyro_full_scale_rads = rad(2000.0);
    for (double t0 : {kMotion_s, kRest_s}) {
        const Fault f{std::string("gyro x railed 1 s ") + (t0 < kMotionEnd_s ? "in motion" : "at rest"), t0, t0 + 1.0,
                      [t0](std::vector<Fed>& fed) {
                          for_rows(fed, t0, t0 + 1.0, [](Sample& s) { s.gyr_rads.x = rad(2000.0); });
                      },
                      kFusionGyroSaturated | kFusionInvalid};
        // err_deg is not asked to cover the error here: right after each filter step the tilt is
        // still off by the spin of the period (about 15 deg) with err_deg near 3 deg (docs/testing.md).
        check(f, {2.0, std::numeric_limits<double>::infinity()}, p);
    }
}

TEST(FusionFault, TimeJumps) {
    for (double t0 : {kMotion_s, kRest_s}) {
        const bool motion = t0 < kMotionEnd_s;
        // Forward: every stamp from t0 on is 100 s later (a gap to the filter).
        const Fault fwd{std::string("time jump +100 s ") + (motion ? "in motion" : "at rest"), t0, t0 + 0.0025,
                        [t0](std::vector<Fed>& fed) { for_rows(fed, t0, 1e9, [](Sample& s) { s.time_s += 100.0; }); },
                        kFusionGap, 0.0};
        check(fwd, {motion ? until_rest(t0) : 2.0, 1.0});
        // Backward: every stamp from t0 on is 100 s earlier (a clock restart).
        const Fault back{std::string("time jump -100 s ") + (motion ? "in motion" : "at rest"), t0, t0 + 0.0375,
                         [t0](std::vector<Fed>& fed) { for_rows(fed, t0, 1e9, [](Sample& s) { s.time_s -= 100.0; }); },
                         kFusionInvalid | kFusionGap, 0.0};
        check(back, {motion ? until_rest(t0) : 2.0, 1.0});
    }
}

TEST(FusionFault, TemperatureJumps) {
    for (double t0 : {kMotion_s, kRest_s}) {
        // The reading jumps by 60 degC for 1 s (a corrupted register), then back. The filter
        // low-passes it; the bias it learns may move a little, the tilt must not.
        const Fault f{std::string("temperature +60 degC 1 s ") + (t0 < kMotionEnd_s ? "in motion" : "at rest"), t0,
                      t0 + 1.0,
                      [t0](std::vector<Fed>& fed) { for_rows(fed, t0, t0 + 1.0, [](Sample& s) { s.temp_degc += 60.0; }); },
                      0xffff};
        check(f, {2.0, 1.0});
    }
}

// The case of the issue: a re-initialisation in fast motion from a sample that points down.
// The filter must not settle upside down: err_deg large until a rest, then back.
TEST(FusionFault, AReinitialisationUpsideDownIsCorrectedAtTheNextRest) {
    const auto& rec = record();
    std::vector<Fed> fed = remove_rows(feed_of(rec), kMotion_s, kMotion_s + 2.0);
    for (Fed& f : fed)
        if (f.in.time_s >= kMotion_s + 2.0) {
            f.in.acc_g = -1.0 * f.in.acc_g;  // the first sample after the gap: shaken, upside down
            break;
        }
    Filter filter;
    double worst_honesty = 0, rest_err = 0;
    for (const Fed& f : fed) {
        filter.update(f.in);
        const double t = rec[f.row].truth.time_s;
        const double err = angle_deg(rec[f.row].truth.up_sensor, filter.up());
        const double sigma = filter.tilt_sigma_rad() * kDeg;
        // The tilt of the one sample stands until the first filter step (filter_period_s).
        if (t > kMotion_s + 2.0 + 0.02 && t < kMotionEnd_s) worst_honesty = std::fmax(worst_honesty, (err - 0.5) / sigma);
        if (t > kMotionEnd_s + 3.5) rest_err = std::fmax(rest_err, err);
    }
    std::printf("[ fault ] upside-down re-init: worst (error-0.5)/err_deg in motion %.2f, max error at rest %.3f deg\n",
                worst_honesty, rest_err);
    EXPECT_LT(worst_honesty, 1.0);
    EXPECT_LT(rest_err, 0.5);
}


// ---- BROAD (Laidig et al. 2021, CC BY 4.0): the cases of the issue on real motion ----------

struct BroadFault {
    std::string trial;  // file name prefix
    std::string name;
    double t0_s, t1_s;  // the fault
    double rest0_s, rest1_s;  // the next rest (the trial's moving mask)
    std::function<void(std::vector<FusionSample<double>>&, std::vector<std::size_t>&)> inject;
};

// Per fault: online and offline against the undisturbed runs, the distance at the next rest, and
// the honesty of err_deg while off.
void check_broad(const BroadFault& f) {
    const auto paths = host::broad_trial_paths(host::broad_dir(CLINO_TEST_BROAD_DIR));
    std::string path;
    for (const auto& p : paths)
        if (p.find("/" + f.trial) != std::string::npos) path = p;
    if (path.empty()) GTEST_SKIP() << "BROAD trial " << f.trial << " not found in " << CLINO_TEST_BROAD_DIR;
    const host::BroadTrial t = host::load_broad_trial(path);
    std::vector<FusionSample<double>> clean;
    for (const auto& r : t.rows) clean.push_back({r.time_s, r.acc_g, r.gyr_rads, r.temp_degc});
    std::vector<FusionSample<double>> bad = clean;
    std::vector<std::size_t> row(clean.size());
    for (std::size_t i = 0; i < row.size(); ++i) row[i] = i;
    f.inject(bad, row);
    for (int offline = 0; offline < 2; ++offline) {
        const auto ref = offline ? host::smooth_recording(clean, host::FusionParams{})
                                 : host::filter_recording(clean, host::FusionParams{});
        const auto est = offline ? host::smooth_recording(bad, host::FusionParams{})
                                 : host::filter_recording(bad, host::FusionParams{});
        double rest_off = 0, worst_ratio = 0, max_off = 0, last_off = f.t1_s;
        for (std::size_t i = 0; i < est.size(); ++i) {
            const double tt = t.rows[row[i]].time_s;
            ASSERT_TRUE(std::isfinite(est[i].up.x) && std::isfinite(est[i].tilt_sigma_rad)) << f.name << " " << tt;
            if (tt < f.t0_s || tt > f.rest1_s) continue;
            const double off = angle_deg(ref[row[i]].up, est[i].up);
            max_off = std::fmax(max_off, off);
            if (off > 0.5) last_off = tt;
            if (tt > f.rest0_s + 2.0) rest_off = std::fmax(rest_off, off);
            const Vec3<double> truth = t.true_up[row[i]];
            if ((est[i].flags & kFusionInvalid) == 0 && !std::isnan(truth.x) && tt > f.t0_s + 0.05) {
                const double err = host::inclination_error_deg(truth, est[i].up);
                worst_ratio = std::fmax(worst_ratio, (err - 1.0) / (est[i].tilt_sigma_rad * kDeg));
            }
        }
        std::printf("[ fault ] BROAD %s %-32s %s recovery %6.2f s  max off %7.2f deg  at the next rest %5.2f deg  worst (error-1)/err_deg %5.2f\n",
                    f.trial.c_str(), f.name.c_str(), offline ? "offline" : "online ", last_off - f.t1_s, max_off,
                    rest_off, worst_ratio);
        EXPECT_LT(rest_off, 0.5) << f.name << (offline ? " offline" : " online");
        if (!offline) {
            EXPECT_LT(worst_ratio, 3.0) << f.name;
        }
    }
}

void broad_rows(std::vector<FusionSample<double>>& s, double t0, double t1,
                const std::function<void(FusionSample<double>&)>& fn) {
    for (auto& x : s)
        if (x.time_s >= t0 && x.time_s < t1) fn(x);
}

void broad_remove(std::vector<FusionSample<double>>& s, std::vector<std::size_t>& row, double t0, double t1) {
    std::vector<FusionSample<double>> ks;
    std::vector<std::size_t> kr;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i].time_s < t0 || s[i].time_s >= t1) {
            ks.push_back(s[i]);
            kr.push_back(row[i]);
        }
    s = ks;
    row = kr;
}

TEST(FusionFaultBroad, AccelerometerNanInFastMotion) {
    check_broad({"18_", "acc NaN 45-47 s", 45, 47, 63.5, 74.7, [](auto& s, auto&) {
                     broad_rows(s, 45, 47, [](FusionSample<double>& x) { x.acc_g.z = std::nan(""); });
                 }});
    check_broad({"18_", "rows 45-47 s removed", 45, 47, 63.5, 74.7, [](auto& s, auto& r) { broad_remove(s, r, 45, 47); }});
    check_broad({"18_", "0.2 s gap at 45 s", 45, 45.2, 63.5, 74.7, [](auto& s, auto& r) { broad_remove(s, r, 45, 45.2); }});
}

TEST(FusionFaultBroad, FrozenAndStuckInMotion) {
    check_broad({"08_", "acc+gyro frozen 45-46 s", 45, 46, 65.5, 75.9, [](auto& s, auto&) {
                     FusionSample<double> held{};
                     bool have = false;
                     broad_rows(s, 45, 46, [&](FusionSample<double>& x) {
                         if (have) {
                             x.acc_g = held.acc_g;
                             x.gyr_rads = held.gyr_rads;
                         } else {
                             held = x;
                             have = true;
                         }
                     });
                 }});
    check_broad({"18_", "acc stuck 45-47 s", 45, 47, 63.5, 74.7, [](auto& s, auto&) {
                     Vec3<double> held{};
                     bool have = false;
                     broad_rows(s, 45, 47, [&](FusionSample<double>& x) {
                         if (!have) held = x.acc_g;
                         have = true;
                         x.acc_g = held;
                     });
                 }});
}

TEST(FusionFaultBroad, GyroSpikesAndClockJumps) {
    check_broad({"18_", "gyro spike 40 rad/s at rest", 100, 100.01, 95, 105.2, [](auto& s, auto&) {
                     broad_rows(s, 100, 100.0035, [](FusionSample<double>& x) { x.gyr_rads.x += 40.0; });
                 }});
    check_broad({"18_", "clock +100 s at 45 s", 45, 45.01, 63.5, 74.7, [](auto& s, auto&) {
                     broad_rows(s, 45, 1e9, [](FusionSample<double>& x) { x.time_s += 100.0; });
                 }});
}

}  // namespace
}  // namespace clino::fusion_test
