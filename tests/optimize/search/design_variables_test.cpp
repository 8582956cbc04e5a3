// The design-variable table and the search's DesignSpace: every row sets and reads its config field, rounds
// to its resolution; the space is the rows searched by default plus those optimize.variables names, in the
// table's order, with the config's ranges checked against each row's limits.
#include "optimize/search/design_variables.hpp"

#include <gtest/gtest.h>

#include "optimize/config/config.hpp"
#include "optimize/optimize_fixtures.hpp"

namespace orthocast::optimize {
namespace {

OptimizeSettings every_row_searched() {
  OptimizeSettings o;
  for (const DesignVariable& v : design_variables()) o.ranges[v.name] = v.defaults;
  return o;
}

TEST(DesignVariables, EachRowSetsAndReadsItsConfigField) {
  const DesignConfig base = test::tiny_config(1.0);
  const DesignSpace space(every_row_searched());
  ASSERT_EQ(space.size(), design_variables().size());
  DesignPoint p;
  for (std::size_t i = 0; i < space.size(); ++i)
    p.push_back(0.5 * (space[i].defaults[0] + space[i].defaults[1]));
  const DesignConfig c = space.with_point(base, space.rounded(p));
  EXPECT_EQ(space.point_of(c), space.rounded(p));
  EXPECT_DOUBLE_EQ(c.clearance_mm, 1.0);
  EXPECT_DOUBLE_EQ(c.ventilation.hole_diameter_mm, 3.75);
  EXPECT_EQ(c.ventilation.holes_per_row, 12);
  EXPECT_DOUBLE_EQ(c.solid.thickness_mm, 2.75);
  EXPECT_EQ(space.with_point(base, space.point_of(base)).ventilation.holes_per_row,
            base.ventilation.holes_per_row);
}

TEST(DesignVariables, RoundToTheirResolutionAndDescribeThemselves) {
  const DesignSpace space{OptimizeSettings{}};
  const DesignPoint p = space.rounded({3.1234, 9.6, 2.0249});
  EXPECT_DOUBLE_EQ(p[0], 3.1);
  EXPECT_DOUBLE_EQ(p[1], 10);
  EXPECT_DOUBLE_EQ(p[2], 2.0);
  EXPECT_EQ(space.describe(p), "d 3.1 mm, m 10, t 2 mm");
  EXPECT_EQ(space.decode(space.encode({7.0, 3, 2.5})), (DesignPoint{6.0, 4, 2.5}));  // clamped to the ranges
}

TEST(DesignVariables, TheDefaultSpaceIsHoleDiameterHolesPerRowAndWall) {
  const DesignSpace space{OptimizeSettings{}};
  ASSERT_EQ(space.size(), 3u);
  EXPECT_STREQ(space[0].name, "hole_diameter_mm");
  EXPECT_STREQ(space[1].name, "holes_per_row");
  EXPECT_STREQ(space[2].name, "thickness_mm");
  EXPECT_EQ(space.wall(), 2u);
  EXPECT_EQ(space[0].stage, DesignStage::pattern);
  EXPECT_EQ(space[2].stage, DesignStage::wall);
  ASSERT_NE(find_design_variable("clearance_mm"), nullptr);
  EXPECT_EQ(find_design_variable("clearance_mm")->stage, DesignStage::prepared);
  EXPECT_FALSE(find_design_variable("clearance_mm")->searched_by_default);
  EXPECT_EQ(find_design_variable("hole_spacing"), nullptr);
}

TEST(DesignVariables, ConfigRangesDefaultToTheTableAndEchoAsTheConfigSaysThem) {
  const DesignConfig c = parse_design_config(
      R"({"clip": [{"point": [0,0,5], "normal": [0,0,1]}, {"point": [0,0,75], "normal": [0,0,-1]}],
          "optimize": {"variables": {"holes_per_row": [6, 9]}}})");
  for (const DesignVariable& v : design_variables())
    if (std::string(v.name) != "holes_per_row" && v.searched_by_default) {
      EXPECT_EQ(c.optimize.ranges.at(v.name), v.defaults) << v.name;
    }
  EXPECT_EQ(c.optimize.ranges.count("clearance_mm"), 0u);  // not searched unless given
  EXPECT_EQ(c.optimize.ranges.at("holes_per_row"), (std::array<double, 2>{6, 9}));
  EXPECT_NE(design_config_json(c).find("\"holes_per_row\": [\n        6,\n        9\n      ]"),
            std::string::npos)
      << design_config_json(c);
  try {
    parse_design_config(
        R"({"clip": [{"point": [0,0,5], "normal": [0,0,1]}, {"point": [0,0,75], "normal": [0,0,-1]}],
                            "optimize": {"variables": {"thickness_mm": [0.01, 3]}}})");
    FAIL() << "a range beyond the row's limits must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'optimize.variables.thickness_mm' must lie within [0.1, 30]"),
              std::string::npos)
        << e.what();
  }
}

TEST(DesignVariables, AVariableGivenARangeJoinsTheSpaceInTheTablesOrder) {
  const DesignConfig c = parse_design_config(
      R"({"clip": [{"point": [0,0,5], "normal": [0,0,1]}, {"point": [0,0,75], "normal": [0,0,-1]}],
          "clearance_mm": 0.5, "optimize": {"variables": {"clearance_mm": [0, 1.5]}}})");
  const DesignSpace space(c.optimize);
  ASSERT_EQ(space.size(), 4u);
  EXPECT_STREQ(space[0].name, "clearance_mm");
  EXPECT_EQ(space.range(0), (std::array<double, 2>{0, 1.5}));
  EXPECT_EQ(space.wall(), 3u);
  EXPECT_DOUBLE_EQ(space.point_of(c)[0], 0.5);
  EXPECT_EQ(space.describe(space.point_of(c)).substr(0, 10), "c 0.5 mm, ");
  // The config echoes it, and reads back to the same space.
  const DesignConfig again = parse_design_config(design_config_json(c));
  EXPECT_EQ(again.optimize.ranges, c.optimize.ranges);
}

TEST(DesignVariables, ASpaceWithoutTheWallOrWithAnUnknownNameIsRefused) {
  OptimizeSettings o;
  o.ranges.erase("thickness_mm");
  EXPECT_THROW(DesignSpace{o}, std::invalid_argument);
  o = OptimizeSettings{};
  o.ranges["hole_spacing_mm"] = {1, 2};
  EXPECT_THROW(DesignSpace{o}, std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::optimize
