// Every sensor file loads, every figure has a source and a plausible value for its unit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "clino/host/errors.hpp"
#include "clino/host/sensors/sensor_database.hpp"

namespace {

using clino::host::SensorDatabase;
using clino::host::SensorFigure;

struct Range {
    const char* suffix;
    double lo, hi;
};
// Physically plausible bounds by unit suffix: a typo of a factor 1000 lands outside.
const Range kRanges[] = {
    {"_mg_per_lsb", 1e-4, 10},      {"_lsb_per_g", 100, 1e7},       {"_pct_per_degc", 0, 1},
    {"_pct_fs", 0, 5},              {"_pct", 0, 20},                {"_mg_per_degc", 0, 2},
    {"_ug_per_rthz", 1, 1000},      {"_mdps_per_rthz", 0.1, 100},   {"_deg_per_rth", 0.01, 10},
    {"_deg_per_h", 0.1, 100},       {"_dps_per_degc", 0, 1},        {"noise_rms_mg", 0.001, 10},
    {"_mps_per_rth", 1e-4, 1},      {"_degc", -60, 150},            {"_hz", 0.1, 1e5},
    {"zero_rate_level_dps", 0, 50}, {"full_scale_dps", 100, 5000},  {"full_scale_g", 0.1, 50},
    {"_mg", 0, 200},
};

bool ends_with(const std::string& s, const char* suffix) {
    const std::string t = suffix;
    return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

const Range* range_of(const std::string& key) {
    for (const Range& r : kRanges)
        if (ends_with(key, r.suffix)) return &r;
    return nullptr;
}

void check_figure(const std::string& where, const std::string& key, const SensorFigure& f) {
    const Range* r = range_of(key);
    ASSERT_NE(r, nullptr) << where << ": no unit suffix this test knows";
    EXPECT_FALSE(f.source.document.empty()) << where;
    EXPECT_FALSE(f.source.table.empty() && f.source.via.empty()) << where << ": neither table nor how obtained";
    auto in_range = [&](double v, const char* what) {
        EXPECT_TRUE(std::isfinite(v) && v >= r->lo && v <= r->hi)
            << where << "." << what << " = " << v << " outside [" << r->lo << ", " << r->hi << "]";
    };
    if (f.min) in_range(*f.min, "min");
    if (f.typ) in_range(*f.typ, "typ");
    if (f.max) in_range(*f.max, "max");
    for (double v : f.values) in_range(v, "values");
    if (f.note_table1) in_range(*f.note_table1, "note_table1");
    if (f.note_table2) in_range(*f.note_table2, "note_table2");
    if (f.min && f.typ) {
        EXPECT_LE(*f.min, *f.typ) << where;
    }
    if (f.typ && f.max) {
        EXPECT_LE(*f.typ, *f.max) << where;
    }
    if (f.min && f.max) {
        EXPECT_LT(*f.min, *f.max) << where;
    }
}

TEST(SensorDatabase, EveryFileLoadsWithSourcedPlausibleFigures) {
    const SensorDatabase db = SensorDatabase::load(CLINO_TEST_SENSOR_DIR);
    const std::vector<std::string> expected{"ADXL355", "ASM330LHH", "IIS2ICLX", "IIS3DHHC",
                                            "ISM330DHCX", "ISM330DLC", "SCL3300"};
    EXPECT_EQ(db.names(), expected);
    for (const auto& part : db.parts()) {
        EXPECT_TRUE(part.axes == 2 || part.axes == 3) << part.part;
        for (const auto& [key, f] : part.accelerometer) check_figure(part.part + ".accelerometer." + key, key, f);
        for (const auto& [key, f] : part.gyroscope) check_figure(part.part + ".gyroscope." + key, key, f);
    }
}

TEST(SensorDatabase, LookupIgnoresCaseAndNamesTheKnownPartsWhenMissing) {
    const SensorDatabase db = SensorDatabase::load(CLINO_TEST_SENSOR_DIR);
    EXPECT_EQ(db.find("iis2iclx").part, "IIS2ICLX");
    EXPECT_EQ(db.find("Adxl355").part, "ADXL355");
    try {
        db.find("LIS2DW12");
        FAIL() << "no throw";
    } catch (const clino::host::InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("unknown sensor 'LIS2DW12'"), std::string::npos) << what;
        EXPECT_NE(what.find("IIS2ICLX"), std::string::npos) << what;
        EXPECT_NE(what.find("SCL3300"), std::string::npos) << what;
    }
}

TEST(SensorDatabase, FiguresTheBudgetUsesMatchTheNote) {
    // The note's Table 2 values for IIS2ICLX, kept beside the datasheet's.
    const SensorDatabase db = SensorDatabase::load(CLINO_TEST_SENSOR_DIR);
    const auto& p = db.find("IIS2ICLX");
    ASSERT_NE(p.acc("noise_density_ug_per_rthz"), nullptr);
    EXPECT_EQ(*p.acc("noise_density_ug_per_rthz")->typ, 15.0);
    EXPECT_EQ(*p.acc("noise_density_ug_per_rthz")->max, 30.0);
    EXPECT_EQ(*p.acc("sensitivity_life_pct")->typ, 0.07);
    EXPECT_EQ(*p.acc("sensitivity_life_pct")->note_table2, 0.7);
    EXPECT_EQ(*p.acc("zero_g_tempco_mg_per_degc")->max, 0.075);
    EXPECT_EQ(p.axes, 2);
    const auto& t1 = db.find("IIS3DHHC");
    EXPECT_EQ(*t1.acc("noise_density_ug_per_rthz")->typ, 45.0);
    EXPECT_EQ(*t1.acc("noise_density_ug_per_rthz")->note_table1, 65.0);
}

TEST(SensorDatabase, Adxl355HoldsTheRev0Table2Figures) {
    // Typed from the ADXL354/ADXL355 data sheet Rev. 0 (9/2016), Table 2 (min / typ / max):
    // sensitivity 256 000 / 128 000 / 64 000 LSB/g at +-2.048 / 4.096 / 8.192 g, +-8 %;
    // 0.01 %/degC; 0.1 %FS; cross-axis 1 %; 0 g output +-25 typ / 75 max mg; its tempco
    // +-0.02 typ / 0.15 max mg/degC; repeatability +-3.5 mg X/Y; 25 ug/sqrt(Hz); -40..+125 degC.
    const SensorDatabase db = SensorDatabase::load(CLINO_TEST_SENSOR_DIR);
    const auto& p = db.find("ADXL355");
    EXPECT_EQ(p.acc("full_scale_g")->values, (std::vector<double>{2.048, 4.096, 8.192}));
    EXPECT_EQ(p.acc("sensitivity_lsb_per_g")->values, (std::vector<double>{256000, 128000, 64000}));
    EXPECT_EQ(*p.acc("sensitivity_tolerance_pct")->max, 8.0);
    EXPECT_EQ(*p.acc("sensitivity_tempco_pct_per_degc")->typ, 0.01);
    EXPECT_EQ(*p.acc("nonlinearity_pct_fs")->typ, 0.1);
    EXPECT_EQ(*p.acc("cross_axis_pct")->typ, 1.0);
    EXPECT_EQ(*p.acc("zero_g_offset_mg")->typ, 25.0);
    EXPECT_EQ(*p.acc("zero_g_offset_mg")->max, 75.0);
    EXPECT_EQ(*p.acc("zero_g_tempco_mg_per_degc")->typ, 0.02);
    EXPECT_EQ(*p.acc("zero_g_tempco_mg_per_degc")->max, 0.15);
    EXPECT_EQ(*p.acc("zero_g_life_mg")->typ, 3.5);
    EXPECT_EQ(*p.acc("noise_density_ug_per_rthz")->typ, 25.0);
    EXPECT_EQ(*p.acc("operating_temp_degc")->min, -40.0);
    EXPECT_EQ(*p.acc("operating_temp_degc")->max, 125.0);
    // Verified against Rev. 0 Table 2, except the two figures whose printed unit is in doubt
    // (VRW "um/sec/sqrt(Hr)", VRE "g").
    for (const auto& [key, f] : p.accelerometer) {
        const bool unit_in_doubt = key == "vrw_mps_per_rth" || key == "vre_mg";
        EXPECT_EQ(f.source.verified, !unit_in_doubt) << key;
        EXPECT_EQ(f.source.revision, "0") << key;
        EXPECT_EQ(f.source.table, "Table 2") << key;
    }
}

TEST(SensorDatabase, Iis3dhhcSecondhandNonlinearityStaysUnverified) {
    const SensorDatabase db = SensorDatabase::load(CLINO_TEST_SENSOR_DIR);
    const auto& p = db.find("IIS3DHHC");
    ASSERT_NE(p.acc("nonlinearity_pct_fs"), nullptr);
    EXPECT_EQ(*p.acc("nonlinearity_pct_fs")->typ, 2.0);
    EXPECT_FALSE(p.acc("nonlinearity_pct_fs")->source.verified);
    // The DS12292 Rev 2 front page: 45 ug/sqrt(Hz), < 0.4 mg/degC, -40..+85 degC.
    EXPECT_TRUE(p.acc("noise_density_ug_per_rthz")->source.verified);
    EXPECT_EQ(*p.acc("zero_g_tempco_mg_per_degc")->max, 0.4);
    EXPECT_TRUE(p.acc("zero_g_tempco_mg_per_degc")->source.verified);
    EXPECT_TRUE(p.acc("operating_temp_degc")->source.verified);
    // The note's Table 1 values that DS12292 Table 2 would have to confirm stay unverified.
    for (const char* key : {"sensitivity_tolerance_pct", "sensitivity_tempco_pct_per_degc", "zero_g_offset_mg"})
        EXPECT_FALSE(p.acc(key)->source.verified) << key;
}

TEST(SensorDatabase, PrintedRandomWalkAgreesWithTheDensityWhereTheSheetIsConsistent) {
    // ARW [deg/sqrt(h)] = ND [deg/s/sqrt(Hz)] 60 / sqrt(2): 5 mdps/sqrt(Hz) -> 0.212.
    const SensorDatabase db = SensorDatabase::load(CLINO_TEST_SENSOR_DIR);
    const auto& p = db.find("ISM330DHCX");
    const double nd_dps = *p.gyr("noise_density_mdps_per_rthz")->typ * 1e-3;
    EXPECT_NEAR(*p.gyr("arw_deg_per_rth")->typ, nd_dps * 60.0 / std::sqrt(2.0), 0.01);
}

class TempDir : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/clino-sensors-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        dir_ = tmpl;
    }
    void TearDown() override {
        for (const std::string& f : written_) std::remove(f.c_str());
        rmdir(dir_.c_str());
    }
    void write(const std::string& name, const std::string& text) {
        const std::string path = dir_ + "/" + name;
        std::ofstream(path) << text;
        written_.push_back(path);
    }
    std::string message_of_load() {
        try {
            SensorDatabase::load(dir_);
        } catch (const clino::host::InputError& e) {
            return e.what();
        }
        return "(no error)";
    }
    std::string dir_;
    std::vector<std::string> written_;
};

