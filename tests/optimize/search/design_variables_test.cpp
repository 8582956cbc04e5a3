// The design-variable table: every row sets and reads its config field, rounds to its resolution, and
// the config's optimize.variables ranges are checked against the row's limits.
#include "optimize/search/design_variables.hpp"

#include <gtest/gtest.h>

#include "optimize/config/config.hpp"
#include "optimize/optimize_fixtures.hpp"

namespace orthocast::optimize {
namespace {

TEST(DesignVariables, EachRowSetsAndReadsItsConfigField) {
  const DesignConfig base = test::tiny_config(1.0);
  DesignPoint p;
  for (const DesignVariable& v : design_variables()) p.push_back(0.5 * (v.defaults[0] + v.defaults[1]));
  const DesignConfig c = with_design_point(base, rounded(p));
  EXPECT_EQ(design_point_of(c), rounded(p));
  EXPECT_DOUBLE_EQ(c.ventilation.hole_diameter_mm, 3.75);
  EXPECT_EQ(c.ventilation.holes_per_row, 12);
  EXPECT_DOUBLE_EQ(c.solid.thickness_mm, 2.75);
  EXPECT_EQ(with_design_point(base, design_point_of(base)).ventilation.holes_per_row,
            base.ventilation.holes_per_row);
}

TEST(DesignVariables, RoundToTheirResolutionAndDescribeThemselves) {
  const DesignPoint p = rounded({3.1234, 9.6, 2.0249});
  EXPECT_DOUBLE_EQ(p[0], 3.1);
  EXPECT_DOUBLE_EQ(p[1], 10);
  EXPECT_DOUBLE_EQ(p[2], 2.0);
  EXPECT_EQ(describe(p), "d 3.1 mm, m 10, t 2 mm");
}

TEST(DesignVariables, ConfigRangesDefaultToTheTableAndEchoAsTheConfigSaysThem) {
  const DesignConfig c = parse_design_config(
      R"({"clip": [{"point": [0,0,5], "normal": [0,0,1]}, {"point": [0,0,75], "normal": [0,0,-1]}],
          "optimize": {"variables": {"holes_per_row": [6, 9]}}})");
  for (const DesignVariable& v : design_variables())
    if (std::string(v.name) != "holes_per_row") {
      EXPECT_EQ(c.optimize.ranges.at(v.name), v.defaults) << v.name;
    }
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

}  // namespace
}  // namespace orthocast::optimize
