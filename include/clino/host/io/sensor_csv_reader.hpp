// Sensor rows from a CSV file or standard input, in the core's units (g, rad/s, s, degC).
//
// Format: the first non-blank line is a header of column names; every other non-blank line
// has exactly as many comma-separated fields. Fields are plain numbers (no quoting). An
// empty field, "nan" or "inf" reads as NaN/inf, which the estimators flag invalid; anything
// else that is not a number, or a wrong field count, throws InputError "FILE:LINE: reason".
// Only the mapped columns are parsed: extra columns may hold anything.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "clino/host/io/line_reader.hpp"
#include "clino/host/io/sensor_columns.hpp"
#include "clino/vec.hpp"

namespace clino::host {

struct SensorRow {
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    double time_s = kNaN;
    Vec3<double> acc_g{kNaN, kNaN, kNaN};
    Vec3<double> gyr_rads{kNaN, kNaN, kNaN};
    double temp_degc = kNaN;
    double speed_mps = kNaN;  // forward speed; NaN: none in this row (a lower rate, a dropout)
    long line = 0;  // line number in the file, for messages
};

class SensorCsvReader {
public:
    // Opens `path` ("-" = standard input), reads the header and maps the columns.
    // Throws InputError for a missing or empty file or a missing column.
    SensorCsvReader(const std::string& path, const SensorColumnsSpec& spec);
    // The same over an open descriptor (kept open); `name` stands for it in messages.
    SensorCsvReader(int fd, const std::string& name, const SensorColumnsSpec& spec);

    // The next data row; false at the end. Channels without a column are NaN.
    bool next(SensorRow& row);

    const SensorColumnMap& columns() const noexcept { return map_; }
    const std::vector<std::string>& header() const noexcept { return header_; }
    const std::string& name() const noexcept { return lines_.name(); }

private:
    void read_header(const SensorColumnsSpec& spec);
    // A field the fast path did not take; NaN when empty, InputError when not a number.
    double parse_field(const char* first, const char* last, int channel) const;
    [[noreturn]] void fail(const std::string& reason) const;

    LineReader lines_;
    std::vector<std::string> header_;
    SensorColumnMap map_{};
    std::vector<signed char> slot_;  // per field: the Channel it feeds, or -1
    double divisor_[kChannelCount] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
};

}  // namespace clino::host
