// The evaluator: the cache by rounded design point, and invalid geometry as an infeasible evaluation.
#include "optimize/search/evaluator.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

// The stages before the pattern are reused only for configs that give them the same values: a value those
// stages read (the clearance, the flare band) is never served the design of another.
TEST(Evaluator, ReusesThePreparedStagesOnlyWhereTheirSettingsAgree) {
  const geometry::ImportedScan scan = test::cylinder_scan();
  const DesignConfig config = test::tiny_config(1.0);
  DesignConfig clearance = config, thicker = config;
  clearance.clearance_mm = 1.0;
  thicker.solid.thickness_mm = config.solid.thickness_mm + 1.0;
  EXPECT_NE(prepared_stage_key(clearance), prepared_stage_key(config));
  EXPECT_EQ(prepared_stage_key(thicker), prepared_stage_key(config));  // the wall is the pattern's stage
  DesignConfig band = config;
  band.flare.band_mm = config.flare.band_mm + 1.0;
  EXPECT_NE(prepared_stage_key(band), prepared_stage_key(config));
  DesignEvaluator evaluator(scan, config);
  const DesignResult plain = evaluator.design_at(config);
  const DesignResult padded = evaluator.design_at(clearance);
  // 1 mm of clearance moves the skin out: the inner surface's mean radius grows by it.
  double plain_radius = 0, padded_radius = 0;
  for (const geometry::Vec3& v : plain.remeshed.vertices) plain_radius += std::hypot(v.x(), v.y());
  for (const geometry::Vec3& v : padded.remeshed.vertices) padded_radius += std::hypot(v.x(), v.y());
  plain_radius /= static_cast<double>(plain.remeshed.vertices.size());
  padded_radius /= static_cast<double>(padded.remeshed.vertices.size());
  EXPECT_NEAR(padded_radius - plain_radius, 1.0, 0.2);
  EXPECT_GT(padded.solid.report.volume_mm3, 0);
}

// A searched variable of the stages before the pattern (clearance_mm): each value is evaluated on its own
// prepared design - the second clearance's evaluation after the first equals a fresh evaluator's.
TEST(Evaluator, APrePatternVariableIsNeverServedAnotherValuesDesign) {
  const geometry::ImportedScan scan = test::cylinder_scan();
  DesignConfig config = test::tiny_config(1.0);
  config.optimize.ranges["clearance_mm"] = {0.0, 2.0};
  const DesignSpace space(config.optimize);
  ASSERT_EQ(space.size(), 4u);
  ASSERT_STREQ(space[0].name, "clearance_mm");
  DesignEvaluator evaluator(scan, config);
  const DesignEvaluation tight = evaluator.evaluate({0.0, 4.0, 6, 2.0}, false);
  const DesignEvaluation padded = evaluator.evaluate({1.5, 4.0, 6, 2.0}, false);
  ASSERT_TRUE(tight.valid_geometry) << tight.invalid_reason;
  ASSERT_TRUE(padded.valid_geometry) << padded.invalid_reason;
  EXPECT_EQ(evaluator.cache_hits(), 0u);
  // 1.5 mm more clearance on the cylinder's ~20 mm radius: about 7 % more wall, so more mass.
  EXPECT_GT(padded.mass_g, 1.03 * tight.mass_g);
  DesignEvaluator fresh(scan, config);
  const DesignEvaluation alone = fresh.evaluate({1.5, 4.0, 6, 2.0}, false);
  EXPECT_DOUBLE_EQ(alone.mass_g, padded.mass_g);
  EXPECT_NEAR(alone.min_safety_factor, padded.min_safety_factor,
              1e-9 * padded.min_safety_factor);  // (solver roundoff)
  EXPECT_DOUBLE_EQ(evaluator.config_for({1.5, 4.0, 6, 2.0}, false).clearance_mm, 1.5);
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

// The search analyses at the coarse sizes; the check (and best/loads.json) at optimize.check_max_edge_mm's
// (auto: the largest of the search's, 0.8 walls and the config's; 0: the config's own), with the finer FE
// edge at the loaded holes when optimize.check_hole_edge_mm is set.
TEST(Evaluator, SearchAndCheckConfigsDifferOnlyInTheirMeshes) {
  DesignConfig config = test::tiny_config(0.5);
  config.remesh.target_edge_mm = 2.0;
  config.fea.max_edge_mm = 1.5;
  config.fea.hole_edge_mm = 0.4;
  config.optimize.coarse_max_edge_mm = 3.0;
  config.optimize.check_hole_edge_mm = 0.3;
  EXPECT_LT(config.optimize.check_max_edge_mm, 0);  // auto by default
  for (const auto& [wall, edge] : {std::pair{2.25, 3.0}, {5.0, 4.0}}) {
    const DesignConfig auto_check = evaluation_config(config, {3.5, 6, wall}, true);
    EXPECT_DOUBLE_EQ(auto_check.remesh.target_edge_mm, edge) << wall;
    EXPECT_DOUBLE_EQ(auto_check.fea.max_edge_mm, edge) << wall;
  }
  config.optimize.check_max_edge_mm = 0;
  const DesignPoint p = {3.5, 6, 2.25};
  const DesignConfig search = evaluation_config(config, p, false), check = evaluation_config(config, p, true);
  EXPECT_EQ(DesignSpace(search.optimize).point_of(search), p);
  EXPECT_EQ(DesignSpace(check.optimize).point_of(check), p);
  EXPECT_EQ(search.remesh.target_edge_mm, 3.0);
  EXPECT_EQ(search.fea.hole_edge_mm, 0.4);
  EXPECT_EQ(check.remesh.target_edge_mm, 2.0);
  EXPECT_EQ(check.fea.max_edge_mm, 1.5);
  EXPECT_EQ(check.fea.hole_edge_mm, 0.3);
  config.optimize.check_hole_edge_mm = 0;
  EXPECT_EQ(evaluation_config(config, p, true).fea.hole_edge_mm, 0.4);
  config.optimize.check_max_edge_mm = 2.7;
  EXPECT_EQ(evaluation_config(config, p, true).remesh.target_edge_mm, 2.7);
}

}  // namespace
}  // namespace orthocast::optimize
