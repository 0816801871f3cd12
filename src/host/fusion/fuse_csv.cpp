#include "clino/host/fusion/fuse_csv.hpp"

#include <fmt/format.h>

#include <cmath>

#include "clino/host/errors.hpp"
#include "clino/host/fusion/gyro_temperature_file.hpp"
#include "clino/host/fusion/part_params.hpp"
#include "clino/host/io/acc_unit_check.hpp"
#include "clino/host/io/csv_writer.hpp"
#include "clino/host/io/output_file.hpp"
#include "clino/host/io/row_pipe.hpp"
#include "clino/host/io/sensor_csv_reader.hpp"
#include "clino/host/sensors/sensor_database.hpp"

namespace clino::host {

namespace {

constexpr int kValueDigits = 7;   // as clino tilt: at least 7 significant digits
constexpr int kTimeDigits = 15;   // reproduces any time written with up to 15 digits
constexpr int kLookaheadRows = 4096;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

// One output row in numbers: computed on the reading thread, formatted on the writing one.
struct FuseRow {
    double time_s;   // NaN: empty field
    double q[4];
    Vec3<double> up;
    Vec3<double> lin_g;
    Vec3<double> bias_rads;
    double err_rad;
    std::uint16_t flags;
};

void write_row(CsvWriter& out, const FuseRow& r) {
    if (std::isfinite(r.time_s)) out.number(r.time_s, kTimeDigits);
    else out.empty();
    if ((r.flags & kFusionNoEstimate) != 0) {
        for (int i = 0; i < 16; ++i) out.empty();
    } else {
        for (double v : r.q) out.number(v, kValueDigits);
        out.number(r.up.x, kValueDigits);
        out.number(r.up.y, kValueDigits);
        out.number(r.up.z, kValueDigits);
        out.number(roll_rad(r.up) * kDeg, kValueDigits);
        out.number(pitch_rad(r.up) * kDeg, kValueDigits);
        out.number(r.lin_g.x, kValueDigits);
        out.number(r.lin_g.y, kValueDigits);
        out.number(r.lin_g.z, kValueDigits);
        out.number(r.bias_rads.x * kDeg, kValueDigits);
        out.number(r.bias_rads.y * kDeg, kValueDigits);
        out.number(r.bias_rads.z * kDeg, kValueDigits);
        out.number(r.err_rad * kDeg, kValueDigits);
    }
    out.integer(r.flags);
    out.end_row();
}

template <typename T>
FusionSample<T> sample_of(const SensorRow& r) {
    FusionSample<T> s;
    s.time_s = static_cast<T>(r.time_s);
    s.acc_g = {static_cast<T>(r.acc_g.x), static_cast<T>(r.acc_g.y), static_cast<T>(r.acc_g.z)};
    s.gyr_rads = {static_cast<T>(r.gyr_rads.x), static_cast<T>(r.gyr_rads.y), static_cast<T>(r.gyr_rads.z)};
    s.temp_degc = static_cast<T>(r.temp_degc);
    s.speed_mps = static_cast<T>(r.speed_mps);
    return s;
}

Vec3<float> to_float3(const Vec3<double>& v) {
    return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

template <typename V>
Vec3<double> to_double(const V& v) {
    return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
}

void count(FuseCsvSummary& sum, std::uint16_t flags) {
    if ((flags & kFusionInvalid) != 0) ++sum.invalid_rows;
    if ((flags & kFusionRest) != 0) ++sum.rest_rows;
    if ((flags & kFusionReinitialised) != 0) ++sum.reinitialised;
}

// Online: one row out per row in, as the rows arrive.
template <typename T>
void run_online(const FuseCsvOptions& o, const FusionParams& p, SensorCsvReader& reader,
                const std::vector<SensorRow>& ahead, bool has_time, RowPipe<FuseRow>& pipe, FuseCsvSummary& sum) {
    DynamicInclinometer<T> f;
    if constexpr (std::is_same_v<T, float>) {
        f.configure(to_float(p));
        f.set_calibration(convert_calibration<float>(o.calibration));
        const GyroTemperatureModel<double>& g = o.gyro_temperature;
        GyroTemperatureModel<float> gf;
        gf.valid = g.valid;
        gf.ref_degc = static_cast<float>(g.ref_degc);
        gf.bias_at_ref_rads = to_float3(g.bias_at_ref_rads);
        gf.slope_rads_per_degc = to_float3(g.slope_rads_per_degc);
        gf.curvature_rads_per_degc2 = to_float3(g.curvature_rads_per_degc2);
        f.set_temperature_model(gf);
    } else {
        f.configure(p);
        f.set_calibration(o.calibration);
        f.set_temperature_model(o.gyro_temperature);
    }
    long index = 0;
    // The step is computed here, in double, from the stamps as read: a float stamp beyond
    // 2^15 s has too few digits for a 1 ms step (the core then takes dt_s and only carries
    // time_s). A step <= 0 is passed as such: the core refuses the sample as a late one.
    double last_accepted_s = std::nan("");
    // The cheap read-outs only: roll and pitch (the trigonometry of output()) are computed once,
    // on the writing thread.
    auto push = [&](const SensorRow& row) {
        FusionSample<T> s = sample_of<T>(row);
        if (std::isfinite(row.time_s) && std::isfinite(last_accepted_s))
            s.dt_s = static_cast<T>(row.time_s - last_accepted_s);
        const std::uint16_t flags = f.update(s);
        if ((flags & kFusionInvalid) == 0 && std::isfinite(row.time_s)) last_accepted_s = row.time_s;
        count(sum, flags);
        FuseRow r{};
        r.time_s = has_time ? row.time_s : static_cast<double>(index) / o.odr_hz;
        r.flags = f.initialised() ? flags : static_cast<std::uint16_t>(flags | kFusionNoEstimate);
        if (f.initialised()) {
            const Quaternion<T> q = f.quaternion();
            r.q[0] = static_cast<double>(q.w);
            r.q[1] = static_cast<double>(q.x);
            r.q[2] = static_cast<double>(q.y);
            r.q[3] = static_cast<double>(q.z);
            r.up = to_double(up_in_sensor(q));
            r.lin_g = to_double(f.state().acc_g) - r.up;
            r.bias_rads = to_double(f.gyro_bias_rads());
            r.err_rad = static_cast<double>(f.tilt_sigma_rad());
        }
        pipe.push(r);
        ++index;
    };
    for (const SensorRow& row : ahead) push(row);
    SensorRow row;
    while (reader.next(row)) push(row);
    sum.rows = index;
    if (!o.save_gyro_temperature.empty()) {
        const auto m = f.current_temperature_model();
        if (!m.valid) throw InputError(reader.name() + ": no temperature column: no gyro temperature model to save");
        GyroTemperatureModel<double> d;
        d.valid = true;
        d.ref_degc = static_cast<double>(m.ref_degc);
        d.bias_at_ref_rads = to_double(m.bias_at_ref_rads);
        d.slope_rads_per_degc = to_double(m.slope_rads_per_degc);
        d.curvature_rads_per_degc2 = to_double(m.curvature_rads_per_degc2);
        sum.gyro_temperature = d;
    }
    if (f.initialised()) {
        sum.final_tilt_sigma_deg = static_cast<double>(f.tilt_sigma_rad()) * kDeg;
        sum.final_bias_dps = kDeg * to_double(f.gyro_bias_rads());
    }
}

// Offline: the whole file, then the smoother, then the rows.
void run_offline(const FuseCsvOptions& o, const FusionParams& p, SensorCsvReader& reader,
                 const std::vector<SensorRow>& ahead, bool has_time, RowPipe<FuseRow>& pipe, FuseCsvSummary& sum) {
    std::vector<FusionSample<double>> samples;
    samples.reserve(ahead.size());
    for (const SensorRow& r : ahead) samples.push_back(sample_of<double>(r));
    SensorRow row;
    while (reader.next(row)) samples.push_back(sample_of<double>(row));
    const std::vector<FusionEstimate> est = smooth_recording(samples, FusionSetup{p, o.calibration, o.gyro_temperature});
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const FusionEstimate& e = est[i];
        count(sum, e.flags);
        FuseRow r{};
        r.time_s = has_time ? samples[i].time_s : static_cast<double>(i) / o.odr_hz;
        r.flags = e.flags;
        r.q[0] = e.q.w;
        r.q[1] = e.q.x;
        r.q[2] = e.q.y;
        r.q[3] = e.q.z;
        r.up = e.up;
        r.lin_g = e.acc_g - e.up;
        r.bias_rads = e.bias_rads;
        r.err_rad = e.tilt_sigma_rad;
        pipe.push(r);
    }
    sum.rows = static_cast<long>(samples.size());
    if (!est.empty() && (est.back().flags & kFusionNoEstimate) == 0) {
        sum.final_tilt_sigma_deg = est.back().tilt_sigma_rad * kDeg;
        sum.final_bias_dps = kDeg * est.back().bias_rads;
    }
}

}  // namespace

const std::vector<std::string>& fuse_csv_columns() {
    static const std::vector<std::string> columns{
        "time_s",   "qw",       "qx",       "qy",         "qz",         "up_x",       "up_y",    "up_z",     "roll_deg",
        "pitch_deg", "lin_x_g", "lin_y_g", "lin_z_g", "bias_x_dps", "bias_y_dps", "bias_z_dps", "err_deg", "flags"};
    return columns;
}

FusionParams fuse_params(const FuseCsvOptions& o) {
    FusionParams p;
    if (!o.sensor.empty()) {
        const PartFusionParams part = fusion_params_for_part(o.sensor, p);
        p = part.params;
        if (o.note)
            for (const std::string& n : part.notes) o.note(n);
    }
    if (!o.params_path.empty()) p = load_fusion_params(o.params_path, p);
    for (const std::string& s : o.set) set_fusion_param(p, s);
    if (o.odr_hz > 0) p.sample_rate_hz = o.odr_hz;
    if (!o.speed_axis.empty()) {
        const std::string& a = o.speed_axis;
        const bool signed_axis = a.size() == 2 && (a[0] == '+' || a[0] == '-');
        const char c = signed_axis ? a[1] : (a.size() == 1 ? a[0] : '?');
        if (c < 'x' || c > 'z') throw UsageError("--speed-axis: expected one of +x, -x, +y, -y, +z, -z, got '" + a + "'");
        const double sign = signed_axis && a[0] == '-' ? -1.0 : 1.0;
        p.speed_axis_x = c == 'x' ? sign : 0.0;
        p.speed_axis_y = c == 'y' ? sign : 0.0;
        p.speed_axis_z = c == 'z' ? sign : 0.0;
    }
    check_fusion_params(p);
    return p;
}

FuseCsvSummary run_fuse_csv(const FuseCsvOptions& o) {
    if (!(o.odr_hz >= 0) || !std::isfinite(o.odr_hz)) throw UsageError("--odr takes a positive rate in Hz");
    if (o.single_precision && o.offline) throw UsageError("--float runs the online filter; --offline computes in double");
    if (o.offline && !o.save_gyro_temperature.empty())
        throw UsageError("--save-gyro-tempco saves what the online filter learned: not with --offline");
    const FusionParams p = fuse_params(o);
    refuse_overwriting_input(o.input, o.output);
    if (names_part_file(o.sensor)) refuse_overwriting_input(o.sensor, o.output);  // a part file is an input

    SensorColumnsSpec spec = o.columns;
    spec.acc.need = Need::kRequired;
    spec.gyr.need = Need::kRequired;
    if (spec.speed.need == Need::kUnused) spec.speed.need = Need::kOptional;  // speed_mps when present
    SensorCsvReader reader(o.input, spec);
    if (reader.columns().acc_axes() != 3)
        throw InputError(reader.name() + ": the dynamic inclinometer needs three accelerometer axes (no acc_z column)");
    const bool has_time = reader.columns().has(Channel::kTime);
    if (!has_time && !(o.odr_hz > 0))
        throw UsageError(reader.name() + " has no time column (time_s, time_ms or time_us): give the sample rate with --odr HZ");

    std::vector<SensorRow> ahead;
    ahead.reserve(kLookaheadRows);
    SensorRow row;
    while (static_cast<int>(ahead.size()) < kLookaheadRows && reader.next(row)) ahead.push_back(row);
    if (ahead.empty()) throw InputError(reader.name() + ": no data rows after the header");
    if (o.warn) {
        std::vector<Vec3<double>> acc;
        acc.reserve(ahead.size());
        for (const SensorRow& r : ahead) acc.push_back(r.acc_g);
        const std::string w = check_acc_unit(acc, 3, *reader.columns()[Channel::kAccX].unit);
        if (!w.empty()) o.warn(reader.name() + ": " + w);
    }

    FuseCsvSummary sum;
    OutputFile file(o.output);
    CsvWriter out(file);
    out.header(fuse_csv_columns());
    RowPipe<FuseRow> pipe([&out](const FuseRow* rows, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) write_row(out, rows[i]);
    });
    if (o.offline) run_offline(o, p, reader, ahead, has_time, pipe, sum);
    else if (o.single_precision) run_online<float>(o, p, reader, ahead, has_time, pipe, sum);
    else run_online<double>(o, p, reader, ahead, has_time, pipe, sum);
    pipe.finish();
    out.finish();  // only now does a named output file appear
    if (!o.save_gyro_temperature.empty()) write_gyro_temperature_file(sum.gyro_temperature, o.save_gyro_temperature);
    return sum;
}

}  // namespace clino::host
