// The rim torque kind: its key, its resultant, its FE case on the rims.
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

const LoadCaseKind& kind() { return *find_load_case_kind("rim_torque"); }

LoadCaseParams read(const std::string& item) {
  LoadCaseParams c;
  c.name = "twist";
  c.kind = &kind();
  kind().read(JsonReader(nlohmann::json::parse(item), "load_cases[1]"), LoadParams{}, c);
  return c;
}

TEST(RimTorque, ReadsWritesAndChecksItsKey) {
  const LoadCaseParams c = read(R"({"torque_nmm": -1000})");
  EXPECT_EQ(c.torque_nmm, -1000);
  nlohmann::json j;
  kind().write(c, j);
  EXPECT_EQ(j, nlohmann::json::parse(R"({"torque_nmm": -1000.0})"));
  test::expect_invalid([] { read("{}"); }, "needs \"torque_nmm\" (N mm)");
  test::expect_invalid([] { read(R"({"torque_nmm": 0})"); }, "load_cases[1].torque_nmm' must not be 0");
}

TEST(RimTorque, TwistsTheDistalRimAboutTheAxis) {
  RimLoads rims;
  rims.axis = geometry::Vec3::UnitZ();
  rims.proximal_triangles = {7};
  rims.distal_triangles = {8, 9};
  DesignLoadCase c;
  c.params = read(R"({"torque_nmm": 1000})");
  const std::optional<DistalLoad> load = kind().distal_load(c.params, rims);  // needs no marker
  ASSERT_TRUE(load);
  EXPECT_EQ(load->torque_nmm, 1000);
  EXPECT_EQ(load->force_n, geometry::Vec3::Zero());
  fem::LoadCaseSpec out;
  kind().build(c, rims, out);
  ASSERT_EQ(out.resultants.size(), 1u);
  EXPECT_EQ(out.resultants[0].torque_nmm, 1000);
  EXPECT_TRUE(out.resultants[0].axis.isApprox(rims.axis));
  EXPECT_EQ(out.fixed[0].triangles, rims.proximal_triangles);
  EXPECT_EQ(kind().applied_json(c, rims)["torque_nmm"], 1000.0);
  EXPECT_NE(kind().describe(c.params).find("1000 N mm about the cast's axis"), std::string::npos);
}

}  // namespace
}  // namespace orthocast::optimize
