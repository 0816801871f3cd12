// Units of CSV columns, named by the suffix of the column name (acc_x_mg, time_ms, ...).
//
// Every value is converted at the io edge into the core's units: g, rad/s, s, degC. The
// conversion is a division by `divisor` because the common divisors (1000, 1e6, 9.80665) are
// exact doubles: 3.5 ms / 1000 is the double nearest to 0.0035 s, so times written back with
// 15 digits reproduce the input text.
#pragma once

#include <string>
#include <string_view>

namespace clino::host {

enum class Quantity { kAcceleration, kAngularRate, kTime, kTemperature, kSpeed };

struct Unit {
    std::string_view suffix;  // as in column names: "mg", "mps2", "dps", ...
    Quantity quantity;
    double divisor;           // core value = raw value / divisor
};

// The unit with this suffix (case-sensitive, as written in headers), or nullptr.
const Unit* find_unit(std::string_view suffix) noexcept;

// The unit named by the text after the last '_' of a column name when it measures q, or nullptr.
const Unit* unit_of_column(std::string_view column, Quantity q) noexcept;

// A unit given on the command line (e.g. --acc-unit mg); throws UsageError naming the choices.
const Unit& parse_unit(std::string_view text, Quantity q);

// "g, mg, mps2": the suffixes of q, for messages and --help.
std::string unit_suffixes(Quantity q);

// "acceleration", "angular rate", ... for messages.
const char* quantity_name(Quantity q) noexcept;

// The core's unit of q ("g", "rad/s", "s", "degC"), for messages.
const char* core_unit_name(Quantity q) noexcept;

}  // namespace clino::host
