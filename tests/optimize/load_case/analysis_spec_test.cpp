// The load-case file: every section read with defaults and ranges, unknown keys refused, and the echo
// round-trips.
#include "optimize/load_case/analysis_spec.hpp"

#include <gtest/gtest.h>

#include "expect_error.hpp"

namespace orthocast::optimize {
namespace {

const char* kBlock = R"({
  "material": {"E_mpa": 2000, "yield_mpa": 40},
  "mesh": {"max_edge_mm": 0.8, "surface": "refine", "element": "linear", "refine": 1,
           "local": [{"faces": {"sphere": {"center": [1, 2, 3], "radius_mm": 2}}, "max_edge_mm": 0.2}]},
  "stress": {"average_radius_mm": 0.3, "safety_factor_basis": "ball_average", "build_direction": [0, 0, 2]},
  "fixed": [{"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}, "tolerance_mm": 0.05}],
  "roller": [{"cylinder": {"point": [0, 0, 0], "axis": [0, 0, 1], "radius_mm": 5}}],
  "pressure": [{"mpa": 2.5, "faces": {"any": [{"box": {"min": [0, 0, 0], "max": [1, 1, 1]}}, {"triangles": [3, 4]}]},
                "rings": [{"center": [1, 2, 3], "axis": [0, 0, 2], "inner_radius_mm": 1.5, "outer_radius_mm": 2,
                           "along_mm": [-0.5, 3], "label": "hole feature 4"}]}],
  "probes": [[1, 1, 1]],
  "solver": "iterative", "solver_relative_tolerance": 1e-9, "solver_max_iterations": 500,
  "solver_preconditioner": "gamg"
})";

void expect_error(const std::string& json, const std::string& fragment) {
  test::expect_invalid([&] { parse_analysis_spec(json); }, fragment);
}

TEST(AnalysisSpec, ReadsEverySection) {
  const fem::AnalysisSpec s = parse_analysis_spec(kBlock);
  EXPECT_DOUBLE_EQ(s.material.E_mpa, 2000);
  EXPECT_DOUBLE_EQ(s.material.nu, 0.42);  // default kept
  EXPECT_DOUBLE_EQ(s.mesh.max_edge_mm, 0.8);
  EXPECT_FALSE(s.mesh.keep_surface);
  EXPECT_EQ(s.element_nodes, 4);
  EXPECT_EQ(s.mesh.refine_levels, 1);
  ASSERT_EQ(s.local_size.size(), 1u);
  EXPECT_EQ(s.local_size[0].faces.kind, fem::Selector::Kind::sphere);
  EXPECT_EQ(s.safety_factor_basis, fem::SafetyBasis::ball_average);
  EXPECT_DOUBLE_EQ(s.stress_average_radius_mm, 0.3);
  ASSERT_EQ(s.cases.at(0).fixed.size(), 1u);
  EXPECT_DOUBLE_EQ(s.cases.at(0).fixed[0].tolerance_mm, 0.05);
  EXPECT_EQ(s.cases.at(0).fixed[0].label, "fixed[0]");
  EXPECT_EQ(s.cases.at(0).roller[0].kind, fem::Selector::Kind::cylinder);
  ASSERT_EQ(s.cases.at(0).pressure.size(), 1u);
  EXPECT_EQ(s.cases.at(0).pressure[0].faces.any.size(), 2u);
  EXPECT_EQ(s.cases.at(0).pressure[0].faces.any[1].triangles, (std::vector<int>{3, 4}));
  ASSERT_EQ(s.cases.at(0).pressure[0].rings.size(), 1u);  // the loaded area: within the ring only
  EXPECT_EQ(s.cases.at(0).pressure[0].rings[0].axis, fem::Vec3(0, 0, 1));
  EXPECT_EQ(s.cases.at(0).pressure[0].rings[0].outer_radius_mm, 2.0);
  EXPECT_EQ(s.cases.at(0).pressure[0].rings[0].along_max_mm, 3.0);
  EXPECT_EQ(s.cases.at(0).pressure[0].rings[0].label, "hole feature 4");
  ASSERT_TRUE(s.build_direction);
  EXPECT_EQ(*s.build_direction, fem::Vec3(0, 0, 1));  // unit
  ASSERT_EQ(s.probes.size(), 1u);
  EXPECT_EQ(s.solver, fem::LinearSolverKind::iterative);
  EXPECT_DOUBLE_EQ(s.iterative.relative_tolerance, 1e-9);
  EXPECT_EQ(s.iterative.max_iterations, 500);
  EXPECT_EQ(s.iterative.preconditioner, fem::Preconditioner::gamg);
  EXPECT_FALSE(  // the default: auto
      parse_analysis_spec(
          R"({"fixed": [{"triangles": [0]}], "pressure": [{"mpa": 1, "faces": {"triangles": [0]}}]})")
          .solver);
}

const char* kCases = R"({
  "cases": [
    {"name": "paper", "kind": "hole_pressure", "fixed": [{"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}],
     "pressure": [{"mpa": 3, "faces": {"triangles": [1]}}]},
    {"name": "flexion", "kind": "rim_force", "fixed": [{"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}],
     "resultants": [{"faces": {"plane": {"point": [0, 0, 100], "normal": [0, 0, 1]}}, "force_n": [400, 0, 0]}]},
    {"fixed": [{"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}],
     "resultants": [{"faces": {"triangles": [7]}, "torque_nmm": 1000, "axis": [0, 0, 2]}]}]
})";

TEST(AnalysisSpec, ReadsNamedLoadCases) {
  const fem::AnalysisSpec s = parse_analysis_spec(kCases);
  ASSERT_EQ(s.cases.size(), 3u);
  EXPECT_EQ(s.cases[0].name, "paper");
  EXPECT_EQ(s.cases[1].kind, "rim_force");
  ASSERT_EQ(s.cases[1].resultants.size(), 1u);
  EXPECT_EQ(s.cases[1].resultants[0].force_n, fem::Vec3(400, 0, 0));
  EXPECT_EQ(s.cases[2].name, "case3");  // unnamed: its place
  EXPECT_EQ(s.cases[2].resultants[0].axis, fem::Vec3(0, 0, 1));
  EXPECT_EQ(s.cases[2].resultants[0].torque_nmm, 1000.0);
  const std::string echo = analysis_spec_json(s);
  EXPECT_EQ(analysis_spec_json(parse_analysis_spec(echo)), echo);
  EXPECT_NE(echo.find("\"cases\""), std::string::npos);

  const std::string base = R"("fixed": [{"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}])";
  expect_error(R"({"cases": []})", "'cases' must be a non-empty array");
  expect_error(R"({"cases": [{"name": "a\"b", )" + base +
                   R"(, "pressure": [{"mpa": 1, "faces": {"triangles": [1]}}]}]})",
               "is not a load case name");
  expect_error(R"({"cases": [{"name": "a", )" + base +
                   R"(, "pressure": [{"mpa": 1, "faces": {"triangles": [1]}}]},
               {"name": "a", )" +
                   base + R"(, "pressure": [{"mpa": 1, "faces": {"triangles": [1]}}]}]})",
               "'cases[1].name' \"a\" is taken");
  expect_error(R"({"cases": [{)" + base + "}]}", "'cases[0]' has no load");
  expect_error(R"({"pressure": [], "cases": [{)" + base + "}]}", "'pressure' and 'cases' are both given");
  expect_error(R"({)" + base + R"(, "resultants": [{"faces": {"triangles": [1]}}]})",
               "needs \"faces\" and a");
  expect_error(R"({)" + base + R"(, "resultants": [{"faces": {"triangles": [1]}, "torque_nmm": 5}]})",
               "give its \"axis\"");
  expect_error(R"({)" + base + R"(, "resultants": [{"faces": {"triangles": [1]}, "force_n": [0, 0, 0]}]})",
               "neither force nor torque");
}

TEST(AnalysisSpec, EchoRoundTrips) {
  const std::string echo = analysis_spec_json(parse_analysis_spec(kBlock));
  EXPECT_EQ(analysis_spec_json(parse_analysis_spec(echo)), echo);
  EXPECT_NE(echo.find("\"units\": \"mm\""), std::string::npos);
}

TEST(AnalysisSpec, BadInputIsNamed) {
  const std::string fixed = R"("fixed": [{"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}}],
      "pressure": [{"mpa": 1, "faces": {"plane": {"point": [1, 0, 0], "normal": [1, 0, 0]}}}])";
  expect_error("{}", "at least one \"fixed\"");
  expect_error("{" + fixed + R"(, "units": "m"})", "must be \"mm\"");
  expect_error("{" + fixed + R"(, "mesh": {"max_edgemm": 1}})", "unknown key 'mesh.max_edgemm'");
  expect_error("{" + fixed + R"(, "mesh": {"surface": "split"}})", "'mesh.surface' must be \"keep\"");
  expect_error("{" + fixed + R"(, "mesh": {"element": "cubic"}})", "'mesh.element' must be");
  expect_error("{" + fixed + R"(, "mesh": {"local": [{"faces": {"triangles": [1]}, "max_edge_mm": 0.5}]}})",
               "'mesh.local' needs \"surface\": \"refine\"");
  expect_error("{" + fixed + R"(, "stress": {"safety_factor_basis": "peak"}})",
               "'stress.safety_factor_basis' must be");
  expect_error("{" + fixed + R"(, "pressure": [{"mpa": 1}]})", "'pressure[0]' needs \"mpa\" and \"faces\"");
  expect_error("{" + fixed + R"(, "pressure": [{"mpa": 1, "faces": {"cone": {}}}]})",
               "'pressure[0].faces' must be one of");
  expect_error("{" + fixed +
                   R"(, "pressure": [{"mpa": 1, "faces": {"triangles": [0]}, "rings": [{"center": [0, 0, 0],
                   "axis": [0, 0, 1], "inner_radius_mm": 2, "outer_radius_mm": 1}]}]})",
               "'pressure[0].rings[0].outer_radius_mm' must exceed inner_radius_mm");
  expect_error("{" + fixed + R"(, "probes": [[1, 2]]})", "'probes[0]' must be an array of three numbers");
  expect_error(R"({"fixed": [{"triangles": 5}]})", "'fixed[0].triangles' must be an array");
  expect_error(R"({"fixed": [{"triangles": [4294967297]}]})", "must hold triangle indices");
  expect_error("{" + fixed + R"(, "material": {"nu": 0.6}})", "'material.nu' = 0.6 is out of range");
  expect_error("{" + fixed + R"(, "solver": "cg"})", "'solver' must be \"auto\"");
  expect_error("{" + fixed + R"(, "solver_relative_tolerance": 0})",
               "'solver_relative_tolerance' = 0 is out of range");
  expect_error("{" + fixed + R"(, "solver_preconditioner": "ilu"})", "'solver_preconditioner' must be");
  expect_error(R"({"fixed": [{"plane": {"point": [0, 0, 0], "normal": [0, 0, 0]}}]})",
               "'fixed[0].plane.normal' must not be the zero vector");
}

}  // namespace
}  // namespace orthocast::optimize
