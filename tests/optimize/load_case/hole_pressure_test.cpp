// The paper's kind: its keys default to the "load" section's; its FE case holds both rims and loads the
// rings.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "expect_error.hpp"
#include "fem/analysis.hpp"
#include "optimize/config/config.hpp"
#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/load_case_kind.hpp"
#include "optimize/load_case/paper_load_case.hpp"

namespace orthocast::optimize {
namespace {

const LoadCaseKind& kind() { return *find_load_case_kind("hole_pressure"); }

TEST(HolePressure, ItsKeysDefaultToTheLoadSection) {
  LoadParams defaults;
  defaults.pressure_mpa = 3.0;
  defaults.ring_mm = 0.5;
  defaults.holes = 1;
  LoadCaseParams c;
  c.kind = &kind();
  kind().read(JsonReader(nlohmann::json::parse(R"({"pressure_mpa": 2})"), "load_cases[0]"), defaults, c);
  EXPECT_EQ(c.pressure.pressure_mpa, 2.0);
  EXPECT_EQ(c.pressure.ring_mm, 0.5);
  EXPECT_EQ(c.pressure.holes, 1);
  nlohmann::json j;
  kind().write(c, j);
  EXPECT_EQ(j["pressure_mpa"], 2.0);
  EXPECT_EQ(j["ring_mm"], 0.5);
  test::expect_invalid(
      [&] {
        kind().read(JsonReader(nlohmann::json::parse(R"({"ring_mm": 0})"), "load_cases[0]"), defaults, c);
      },
      "load_cases[0].ring_mm");
  EXPECT_FALSE(kind().distal_load(c, RimLoads{}));
}

TEST(HolePressure, HoldsBothRimsAndLoadsTheRings) {
  DesignLoadCase c;
  c.params = paper_case_params(LoadParams{});
  c.holes.fixed_triangles = {1, 2};
  c.holes.pressure_triangles = {5, 6, 7};
  c.holes.rings.resize(2);
  fem::LoadCaseSpec out;
  kind().build(c, RimLoads{}, out);
  ASSERT_EQ(out.fixed.size(), 1u);
  EXPECT_EQ(out.fixed[0].triangles, c.holes.fixed_triangles);
  ASSERT_EQ(out.pressure.size(), 1u);
  EXPECT_EQ(out.pressure[0].mpa, c.params.pressure.pressure_mpa);
  EXPECT_EQ(out.pressure[0].faces.triangles, c.holes.pressure_triangles);
  EXPECT_EQ(out.pressure[0].rings.size(), 2u);
  EXPECT_TRUE(out.resultants.empty());
  EXPECT_EQ(kind().applied_json(c, RimLoads{})["fixed"], "both rims");
}

}  // namespace
}  // namespace orthocast::optimize
