// The budget never recommends a part it cannot assess: a part without a figure a required
// line needs is listed after the assessed parts as "cannot be assessed (missing: ...)", with
// no total and never as meeting; figures not verified against the datasheet are marked.
// Fixtures: tests/budget/fixtures_gaps (GAPPY: no temperature coefficients; DOUBTFUL: complete,
// its zero-g offset unverified) and the project's own database (ISM330DLC stores only an LSB).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "clino/host/budget/database.hpp"
#include "clino/host/budget/ranking.hpp"
#include "clino/host/budget/report.hpp"
#include "clino/host/sensors/sensor_database.hpp"
#include "support/clino_run.hpp"

namespace cb = clino::host::budget;
using cb::Source;

namespace {

const std::string kGapDir = CLINO_BUDGET_GAP_FIXTURES;

cb::SensorFigures gap_part(const std::string& file) {
    return cb::to_budget_figures(clino::host::SensorDatabase::load_part_file(kGapDir + "/" + file));
}

// `clino budget ARGS` with the sensor database at `dir` (empty: the project's own).
clino_test::Result run_budget(const std::string& args, const std::string& dir) {
    const char* old = std::getenv("CLINO_SENSOR_DIR");
    const std::string saved = old != nullptr ? old : "";
    if (dir.empty()) ::unsetenv("CLINO_SENSOR_DIR");
    else ::setenv("CLINO_SENSOR_DIR", dir.c_str(), 1);
    clino_test::Result r = clino_test::run("budget " + args);
    if (old != nullptr) ::setenv("CLINO_SENSOR_DIR", saved.c_str(), 1);
    else ::unsetenv("CLINO_SENSOR_DIR");
    return r;
}

const cb::Ranked& find(const std::vector<cb::Ranked>& r, const std::string& part) {
    for (const cb::Ranked& x : r)
        if (x.part == part) return x;
    throw std::runtime_error("no " + part);
}

// The line of a table that starts (after the rank column) with the part's name.
std::string row_of(const std::string& table, const std::string& part) {
    std::istringstream in(table);
    std::string line;
    while (std::getline(in, line))
        if (!line.empty() && line[0] != '#' && line.find("  " + part + " ") != std::string::npos) return line;
    ADD_FAILURE() << "no row for " << part << " in\n" << table;
    return {};
}

// The assessed parts come first, every part that cannot be assessed after them, none of those
// meets, and inapplicable parts close the list.
void expect_assessed_first(const std::vector<cb::Ranked>& ranked) {
    int group = 0;  // 0 assessed, 1 cannot be assessed, 2 not applicable
    for (const cb::Ranked& r : ranked) {
        const int g = !r.reason.empty() ? 2 : r.complete ? 0 : 1;
        EXPECT_GE(g, group) << r.part << " listed after a later group";
        group = std::max(group, g);
        if (!r.complete) {
            EXPECT_FALSE(r.meets) << r.part;
            EXPECT_FALSE(r.assessed()) << r.part;
        }
    }
}

}  // namespace

TEST(Assessment, APartFileWithoutTemperatureCoefficientsIsNotAssessed) {
    const cb::SensorFigures gappy = gap_part("gappy.json");
    // Its partial worst case after factory calibration is the noise alone, ~0.006 deg: it would
    // "meet" 0.5 deg if the missing lines counted as zero.
    const cb::Budget b = cb::compute_budget(gappy, {});
    EXPECT_LT(b.totals[std::size_t(cb::CalStep::factory)].worst_deg, 0.5);
    EXPECT_FALSE(b.assessed());
    EXPECT_EQ(b.missing_required, (std::vector<Source>{Source::sensitivity_temp, Source::zero_g_temp}));
    EXPECT_EQ(cb::cannot_assess_text(b),
              "cannot be assessed (missing: sensitivity vs temperature, zero-g vs temperature)");

    for (cb::Criterion crit : {cb::Criterion::worst_case, cb::Criterion::rss})
        for (double req : {0.01, 0.5, 100.0}) {
            const auto ranked = cb::rank_for_requirement({gappy, gap_part("doubtful.json")}, req, crit, {});
            const cb::Ranked& g = find(ranked, "GAPPY");
            EXPECT_FALSE(g.meets) << req;
            EXPECT_FALSE(g.complete);
            EXPECT_EQ(g.missing_required, (std::vector<Source>{Source::sensitivity_temp, Source::zero_g_temp}));
            EXPECT_EQ(ranked.back().part, "GAPPY") << "listed after the assessed DOUBTFUL, " << req;
            expect_assessed_first(ranked);
        }
}

