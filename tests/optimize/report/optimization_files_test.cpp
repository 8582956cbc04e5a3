// optimum.json, history.csv and history.svg from a search's result.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "optimize/optimize_fixtures.hpp"
#include "optimize/report/report.hpp"

namespace orthocast::optimize {
namespace {

TEST(OptimizationFiles, HistoryHasAColumnPerDesignVariable) {
  OptimizationResult r;
  DesignEvaluation e;
  e.variables = {3.1, 15, 3.75};
  e.valid_geometry = e.feasible = true;
  e.mass_g = 111.8;
  r.history = {e, e};
  const std::string csv = history_csv(test::tiny_config(3.0), r);
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "evaluation,hole_diameter_mm,holes_per_row,thickness_mm,mass_g,min_safety_factor,max_displacement_mm,"
      "max_von_mises_mpa,max_von_mises_averaged_mpa,feasible,valid_geometry,seconds");
  EXPECT_NE(csv.find("\n1,3.1,15,3.75,111.8,"), std::string::npos) << csv;
  const std::string svg = history_svg(r, 3.0);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("required SF 3.00"), std::string::npos);
}

TEST(OptimizationFiles, OptimumJsonKeepsItsShape) {
  OptimizationResult r;
  DesignEvaluation e;
  e.variables = {3.1, 15, 3.75};
  e.valid_geometry = e.feasible = true;
  r.start_coarse = r.start_full = r.optimum_coarse = r.optimum_full = e;
  r.found_feasible = true;
  r.evaluations = 1;
  const nlohmann::json j = nlohmann::json::parse(optimum_json(test::tiny_config(3.0), r));
  for (const char* key :
       {"start", "optimum", "evaluations", "wall_s", "algorithm", "stop_reason", "config", "units"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["optimum"]["variables"]["holes_per_row"], 15);
  EXPECT_TRUE(j["optimum"]["variables"]["holes_per_row"].is_number_integer());
  EXPECT_DOUBLE_EQ(j["optimum"]["variables"]["thickness_mm"].get<double>(), 3.75);
  for (const char* key : {"coarse", "full", "variables"}) EXPECT_TRUE(j["start"].contains(key)) << key;
  EXPECT_EQ(j["orthocast"]["output"], "optimize");
}

// A config that searches the clearance too: every output carries its column, in the space's order.
TEST(OptimizationFiles, ASearchedClearanceIsInEveryOutput) {
  DesignConfig config = test::tiny_config(3.0);
  config.optimize.ranges["clearance_mm"] = {0, 2};
  OptimizationResult r;
  DesignEvaluation e;
  e.variables = {0.75, 3.1, 15, 3.75};
  e.valid_geometry = e.feasible = true;
  r.history = {e};
  r.start_coarse = r.start_full = r.optimum_coarse = r.optimum_full = e;
  r.found_feasible = true;
  const std::string csv = history_csv(config, r);
  EXPECT_EQ(csv.substr(0, csv.find(",mass_g")),
            "evaluation,clearance_mm,hole_diameter_mm,holes_per_row,thickness_mm");
  EXPECT_NE(csv.find("\n1,0.75,3.1,15,3.75,"), std::string::npos) << csv;
  const nlohmann::json j = nlohmann::json::parse(optimum_json(config, r));
  EXPECT_DOUBLE_EQ(j["optimum"]["variables"]["clearance_mm"].get<double>(), 0.75);
  EXPECT_EQ(j["optimum"]["variables"]["holes_per_row"], 15);
  EXPECT_EQ(j["config"]["optimize"]["variables"]["clearance_mm"], nlohmann::json::array({0.0, 2.0}));
}

}  // namespace
}  // namespace orthocast::optimize
