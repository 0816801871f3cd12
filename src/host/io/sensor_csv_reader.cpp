#include "clino/host/io/sensor_csv_reader.hpp"

#include <fast_float/fast_float.h>

#include <cstdint>
#include <cstring>

#include "clino/host/errors.hpp"

namespace clino::host {

namespace {

bool blank(std::string_view line) noexcept {
    for (char c : line)
        if (c != ' ' && c != '\t') return false;
    return true;
}

constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                             1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// Plain decimals ("-12.345", "0.0035", "1013") with at most 15 digits: the digits form an
// exact integer and one division by an exact power of ten rounds correctly (Clinger's fast
// path), so the result equals fast_float's at a fraction of the cost. Scans from p and stops
// at the first character that is neither digit nor point; returns that place, or nullptr
// when the field is not of this form or not followed by ',' / end (the caller then takes
// the general path).
const char* parse_plain_decimal(const char* p, const char* end, double& out) noexcept {
    const bool negative = p != end && *p == '-';
    if (negative) ++p;
    std::uint64_t m = 0;
    const char* const first = p;
    while (p != end && static_cast<unsigned>(*p - '0') < 10) m = m * 10 + static_cast<unsigned>(*p++ - '0');
    long digits = p - first;
    long fraction = 0;
    if (p != end && *p == '.') {
        const char* const point = ++p;
        while (p != end && static_cast<unsigned>(*p - '0') < 10) m = m * 10 + static_cast<unsigned>(*p++ - '0');
        fraction = p - point;
        digits += fraction;
    }
    if (digits == 0 || digits > 15 || (p != end && *p != ',')) return nullptr;
    const double v = static_cast<double>(m) / kPow10[fraction];
    out = negative ? -v : v;
    return p;
}

bool parse_number(const char* a, const char* b, double& v) noexcept {
    const auto r = fast_float::from_chars(a, b, v);
    return r.ec == std::errc() && r.ptr == b;
}

// The end of a field from p: the next ',' or the line's end. A field that opens with '"' is
// quoted (RFC 4180): commas inside it do not count and "" stands for one quote; nullptr when
// the closing quote is missing. (A quoted field spanning lines is not supported.)
const char* field_end(const char* p, const char* end) noexcept {
    if (p != end && *p == '"') {
        for (++p;; ++p) {
            if (p == end) return nullptr;
            if (*p == '"') {
                if (p + 1 != end && p[1] == '"') ++p;  // an escaped quote
                else break;
            }
        }
    }
    const void* comma = std::memchr(p, ',', static_cast<std::size_t>(end - p));
    return comma == nullptr ? end : static_cast<const char*>(comma);
}

std::string quoted(const char* first, const char* last) {
    std::string s(first, static_cast<std::size_t>(last - first));
    if (s.size() > 24) s = s.substr(0, 21) + "...";
    return "'" + s + "'";
}

}  // namespace

SensorCsvReader::SensorCsvReader(const std::string& path, const SensorColumnsSpec& spec) : lines_(path) {
    read_header(spec);
}

SensorCsvReader::SensorCsvReader(int fd, const std::string& name, const SensorColumnsSpec& spec)
    : lines_(fd, name) {
    read_header(spec);
}

void SensorCsvReader::read_header(const SensorColumnsSpec& spec) {
    std::string_view line;
    do {
        if (!lines_.next(line)) throw InputError(lines_.name() + ": empty file (no header row)");
    } while (blank(line));
    header_ = split_header(std::string(line));
    // A header of numbers means the file has none: say so instead of "no column acc_x_*".
    double probe = 0;
    const std::string& first = header_.front();
    const auto r = fast_float::from_chars(first.data(), first.data() + first.size(), probe);
    if (!first.empty() && r.ec == std::errc() && r.ptr == first.data() + first.size())
        fail("the first line must be a header of column names (e.g. time_s,acc_x_g,acc_y_g,acc_z_g)");
    map_ = map_columns(header_, spec, lines_.name());
    slot_.assign(header_.size(), -1);
    for (int c = 0; c < kChannelCount; ++c) {
        const ColumnBinding& b = map_.channels[static_cast<std::size_t>(c)];
        if (!b.bound()) continue;
        slot_[static_cast<std::size_t>(b.index)] = static_cast<signed char>(c);
        divisor_[c] = b.unit->divisor;
    }
}

double SensorCsvReader::parse_field(const char* first, const char* last, int channel) const {
    const char* a = first;
    const char* b = last;
    while (a != b && (*a == ' ' || *a == '\t')) ++a;
    while (b != a && (b[-1] == ' ' || b[-1] == '\t')) --b;
    if (b - a >= 2 && *a == '"' && b[-1] == '"') {  // a quoted number, as spreadsheets write
        ++a;
        --b;
        while (a != b && (*a == ' ' || *a == '\t')) ++a;
        while (b != a && (b[-1] == ' ' || b[-1] == '\t')) --b;
    }
    if (a == b) return SensorRow::kNaN;  // an empty field: the row is flagged, not refused
    const bool plus = *a == '+';          // from_chars takes no '+'; "+-1" stays an error
    if (plus) ++a;
    double v = 0;
    if ((plus && a != b && *a == '-') || !parse_number(a, b, v))
        fail("column '" + map_.channels[static_cast<std::size_t>(channel)].name + "': " + quoted(first, last) +
             " is not a number");
    return v;
}

void SensorCsvReader::fail(const std::string& reason) const {
    throw InputError(lines_.name(), lines_.line_number(), reason);
}

bool SensorCsvReader::next(SensorRow& row) {
    std::string_view line;
    do {
        if (!lines_.next(line)) return false;
    } while (blank(line));

    double value[kChannelCount];
    for (double& v : value) v = SensorRow::kNaN;
    const char* p = line.data();
    const char* const end = p + line.size();
    const int fields = map_.field_count;
    int field = 0;
    for (;;) {
        const int s = field < fields ? slot_[static_cast<std::size_t>(field)] : -1;
        const char* q = nullptr;
        if (s >= 0) {
            double v = 0;
            q = parse_plain_decimal(p, end, v);
            if (q == nullptr) {  // the general path: blanks, quotes, empty, exponents, nan, errors
                const char* a = p;
                while (a != end && (*a == ' ' || *a == '\t')) ++a;
                q = field_end(a, end);
                if (q == nullptr) fail("a quoted field has no closing quote");
                v = parse_field(p, q, s);
            }
            value[s] = v / divisor_[s];
        } else {
            q = field_end(p, end);
            if (q == nullptr) fail("a quoted field has no closing quote");
        }
        ++field;
        if (q == end) break;
        p = q + 1;
    }
    if (field != fields)
        fail("expected " + std::to_string(fields) + " fields (as in the header), found " + std::to_string(field));

    row.time_s = value[static_cast<int>(Channel::kTime)];
    row.acc_g = {value[static_cast<int>(Channel::kAccX)], value[static_cast<int>(Channel::kAccY)],
                 value[static_cast<int>(Channel::kAccZ)]};
    row.gyr_rads = {value[static_cast<int>(Channel::kGyrX)], value[static_cast<int>(Channel::kGyrY)],
                    value[static_cast<int>(Channel::kGyrZ)]};
    row.temp_degc = value[static_cast<int>(Channel::kTemp)];
    row.speed_mps = value[static_cast<int>(Channel::kSpeed)];
    row.line = lines_.line_number();
    return true;
}

}  // namespace clino::host
