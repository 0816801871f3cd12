#include "clino/host/io/units.hpp"

#include <array>

#include "clino/host/errors.hpp"
#include "clino/scalar_traits.hpp"

namespace clino::host {

namespace {

constexpr double kDegPerRad = 57.295779513082320876798;

constexpr std::array<Unit, 12> kUnits{{
    {"g", Quantity::kAcceleration, 1.0},
    {"mg", Quantity::kAcceleration, 1000.0},
    {"mps2", Quantity::kAcceleration, kStandardGravity_mps2},
    {"rads", Quantity::kAngularRate, 1.0},
    {"dps", Quantity::kAngularRate, kDegPerRad},
    {"mdps", Quantity::kAngularRate, 1000.0 * kDegPerRad},
    {"s", Quantity::kTime, 1.0},
    {"ms", Quantity::kTime, 1000.0},
    {"us", Quantity::kTime, 1e6},
    {"degc", Quantity::kTemperature, 1.0},
    {"mps", Quantity::kSpeed, 1.0},
    {"kmh", Quantity::kSpeed, 3.6},
}};

}  // namespace

const Unit* find_unit(std::string_view suffix) noexcept {
    for (const Unit& u : kUnits)
        if (u.suffix == suffix) return &u;
    return nullptr;
}

const Unit* unit_of_column(std::string_view column, Quantity q) noexcept {
    const auto cut = column.rfind('_');
    if (cut == std::string_view::npos) return nullptr;
    const Unit* u = find_unit(column.substr(cut + 1));
    return (u != nullptr && u->quantity == q) ? u : nullptr;
}

const Unit& parse_unit(std::string_view text, Quantity q) {
    const Unit* u = find_unit(text);
    if (u == nullptr || u->quantity != q)
        throw UsageError("unknown " + std::string(quantity_name(q)) + " unit '" + std::string(text) +
                         "' (use one of: " + unit_suffixes(q) + ")");
    return *u;
}

std::string unit_suffixes(Quantity q) {
    std::string list;
    for (const Unit& u : kUnits) {
        if (u.quantity != q) continue;
        if (!list.empty()) list += ", ";
        list += u.suffix;
    }
    return list;
}

const char* quantity_name(Quantity q) noexcept {
    switch (q) {
        case Quantity::kAcceleration: return "acceleration";
        case Quantity::kAngularRate: return "angular rate";
        case Quantity::kTime: return "time";
        case Quantity::kTemperature: return "temperature";
        case Quantity::kSpeed: return "speed";
    }
    return "?";
}

const char* core_unit_name(Quantity q) noexcept {
    switch (q) {
        case Quantity::kAcceleration: return "g";
        case Quantity::kAngularRate: return "rad/s";
        case Quantity::kTime: return "s";
        case Quantity::kTemperature: return "degC";
        case Quantity::kSpeed: return "m/s";
    }
    return "?";
}

}  // namespace clino::host
