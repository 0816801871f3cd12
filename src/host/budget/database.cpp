#include "clino/host/budget/database.hpp"

#include <cctype>
#include <cmath>
#include <fmt/format.h>

#include "clino/host/errors.hpp"
#include "clino/host/sensors/sensor_database.hpp"

namespace clino::host::budget {

namespace {
bool same_name(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}
}  // namespace

SensorFigures resolve_part(const std::vector<SensorFigures>& parts, const std::string& name, FigureSet set) {
    if (names_part_file(name)) return to_budget_figures(SensorDatabase::load_part_file(name), set);
    return find_part(parts, name);
}

const SensorFigures& find_part(const std::vector<SensorFigures>& parts, std::string_view name) {
    for (const SensorFigures& p : parts)
        if (same_name(p.part, name)) return p;
    std::string known;
    for (const SensorFigures& p : parts) known += (known.empty() ? "" : ", ") + p.part;
    throw UsageError("unknown sensor '" + std::string(name) + "' (known: " +
                     (known.empty() ? std::string("none, the sensor database is empty") : known) + ")");
}

}  // namespace clino::host::budget


namespace clino::host::budget {

namespace {

// The note recommends a full scale of at least 2 g for tilt over [-90, 90] deg (section 6);
// nonlinearity, in %FS, is taken at the smallest such range the part offers.
constexpr double kTiltFullScaleG = 2.0;

struct Reader {
    const SensorPart& part;
    FigureSet set;
    SensorFigures& out;

    // The figure's value for the budget, or nothing; notes how it was read, and lists the
    // line as unverified when the value taken is not verified against the datasheet.
    std::optional<double> take(const char* key, const char* label, Source source) {
        const SensorFigure* f = part.acc(key);
        if (f == nullptr) return std::nullopt;
        bool verified = f->source.verified;
        const std::optional<double> v = value(*f, label, source, verified);
        if (v && !verified) mark_unverified(source);
        return v;
    }

