#include "clino/host/sensors/sensor_database.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <dirent.h>
#include <nlohmann/json.hpp>

#include "clino/host/errors.hpp"
#include "clino/host/io/installed_data.hpp"
#include "clino/host/io/text_file.hpp"

namespace clino::host {

namespace {

using nlohmann::json;

std::string upper(std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// Errors name the file and the JSON path of the field, so a broken file is fixed in one go.
[[noreturn]] void bad(const std::string& file, const std::string& where, const std::string& what) {
    throw InputError(file + ": " + where + ": " + what);
}

std::optional<double> number_field(const json& j, const char* key, const std::string& file, const std::string& where) {
    if (!j.contains(key) || j[key].is_null()) return std::nullopt;
    if (!j[key].is_number()) bad(file, where + "." + key, "must be a number");
    return j[key].get<double>();
}

std::string text_field(const json& j, const char* key, const std::string& file, const std::string& where,
                       bool required) {
    if (!j.contains(key)) {
        if (required) bad(file, where + "." + key, "is missing");
        return {};
    }
    if (!j[key].is_string()) bad(file, where + "." + key, "must be a string");
    return j[key].get<std::string>();
}

SensorFigure parse_figure(const json& j, const std::string& file, const std::string& where) {
    if (!j.is_object()) bad(file, where, "must be an object with min/typ/max/values and a source");
    SensorFigure f;
    f.min = number_field(j, "min", file, where);
    f.typ = number_field(j, "typ", file, where);
    f.max = number_field(j, "max", file, where);
    if (j.contains("values")) {
        if (!j["values"].is_array() || j["values"].empty()) bad(file, where + ".values", "must be a non-empty array");
        for (const json& v : j["values"]) {
            if (!v.is_number()) bad(file, where + ".values", "must hold numbers only");
            f.values.push_back(v.get<double>());
        }
    }
    if (!f.min && !f.typ && !f.max && f.values.empty()) bad(file, where, "has none of min, typ, max, values");
    f.condition = text_field(j, "condition", file, where, false);
    f.note_table1 = number_field(j, "note_table1", file, where);
    f.note_table2 = number_field(j, "note_table2", file, where);
    if (!j.contains("source") || !j["source"].is_object()) bad(file, where + ".source", "is missing");
    const json& s = j["source"];
    const std::string sw = where + ".source";
    f.source.document = text_field(s, "document", file, sw, true);
    if (f.source.document.empty()) bad(file, sw + ".document", "is empty");
    f.source.revision = text_field(s, "revision", file, sw, true);
    f.source.table = text_field(s, "table", file, sw, true);
    f.source.via = text_field(s, "via", file, sw, false);
    if (!s.contains("verified") || !s["verified"].is_boolean()) bad(file, sw + ".verified", "must be true or false");
    f.source.verified = s["verified"].get<bool>();
    return f;
}

std::map<std::string, SensorFigure> parse_block(const json& doc, const char* block, const std::string& file) {
    std::map<std::string, SensorFigure> figures;
    if (!doc.contains(block)) return figures;
    if (!doc[block].is_object()) bad(file, block, "must be an object of figures");
    for (auto it = doc[block].begin(); it != doc[block].end(); ++it)
        figures.emplace(it.key(), parse_figure(it.value(), file, std::string(block) + "." + it.key()));
    return figures;
}

const SensorFigure* lookup(const std::map<std::string, SensorFigure>& m, const std::string& key) {
    const auto it = m.find(key);
    return it == m.end() ? nullptr : &it->second;
}

}  // namespace

std::optional<double> SensorFigure::nominal() const {
    if (typ) return typ;
    if (max) return max;
    if (!values.empty()) return values.front();
    return min;
}

const SensorFigure* SensorPart::acc(const std::string& key) const { return lookup(accelerometer, key); }
const SensorFigure* SensorPart::gyr(const std::string& key) const { return lookup(gyroscope, key); }

std::string default_sensor_dir() { return data_dir("CLINO_SENSOR_DIR", "sensors", CLINO_SOURCE_SENSOR_DIR); }

bool names_part_file(const std::string& name) {
    return name.size() > 5 && upper(name.substr(name.size() - 5)) == ".JSON";
}

SensorPart SensorDatabase::load_part_file(const std::string& path) {
    const std::string text = read_text_file(path, "sensor file");
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::exception& e) {
        // A syntax error or a number beyond double (1e309: out_of_range); nlohmann's message
        // carries the byte offset of the first error.
        throw InputError(path + ": malformed JSON (" + e.what() + ")");
    }
    if (!doc.is_object()) bad(path, "top level", "must be an object");
    if (text_field(doc, "schema", path, "top level", true) != "clino-sensor/1")
        bad(path, "schema", "must be \"clino-sensor/1\"");
    SensorPart p;
    p.file = path;
    p.part = text_field(doc, "part", path, "top level", true);
    if (p.part.empty()) bad(path, "part", "is empty");
    p.vendor = text_field(doc, "vendor", path, "top level", true);
    p.kind = text_field(doc, "kind", path, "top level", true);
    if (!doc.contains("axes") || !doc["axes"].is_number_integer()) bad(path, "axes", "must be 1, 2 or 3");
    p.axes = doc["axes"].get<int>();
    if (p.axes < 1 || p.axes > 3) bad(path, "axes", "must be 1, 2 or 3");
    p.accelerometer = parse_block(doc, "accelerometer", path);
    p.gyroscope = parse_block(doc, "gyroscope", path);
    return p;
}

SensorDatabase SensorDatabase::load(const std::string& dir) {
    DIR* d = opendir(dir.c_str());
    if (d == nullptr) throw InputError(dir + ": cannot open the sensor folder (set CLINO_SENSOR_DIR)");
    std::vector<std::string> files;
    while (const dirent* e = readdir(d)) {
        const std::string name = e->d_name;
        if (name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0) files.push_back(dir + "/" + name);
    }
    closedir(d);
    std::sort(files.begin(), files.end());
    SensorDatabase db;
    db.dir_ = dir;
    for (const std::string& f : files) {
        SensorPart p = load_part_file(f);
        for (const SensorPart& q : db.parts_)
            if (upper(q.part) == upper(p.part)) throw InputError(f + ": part " + p.part + " is also in " + q.file);
        db.parts_.push_back(std::move(p));
    }
    if (db.parts_.empty()) throw InputError(dir + ": no sensor files (*.json)");
    std::sort(db.parts_.begin(), db.parts_.end(),
              [](const SensorPart& a, const SensorPart& b) { return a.part < b.part; });
    return db;
}

const SensorPart& SensorDatabase::find(const std::string& name) const {
    for (const SensorPart& p : parts_)
        if (upper(p.part) == upper(name)) return p;
    std::string known;
    for (const SensorPart& p : parts_) known += (known.empty() ? "" : ", ") + p.part;
    throw InputError("unknown sensor '" + name + "' (known: " + known + ")");
}

std::vector<std::string> SensorDatabase::names() const {
    std::vector<std::string> n;
    for (const SensorPart& p : parts_) n.push_back(p.part);
    return n;
}

}  // namespace clino::host
