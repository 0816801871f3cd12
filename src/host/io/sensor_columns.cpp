#include "clino/host/io/sensor_columns.hpp"

#include <string_view>

#include "clino/host/errors.hpp"

namespace clino::host {

namespace {

// How one group is named by default and on the command line (for messages).
struct GroupDef {
    Quantity quantity;
    const char* cols_flag;
    const char* unit_flag;
    std::array<const char*, 3> bases;
    std::array<Channel, 3> channels;
    int size;
};

constexpr GroupDef kTimeDef{Quantity::kTime, "--time-col", "--time-unit", {"time", "", ""}, {Channel::kTime, Channel::kTime, Channel::kTime}, 1};
constexpr GroupDef kAccDef{Quantity::kAcceleration, "--acc-cols", "--acc-unit", {"acc_x", "acc_y", "acc_z"}, {Channel::kAccX, Channel::kAccY, Channel::kAccZ}, 3};
constexpr GroupDef kGyrDef{Quantity::kAngularRate, "--gyr-cols", "--gyr-unit", {"gyr_x", "gyr_y", "gyr_z"}, {Channel::kGyrX, Channel::kGyrY, Channel::kGyrZ}, 3};
constexpr GroupDef kSpeedDef{Quantity::kSpeed, "--speed-col", "--speed-unit", {"speed", "", ""}, {Channel::kSpeed, Channel::kSpeed, Channel::kSpeed}, 1};
constexpr GroupDef kTempDef{Quantity::kTemperature, "--temp-col", "--temp-unit", {"temp", "", ""}, {Channel::kTemp, Channel::kTemp, Channel::kTemp}, 1};

std::string_view trim(std::string_view s) noexcept {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '"')) s.remove_suffix(1);
    return s;
}

std::string header_list(const std::vector<std::string>& header) {
    std::string list;
    for (const std::string& h : header) {
        if (list.size() > 160) {
            list += ", ...";
            break;
        }
        if (!list.empty()) list += ", ";
        list += h;
    }
    return list;
}

class Binder {
public:
    Binder(const std::vector<std::string>& header, const std::string& file) : header_(header), file_(file) {
        map_.field_count = static_cast<int>(header.size());
    }

    // Binds channel k of a group to a column the user named.
    void bind_named(const GroupDef& g, int k, const std::string& name, const Unit* override_unit) {
        int found = -1;
        for (std::size_t i = 0; i < header_.size(); ++i) {
            if (header_[i] != name) continue;
            if (found >= 0) throw InputError(file_ + ": column '" + name + "' appears twice in the header");
            found = static_cast<int>(i);
        }
        if (found < 0)
            throw InputError(file_ + ": no column '" + name + "' (named by " + g.cols_flag + "); the header has: " +
                             header_list(header_));
        const Unit* unit = override_unit != nullptr ? override_unit : unit_of_column(name, g.quantity);
        if (unit == nullptr)
            throw UsageError("column '" + name + "' carries no " + quantity_name(g.quantity) + " unit suffix (" +
                             unit_suffixes(g.quantity) + "): give " + g.unit_flag);
        set(g.channels[static_cast<std::size_t>(k)], found, unit);
    }

    // Binds channel k to the column <base>_<suffix>; false when there is none.
    bool bind_default(const GroupDef& g, int k, const Unit* override_unit) {
        const std::string prefix = std::string(g.bases[static_cast<std::size_t>(k)]) + "_";
        int found = -1;
        const Unit* unit = nullptr;
        for (std::size_t i = 0; i < header_.size(); ++i) {
            const std::string& h = header_[i];
            if (h.compare(0, prefix.size(), prefix) != 0) continue;
            const Unit* u = find_unit(std::string_view(h).substr(prefix.size()));
            if (u == nullptr || u->quantity != g.quantity) continue;
            if (found >= 0)
                throw InputError(file_ + ": columns '" + header_[static_cast<std::size_t>(found)] + "' and '" + h +
                                 "' both match " + prefix + "*; choose one with " + g.cols_flag);
            found = static_cast<int>(i);
            unit = u;
        }
        if (found < 0) return false;
        set(g.channels[static_cast<std::size_t>(k)], found, override_unit != nullptr ? override_unit : unit);
        return true;
    }

    [[noreturn]] void missing(const GroupDef& g, int k) const {
        const std::string base = g.bases[static_cast<std::size_t>(k)];
        throw InputError(file_ + ": no " + quantity_name(g.quantity) + " column " + base + "_* (suffix one of " +
                         unit_suffixes(g.quantity) + "); name it with " + g.cols_flag);
    }

    void unbind(Channel c) { map_.channels[static_cast<std::size_t>(c)] = ColumnBinding{}; }
    const SensorColumnMap& map() const noexcept { return map_; }

private:
    void set(Channel c, int index, const Unit* unit) {
        for (const ColumnBinding& b : map_.channels)
            if (b.index == index)
                throw UsageError("column '" + header_[static_cast<std::size_t>(index)] + "' is asked for twice");
        ColumnBinding& b = map_.channels[static_cast<std::size_t>(c)];
        b.index = index;
        b.unit = unit;
        b.name = header_[static_cast<std::size_t>(index)];
    }

