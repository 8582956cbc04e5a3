// The config: defaults, range checks, unknown keys, and the round trip through design.json.
#include "optimize/config/config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "expect_error.hpp"

namespace orthocast::optimize {
namespace {

const std::string kClip =
    R"("clip": [{"point": [0, 0, 10], "normal": [0, 0, 1]}, {"point": [0, 0, 90], "normal": [0, 0, -1]}])";

std::string with(const std::string& extra) { return "{" + kClip + (extra.empty() ? "" : ", " + extra) + "}"; }

void expect_error(const std::string& json, const std::string& fragment) {
  test::expect_invalid([&] { parse_design_config(json); }, fragment);
}

TEST(Config, DefaultsAreThePapers) {
  const DesignConfig c = parse_design_config(with(""));
  EXPECT_EQ(c.units, "mm");
  EXPECT_DOUBLE_EQ(c.flare.band_mm, 5.0);
  EXPECT_DOUBLE_EQ(c.flare.max_coefficient, 1.15);
  EXPECT_DOUBLE_EQ(c.solid.thickness_mm, 2.0);
  EXPECT_DOUBLE_EQ(c.solid.step_mm, 1.0);
  EXPECT_EQ(c.fine_clip.tangent_points, 5);
  EXPECT_DOUBLE_EQ(c.material.E_mpa, 1300);
  EXPECT_DOUBLE_EQ(c.material.nu, 0.42);
  EXPECT_DOUBLE_EQ(c.material.yield_mpa, 35);
  EXPECT_DOUBLE_EQ(c.material.density_g_cm3, 0.90);
}

TEST(Config, RoundTripsThroughItsJson) {
  const DesignConfig c = parse_design_config(with(R"("solid": {"thickness_mm": 3.5}, "units": "cm")"));
  const DesignConfig d = parse_design_config(design_config_json(c));
  EXPECT_EQ(design_config_json(c), design_config_json(d));
  EXPECT_DOUBLE_EQ(d.solid.thickness_mm, 3.5);
  EXPECT_DOUBLE_EQ(d.unit_scale_to_mm(), 10.0);
}

TEST(Config, ClipIsRequiredAndChecked) {
  expect_error("{}", "'clip' is required");
  expect_error(R"({"clip": [{"point": [0,0,0], "normal": [0,0,1]}]})", "exactly two planes");
  expect_error(R"({"clip": [{"point": [0,0,0], "normal": [0,0,0]}, {"point": [0,0,9], "normal": [0,0,-1]}]})",
               "zero vector");
  expect_error(R"({"clip": [{"point": [0,0,0], "normal": [0,0,1]}, {"point": [0,0,9], "normal": [0,0,1]}]})",
               "face each other");
  expect_error(R"({"clip": [{"point": [0,0,0]}, {"point": [0,0,9], "normal": [0,0,-1]}]})", "needs both");
  expect_error(R"({"clip": [{"point": [0,0], "normal": [0,0,1]}, {"point": [0,0,9], "normal": [0,0,-1]}]})",
               "three numbers");
}

TEST(Config, UnknownKeysAreRejectedByName) {
  expect_error(with(R"("flare": {"bnad_mm": 4})"), "unknown key 'flare.bnad_mm'");
  expect_error(with(R"("thickness": 2)"), "unknown key 'thickness'");
}

TEST(Config, OutOfRangeValuesAreRejected) {
  expect_error(with(R"("load": {"holes": 4294967297})"), "'load.holes' must be \"all\" or a whole number");
  expect_error(with(R"("ventilation": {"holes_per_row": 18446744073709551615})"),
               "'ventilation.holes_per_row' =");
  expect_error(with(R"("solid": {"thickness_mm": 0})"), "solid.thickness_mm");
  expect_error(with(R"("solid": {"thickness_mm": -1})"), "solid.thickness_mm");
  expect_error(with(R"("solid": {"step_mm": 0})"), "solid.step_mm");
  expect_error(with(R"("flare": {"max_coefficient": 0.9})"), "flare.max_coefficient");
  expect_error(with(R"("flare": {"band_mm": 0})"), "flare.band_mm");
  expect_error(with(R"("material": {"nu": 0.5})"), "material.nu");
  expect_error(with(R"("material": {"E_mpa": -3})"), "material.E_mpa");
  expect_error(with(R"("units": "furlong")"), "units");
  expect_error(with(R"("remesh": {"iterations": 2.5})"), "whole number");
  expect_error(with(R"("solid": {"thickness_mm": "2"})"), "must be a number");
}

TEST(Config, LoadCasesAndThePreset) {
  EXPECT_EQ(design_load_cases(parse_design_config(with(""))).size(), 1u);  // the paper's, from "load"
  const DesignConfig c = parse_design_config(with(R"("load": {"ring_mm": 0.5, "holes": 2},
      "load_cases": [{"name": "knock", "kind": "hole_pressure", "pressure_mpa": 2},
                     {"name": "flexion", "kind": "rim_force", "force_n": 400, "direction": "away_from_marker",
                      "max_displacement_mm": 10},
                     {"name": "push", "kind": "rim_force", "force_n": 50, "direction": [0, 1, 0]},
                     {"name": "twist", "kind": "rim_torque", "torque_nmm": -1000}],
      "load_preset": "clinical", "proximal_rim": "second", "material": {"allowable_mpa": 22.4})"));
  const std::vector<LoadCaseParams> cases = design_load_cases(c);
  ASSERT_EQ(cases.size(), 10u);  // four of the config's, six of the preset's
  EXPECT_DOUBLE_EQ(cases[0].pressure.pressure_mpa, 2.0);
  EXPECT_DOUBLE_EQ(cases[0].pressure.ring_mm, 0.5);  // the "load" section's default
  EXPECT_EQ(cases[0].pressure.holes, 2);
  EXPECT_EQ(cases[1].direction, "away_from_marker");
  EXPECT_EQ(*cases[1].max_displacement_mm, 10.0);
  EXPECT_EQ(cases[2].direction_vector, geometry::Vec3(0, 1, 0));
  EXPECT_STREQ(cases[3].kind_name(), "rim_torque");
  EXPECT_EQ(cases[4].name, "force_toward_marker");
  EXPECT_DOUBLE_EQ(cases[4].force_n, 400);
  EXPECT_DOUBLE_EQ(cases[9].torque_nmm, -1000);
  EXPECT_EQ(c.proximal_rim, 1);
  EXPECT_DOUBLE_EQ(c.material.allowable(), 22.4);
  const DesignConfig again = parse_design_config(design_config_json(c));  // the echo round-trips
  EXPECT_EQ(design_config_json(again), design_config_json(c));

  expect_error(with(R"("load_cases": [{"name": "a", "kind": "rim_bend"}])"), "is not a load case kind");
  expect_error(with(R"("load_cases": [{"name": "a", "kind": "rim_force", "force_n": 0, "direction": [1, 0, 0]}])"),
               "load_cases[0].force_n");
  expect_error(with(R"("load_cases": [{"name": "a", "kind": "rim_force", "force_n": 5, "direction": "up"}])"),
               "is not a direction");
  expect_error(with(R"("load_cases": [{"name": "a", "kind": "rim_torque", "torque_nmm": 0}])"), "must not be 0");
  expect_error(with(R"("load_cases": [{"name": "a", "kind": "rim_torque"}])"), "needs \"torque_nmm\"");
  expect_error(with(R"("load_cases": [{"name": "a", "kind": "rim_torque", "torque_nmm": 1, "force_n": 2}])"),
               "unknown key 'load_cases[0].force_n'");
  expect_error(with(R"("load_cases": [{"kind": "rim_torque", "torque_nmm": 1}])"), "needs a \"name\"");
  expect_error(with(R"("load_cases": [{"name": "a", "kind": "rim_torque", "torque_nmm": 1},
                                      {"name": "a", "kind": "rim_torque", "torque_nmm": 2}])"),
               "\"a\" is taken");
  expect_error(with(R"("proximal_rim": "third")"), "'proximal_rim' must be");
  expect_error(with(R"("load_cases": [{"name": "my case", "kind": "rim_torque", "torque_nmm": 1}])"),
               "is not a load case name");
  expect_error(with(R"("load_cases": [{"name": "a", "kind": "hole_pressure", "holes": 0}])"),
               "'load_cases[0].holes' must be");
  expect_error(with(R"("load_preset": "sport")"), "'load_preset' must be");
  expect_error(with(R"("material": {"allowable_mpa": 40})"), "material.allowable_mpa");
  EXPECT_THROW(design_load_cases(parse_design_config(with(R"("load_preset": "clinical",
      "load_cases": [{"name": "torque_positive", "kind": "rim_torque", "torque_nmm": 1}])"))),
               std::invalid_argument);
}

TEST(Config, FeaMeshSettings) {
  const DesignConfig c =
      parse_design_config(with(R"("fea": {"max_edge_mm": 2, "surface": "refine", "hole_edge_mm": 0.5})"));
  EXPECT_DOUBLE_EQ(c.fea.max_edge_mm, 2.0);
  EXPECT_TRUE(c.fea.refine_surface);
  EXPECT_DOUBLE_EQ(c.fea.hole_edge_mm, 0.5);
  EXPECT_EQ(design_config_json(parse_design_config(design_config_json(c))), design_config_json(c));
  // Default: the surface split to the FE size, every hole rounded onto its cylinder as it is.
  EXPECT_TRUE(parse_design_config(with("")).fea.refine_surface);
  EXPECT_TRUE(parse_design_config(with("")).fea.round_holes);
  expect_error(with(R"("fea": {"surface": "fine"})"), "fea.surface");
  expect_error(with(R"("fea": {"surface": "keep", "hole_edge_mm": 0.5})"), "needs \"surface\": \"refine\"");
  expect_error(with(R"("fea": {"surface": "refine", "hole_edge_mm": -1})"), "fea.hole_edge_mm");
  expect_error(with(R"("fea": {"safety_factor_basis": "average"})"), "fea.safety_factor_basis");
  const DesignConfig b = parse_design_config(
      with(R"("fea": {"safety_factor_basis": "ball_average", "stress_average_radius_mm": 0.8})"));
  EXPECT_EQ(b.fea.safety_factor_basis, fem::SafetyBasis::ball_average);
  EXPECT_DOUBLE_EQ(b.fea.stress_average_radius_mm, 0.8);
}

TEST(Config, TheSearchModelChoice) {
  EXPECT_TRUE(parse_design_config(with("")).optimize.search_models);  // the fast path is the default
  const DesignConfig whole = parse_design_config(with(R"("optimize": {"search_model": "whole_cast"})"));
  EXPECT_FALSE(whole.optimize.search_models);
  EXPECT_EQ(design_config_json(parse_design_config(design_config_json(whole))), design_config_json(whole));
  expect_error(with(R"("optimize": {"search_model": "shell"})"), "optimize.search_model");
}

// The bundled examples load as they are (the README's demo, the clinical question, among them).
TEST(Config, TheBundledExamplesLoad) {
  for (const char* name : {"forearm.json", "forearm_optimize.json", "forearm_clinical.json"}) {
    const DesignConfig c = load_design_config(std::string(ORTHOCAST_SOURCE_DIR) + "/tools/examples/" + name);
    EXPECT_TRUE(c.marker.has_value()) << name;
  }
  const DesignConfig clinical =
      load_design_config(std::string(ORTHOCAST_SOURCE_DIR) + "/tools/examples/forearm_clinical.json");
  EXPECT_EQ(design_load_cases(clinical).size(), 7u);  // the paper's case and the preset's six
  EXPECT_DOUBLE_EQ(clinical.optimize.min_safety_factor, 1.5);
}

TEST(Config, BadJsonAndMissingFile) {
  expect_error("{\"clip\": ", "not valid JSON");
  EXPECT_THROW(load_design_config("/nonexistent/config.json"), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::optimize
