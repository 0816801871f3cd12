#include "clino/host/analysis/noise_input.hpp"

#include <cmath>
#include <cstdio>

#include "clino/host/errors.hpp"
#include "clino/host/io/sample_rate.hpp"
#include "clino/host/io/sensor_csv_reader.hpp"
#include "clino/host/io/units.hpp"

namespace clino::host {

namespace {

constexpr double kDegPerRad = 57.295779513082320876798;

struct Source {
    Channel channel;
    NoiseQuantity quantity;
};
constexpr Source kSources[] = {
    {Channel::kAccX, NoiseQuantity::kAcceleration}, {Channel::kAccY, NoiseQuantity::kAcceleration},
    {Channel::kAccZ, NoiseQuantity::kAcceleration}, {Channel::kGyrX, NoiseQuantity::kAngularRate},
    {Channel::kGyrY, NoiseQuantity::kAngularRate},  {Channel::kGyrZ, NoiseQuantity::kAngularRate},
    {Channel::kTemp, NoiseQuantity::kTemperature},
};

double value_of(const SensorRow& row, Channel c) {
    switch (c) {
        case Channel::kAccX: return row.acc_g.x;
        case Channel::kAccY: return row.acc_g.y;
        case Channel::kAccZ: return row.acc_g.z;
        // The reader hands out rad/s; the noise figures of gyroscopes are quoted in deg/s.
        case Channel::kGyrX: return row.gyr_rads.x * kDegPerRad;
        case Channel::kGyrY: return row.gyr_rads.y * kDegPerRad;
        case Channel::kGyrZ: return row.gyr_rads.z * kDegPerRad;
        case Channel::kTemp: return row.temp_degc;
        case Channel::kSpeed: return row.speed_mps;
        case Channel::kTime: return row.time_s;
    }
    return row.time_s;
}

// A header name that looks like a channel axis (acc_x_..., gyr_z_...) but was not bound
// has a unit suffix nobody knows: say so rather than analyse less than the user expects.
void refuse_unknown_suffixes(const std::vector<std::string>& header, const SensorColumnMap& map,
                             const std::string& file) {
    struct Prefix {
        const char* text;
        Quantity quantity;
    };
    const Prefix prefixes[] = {{"acc_x_", Quantity::kAcceleration}, {"acc_y_", Quantity::kAcceleration},
                               {"acc_z_", Quantity::kAcceleration}, {"gyr_x_", Quantity::kAngularRate},
                               {"gyr_y_", Quantity::kAngularRate},  {"gyr_z_", Quantity::kAngularRate}};
    for (std::size_t i = 0; i < header.size(); ++i) {
        bool bound = false;
        for (const ColumnBinding& b : map.channels) bound = bound || b.index == static_cast<int>(i);
        if (bound) continue;
        for (const Prefix& p : prefixes) {
            const std::string prefix = p.text;
            if (header[i].compare(0, prefix.size(), prefix) != 0) continue;
            if (unit_of_column(header[i], p.quantity) != nullptr) continue;  // bound elsewhere or a duplicate
            throw InputError(file + ": column '" + header[i] + "' has no known " + quantity_name(p.quantity) +
                             " unit suffix (" + unit_suffixes(p.quantity) + ")");
        }
    }
}

}  // namespace

NoiseRecording read_noise_recording(const std::string& path, SensorColumnsSpec spec,
                                    const std::function<void(std::size_t rows)>& progress) {
    // Every group is read axis by axis unless the user named its columns.
    spec.time.need = Need::kOptional;
    spec.acc.need = spec.acc.names.empty() ? Need::kEach : Need::kRequired;
    spec.gyr.need = spec.gyr.names.empty() ? Need::kEach : Need::kRequired;
    spec.temp.need = spec.temp.names.empty() ? Need::kEach : Need::kRequired;
    SensorCsvReader reader(path, spec);
    const SensorColumnMap& map = reader.columns();
    refuse_unknown_suffixes(reader.header(), map, reader.name());

    NoiseRecording rec;
    rec.source = reader.name();
    std::vector<Channel> channels;
    for (const Source& s : kSources) {
        if (!map.has(s.channel)) continue;
        rec.columns.push_back({map[s.channel].name, s.quantity, {}});
        channels.push_back(s.channel);
    }
    if (rec.columns.empty())
        throw InputError(rec.source + ": no accelerometer, gyroscope or temperature column (acc_x_g, gyr_z_dps, "
                                      "temp_degc, ...)");
    const bool timed = map.has(Channel::kTime);

    SensorRow row;
    std::size_t rows = 0;
    while (reader.next(row)) {
        for (std::size_t c = 0; c < channels.size(); ++c) {
            const double v = value_of(row, channels[c]);
            if (!std::isfinite(v))
                throw InputError(rec.source, row.line,
                                 "column '" + rec.columns[c].name +
                                     "': empty, nan or inf; the noise analysis needs a gap-free record");
            rec.columns[c].values.push_back(v);
        }
        if (timed) rec.time_s.push_back(row.time_s);
        ++rows;
        if (progress && rows % 65536 == 0) progress(rows);
    }
    if (rows == 0) throw InputError(rec.source + ": no data rows after the header");
    return rec;
}

double noise_sample_rate_hz(const NoiseRecording& rec, double rate_hz,
                            const std::function<void(const std::string&)>& warn) {
    if (rate_hz > 0.0) return rate_hz;
    if (rec.time_s.empty()) throw UsageError(rec.source + " has no time column: give the sample rate with --rate HZ");
    const double step = median_time_step_s(rec.time_s);
    if (!(step > 0.0) || !std::isfinite(step))
        throw InputError(rec.source + ": the time column does not increase; give the rate with --rate HZ");
    const double span = rec.time_s.back() - rec.time_s.front();
    const double expected = step * static_cast<double>(rec.time_s.size() - 1);
    if (warn && std::fabs(span - expected) > 0.01 * expected) {
        char text[200];
        std::snprintf(text, sizeof text,
                      "%s: the time steps are irregular (span %.6g s, %.6g s expected from the median step): the "
                      "analysis assumes uniform sampling at %.6g Hz",
                      rec.source.c_str(), span, expected, 1.0 / step);
        warn(text);
    }
    return 1.0 / step;
}

}  // namespace clino::host
