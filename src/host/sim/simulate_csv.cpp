#include "clino/host/sim/simulate_csv.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "clino/host/errors.hpp"
#include "clino/host/io/csv_writer.hpp"
#include "clino/host/io/output_file.hpp"
#include "clino/host/io/row_pipe.hpp"
#include "clino/host/sim/random.hpp"
#include "clino/host/sim/sensor_lookup.hpp"
#include "clino/host/sim/simulator.hpp"
#include "clino/scalar_traits.hpp"
#include "clino/tilt.hpp"

namespace clino::host::sim {

namespace {

// Significant digits: 8 keeps 10 ng, 1e-6 deg and 10 udps at unit scale, far below the noise
// of any part, and takes the formatter's one-block fast path; times need more to stay exact.
constexpr int kTimeDigits = 12;
constexpr int kDigits = 8;

constexpr double kDegPerRad = clino::kDegPerRad<double>;

// Truth values within rounding of zero (a quaternion's 2e-16) are written as 0.
inline double tidy(double v) noexcept { return std::fabs(v) < 1e-12 ? 0.0 : v; }

// One output row in numbers: simulated on this thread, formatted and written on another.
struct Row {
    static constexpr int kMaxValues = 40;
    double value[kMaxValues];  // every column but the last, in column order
    int count;
    bool moving;
};

}  // namespace

SensorSet resolve_sensors(const SimulateOptions& o) {
    PartOptions po;
    po.draw = o.draw;
    po.seed = o.seed;
    po.odr_hz = o.odr_hz;
    po.life_fraction = o.life_fraction;
    po.full_scale_g = o.full_scale_g;
    po.full_scale_dps = o.gyro_full_scale_dps;
    SensorSet s = find_sensor(o.sensor, po);
    if (o.bandwidth_hz) {
        const double bw = *o.bandwidth_hz;
        if (!(bw > 0) || !std::isfinite(bw)) throw UsageError("--bandwidth: must be positive");
        if (bw > 0.5 * s.acc.odr_hz) throw UsageError("--bandwidth: must not exceed half the ODR");
        s.acc.bandwidth_hz = bw;
        if (s.gyro) s.gyro->bandwidth_hz = bw;
    }
    return s;
}

namespace {

// The speed reading of row k (NaN: none in this row): one per 1 / rate_hz, on the first row at
// or after its instant.
class SpeedSensor {
public:
    SpeedSensor(const SpeedSensorOptions& o, double odr_hz, std::uint64_t seed)
        : o_(o), rate_hz_(o.rate_hz.value_or(std::fmin(20.0, odr_hz))), odr_hz_(odr_hz), rng_(seed) {
        if (!(o.noise_mps >= 0) || !std::isfinite(o.noise_mps)) throw UsageError("--speed-noise: must not be negative");
        if (!(rate_hz_ > 0) || !(rate_hz_ <= odr_hz))
            throw UsageError("--speed-rate: must be positive and at most the ODR");
        for (const SpeedWindow& w : o.slips)
            if (!(w.factor >= 0) || !std::isfinite(w.factor)) throw UsageError("--speed-slip: the factor must not be negative");
    }
    double read(long k, double t_s, double true_mps) {
        const long j = static_cast<long>(std::floor(static_cast<double>(k) * rate_hz_ / odr_hz_ + 1e-9));
        if (j == last_) return std::nan("");
        last_ = j;
        const double noise = o_.noise_mps * rng_.normal();  // drawn for every reading: dropouts keep the stream
        for (const SpeedWindow& w : o_.dropouts)
            if (t_s >= w.start_s && t_s < w.start_s + w.duration_s) return std::nan("");
        double v = true_mps;
        for (const SpeedWindow& w : o_.slips)
            if (t_s >= w.start_s && t_s < w.start_s + w.duration_s) v *= w.factor;
        return v + noise;
    }

private:
    SpeedSensorOptions o_;
    double rate_hz_;
    double odr_hz_;
    Rng rng_;
    long last_ = -1;
};

}  // namespace

std::vector<std::string> simulate_columns(const SensorSet& s, bool vehicle) {
    std::vector<std::string> c{"time_s", "acc_x_g"};
    if (s.acc.axes >= 2) c.emplace_back("acc_y_g");
    if (s.acc.axes == 3) c.emplace_back("acc_z_g");
    if (s.gyro) c.insert(c.end(), {"gyr_x_dps", "gyr_y_dps", "gyr_z_dps"});
    if (s.temp) c.emplace_back("temp_degc");
    c.insert(c.end(), {"true_qw",        "true_qx",        "true_qy",        "true_qz",        "true_up_x",
                       "true_up_y",      "true_up_z",      "true_theta_deg", "true_psi_deg",   "true_phi_deg",
                       "true_tilt_deg",  "true_pitch_deg", "true_roll_deg",  "true_plane_deg", "true_gyr_x_dps",
                       "true_gyr_y_dps", "true_gyr_z_dps", "true_lin_x_g",   "true_lin_y_g",   "true_lin_z_g",
                       "true_temp_degc"});
    if (vehicle) c.insert(c.end(), {"speed_mps", "true_speed_mps"});
    c.emplace_back("moving");
    return c;
}

SimulateSummary run_simulate(const SimulateOptions& o) {
    // A part file given by path is an input: never replace it with the output.
    if (names_part_file(o.sensor)) refuse_overwriting_input(o.sensor, o.output);
    const SensorSet sensors = resolve_sensors(o);
    TrajectoryParts parts = make_profile(o.profile, o.params, derive_seed(o.seed, Stream::kProfile));
    const bool vehicle = !parts.vehicle.empty();
    std::vector<std::string> warnings;
    {
        // The models extrapolate their linear and quadratic terms; say so when the programme
        // leaves the range the datasheet covers.
        const TemperatureTrack& track = parts.temperature;
        double lo = track.at(parts.duration_s), hi = lo;
        for (std::size_t i = 0; i < track.times_s().size(); ++i) {
            if (track.times_s()[i] > parts.duration_s) break;
            lo = std::fmin(lo, track.temps_degc()[i]);
            hi = std::fmax(hi, track.temps_degc()[i]);
        }
        if (lo < sensors.temp_min_degc || hi > sensors.temp_max_degc) {
            char buf[200];
            std::snprintf(buf, sizeof buf, "temperature %g..%g degC leaves the part's operating range %g..%g degC", lo,
                          hi, sensors.temp_min_degc, sensors.temp_max_degc);
            warnings.emplace_back(buf);
        }
    }
    // A mistyped duration or rate (1e12 s, 1e9 Hz) would otherwise fill the disk before anyone
    // notices; no honest use needs more than this in one file.
    const double row_count = std::floor(parts.duration_s * sensors.acc.odr_hz) + 1.0;
    if (!(row_count <= kMaxSimulatedRows)) {
        char buf[240];
        std::snprintf(buf, sizeof buf,
                      "--duration %g s at %g Hz is %.3g rows; clino simulate writes at most %.0e rows per run "
                      "(about 250 GB of CSV)",
                      parts.duration_s, sensors.acc.odr_hz, row_count, kMaxSimulatedRows);
        throw UsageError(buf);
    }
    SimulatorOptions so;
    so.odr_hz = sensors.acc.odr_hz;
    so.oversampling = o.oversampling;
    so.seed = o.seed;
    Simulator sim(std::move(parts), sensors, so);

    SimulateSummary summary;
    summary.odr_hz = sim.odr_hz();
    summary.oversampling = sim.oversampling();
    summary.sensor_description = sensors.description;
    summary.missing = sensors.missing;
    summary.notes = sensors.notes;
    summary.warnings = warnings;
    summary.columns = simulate_columns(sensors, vehicle);
    // The speed sensor of a vehicle profile (its options are not read on other profiles).
    std::optional<SpeedSensor> speed;
    if (vehicle) speed.emplace(o.speed, sim.odr_hz(), derive_seed(o.seed, Stream::kSpeedSensor));

    OutputFile file(o.output);
    CsvWriter out(file);
    out.header(summary.columns);
    RowPipe<Row> pipe([&out](const Row* rows, std::size_t n) {
        for (std::size_t r = 0; r < n; ++r) {
            const Row& row = rows[r];
            out.number(row.value[0], kTimeDigits);
            for (int i = 1; i < row.count; ++i) {
                if (std::isnan(row.value[i])) out.empty();  // a row without a speed reading
                else out.number(row.value[i], kDigits);
            }
            out.integer(row.moving ? 1u : 0u);
            out.end_row();
        }
    });
    const bool two = sensors.acc.axes >= 2;
    const bool three = sensors.acc.axes == 3;
    const bool gyro = sensors.gyro.has_value();
    const bool temp = sensors.temp.has_value();
    SimulatedSample x;
    Row row{};
    while (sim.next(x)) {
        const TrueState& t = x.truth;
        int n = 0;
        double* v = row.value;
        v[n++] = t.time_s;
        v[n++] = x.acc_g.x;
        if (two) v[n++] = x.acc_g.y;
        if (three) v[n++] = x.acc_g.z;
        if (gyro)
            for (int i = 0; i < 3; ++i) v[n++] = x.gyr_rads[i] * kDegPerRad;
        if (temp) v[n++] = x.temp_degc;
        const Quat& q = t.q_earth_from_sensor;
        v[n++] = tidy(q.w);
        v[n++] = tidy(q.x);
        v[n++] = tidy(q.y);
        v[n++] = tidy(q.z);
        const Vec3<double> u{tidy(t.up_sensor.x), tidy(t.up_sensor.y), tidy(t.up_sensor.z)};
        v[n++] = u.x;
        v[n++] = u.y;
        v[n++] = u.z;
        const double theta_deg = theta_rad(u) * kDegPerRad;
        v[n++] = theta_deg;
        v[n++] = psi_rad(u) * kDegPerRad;
        v[n++] = phi_rad(u) * kDegPerRad;
        v[n++] = tilt_rad(u) * kDegPerRad;
        v[n++] = theta_deg;  // pitch: the same formula as theta (eq. 8)
        v[n++] = roll_rad(u) * kDegPerRad;
        v[n++] = plane_rad(u) * kDegPerRad;
        for (int i = 0; i < 3; ++i) v[n++] = tidy(t.rate_rads[i] * kDegPerRad);
        for (int i = 0; i < 3; ++i) v[n++] = tidy(t.nongravity_g[i]);
        v[n++] = t.temp_degc;
        if (vehicle) {
            v[n++] = speed->read(x.index, t.time_s, t.speed_mps);
            v[n++] = tidy(t.speed_mps);
        }
        row.count = n;
        row.moving = t.moving;
        pipe.push(row);
        ++summary.rows;
    }
    pipe.finish();
    out.finish();
    return summary;
}

}  // namespace clino::host::sim
