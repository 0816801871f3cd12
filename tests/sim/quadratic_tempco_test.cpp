// The quadratic offset tempco from a part file: the simulator reads
// zero_g_tempco_quadratic_mg_per_degc2, and the simulated offset against temperature gives
// it back by a quadratic least-squares fit.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "clino/host/sensors/sensor_database.hpp"
#include "clino/host/sim/profiles.hpp"
#include "clino/host/sim/sensor_lookup.hpp"
#include "sim_support.hpp"

namespace clino::host::sim {
namespace {

constexpr double kSigmas = 4.0;

// An absolute path from the build: __FILE__ may be relative (a compiler cache's base_dir).
std::string fixture_file() { return std::string(CLINO_SIM_TEST_FIXTURES) + "/quadratic_tempco.json"; }

TEST(QuadraticTempco, ReadFromThePartFile) {
    const PartFigures f = figures_from_database(SensorDatabase::load_part_file(fixture_file()));
    ASSERT_TRUE(f.acc_offset_tempco2_mg_per_degc2);
    EXPECT_DOUBLE_EQ(*f.acc_offset_tempco2_mg_per_degc2, 0.0005);
    // The typical part: the figure with the signs +, -, + on x, y, z, in g/degC^2.
    const SensorSet s = find_sensor(fixture_file(), {});
    EXPECT_DOUBLE_EQ(s.acc.offset_tempco2_g_per_degc2.x, 0.5e-6);
    EXPECT_DOUBLE_EQ(s.acc.offset_tempco2_g_per_degc2.y, -0.5e-6);
    EXPECT_DOUBLE_EQ(s.acc.offset_tempco2_g_per_degc2.z, 0.5e-6);
    // A part without the field has none, and it is not listed as missing (no datasheet prints it).
    const SensorSet plain = find_sensor(std::string(CLINO_TEST_SENSOR_DIR) + "/iis2iclx.json", {});
    EXPECT_EQ(plain.acc.offset_tempco2_g_per_degc2.x, 0.0);
    for (const std::string& m : plain.missing) EXPECT_EQ(m.find("quadratic"), std::string::npos) << m;
}

TEST(QuadraticTempco, SimulatedOffsetGivesItBackByAQuadraticFit) {
    const SensorSet s = find_sensor(fixture_file(), {});
    ProfileParams p;
    p.temp_rate_degc_per_min = 5.0;  // -40 -> 85 degC, 25 min of ramp between 10 min soaks
    const auto rec = sim_test::run(make_profile("temp_ramp", p, 1), s, s.acc.odr_hz, 3);
    std::vector<double> dt;
    for (const SimulatedSample& x : rec) dt.push_back(x.temp_degc - kReferenceTempDegc);
    // Lying flat: x and y read the offset alone, z carries 1 g besides.
    for (int i = 0; i < 3; ++i) {
        std::vector<double> a;
        for (const SimulatedSample& x : rec) a.push_back(x.acc_g[i] - (i == 2 ? 1.0 : 0.0));
        const sim_test::QuadFit q = sim_test::fit_quadratic(dt, a);
        EXPECT_NEAR(q.c[2], s.acc.offset_tempco2_g_per_degc2[i], kSigmas * q.se[2]) << "axis " << i;
        EXPECT_NEAR(q.c[1], s.acc.offset_tempco_g_per_degc[i], kSigmas * q.se[1]) << "axis " << i;
        EXPECT_LT(kSigmas * q.se[2], 0.05e-6);  // the fit resolves 10 % of the coefficient
        sim_test::report("part_file_tempco2_fit_over_configured_axis" + std::to_string(i),
                         q.c[2] / s.acc.offset_tempco2_g_per_degc2[i]);
    }
}

}  // namespace
}  // namespace clino::host::sim
