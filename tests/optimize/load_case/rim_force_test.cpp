// The rim force kind: its keys, its direction in the cast's frame, its FE case on the rims.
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

const LoadCaseKind& kind() { return *find_load_case_kind("rim_force"); }

// The cast along +z, the marker's side +x.
RimLoads frame() {
  RimLoads rims;
  rims.axis = geometry::Vec3::UnitZ();
  rims.toward_marker = geometry::Vec3::UnitX();
  rims.proximal_triangles = {0, 1};
  rims.distal_triangles = {2, 3, 4};
  return rims;
}

LoadCaseParams read(const std::string& item) {
  const nlohmann::json j = nlohmann::json::parse(item);
  LoadCaseParams c;
  c.name = "push";
  c.kind = &kind();
  kind().read(JsonReader(j, "load_cases[0]"), LoadParams{}, c);
  return c;
}

TEST(RimForce, ReadsWritesAndChecksItsKeys) {
  const LoadCaseParams c = read(R"({"force_n": 400, "direction": "across_negative"})");
  EXPECT_EQ(c.force_n, 400);
  EXPECT_EQ(c.direction, "across_negative");
  nlohmann::json j;
  kind().write(c, j);
  EXPECT_EQ(j, nlohmann::json::parse(R"({"force_n": 400.0, "direction": "across_negative"})"));
  test::expect_invalid([] { read(R"({"force_n": 400})"); }, "needs \"force_n\" (N) and a \"direction\"");
  test::expect_invalid([] { read(R"({"force_n": 400, "direction": "up"})"); }, "is not a direction");
  test::expect_invalid([] { read(R"({"force_n": 0, "direction": [1, 0, 0]})"); }, "force_n");
}

TEST(RimForce, NamedDirectionsAreInTheCastsFrame) {
  const RimLoads rims = frame();
  const auto force = [&](const std::string& d) {
    return kind().distal_load(read(R"({"force_n": 10, "direction": ")" + d + "\"}"), rims)->force_n;
  };
  EXPECT_TRUE(force("toward_marker").isApprox(geometry::Vec3(10, 0, 0)));
  EXPECT_TRUE(force("away_from_marker").isApprox(geometry::Vec3(-10, 0, 0)));
  EXPECT_TRUE(force("across_positive").isApprox(geometry::Vec3(0, 10, 0)));  // axis x toward_marker
  EXPECT_TRUE(force("across_negative").isApprox(geometry::Vec3(0, -10, 0)));
  const LoadCaseParams given = read(R"({"force_n": 5, "direction": [0, 3, 0]})");
  EXPECT_TRUE(kind().distal_load(given, rims)->force_n.isApprox(geometry::Vec3(0, 5, 0)));
  EXPECT_EQ(kind().distal_load(given, rims)->torque_nmm, 0);
}

TEST(RimForce, RefusesAnAxialForceAndANamedDirectionWithoutAMarker) {
  RimLoads rims = frame();
  test::expect_invalid([&] { kind().distal_load(read(R"({"force_n": 5, "direction": [0.2, 0, 1]})"), rims); },
                       "within 25 degrees of the cast's axis");
  rims.toward_marker.reset();
  test::expect_invalid(
      [&] { kind().distal_load(read(R"({"force_n": 5, "direction": "toward_marker"})"), rims); },
      "needs a \"marker\"");
}

TEST(RimForce, HoldsTheProximalRimAndLoadsTheDistalOne) {
  const RimLoads rims = frame();
  DesignLoadCase c;
  c.params = read(R"({"force_n": 400, "direction": "toward_marker"})");
  fem::LoadCaseSpec out;
  kind().build(c, rims, out);
  ASSERT_EQ(out.fixed.size(), 1u);
  EXPECT_EQ(out.fixed[0].triangles, rims.proximal_triangles);
  ASSERT_EQ(out.resultants.size(), 1u);
  EXPECT_EQ(out.resultants[0].faces.triangles, rims.distal_triangles);
  EXPECT_TRUE(out.resultants[0].force_n.isApprox(geometry::Vec3(400, 0, 0)));
  EXPECT_EQ(kind().applied_json(c, rims)["fixed"], "proximal rim");
  EXPECT_NE(kind().describe(c.params).find("400 N on the distal rim, toward_marker"), std::string::npos);
  RimLoads no_distal = rims;
  no_distal.distal_triangles.clear();
  test::expect_invalid([&] { kind().build(c, no_distal, out); }, "no distal rim wall to load");
}

}  // namespace
}  // namespace orthocast::optimize