TEST_F(TempDir, MalformedJsonNamesTheFile) {
    write("bad.json", "{\"schema\": \"clino-sensor/1\", \"part\": ");
    const std::string m = message_of_load();
    EXPECT_NE(m.find("bad.json: malformed JSON"), std::string::npos) << m;
}

// Found by tests/fuzz: a number beyond double is nlohmann's out_of_range, not a parse_error,
// and escaped the loader as an unexplained exception.
TEST_F(TempDir, ANumberBeyondDoubleIsMalformedJsonNotACrash) {
    write("big.json", R"({"schema": "clino-sensor/1", "part": "X1", "vendor": "v", "kind": "accelerometer",
                          "axes": 3, "accelerometer": {"zero_g_offset_mg": {"typ": 1e309}}})");
    const std::string m = message_of_load();
    EXPECT_NE(m.find("big.json: malformed JSON"), std::string::npos) << m;
}

TEST_F(TempDir, FigureWithoutSourceIsRefusedWithItsPath) {
    write("x.json", R"({"schema": "clino-sensor/1", "part": "X1", "vendor": "v", "kind": "accelerometer",
                        "axes": 3, "accelerometer": {"zero_g_offset_mg": {"typ": 5}}})");
    const std::string m = message_of_load();
    EXPECT_NE(m.find("accelerometer.zero_g_offset_mg.source: is missing"), std::string::npos) << m;
}

TEST_F(TempDir, TextWhereANumberBelongsIsRefused) {
    write("x.json", R"({"schema": "clino-sensor/1", "part": "X1", "vendor": "v", "kind": "accelerometer",
                        "axes": 3, "accelerometer": {"zero_g_offset_mg": {"typ": "5 mg",
                        "source": {"document": "D", "revision": "1", "table": "T", "verified": false}}}})");
    const std::string m = message_of_load();
    EXPECT_NE(m.find("accelerometer.zero_g_offset_mg.typ: must be a number"), std::string::npos) << m;
}

TEST_F(TempDir, EmptyFolderAndMissingFolderAreClear) {
    EXPECT_NE(message_of_load().find("no sensor files"), std::string::npos);
    EXPECT_THROW(SensorDatabase::load(dir_ + "/nowhere"), clino::host::InputError);
}

}  // namespace