TEST(Assessment, RankingTableCsvAndJsonSayCannotBeAssessed) {
    const clino_test::Result t = run_budget("--requirement 0.5", kGapDir);
    ASSERT_EQ(t.status, 0) << t.err;
    const std::string gappy = row_of(t.out, "GAPPY");
    EXPECT_NE(gappy.find("cannot be assessed (missing: sensitivity vs temperature, zero-g vs temperature)"),
              std::string::npos) << gappy;
    EXPECT_EQ(gappy.find("   —  GAPPY"), 0u) << "no rank: " << gappy;
    EXPECT_NE(gappy.find("not assessed"), std::string::npos) << gappy;
    EXPECT_EQ(gappy.find("meets"), std::string::npos) << gappy;
    EXPECT_LT(t.out.find("  DOUBTFUL"), t.out.find("  GAPPY")) << t.out;

    const nlohmann::json j = nlohmann::json::parse(run_budget("--requirement 0.5 --format json", kGapDir).out);
    ASSERT_EQ(j["ranking"].size(), 2u);
    const nlohmann::json& last = j["ranking"][1];
    EXPECT_EQ(last["part"], "GAPPY");
    EXPECT_FALSE(last["meets"].get<bool>());
    EXPECT_FALSE(last["assessed"].get<bool>());
    EXPECT_FALSE(last.contains("total_deg"));
    EXPECT_FALSE(last.contains("rank"));
    EXPECT_EQ(last["missing_required"], nlohmann::json::array({"sensitivity_temp", "zero_g_temp"}));
    EXPECT_EQ(j["ranking"][0]["rank"], 1);

    const std::string csv = run_budget("--requirement 0.5 --format csv", kGapDir).out;
    const std::size_t at = csv.find("\n,GAPPY,");
    ASSERT_NE(at, std::string::npos) << csv;
    const std::string line = csv.substr(at + 1, csv.find('\n', at + 1) - at - 1);
    EXPECT_NE(line.find(",no,no,,worst,,0.5,"), std::string::npos) << "no total: " << line;
    EXPECT_NE(line.find("cannot be assessed (missing: sensitivity_temp; zero_g_temp)"), std::string::npos) << line;
}

TEST(Assessment, BudgetAndCompareGiveNoTotalForAPartThatCannotBeAssessed) {
    const std::string gappy = kGapDir + "/gappy.json";
    const clino_test::Result one = run_budget("--sensor " + gappy, kGapDir);
    ASSERT_EQ(one.status, 0) << one.err;
    EXPECT_NE(one.out.find("  cannot be assessed (missing: sensitivity vs temperature, zero-g vs temperature)"),
              std::string::npos) << one.out;
    const std::size_t totals = one.out.find("\n  uncalibrated");
    ASSERT_NE(totals, std::string::npos);
    const std::string uncal = one.out.substr(totals + 1, one.out.find('\n', totals + 1) - totals - 1);
    EXPECT_EQ(uncal.find_first_of("0123456789"), std::string::npos) << uncal;

    const clino_test::Result side = run_budget("--compare DOUBTFUL," + gappy, kGapDir);
    ASSERT_EQ(side.status, 0) << side.err;
    EXPECT_NE(side.out.find("# GAPPY: cannot be assessed (missing: sensitivity vs temperature, zero-g vs "
                            "temperature): no totals"),
              std::string::npos) << side.out;
    // DOUBTFUL's totals are numbers, GAPPY's are not.
    const std::size_t at = side.out.find("\n  uncalibrated");
    ASSERT_NE(at, std::string::npos);
    const std::string row = side.out.substr(at + 1, side.out.find('\n', at + 1) - at - 1);
    EXPECT_NE(row.find_first_of("0123456789"), std::string::npos) << row;
    EXPECT_EQ(row.substr(row.size() - 3), "—") << row;

    // The Monte Carlo checks the lines it has, and gives no total either.
    const clino_test::Result mc = run_budget("--sensor " + gappy + " --monte-carlo 100", kGapDir);
    ASSERT_EQ(mc.status, 0) << mc.err;
    EXPECT_NE(mc.out.find("every line: no total, the part cannot be assessed (missing: sensitivity vs temperature, "
                          "zero-g vs temperature)"),
              std::string::npos) << mc.out;
    EXPECT_EQ(mc.out.find("every line: RSS"), std::string::npos);

    const nlohmann::json j = nlohmann::json::parse(run_budget("--sensor " + gappy + " --format json", kGapDir).out);
    EXPECT_FALSE(j["assessed"].get<bool>());
    EXPECT_EQ(j["missing_required"], nlohmann::json::array({"sensitivity_temp", "zero_g_temp"}));
    const std::string csv = run_budget("--sensor " + gappy + " --format csv", kGapDir).out;
    EXPECT_NE(csv.find("total,GAPPY,none,total,"), std::string::npos);
    EXPECT_NE(csv.find("cannot be assessed (missing: sensitivity vs temperature, zero-g vs temperature)"),
              std::string::npos);
}

