// The paper's load case on a design: fixed rims, pressure rings, and the FE mesh refined at the loaded holes.
#include "optimize/load_case/paper_load_case.hpp"
#include "optimize/load_case/load_case_kind.hpp"

#include <gtest/gtest.h>

#include "expect_error.hpp"
#include "optimize/optimize_fixtures.hpp"
#include "optimize/pipeline/design_outputs.hpp"

namespace orthocast::optimize {
namespace {

using test::cylinder_scan;
using test::tiny_config;

TEST(PaperLoadCase, FixesTheRimWallsAndLoadsRingsAroundTheNearestHoles) {
  const DesignConfig config = tiny_config(0.5);
  const DesignResult design = run_design(cylinder_scan(), config);
  ASSERT_TRUE(design.pattern);
  const PaperLoadCase& load = design.load;
  ASSERT_EQ(load.loaded_holes.size(), 2u);  // "holes": 2
  const geometry::Vec3 middle =
      design.fine_clip.centerline.points[design.fine_clip.centerline.points.size() / 2];
  double farthest_loaded = 0;
  for (int h : load.loaded_holes)
    farthest_loaded = std::max(farthest_loaded, (design.pattern->holes[h].centre - middle).norm());
  for (std::size_t h = 0; h < design.pattern->holes.size(); ++h)
    if (std::find(load.loaded_holes.begin(), load.loaded_holes.end(), static_cast<int>(h)) ==
        load.loaded_holes.end()) {
      EXPECT_GE((design.pattern->holes[h].centre - middle).norm(),
                farthest_loaded - 1e-9);  // the nearest are loaded
    }
  for (int t : load.fixed_triangles) EXPECT_EQ(design.fea_model.face_kind[t], geometry::SolidFace::wall);
  // Each ring is at most the annulus between r and r + ring_mm, on the outer shell.
  const double r = 0.5 * config.ventilation.hole_diameter_mm, R = r + config.load.ring_mm;
  EXPECT_GT(load.loaded_area_mm2, 0.0);
  EXPECT_LT(load.loaded_area_mm2, 2 * M_PI * (R * R - r * r) * 1.3);
  EXPECT_NEAR(load.total_force_n, config.load.pressure_mpa * load.loaded_area_mm2, 1e-9);
  for (int t : load.pressure_triangles) EXPECT_EQ(design.fea_model.face_kind[t], geometry::SolidFace::outer);
}

TEST(PaperLoadCase, GivesEachHoleItsOwnWall) {
  DesignConfig config = tiny_config(0.5);
  config.solid.thickness_mm = 3.5;  // thicker than the gap between neighbouring holes' walls
  const DesignResult design = run_design(cylinder_scan(), config);
  ASSERT_TRUE(design.pattern);
  const auto& holes = design.pattern->holes;
  ASSERT_EQ(design.load.hole_walls.size(), holes.size());
  const auto& m = design.fea_model.mesh;
  for (std::size_t h = 0; h < holes.size(); ++h) {
    EXPECT_GE(design.load.hole_walls[h].size(), 6u);  // a quad per rim edge, three edges at least
    for (int t : design.load.hole_walls[h]) {
      EXPECT_EQ(design.fea_model.face_kind[t], geometry::SolidFace::wall);
      const geometry::Vec3 c =
          (m.vertices[m.triangles[t][0]] + m.vertices[m.triangles[t][1]] + m.vertices[m.triangles[t][2]]) /
          3.0;
      for (std::size_t other = 0; other < holes.size(); ++other)  // nearer its own hole than any other
        EXPECT_LE((c - holes[h].centre).norm(), (c - holes[other].centre).norm() + 1e-9);
    }
  }
}

TEST(PaperLoadCase, RefinesTheMeshAtTheLoadedHolesOnly) {
  DesignConfig config = tiny_config(0.5);
  const DesignResult design = run_design(cylinder_scan(), config);
  ASSERT_TRUE(design.pattern);
  const std::vector<std::array<int, 3>> tris(design.fea_model.mesh.triangles.begin(),
                                             design.fea_model.mesh.triangles.end());
  config.fea.refine_surface = true;
  EXPECT_EQ(design_analysis_spec(config, design).round_holes.size(), design.pattern->holes.size());
  config.fea.round_holes = false;  // faceted holes: the same loaded area on every mesh
  fem::AnalysisSpec uniform = design_analysis_spec(config, design);
  EXPECT_TRUE(uniform.round_holes.empty());
  uniform.element_nodes = 4;  // the mesh is what is tested: linear elements keep the test fast
  EXPECT_FALSE(uniform.mesh.keep_surface);
  EXPECT_TRUE(uniform.local_size.empty());
  config.fea.hole_edge_mm = 0.8;
  config.fea.safety_factor_basis = fem::SafetyBasis::ball_average;
  fem::AnalysisSpec local = design_analysis_spec(config, design);
  EXPECT_EQ(local.safety_factor_basis, fem::SafetyBasis::ball_average);
  // The band next to the fixed rims left out of the safety factor: three walls by default, or as given.
  EXPECT_DOUBLE_EQ(local.exclude_near_supports_mm, 3 * config.solid.thickness_mm);
  config.fea.exclude_near_supports_mm = 0;
  EXPECT_EQ(design_analysis_spec(config, design).exclude_near_supports_mm, 0.0);
  config.fea.exclude_near_supports_mm = -1;
  local.element_nodes = 4;
  ASSERT_EQ(local.local_size.size(), 1u);
  ASSERT_EQ(local.local_size[0].faces.any.size(), design.load.loaded_holes.size());
  const fem::AnalysisResult a = fem::analyze_surface(design.fea_model.mesh.vertices, tris, uniform);
  const fem::AnalysisResult b = fem::analyze_surface(design.fea_model.mesh.vertices, tris, local);
  // The same rings on a finer mesh: the same area to the ring quadrature's accuracy (kPressureRingSubdivision:
  // about 1 %).
  EXPECT_NEAR(b.governing().loaded_area_mm2, a.governing().loaded_area_mm2, 1e-2 * a.governing().loaded_area_mm2);
  EXPECT_GT(b.solution().dofs, a.solution().dofs);
  // Nodes within the refinement balls: many more; the loaded holes are where the peak stress is.
  auto nodes_near_loaded_holes = [&](const fem::AnalysisResult& r) {
    std::size_t n = 0;
    for (const fem::Vec3& x : r.mesh.nodes)
      for (const fem::Selector& ball : local.local_size[0].faces.any)
        if ((x - ball.point).norm() < ball.radius_mm) {
          ++n;
          break;
        }
    return n;
  };
  EXPECT_GT(nodes_near_loaded_holes(b), 3 * nodes_near_loaded_holes(a));
  EXPECT_LT(b.solution().dofs, 3 * a.solution().dofs);  // the rest stays about as coarse
  // loads.json carries the same spec: it round-trips through the analyze format.
  const std::string text = paper_loads_json(config, design);
  EXPECT_NE(text.find("\"surface\": \"refine\""), std::string::npos);
  EXPECT_NE(text.find("\"local\""), std::string::npos);
  EXPECT_NE(text.find("\"ball_average\""), std::string::npos);
  EXPECT_NEAR(b.min_safety_factor, config.material.yield_mpa / b.max_von_mises_averaged_mpa, 1e-9);
}


TEST(DesignLoadCases, PutRimForcesAndTorquesInTheCastsFrame) {
  // The tiny cylinder (z 5 -> 75, marker at +x) with the clinical preset: the paper's case and six rim cases.
  DesignConfig config = tiny_config(0.5);
  config.load_preset = "clinical";
  const DesignResult design = run_design(cylinder_scan(), config);
  ASSERT_EQ(design.cases.size(), 7u);
  EXPECT_GT(design.rims.axis.z(), 0.99);  // from the first clip plane's rim to the second's
  ASSERT_TRUE(design.rims.toward_marker);
  EXPECT_GT(design.rims.toward_marker->x(), 0.99);
  ASSERT_FALSE(design.rims.proximal_triangles.empty());
  ASSERT_FALSE(design.rims.distal_triangles.empty());
  auto centroid_z = [&](int t) {
    const auto& tri = design.fea_model.mesh.triangles[t];
    return (design.fea_model.mesh.vertices[tri[0]].z() + design.fea_model.mesh.vertices[tri[1]].z() +
            design.fea_model.mesh.vertices[tri[2]].z()) / 3;
  };
  for (int t : design.rims.proximal_triangles) EXPECT_LT(centroid_z(t), 40.0);
  for (int t : design.rims.distal_triangles) EXPECT_GT(centroid_z(t), 40.0);
  fem::AnalysisSpec spec = design_analysis_spec(config, design);
  ASSERT_EQ(spec.cases.size(), 7u);
  EXPECT_EQ(spec.cases[0].kind, "hole_pressure");
  EXPECT_EQ(spec.cases[3].name, "force_across_positive");  // z x x = +y
  EXPECT_GT(spec.cases[3].resultants.at(0).force_n.y(), 399.0);
  spec.element_nodes = 4;  // the cases are what is tested: linear elements keep the test fast
  spec.hot_spot_check = false;
  const fem::AnalysisResult r = fem::analyze_surface(design.fea_model.mesh.vertices, design.fea_model.mesh.triangles, spec);
  EXPECT_EQ(r.factorizations, 1);  // both rims fixed (the paper's) contains the proximal rim fixed
  for (const fem::CaseResult& c : r.cases) {
    EXPECT_LT(c.solution.equilibrium_error + c.solution.moment_equilibrium_error, 1e-8) << c.name;
    if (c.kind == "rim_force") {
      EXPECT_NEAR(c.solution.applied_force.norm(), 400.0, 1e-6) << c.name;
    }
  }
  // The torque about the axis: the moment's axial part about the proximal rim's centroid.
  EXPECT_NEAR(r.cases[5].solution.applied_moment.dot(design.rims.axis), 1000.0, 1e-6);
  EXPECT_NEAR(r.cases[6].solution.applied_moment.dot(design.rims.axis), -1000.0, 1e-6);
  EXPECT_EQ(r.governing().min_safety_factor, r.min_safety_factor);

  LoadCaseParams axial;
  axial.name = "pull";
  axial.kind = find_load_case_kind("rim_force");
  axial.force_n = 10;
  axial.direction_vector = geometry::Vec3(0.1, 0, 1).normalized();
  test::expect_invalid([&] { axial.kind->distal_load(axial, design.rims); }, "within 25 degrees of the cast's axis");
  RimLoads no_marker = design.rims;
  no_marker.toward_marker.reset();
  LoadCaseParams named = design.cases[1].params;
  test::expect_invalid([&] { named.kind->distal_load(named, no_marker); }, "needs a \"marker\"");
}

}  // namespace
}  // namespace orthocast::optimize
