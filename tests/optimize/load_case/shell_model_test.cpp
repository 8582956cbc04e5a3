// The shell search model of the rim cases: built from the pattern's fea surface on the tests' clipped
// cylinder, its loads as the solid model's (400 N, 1 N m), and its answer beside the whole solid cast's.
#include "optimize/load_case/shell_model.hpp"

#include <gtest/gtest.h>

#include "expect_error.hpp"
#include "optimize/optimize_fixtures.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/search/evaluator.hpp"

namespace orthocast::optimize {
namespace {

DesignConfig clinical_tiny_config() {
  DesignConfig c = test::tiny_config(1.0);
  c.load_preset = "clinical";
  return c;
}

TEST(ShellModel, ClampsTheProximalRimAndLoadsTheDistalOneOnTheMidSurface) {
  const DesignConfig config = clinical_tiny_config();
  const DesignResult prepared = prepare_design(test::cylinder_scan(), config);
  const geometry::SurfacePattern pattern = design_pattern(prepared, config);
  const ShellSearchModel model =
      shell_search_model(pattern.with_holes, prepared.fine_clip.centerline, prepared.fine_clip.ends, config);
  EXPECT_DOUBLE_EQ(model.offset_mm, 0.5 * config.solid.thickness_mm);  // a cylinder has no sharp crease
  EXPECT_EQ(model.cases.size(), 6u);                                    // the preset's rim cases
  EXPECT_DOUBLE_EQ(model.options.exclude_near_supports_mm, 3 * config.solid.thickness_mm);
  // The first clip plane (z = 5) is proximal; its loop is clamped, the one at z = 75 loaded. The mid-surface
  // lies half the wall outside the skin (radius 20).
  const fem::Vec3 proximal_end = prepared.fine_clip.ends.first.point.z() < 40
                                          ? prepared.fine_clip.ends.first.point
                                          : prepared.fine_clip.ends.second.point;
  for (int p : model.proximal_loop) EXPECT_NEAR(model.mesh.points[p].z(), proximal_end.z(), 0.1);
  EXPECT_LT(proximal_end.z(), 10);
  ASSERT_EQ(model.mesh.points.size(), pattern.with_holes.vertices.size());
  for (std::size_t v = 0; v < model.mesh.points.size(); ++v)
    ASSERT_NEAR((model.mesh.points[v] - pattern.with_holes.vertices[v]).norm(), model.offset_mm, 1e-9);
  const fem::ShellAnalysisResult r = fem::analyze_shell(model.mesh, model.cases, model.options);
  EXPECT_EQ(r.factorizations, 1);
  for (const fem::ShellCaseResult& c : r.cases) {
    EXPECT_LT(c.equilibrium_error, 1e-9) << c.name;
    EXPECT_LT(c.moment_equilibrium_error, 1e-9) << c.name;
    if (c.kind == "rim_force") {
      EXPECT_NEAR(c.applied_force.norm(), 400, 1e-9) << c.name;
    }
    if (c.kind == "rim_torque") {
      EXPECT_LT(c.applied_force.norm(), 1e-9);
      EXPECT_NEAR(std::abs(c.applied_moment.z()), 1000, 1e-6);  // about the cylinder's axis
    }
    EXPECT_GT(c.min_safety_factor, 0);
  }
  // A load and its opposite: the same von Mises field.
  EXPECT_NEAR(r.cases[0].max_von_mises_mpa, r.cases[1].max_von_mises_mpa, 1e-9 * r.cases[0].max_von_mises_mpa);
}

TEST(ShellModel, RefusesAConfigWithoutRimCases) {
  const DesignConfig config = test::tiny_config(1.0);
  const DesignResult prepared = prepare_design(test::cylinder_scan(), config);
  const geometry::SurfacePattern pattern = design_pattern(prepared, config);
  test::expect_invalid(
      [&] { shell_search_model(pattern.with_holes, prepared.fine_clip.centerline, prepared.fine_clip.ends, config); },
      "no case on the rims (\"rim_force\" or \"rim_torque\")");
}

// The search's evaluation with the clinical set uses the patch and the shell; the whole solid cast at the
// same mesh agrees with the shell in displacement (beam bending and twist of the tube: what a shell is
// good at) and in the bending cases' safety factors within the spread the optimizer's per-case calibration
// absorbs. The torsion cases' peaks sit at the holes' edges (a hole in a sheet under shear), which the
// shell's facets at the search's 2.5 mm resolve less: their shell safety factor is higher, never lower.
TEST(ShellModel, TheSearchEvaluationUsesThePatchAndTheShellAndAgreesWithTheWholeCast) {
  const geometry::ImportedScan scan = test::cylinder_scan();
  auto search_evaluation = [&](const DesignConfig& config) {
    DesignEvaluator evaluator(scan, config);
    return evaluator.evaluate({4.0, 6, 2.0}, false);
  };
  const DesignConfig config = clinical_tiny_config();
  ASSERT_TRUE(search_models_hold(config));
  const DesignEvaluation s = search_evaluation(config);
  ASSERT_TRUE(s.valid_geometry) << s.invalid_reason;
  EXPECT_EQ(s.model, "patch + shell");
  ASSERT_EQ(s.cases.size(), 7u);
  EXPECT_EQ(s.cases.front().model, "patch");
  EXPECT_EQ(s.cases.back().model, "shell");

  DesignConfig whole_config = config;
  whole_config.optimize.search_models = false;
  EXPECT_FALSE(search_models_hold(whole_config));
  const DesignEvaluation w = search_evaluation(whole_config);
  ASSERT_TRUE(w.valid_geometry) << w.invalid_reason;
  EXPECT_EQ(w.model, "whole cast");
  ASSERT_EQ(w.cases.size(), 7u);
  for (std::size_t k = 1; k < 7; ++k) {
    ASSERT_EQ(s.cases[k].name, w.cases[k].name);
    EXPECT_NEAR(s.cases[k].max_displacement_mm / w.cases[k].max_displacement_mm, 1.0, 0.1) << s.cases[k].name;
    const double sf_ratio = s.cases[k].min_safety_factor / w.cases[k].min_safety_factor;
    if (s.cases[k].kind == "rim_force") {
      EXPECT_NEAR(sf_ratio, 1.0, 0.35) << s.cases[k].name;
    } else {
      EXPECT_GE(sf_ratio, 1.0) << s.cases[k].name;
      EXPECT_LE(sf_ratio, 2.5) << s.cases[k].name;
    }
  }
}

}  // namespace
}  // namespace orthocast::optimize