    const std::vector<std::string>& header_;
    const std::string& file_;
    SensorColumnMap map_{};
};

const Unit* override_of(const ColumnGroupSpec& s, const GroupDef& g) {
    return s.unit.empty() ? nullptr : &parse_unit(s.unit, g.quantity);
}

// Binds a group whose channels are all required together (time, gyroscope, temperature).
void bind_group(Binder& b, const ColumnGroupSpec& s, const GroupDef& g) {
    if (s.need == Need::kUnused) return;
    const Unit* unit = override_of(s, g);
    if (!s.names.empty()) {
        if (static_cast<int>(s.names.size()) != g.size)
            throw UsageError(std::string(g.cols_flag) + " takes " + std::to_string(g.size) + " name" +
                             (g.size == 1 ? "" : "s"));
        for (int k = 0; k < g.size; ++k) b.bind_named(g, k, s.names[static_cast<std::size_t>(k)], unit);
        return;
    }
    int found = 0;
    for (int k = 0; k < g.size; ++k) found += b.bind_default(g, k, unit) ? 1 : 0;
    if (found == g.size || s.need == Need::kEach) return;
    for (int k = 0; k < g.size; ++k) {
        if (s.need == Need::kRequired && !b.map().has(g.channels[static_cast<std::size_t>(k)])) b.missing(g, k);
        b.unbind(g.channels[static_cast<std::size_t>(k)]);  // optional and incomplete: not read
    }
}

void bind_acc(Binder& b, const ColumnGroupSpec& s, int axes_wanted) {
    if (s.need == Need::kUnused) return;
    if (axes_wanted != 0 && axes_wanted != 2 && axes_wanted != 3)
        throw UsageError("the number of axes must be 2 or 3");
    const Unit* unit = override_of(s, kAccDef);
    if (!s.names.empty()) {
        if (s.names.size() != 2 && s.names.size() != 3) throw UsageError("--acc-cols takes 2 or 3 names");
        const int n = axes_wanted == 2 ? 2 : static_cast<int>(s.names.size());
        if (axes_wanted == 3 && s.names.size() == 2)
            throw UsageError("3 axes asked for but --acc-cols names only 2 columns");
        for (int k = 0; k < n; ++k) b.bind_named(kAccDef, k, s.names[static_cast<std::size_t>(k)], unit);
        return;
    }
    const bool have_x = b.bind_default(kAccDef, 0, unit);
    const bool have_y = b.bind_default(kAccDef, 1, unit);
    if (s.need == Need::kEach) {
        b.bind_default(kAccDef, 2, unit);
        return;
    }
    if (!have_x || !have_y) {
        if (s.need == Need::kRequired) b.missing(kAccDef, have_x ? 1 : 0);
        b.unbind(Channel::kAccX);
        b.unbind(Channel::kAccY);
        return;
    }
    if (axes_wanted == 2) return;  // a z column, if any, stays unread
    if (!b.bind_default(kAccDef, 2, unit) && axes_wanted == 3) b.missing(kAccDef, 2);
}

}  // namespace

std::vector<std::string> split_header(const std::string& line) {
    std::string_view rest(line);
    // A UTF-8 byte-order mark is not part of the first name.
    if (rest.size() >= 3 && rest.compare(0, 3, "\xEF\xBB\xBF") == 0) rest.remove_prefix(3);
    std::vector<std::string> names;
    for (;;) {
        // A quoted name (RFC 4180) may hold commas, and "" stands for one quote.
        std::size_t start = 0;
        while (start < rest.size() && (rest[start] == ' ' || rest[start] == '\t')) ++start;
        if (start < rest.size() && rest[start] == '"') {
            std::string name;
            std::size_t i = start + 1;
            for (; i < rest.size(); ++i) {
                if (rest[i] != '"') {
                    name += rest[i];
                } else if (i + 1 < rest.size() && rest[i + 1] == '"') {
                    name += '"';
                    ++i;
                } else {
                    break;
                }
            }
            const auto comma = rest.find(',', i);
            names.emplace_back(trim(name));
            if (comma == std::string_view::npos) break;
            rest.remove_prefix(comma + 1);
            continue;
        }
        const auto comma = rest.find(',');
        names.emplace_back(trim(rest.substr(0, comma)));
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
    }
    return names;
}

SensorColumnMap map_columns(const std::vector<std::string>& header, const SensorColumnsSpec& spec,
                            const std::string& file) {
    Binder b(header, file);
    bind_group(b, spec.time, kTimeDef);
    bind_acc(b, spec.acc, spec.acc_axes);
    bind_group(b, spec.gyr, kGyrDef);
    bind_group(b, spec.temp, kTempDef);
    bind_group(b, spec.speed, kSpeedDef);
    return b.map();
}

}  // namespace clino::host
