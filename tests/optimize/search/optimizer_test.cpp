// The optimizer on a tiny problem: a clipped cylinder, a coarse mesh, a few evaluations.
#include "optimize/search/optimizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "optimize/optimize_fixtures.hpp"
#include "optimize/report/report.hpp"

namespace orthocast::optimize {
namespace {

using test::cylinder_scan;
using test::tiny_config;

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
    EXPECT_GE(e.variables[0], 3.0);  // hole_diameter_mm
    EXPECT_LE(e.variables[0], 6.0);
    EXPECT_GE(e.variables[1], 4);  // holes_per_row
    EXPECT_LE(e.variables[1], 8);
  }
  // history.csv agrees with the run: a header and one row per evaluation.
  const std::string csv = history_csv(config, r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), r.evaluations + 1);
  const std::string json = optimum_json(config, r);
  EXPECT_NE(json.find("\"evaluations\": " + std::to_string(r.evaluations)), std::string::npos);
  EXPECT_NE(json.find("\"is_feasible_optimum\": true"), std::string::npos);
  // The verified safety factor is the one with the check mesh halved at its hot spot, and the check mesh's
  // own is kept beside it.
  ASSERT_TRUE(r.best_hot_spot);
  EXPECT_DOUBLE_EQ(r.optimum_full.min_safety_factor, r.best_hot_spot->min_safety_factor);
  EXPECT_NEAR(r.best_hot_spot->safety_factor_change,
              std::abs(r.best_fea.min_safety_factor - r.optimum_full.min_safety_factor), 1e-12);
  EXPECT_NE(json.find("\"check_mesh_min_safety_factor\""), std::string::npos);
  EXPECT_FALSE(r.printed_design);  // checked at the config's own remesh: best/cast.stl is the checked cast
}

// A check at another surface size (optimize.check_max_edge_mm) analyses its own model; the chosen design is then
// built again at the config's remesh for the printer, the same cast to within the remesh's faceting.
TEST(Optimizer, BuildsTheChosenDesignAtTheConfigsRemeshWhenTheChecksDiffers) {
  const geometry::ImportedScan scan = cylinder_scan();
  DesignConfig config = tiny_config(0.5);
  config.optimize.max_evaluations = 2;
  config.optimize.check_max_edge_mm = 3.0;
  const OptimizationResult r = optimize_design(scan, config);
  ASSERT_TRUE(r.optimum_full.valid_geometry);
  EXPECT_EQ(evaluation_config(config, r.optimum_full.variables, true).remesh.target_edge_mm, 3.0);
  ASSERT_TRUE(r.printed_design) << r.printed_design_error;
  EXPECT_TRUE(r.printed_design->solid.report.valid());
  EXPECT_NEAR(r.printed_design->mass_g, r.optimum_full.mass_g, 0.05 * r.optimum_full.mass_g);
  EXPECT_NE(optimum_json(config, r).find("\"printed\""), std::string::npos);
}

// Ctrl-C: the search stops at its next evaluation and the answer is the best verified design so far - here
// the start, verified on the whole cast before the search began.
TEST(Optimizer, StopsWhenInterruptedWithTheBestVerifiedDesign) {
  const DesignConfig config = tiny_config(0.5);
  const std::atomic<bool> interrupt{true};
  const OptimizationResult r = optimize_design(cylinder_scan(), config, {}, &interrupt);
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_NE(r.stop_reason.find("interrupted"), std::string::npos);
  ASSERT_TRUE(r.found_feasible);
  EXPECT_EQ(r.optimum_full.variables, r.start_full.variables);
  EXPECT_EQ(r.optimum_full.model, "whole cast");
  EXPECT_TRUE(r.best_hot_spot);  // its verification's error bar
}

// The search runs on the patch, calibrated against the whole cast at the start and again at every design it
// verifies: at each of them the corrected search answer equals the whole cast's (the blend of the ratios is
// exact at the designs they were measured at), and optimum.json lists every verification.
TEST(Optimizer, CalibratesThePatchAtEveryDesignItVerifies) {
  DesignConfig config = tiny_config(0.5);
  config.optimize.max_evaluations = 8;
  const OptimizationResult r = optimize_design(cylinder_scan(), config);
  ASSERT_GE(r.verifications.size(), 2u);
  EXPECT_EQ(r.verifications.front().whole_cast.variables, r.start_coarse.variables);
  EXPECT_EQ(r.start_coarse.model, "patch");
  EXPECT_NE(r.start_coarse.model_correction, 1.0);
  for (const Verification& v : r.verifications) {
    const auto at = std::find_if(r.history.begin(), r.history.end(), [&](const DesignEvaluation& e) {
      return e.variables == v.whole_cast.variables;
    });
    ASSERT_NE(at, r.history.end());
    EXPECT_NEAR(at->min_safety_factor, v.whole_cast.min_safety_factor, 1e-9 * v.whole_cast.min_safety_factor)
        << DesignSpace(config.optimize).describe(v.whole_cast.variables);
  }
  const std::string json = optimum_json(config, r);
  EXPECT_NE(json.find("\"verifications\""), std::string::npos);
  EXPECT_NE(json.find("\"search_min_safety_factor\""), std::string::npos);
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
  const std::string clip =
      R"("clip": [{"point": [0,0,5], "normal": [0,0,1]}, {"point": [0,0,75], "normal": [0,0,-1]}])";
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