TEST(Assessment, TheDatabasesIsm330dlcIsNotRecommended) {
    // ISM330DLC stores only its LSB (data/sensors/ism330dlc.json): 0.0024 deg of quantisation
    // is no budget. The project's own database, as `clino budget --requirement 0.1` reads it.
    const std::vector<cb::SensorFigures> parts = cb::database_parts();
    const std::vector<cb::Ranked> ranked = cb::rank_for_requirement(parts, 0.1, cb::Criterion::worst_case, {});
    const cb::Ranked& dlc = find(ranked, "ISM330DLC");
    EXPECT_FALSE(dlc.meets);
    EXPECT_FALSE(dlc.complete);
    EXPECT_EQ(dlc.missing_required, (std::vector<Source>{Source::sensitivity, Source::sensitivity_temp,
                                                          Source::zero_g, Source::zero_g_temp, Source::noise}));
    expect_assessed_first(ranked);
    // No part that lacks a required figure meets, whatever the requirement.
    for (double req : {0.01, 0.1, 1.0, 100.0})
        for (const cb::Ranked& r : cb::rank_for_requirement(parts, req, cb::Criterion::rss, {}))
            if (!r.missing_required.empty()) {
                EXPECT_FALSE(r.meets) << r.part << " " << req;
            }

    const clino_test::Result t = run_budget("--requirement 0.1", "");
    ASSERT_EQ(t.status, 0) << t.err;
    const std::string row = row_of(t.out, "ISM330DLC");
    EXPECT_EQ(row.find("   —  ISM330DLC"), 0u) << row;
    EXPECT_NE(row.find("cannot be assessed (missing: sensitivity error, sensitivity vs temperature, zero-g "
                       "offset, zero-g vs temperature, noise)"),
              std::string::npos) << row;
    EXPECT_EQ(row.find("0.0024"), std::string::npos) << row;
    EXPECT_EQ(row.find("no calibration"), std::string::npos) << row;
}

