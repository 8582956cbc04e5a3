// The evaluator: the cache by rounded design point, and invalid geometry as an infeasible evaluation.
#include "optimize/search/evaluator.hpp"

#include <gtest/gtest.h>

#include "optimize/optimize_fixtures.hpp"

namespace orthocast::optimize {
namespace {

TEST(Evaluator, CachesByTheRoundedPointAndNamesTheBindingConstraint) {
  const geometry::ImportedScan scan = test::cylinder_scan();
  const DesignConfig config = test::tiny_config(1000.0);  // an unreachable safety factor: binding
  DesignEvaluator evaluator(scan, config);
  const DesignEvaluation a = evaluator.evaluate({4.0, 6, 2.0}, false);
  ASSERT_TRUE(a.valid_geometry) << a.invalid_reason;
  EXPECT_FALSE(a.feasible);
  EXPECT_EQ(a.binding, "min_safety_factor");
  EXPECT_NEAR(a.constraint, 1.0 - a.min_safety_factor / 1000.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.violation, a.constraint);
  EXPECT_GT(a.mass_g, 0);
  const DesignEvaluation b = evaluator.evaluate({4.0, 6, 2.0}, false);
  EXPECT_EQ(evaluator.cache_hits(), 1u);
  EXPECT_DOUBLE_EQ(b.mass_g, a.mass_g);
  ASSERT_NE(evaluator.cached({4.0, 6, 2.0}, false), nullptr);
  EXPECT_EQ(evaluator.cached({4.0, 6, 2.0}, true), nullptr);  // the full mesh is another cache line
  EXPECT_DOUBLE_EQ(evaluator.config_for({4.0, 6, 2.0}, false).remesh.target_edge_mm,
                   config.optimize.coarse_max_edge_mm);
}

TEST(Evaluator, InvalidGeometryIsInfeasibleWithAReasonNeverACrash) {
  const geometry::ImportedScan scan = test::cylinder_scan();
  DesignEvaluator evaluator(scan, test::tiny_config(1.0));
  const DesignEvaluation e =
      evaluator.evaluate({6.0, 30, 2.0}, false);  // 30 holes of 6 mm per row cannot fit
  EXPECT_FALSE(e.valid_geometry);
  EXPECT_FALSE(e.feasible);
  EXPECT_NE(e.invalid_reason.find("ligament"), std::string::npos) << e.invalid_reason;
  EXPECT_DOUBLE_EQ(e.constraint, kInvalidDesignPenalty);
}

}  // namespace
}  // namespace orthocast::optimize
