// The optimizer on a tiny problem: a clipped cylinder, a coarse mesh, a few evaluations.
#include "optimize/optimizer.hpp"

#include "optimize/design.hpp"
#include "optimize/report.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace orthocast::optimize {
namespace {

geometry::ImportedScan cylinder_scan() {
  geometry::ImportedScan s;
  s.mesh = test::open_cylinder(20, 80, 60, 40, 1e-3);
  return s;
}

DesignConfig tiny_config(double min_sf) {
  DesignConfig c = parse_design_config(R"({
    "clip": [{"point": [0, 0, 5], "normal": [0, 0, 1]}, {"point": [0, 0, 75], "normal": [0, 0, -1]}],
    "marker": [20, 0, 40], "margin_mm": [12, 12],
    "ventilation": {"hole_diameter_mm": 4, "holes_per_row": 6, "row_spacing_mm": 10},
    "remesh": {"target_edge_mm": 2.5, "iterations": 2},
    "load": {"holes": 2}, "fea": {"max_edge_mm": 2.5},
    "optimize": {"variables": {"hole_diameter_mm": [3, 6], "holes_per_row": [4, 8], "thickness_mm": [1.5, 3]},
                 "max_evaluations": 4, "coarse_max_edge_mm": 2.5, "max_displacement_mm": 4.9}})");
  c.optimize.min_safety_factor = min_sf;
  return c;
}

TEST(Optimizer, HonoursTheConstraintsAndIsNoHeavierThanTheStart) {
  const geometry::ImportedScan scan = cylinder_scan();
  const DesignConfig config = tiny_config(0.5);
  const OptimizationResult r = optimize_design(scan, config);
  ASSERT_TRUE(r.found_feasible) << r.optimum_full.binding;
  EXPECT_LE(r.evaluations, config.optimize.max_evaluations);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.evaluations);
  EXPECT_GE(r.optimum_full.min_safety_factor, config.optimize.min_safety_factor);
  EXPECT_LE(r.optimum_full.max_displacement_mm, config.optimize.max_displacement_mm);
  EXPECT_LE(r.optimum_full.mass_g, r.start_full.mass_g + 1e-9);
  for (const DesignEvaluation& e : r.history) {
    if (!e.feasible) continue;
    EXPECT_GE(e.min_safety_factor, config.optimize.min_safety_factor);
    EXPECT_GE(e.variables.hole_diameter_mm, 3.0);
    EXPECT_LE(e.variables.hole_diameter_mm, 6.0);
    EXPECT_GE(e.variables.holes_per_row, 4);
    EXPECT_LE(e.variables.holes_per_row, 8);
  }
  // history.csv agrees with the run: a header and one row per evaluation.
  const std::string csv = history_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), r.evaluations + 1);
  const std::string json = optimum_json(config, r);
  EXPECT_NE(json.find("\"evaluations\": " + std::to_string(r.evaluations)), std::string::npos);
  EXPECT_NE(json.find("\"is_feasible_optimum\": true"), std::string::npos);
}

