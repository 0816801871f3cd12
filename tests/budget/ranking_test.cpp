// --requirement: which fixture parts meet a requirement, with which calibration, in order.
#include <gtest/gtest.h>

#include "clino/host/budget/ranking.hpp"
#include "fixture_parts.hpp"

namespace cb = clino::host::budget;

namespace {
const cb::Ranked& find(const std::vector<cb::Ranked>& r, const std::string& part) {
    for (const cb::Ranked& x : r)
        if (x.part == part) return x;
    throw std::runtime_error("no " + part);
}
}  // namespace

TEST(Ranking, OrdersByCalibrationThenTotal) {
    const auto parts = fixture::database();
    const auto ranked = cb::rank_for_requirement(parts, 0.5, cb::Criterion::worst_case, {});
    ASSERT_EQ(ranked.size(), parts.size());
    // Meeting parts come first, least calibration first, then by total; a part that cannot
    // be assessed never meets and follows every assessed part.
    for (std::size_t i = 1; i < ranked.size(); ++i) {
        const cb::Ranked& a = ranked[i - 1];
        const cb::Ranked& b = ranked[i];
        EXPECT_FALSE(!a.complete && b.complete && b.reason.empty()) << a.part << " before " << b.part;
        if (a.meets && b.meets) {
            EXPECT_LE(int(a.needs), int(b.needs));
            if (a.needs == b.needs) {
                EXPECT_LE(a.total_deg, b.total_deg);
            }
        }
        EXPECT_FALSE(!a.meets && b.meets) << a.part << " before " << b.part;
    }
    // The 7 % / 0.7 %/degC part cannot make 0.5 deg at 85 degC even after calibration.
    EXPECT_FALSE(find(ranked, "IIS3DHHC").meets);
    EXPECT_TRUE(find(ranked, "IIS2ICLX").meets);
    EXPECT_TRUE(find(ranked, "FINE").meets);
}

TEST(Ranking, SaysWhichCalibrationEachNeeds) {
    const auto parts = fixture::database();
    // Each part's needed step is the first whose worst-case total meets the requirement.
    for (double req : {0.05, 0.2, 0.5, 1.0, 5.0}) {
        for (const cb::Ranked& r : cb::rank_for_requirement(parts, req, cb::Criterion::worst_case, {})) {
            if (!r.reason.empty()) continue;
            for (const auto& p : parts) {
                if (p.part != r.part) continue;
                const cb::Budget b = cb::compute_budget(p, {});
                int first = -1;
                for (int s = 0; s < cb::kCalStepCount; ++s)
                    if (first < 0 && b.totals[std::size_t(s)].worst_deg <= req) first = s;
                // A part without a required figure is never said to meet (assessment_test.cpp).
                EXPECT_EQ(r.meets, first >= 0 && r.complete) << r.part << " " << req;
                if (r.meets) {
                    EXPECT_EQ(int(r.needs), first) << r.part << " " << req;
                }
            }
        }
    }
}

TEST(Ranking, RssIsNoStricterThanWorstCase) {
    const auto parts = fixture::database();
    const auto worst = cb::rank_for_requirement(parts, 0.3, cb::Criterion::worst_case, {});
    const auto rss = cb::rank_for_requirement(parts, 0.3, cb::Criterion::rss, {});
    for (const cb::Ranked& w : worst)
        if (w.meets) {
            const cb::Ranked& r = find(rss, w.part);
            EXPECT_TRUE(r.meets);
            EXPECT_LE(int(r.needs), int(w.needs));
        }
}

TEST(Ranking, FlagsIncompleteAndInapplicableParts) {
    cb::Conditions c;
    c.temp_degc = 100.0;  // above IIS3DHHC's 85 degC
    const auto ranked = cb::rank_for_requirement(fixture::database(), 1.0, cb::Criterion::rss, c);
    EXPECT_FALSE(find(ranked, "IIS3DHHC").reason.empty());
    EXPECT_EQ(ranked.back().part, "IIS3DHHC");  // inapplicable parts last
    EXPECT_FALSE(find(ranked, "SPARSE").missing.empty());
    cb::Conditions three;
    three.estimator = cb::Estimator::three_axis;
    EXPECT_FALSE(find(cb::rank_for_requirement(fixture::database(), 1.0, cb::Criterion::rss, three),
                      "IIS2ICLX").reason.empty());
}

TEST(Ranking, IncompletePartsAreNotAssessedAndFollowTheAssessedOnes) {
    // SPARSE has only offset and noise: its partial total is small because terms are missing,
    // so it meets nothing and comes after every assessed part.
    const auto ranked = cb::rank_for_requirement(fixture::database(), 0.5, cb::Criterion::worst_case, {});
    const cb::Ranked& sparse = find(ranked, "SPARSE");
    EXPECT_FALSE(sparse.complete);
    EXPECT_FALSE(sparse.meets);
    EXPECT_EQ(sparse.missing_required,
              (std::vector<cb::Source>{cb::Source::sensitivity, cb::Source::sensitivity_temp, cb::Source::zero_g_temp}));
    EXPECT_EQ(ranked[0].part, "FINE");
    EXPECT_EQ(ranked[1].part, "IIS2ICLX");
    EXPECT_EQ(ranked[2].part, "IIS3DHHC");  // assessed, does not meet
    EXPECT_EQ(ranked[3].part, "SPARSE");
}