    void mark_unverified(Source source) {
        for (Source s : out.unverified)
            if (s == source) return;
        out.unverified.push_back(source);
    }

private:
    std::optional<double> value(const SensorFigure& f, const char* label, Source source, bool& verified) {
        if (set == FigureSet::max) {
            if (f.max) return f.max;
            if (f.typ) out.typ_in_place_of_max.push_back(source);
            return f.typ;
        }
        if (set == FigureSet::note) {
            const std::optional<double> n = f.note_table1 ? f.note_table1 : f.note_table2;
            if (n) {
                if (f.typ && *f.typ != *n)
                    out.caveats.push_back(fmt::format("{}: the note's {:g}, not the datasheet's typ {:g}",
                                                      label, *n, *f.typ));
                // The note's value is the datasheet's only where it equals the verified value
                // the datasheet set takes (typ, else max).
                const std::optional<double> sheet = f.typ ? f.typ : f.max;
                verified = verified && sheet && *sheet == *n;
                return n;
            }
        }
        if (f.typ) return f.typ;
        if (f.max) {
            out.caveats.push_back(fmt::format("{}: max {:g} used as typ (no typ given)", label, *f.max));
            return f.max;
        }
        return std::nullopt;
    }
};

}  // namespace

SensorFigures to_budget_figures(const SensorPart& part, FigureSet set) {
    SensorFigures s;
    s.part = part.part;
    s.axes = part.axes;
    Reader r{part, set, s};
    s.sensitivity_tolerance_pct = r.take("sensitivity_tolerance_pct", "sensitivity error", Source::sensitivity);
    s.sensitivity_life_pct = r.take("sensitivity_life_pct", "sensitivity over life", Source::sensitivity_life);
    s.sensitivity_tempco_pct_per_degc = r.take("sensitivity_tempco_pct_per_degc", "sensitivity tempco", Source::sensitivity_temp);
    s.zero_g_offset_mg = r.take("zero_g_offset_mg", "zero-g offset", Source::zero_g);
    s.zero_g_life_mg = r.take("zero_g_life_mg", "zero-g over life", Source::zero_g_life);
    s.zero_g_tempco_mg_per_degc = r.take("zero_g_tempco_mg_per_degc", "zero-g tempco", Source::zero_g_temp);
    s.noise_density_ug_per_sqrt_hz = r.take("noise_density_ug_per_rthz", "noise density", Source::noise);
    s.nonlinearity_pct_fs = r.take("nonlinearity_pct_fs", "nonlinearity", Source::nonlinearity);
    s.cross_axis_pct = r.take("cross_axis_pct", "cross-axis", Source::cross_axis);
    s.vre_mg = r.take("vre_mg", "VRE", Source::vre);
    s.misalignment_deg = r.take("misalignment_deg", "misalignment", Source::misalignment);
    // The key the simulator's part lookup reads too (clino/host/sim/sensor_lookup).
    s.hysteresis_mg = r.take("hysteresis_mg", "hysteresis", Source::hysteresis);
    s.max_figures = set == FigureSet::max;

    // A part that prints RMS noise in a fixed bandwidth instead of a density (SCL3300): the
    // density that eq. 13 maps back onto it, from the first mode listed.
    const SensorFigure* rms = part.acc("noise_rms_mg");
    const SensorFigure* bw = part.acc("bandwidth_hz");
    if (!s.noise_density_ug_per_sqrt_hz && rms && bw && rms->nominal() && bw->nominal() && *bw->nominal() > 0.0) {
        s.noise_density_ug_per_sqrt_hz = *rms->nominal() * 1e3 / std::sqrt(1.6 * *bw->nominal());
        if (!rms->source.verified || !bw->source.verified) r.mark_unverified(Source::noise);
        s.caveats.push_back(fmt::format(
            "noise density {:.1f} µg/√Hz = RMS / √(1.6·BW) from {:g} mg in {:g} Hz (no density given)",
            *s.noise_density_ug_per_sqrt_hz, *rms->nominal(), *bw->nominal()));
    }

    if (const SensorFigure* fs = part.acc("full_scale_g")) {
        std::vector<double> ranges = fs->values;
        if (ranges.empty() && fs->nominal()) ranges.push_back(*fs->nominal());
        double chosen = 0.0;
        for (double g : ranges)
            if (g >= kTiltFullScaleG && (chosen == 0.0 || g < chosen)) chosen = g;
        if (chosen == 0.0)
            for (double g : ranges) chosen = std::max(chosen, g);
        if (chosen > 0.0) s.full_scale_g = chosen;
        // The LSB of that range: per range in the order of full_scale_g, or one for one range.
        std::vector<double> lsb_mg;
        if (const SensorFigure* m = part.acc("sensitivity_mg_per_lsb")) {
            lsb_mg = m->values;
            if (lsb_mg.empty() && m->nominal()) lsb_mg.push_back(*m->nominal());
        } else if (const SensorFigure* c = part.acc("sensitivity_lsb_per_g")) {
            std::vector<double> per_g = c->values;
            if (per_g.empty() && c->nominal()) per_g.push_back(*c->nominal());
            for (double v : per_g)
                if (v > 0.0) lsb_mg.push_back(1e3 / v);
        }
        bool lsb_verified = fs->source.verified;
        if (const SensorFigure* m = part.acc("sensitivity_mg_per_lsb")) lsb_verified = lsb_verified && m->source.verified;
        else if (const SensorFigure* c = part.acc("sensitivity_lsb_per_g")) lsb_verified = lsb_verified && c->source.verified;
        if (lsb_mg.size() == ranges.size())
            for (std::size_t i = 0; i < ranges.size(); ++i)
                if (ranges[i] == s.full_scale_g && lsb_mg[i] > 0.0) s.lsb_mg = lsb_mg[i];
        if (s.lsb_mg && !lsb_verified) r.mark_unverified(Source::quantisation);
        // Nonlinearity is in %FS of this range.
        if (s.nonlinearity_pct_fs && !fs->source.verified) r.mark_unverified(Source::nonlinearity);
    } else if (s.nonlinearity_pct_fs) {
        s.caveats.push_back(fmt::format("full scale not given: {:g} g assumed", s.full_scale_g));
        r.mark_unverified(Source::nonlinearity);
    }
    // The calibrated nonlinearity is the same figure after the factory step.
    for (std::size_t i = 0, n = s.unverified.size(); i < n; ++i)
        if (s.unverified[i] == Source::nonlinearity) r.mark_unverified(Source::nonlinearity_residual);

    const SensorFigure* t = part.acc("operating_temp_degc");
    if (t && t->min && t->max) {
        s.temp_min_degc = *t->min;
        s.temp_max_degc = *t->max;
    } else {
        s.caveats.push_back(fmt::format("operating range not given: {:g}..{:g} °C assumed",
                                        s.temp_min_degc, s.temp_max_degc));
    }
    return s;
}

std::vector<SensorFigures> database_parts(FigureSet set) {
    const SensorDatabase db = SensorDatabase::load(default_sensor_dir());
    std::vector<SensorFigures> out;
    for (const SensorPart& p : db.parts()) out.push_back(to_budget_figures(p, set));
    return out;
}

}  // namespace clino::host::budget