TEST(PaperLoadCase, RefinesTheMeshAtTheLoadedHolesOnly) {
  DesignConfig config = tiny_config(0.5);
  const DesignResult design = run_design(cylinder_scan(), config);
  ASSERT_TRUE(design.pattern);
  const std::vector<std::array<int, 3>> tris(design.fea_model.mesh.triangles.begin(), design.fea_model.mesh.triangles.end());
  config.fea.refine_surface = true;
  fem::AnalysisSpec uniform = paper_analysis_spec(config, design);
  uniform.element_nodes = 4;  // the mesh is what is tested: linear elements keep the test fast
  EXPECT_FALSE(uniform.mesh.keep_surface);
  EXPECT_TRUE(uniform.local_size.empty());
  config.fea.hole_edge_mm = 0.8;
  config.fea.safety_factor_basis = fem::SafetyBasis::ball_average;
  fem::AnalysisSpec local = paper_analysis_spec(config, design);
  EXPECT_EQ(local.safety_factor_basis, fem::SafetyBasis::ball_average);
  local.element_nodes = 4;
  ASSERT_EQ(local.local_size.size(), 1u);
  ASSERT_EQ(local.local_size[0].faces.any.size(), design.load.loaded_holes.size());
  const fem::AnalysisResult a = fem::analyze_surface(design.fea_model.mesh.vertices, tris, uniform);
  const fem::AnalysisResult b = fem::analyze_surface(design.fea_model.mesh.vertices, tris, local);
  EXPECT_NEAR(b.loaded_area_mm2, a.loaded_area_mm2, 1e-9);  // same load, finer mesh
  EXPECT_GT(b.solution.dofs, a.solution.dofs);
  // Nodes within the refinement balls: many more; the loaded holes are where the peak stress is.
  auto nodes_near_loaded_holes = [&](const fem::AnalysisResult& r) {
    std::size_t n = 0;
    for (const fem::Vec3& x : r.mesh.nodes)
      for (const fem::Selector& ball : local.local_size[0].faces.any)
        if ((x - ball.point).norm() < ball.radius_mm) { ++n; break; }
    return n;
  };
  EXPECT_GT(nodes_near_loaded_holes(b), 3 * nodes_near_loaded_holes(a));
  EXPECT_LT(b.solution.dofs, 3 * a.solution.dofs);  // the rest stays about as coarse
  // loads.json carries the same spec: it round-trips through the analyze format.
  const std::string text = paper_loads_json(config, design);
  EXPECT_NE(text.find("\"surface\": \"refine\""), std::string::npos);
  EXPECT_NE(text.find("\"local\""), std::string::npos);
  EXPECT_NE(text.find("\"ball_average\""), std::string::npos);
  EXPECT_NEAR(b.min_safety_factor, config.material.yield_mpa / b.max_von_mises_averaged_mpa, 1e-9);
}

TEST(Optimizer, SaysPlainlyWhenNothingIsFeasible) {
  const geometry::ImportedScan scan = cylinder_scan();
  DesignConfig config = tiny_config(1000.0);
  config.optimize.max_evaluations = 2;
  const OptimizationResult r = optimize_design(scan, config);
  EXPECT_FALSE(r.found_feasible);
  EXPECT_FALSE(r.optimum_full.feasible);
  EXPECT_EQ(r.optimum_full.binding, "min_safety_factor");
  const std::string json = optimum_json(config, r);
  EXPECT_NE(json.find("\"is_feasible_optimum\": false"), std::string::npos);
  EXPECT_NE(json.find("not an optimum"), std::string::npos);
}

TEST(Optimizer, BadSettingsAreRefused) {
  const std::string clip = R"("clip": [{"point": [0,0,5], "normal": [0,0,1]}, {"point": [0,0,75], "normal": [0,0,-1]}])";
  auto expect = [&](const std::string& opt, const char* fragment) {
    try {
      parse_design_config("{" + clip + ", \"optimize\": " + opt + "}");
      FAIL() << opt;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect(R"({"variables": {"thickness_mm": [3, 3]}})", "empty range");
  expect(R"({"variables": {"hole_diameter_mm": [6, 2]}})", "empty range");
  expect(R"({"variables": {"holes_per_row": [4.5, 9]}})", "whole numbers");
  expect(R"({"min_safety_factor": 0})", "min_safety_factor");
  expect(R"({"min_safety_factor": -1})", "min_safety_factor");
  expect(R"({"max_evaluations": 0})", "max_evaluations");
  expect(R"({"varables": {}})", "unknown key 'optimize.varables'");
  // No marker: nothing to optimize.
  DesignConfig c = tiny_config(1.0);
  c.marker.reset();
  EXPECT_THROW(optimize_design(cylinder_scan(), c), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::optimize
