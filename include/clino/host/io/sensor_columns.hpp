// Which CSV columns feed which sensor channel, and in which unit.
//
// Default names are <base>_<unit suffix>: time_s, acc_x_mg, gyr_z_dps, temp_degc (see
// units.hpp for the suffixes). A command states what it needs; the user may name other
// columns and override units. Columns nobody asks for are ignored.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "clino/host/io/units.hpp"

namespace clino::host {

enum class Channel : std::uint8_t { kTime, kAccX, kAccY, kAccZ, kGyrX, kGyrY, kGyrZ, kTemp, kSpeed };
inline constexpr int kChannelCount = 9;

// kEach: every default column of the group that exists is read on its own, whatever the
// others (a log of gyr_x alone, for the noise analysis); named columns are taken as given.
enum class Need : std::uint8_t { kUnused, kOptional, kRequired, kEach };

// One group of columns (time, acceleration, angular rate or temperature).
struct ColumnGroupSpec {
    std::vector<std::string> names;  // exact column names; empty = the default names
    std::string unit;                // overrides the names' suffixes; empty = from the names
    Need need = Need::kUnused;
};

struct SensorColumnsSpec {
    ColumnGroupSpec time{{}, {}, Need::kOptional};
    // x and y are required when acc is; z is optional (a two-axis sensor has none).
    ColumnGroupSpec acc{{}, {}, Need::kRequired};
    ColumnGroupSpec gyr{{}, {}, Need::kUnused};  // all three axes when needed
    ColumnGroupSpec temp{{}, {}, Need::kOptional};
    ColumnGroupSpec speed{{}, {}, Need::kUnused};  // forward speed (speed aiding), speed_mps by default
    int acc_axes = 0;  // 2 or 3 forces the axis count; 0: 3 when a z column exists, else 2
};

struct ColumnBinding {
    int index = -1;  // field index within a row; -1 = not read
    const Unit* unit = nullptr;
    std::string name;

    bool bound() const noexcept { return index >= 0; }
};

struct SensorColumnMap {
    std::array<ColumnBinding, kChannelCount> channels{};
    int field_count = 0;  // fields per row: the header's count

    const ColumnBinding& operator[](Channel c) const noexcept { return channels[static_cast<std::size_t>(c)]; }
    bool has(Channel c) const noexcept { return (*this)[c].bound(); }
    // 3 with a z column, 2 with x and y only, 0 without acceleration.
    int acc_axes() const noexcept {
        return has(Channel::kAccZ) ? 3 : (has(Channel::kAccX) && has(Channel::kAccY) ? 2 : 0);
    }
};

// Column names of a header line (split at commas, blanks and double quotes trimmed).
std::vector<std::string> split_header(const std::string& line);

// Binds the spec to a header. Throws InputError naming `file` for a missing or ambiguous
// column, UsageError for a bad override (unknown unit, wrong number of names).
SensorColumnMap map_columns(const std::vector<std::string>& header, const SensorColumnsSpec& spec,
                            const std::string& file);

}  // namespace clino::host