TEST(Assessment, UnverifiedFiguresAreMarked) {
    const cb::SensorFigures doubtful = gap_part("doubtful.json");
    EXPECT_EQ(doubtful.unverified, std::vector<Source>{Source::zero_g});
    const auto ranked = cb::rank_for_requirement({doubtful}, 0.5, cb::Criterion::worst_case, {});
    EXPECT_EQ(ranked[0].unverified, std::vector<Source>{Source::zero_g});
    // Assessed all the same: verification is said, not a reason to drop the part.
    EXPECT_TRUE(ranked[0].assessed());

    const clino_test::Result t = run_budget("--requirement 0.5", kGapDir);
    ASSERT_EQ(t.status, 0) << t.err;
    const std::string row = row_of(t.out, "DOUBTFUL");
    EXPECT_NE(row.find("DOUBTFUL †"), std::string::npos) << row;
    EXPECT_NE(row.find("unverified: zero-g offset"), std::string::npos) << row;
    EXPECT_EQ(row_of(t.out, "GAPPY").find("†"), std::string::npos) << "every GAPPY figure is verified";
    EXPECT_NE(t.out.find("# †: the total rests on figures the sensor database does not mark verified"),
              std::string::npos) << t.out;

    const clino_test::Result one = run_budget("--sensor DOUBTFUL", kGapDir);
    auto line_of = [&](const std::string& label) {
        const std::size_t at = one.out.find("\n" + label + " ");
        EXPECT_NE(at, std::string::npos) << label << " in\n" << one.out;
        return at == std::string::npos ? std::string() : one.out.substr(at + 1, one.out.find('\n', at + 1) - at - 1);
    };
    EXPECT_NE(line_of("zero-g offset").find("2 mg (unverified)"), std::string::npos) << one.out;
    EXPECT_EQ(line_of("zero-g vs temperature").find("unverified"), std::string::npos) << one.out;
    EXPECT_EQ(line_of("noise").find("unverified"), std::string::npos) << one.out;
    EXPECT_NE(one.out.find("# (unverified): "), std::string::npos);
    const clino_test::Result side = run_budget("--compare DOUBTFUL,GAPPY", kGapDir);
    EXPECT_NE(side.out.find("ᵘ"), std::string::npos);
    EXPECT_NE(side.out.find("# ᵘ : "), std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(run_budget("--sensor DOUBTFUL --format json", kGapDir).out);
    for (const auto& term : j["terms"])
        EXPECT_EQ(term["verified"].get<bool>(), term["source"] != "zero_g") << term["source"];
    const nlohmann::json q = nlohmann::json::parse(run_budget("--requirement 0.5 --format json", kGapDir).out);
    EXPECT_EQ(q["ranking"][0]["unverified"], nlohmann::json::array({"zero_g"}));
}

TEST(Assessment, TheDatabasesUnverifiedFiguresFollowTheirFiles) {
    const clino::host::SensorDatabase db = clino::host::SensorDatabase::load(clino::host::default_sensor_dir());
    // IIS2ICLX: every figure read off DS13005 Rev 7 Table 2.
    EXPECT_TRUE(cb::to_budget_figures(db.find("IIS2ICLX")).unverified.empty());
    // The note's 0.7 % and 2.5 mg over life are not the datasheet's verified 0.07 % and 1 mg.
    std::vector<Source> note = cb::to_budget_figures(db.find("IIS2ICLX"), cb::FigureSet::note).unverified;
    std::sort(note.begin(), note.end());
    EXPECT_EQ(note, (std::vector<Source>{Source::sensitivity_life, Source::zero_g_life}));
    // IIS3DHHC: tolerance, TCSo and zero-g are the note's Table 1 only, the nonlinearity is
    // secondhand (and its calibrated line comes from it); noise, TCOff, LSB are verified.
    std::vector<Source> u = cb::to_budget_figures(db.find("IIS3DHHC")).unverified;
    std::sort(u.begin(), u.end());
    EXPECT_EQ(u, (std::vector<Source>{Source::sensitivity, Source::sensitivity_temp, Source::zero_g,
                                      Source::nonlinearity, Source::nonlinearity_residual}));
    // With the note's Table 1: its 0.4 mg/degC is the datasheet's verified bound, its 65 ug/sqrt(Hz)
    // is not the datasheet's 45.
    const std::vector<Source> note1 = cb::to_budget_figures(db.find("IIS3DHHC"), cb::FigureSet::note).unverified;
    EXPECT_EQ(std::count(note1.begin(), note1.end(), Source::zero_g_temp), 0);
    EXPECT_EQ(std::count(note1.begin(), note1.end(), Source::noise), 1);
    // ADXL355, checked against Rev. 0 Table 2: only the VRE's printed unit is in doubt.
    EXPECT_EQ(cb::to_budget_figures(db.find("ADXL355")).unverified, std::vector<Source>{Source::vre});
}
