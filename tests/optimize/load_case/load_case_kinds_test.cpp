// The load-case registry: every kind once, found by name, listed for messages, and the paper's case as the
// default.
#include <gtest/gtest.h>

#include <set>

#include "optimize/config/config.hpp"
#include "optimize/load_case/load_case_kind.hpp"

namespace orthocast::optimize {
namespace {

TEST(LoadCaseKinds, EachKindIsRegisteredOnceAndFoundByItsName) {
  std::set<std::string> names;
  for (const LoadCaseKind* kind : load_case_kinds()) {
    EXPECT_TRUE(names.insert(kind->name()).second) << kind->name() << " registered twice";
    EXPECT_EQ(find_load_case_kind(kind->name()), kind);
    EXPECT_FALSE(kind->summary().empty()) << kind->name();
  }
  EXPECT_EQ(find_load_case_kind("no_such_kind"), nullptr);
  EXPECT_EQ(load_case_kind_list(), "\"hole_pressure\", \"rim_force\" or \"rim_torque\"");
  EXPECT_EQ(load_case_kind_list(LoadedPart::rims), "\"rim_force\" or \"rim_torque\"");
}

TEST(LoadCaseKinds, TheDefaultCaseIsThePapersOnTheHoles) {
  LoadParams load;
  load.pressure_mpa = 2.5;
  const LoadCaseParams paper = paper_case_params(load);
  EXPECT_EQ(paper.name, "paper");
  EXPECT_TRUE(paper.loads_hole_rings());
  EXPECT_EQ(paper.kind, load_case_kinds().front());
  EXPECT_DOUBLE_EQ(paper.pressure.pressure_mpa, 2.5);
}

TEST(LoadCaseKinds, TheClinicalPresetIsFourForcesAndTwoTorques) {
  DesignConfig config = parse_design_config(
      R"({"clip": [{"point": [0, 0, 10], "normal": [0, 0, 1]}, {"point": [0, 0, 90], "normal": [0, 0, -1]}],
          "load_preset": "clinical"})");
  const std::vector<LoadCaseParams> cases = design_load_cases(config);
  ASSERT_EQ(cases.size(), 7u);
  EXPECT_EQ(cases[0].name, "paper");
  int forces = 0, torques = 0;
  for (const LoadCaseParams& c : cases) {
    if (c.loads_hole_rings()) continue;
    const std::string kind = c.kind_name();
    forces += kind == "rim_force" && c.force_n == 400;
    torques += kind == "rim_torque" && std::abs(c.torque_nmm) == 1000;
  }
  EXPECT_EQ(forces, 4);
  EXPECT_EQ(torques, 2);
  for (const LoadCaseKind* kind : load_case_kinds()) EXPECT_TRUE(kind->preset_cases("none").empty());
}

}  // namespace
}  // namespace orthocast::optimize
