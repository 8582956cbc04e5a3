// The one-call analysis on closed surfaces: supports and loads carried onto the mesh, kept and refined
// surfaces, local sizes, refinement, the stress measures it reports.
#include "fem/analysis.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>

#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

using test::box_surface;
using test::tetgen_params;

// A 20 x 2 x 2 mm bar [0, 20] x [0, 2] x [0, 2], meshed at 1 mm with its surface split, and the plane
// selectors of its end x = 0 (the clamp), end x = 20 (the tip) and top z = 2.
struct Bar {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  AnalysisSpec spec;
  Selector clamp, tip, top;
};

Bar bar() {
  Bar b;
  box_surface(20, 2, 2, b.pts, b.tris);
  b.spec.mesh = tetgen_params(1.0, false);
  b.clamp.kind = b.tip.kind = b.top.kind = Selector::Kind::plane;
  b.clamp.direction = b.tip.direction = Vec3::UnitX();
  b.tip.point = Vec3(20, 0, 0);
  b.top.point = Vec3(0, 0, 2), b.top.direction = Vec3::UnitZ();
  return b;
}

class CompressedBlock : public ::testing::TestWithParam<bool> {};

TEST_P(CompressedBlock, GivesTheUniaxialAnswer) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  AnalysisSpec spec;
  spec.mesh = tetgen_params(GetParam() ? 1.0 : 0.7, GetParam());
  Selector x0, y0, z0, xa;
  x0.kind = y0.kind = z0.kind = xa.kind = Selector::Kind::plane;
  x0.direction = Vec3::UnitX(), y0.direction = Vec3::UnitY(), z0.direction = Vec3::UnitZ();
  xa.point = Vec3(10, 0, 0), xa.direction = Vec3::UnitX();
  spec.cases.emplace_back().roller = {x0, y0, z0};
  spec.cases.back().pressure = {{2.0, xa}};
  spec.probes = {Vec3(5, 2, 1), Vec3(50, 0, 0)};
  const AnalysisResult r = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(r.governing().loaded_area_mm2, 8.0, 1e-9);
  EXPECT_NEAR(r.solution().applied_force.x(), -16.0, 1e-9);
  if (!GetParam()) {
    EXPECT_GT(r.governing().load.pressure.size(), 8u);  // the 8 loaded triangles were split
  }
  EXPECT_NEAR(r.max_von_mises_gauss_mpa, 2.0, 1e-8);
  EXPECT_NEAR(r.min_safety_factor, spec.material.yield_mpa / 2.0, 1e-6);
  const double E = spec.material.E_mpa, nu = spec.material.nu;
  EXPECT_NEAR(r.max_displacement_mm, std::hypot(2.0 * 10 / E, nu * 2.0 * 4 / E, nu * 2.0 * 2 / E), 1e-9);
  ASSERT_EQ(r.governing().probes.size(), 2u);
  EXPECT_TRUE(r.governing().probes[0].inside);
  EXPECT_NEAR(r.governing().probes[0].displacement_mm.x(), -2.0 * 5 / E, 1e-10);
  EXPECT_NEAR(r.governing().probes[0].von_mises_mpa, 2.0, 1e-8);
  EXPECT_FALSE(r.governing().probes[1].inside);
  EXPECT_LT(r.solution().equilibrium_error, 1e-10);
  // Uniform stress: its average over any ball is the same; compliance f.u = F * p L / E.
  EXPECT_NEAR(r.max_von_mises_averaged_mpa, 2.0, 1e-8);
  EXPECT_NEAR(r.solution().compliance_nmm, 16.0 * 2.0 * 10 / E, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(KeptAndRefinedSurface, CompressedBlock, ::testing::Bool());

TEST(Analysis, TheSafetyFactorLeavesOutTheBandNextToTheSupports) {
  // A 20 x 2 x 2 mm cantilever clamped at x = 0 under 0.1 MPa on its top: the bending stress is largest at
  // the clamp, where the clamped face meets the free ones and the elastic stress is singular. Beyond a
  // 6 mm band the peak is the beam's, 6 M / (b h^2) with M = p b (L - x)^2 / 2 at x = 6: 14.7 MPa.
  auto [pts, tris, spec, clamp, tip, top] = bar();
  spec.cases.emplace_back().fixed = {clamp};
  spec.cases.back().pressure = {{0.1, top}};
  spec.safety_factor_basis = SafetyBasis::gauss_peak;
  const AnalysisResult all = analyze_surface(pts, tris, spec);
  EXPECT_DOUBLE_EQ(all.max_von_mises_gauss_away_mpa, all.max_von_mises_gauss_mpa);
  EXPECT_EQ(all.max_von_mises_near_supports_mpa, 0.0);
  EXPECT_NEAR(all.min_safety_factor, spec.material.yield_mpa / all.max_von_mises_gauss_mpa, 1e-12);

  spec.exclude_near_supports_mm = 6.0;
  const AnalysisResult away = analyze_surface(pts, tris, spec);
  const double peak = all.max_von_mises_gauss_mpa;  // the same mesh and solution, up to summation order
  EXPECT_NEAR(away.max_von_mises_gauss_mpa, peak, 1e-9 * peak);
  EXPECT_NEAR(away.max_von_mises_near_supports_mpa, peak, 1e-9 * peak);
  EXPECT_LT(away.max_von_mises_gauss_at.x(), 1.0);  // the overall peak: at the clamp
  EXPECT_GE(away.max_von_mises_gauss_away_at.x(), 6.0);
  const double beam = 6 * (0.1 * 2 * 14 * 14 / 2) / (2 * 2 * 2);
  EXPECT_GT(away.max_von_mises_gauss_away_mpa, 0.7 * beam);
  EXPECT_LT(away.max_von_mises_gauss_away_mpa, 1.05 * beam);
  EXPECT_NEAR(away.min_safety_factor, spec.material.yield_mpa / away.max_von_mises_gauss_away_mpa, 1e-12);
  EXPECT_LE(away.max_von_mises_averaged_away_mpa, away.max_von_mises_averaged_mpa);
  EXPECT_GE(away.max_von_mises_averaged_away_at.x(), 6.0);
  // The nodal peak beyond the band is the surface value the beam formula gives at x = 6 (the Gauss points
  // lie inside, where the bending stress is lower).
  EXPECT_GE(away.max_von_mises_nodal_away_at.x(), 6.0);
  EXPECT_GT(away.max_von_mises_nodal_away_mpa, away.max_von_mises_gauss_away_mpa);
  EXPECT_NEAR(away.max_von_mises_nodal_away_mpa, beam, 0.02 * beam);  // 14.72 vs 14.70; Gauss 14.56
  spec.safety_factor_basis = SafetyBasis::nodal_peak;
  const AnalysisResult nodal = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(nodal.min_safety_factor, spec.material.yield_mpa / nodal.max_von_mises_nodal_away_mpa, 1e-12);

  spec.exclude_near_supports_mm = -1;
  EXPECT_THROW(analyze_surface(pts, tris, spec), std::invalid_argument);
}

TEST(Analysis, LocalSizesOnAKeptSurfaceSplitOnlyTheirFaces) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  AnalysisSpec spec;
  spec.element_nodes = 4;
  Selector x0, xa;
  x0.kind = xa.kind = Selector::Kind::plane;
  x0.direction = xa.direction = Vec3::UnitX();
  xa.point = Vec3(10, 0, 0);
  spec.cases.emplace_back().fixed = {x0};
  spec.cases.back().pressure = {{1.0, xa}};
  spec.local_size = {{x0, 0.3}};
  const AnalysisResult r = analyze_surface(pts, tris, spec);
  EXPECT_EQ(r.governing().load.pressure.size(), 8u);  // the loaded end's 8 triangles kept
  std::size_t on_x0 = 0;
  for (const BoundaryFace& f : r.surface)
    on_x0 += std::abs(r.mesh.nodes[f.nodes[0]].x()) + std::abs(r.mesh.nodes[f.nodes[1]].x()) +
                 std::abs(r.mesh.nodes[f.nodes[2]].x()) <
             1e-12;
  EXPECT_GT(on_x0, 8u * 16);  // the fixed end split to 0.3 mm
  EXPECT_NEAR(r.governing().loaded_area_mm2, 8.0, 1e-9);
}

TEST(Analysis, UniformRefinementKeepsTheGeometryAndTheLoad) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  const TetgenResult coarse = tetrahedralize(pts, tris, tetgen_params(1.0));
  ASSERT_EQ(coarse.status, TetgenStatus::ok);
  const RefinedTets fine = refine_uniformly(coarse.nodes, coarse.tets);
  EXPECT_EQ(fine.tets.size(), 8 * coarse.tets.size());
  EXPECT_NEAR(mesh_volume(make_linear(fine.nodes, fine.tets)), 80.0, 1e-9);
  EXPECT_EQ(boundary_faces(make_linear(fine.nodes, fine.tets)).size(), 4 * tris.size());

  AnalysisSpec spec;
  Selector fixed, end;
  fixed.kind = end.kind = Selector::Kind::plane;
  fixed.direction = Vec3::UnitX();
  end.point = Vec3(10, 0, 0), end.direction = Vec3::UnitX();
  spec.cases.emplace_back().fixed = {fixed};
  spec.cases.back().pressure = {{1.0, end}};
  const AnalysisResult r0 = analyze_surface(pts, tris, spec);
  spec.mesh.refine_levels = 1;
  const AnalysisResult r1 = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(r1.governing().loaded_area_mm2, r0.governing().loaded_area_mm2, 1e-12);
  EXPECT_NEAR(r1.solution().applied_force.x(), r0.solution().applied_force.x(), 1e-9);
  EXPECT_GT(r1.solution().dofs, 4 * r0.solution().dofs);
  EXPECT_GE(r1.max_displacement_mm, r0.max_displacement_mm * (1 - 1e-9));  // a finer mesh is not stiffer
  EXPECT_GE(r1.solution().compliance_nmm, r0.solution().compliance_nmm * (1 - 1e-12));  // nested spaces: monotone
}

TEST(Analysis, ASelectorThatSelectsNothingIsNamed) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  AnalysisSpec spec;
  Selector fixed, miss;
  fixed.kind = Selector::Kind::plane, fixed.direction = Vec3::UnitX();
  miss.kind = Selector::Kind::sphere, miss.point = Vec3(100, 100, 100), miss.radius_mm = 1,
  miss.label = "pressure[0].faces";
  spec.cases.emplace_back().fixed = {fixed};
  spec.cases.back().pressure = {{1.0, miss}};
  try {
    analyze_surface(pts, tris, spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'pressure[0].faces' selects no triangle"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace orthocast::fem

namespace orthocast::fem {
namespace {

// A ring pressure (the paper's "area near a hole") on the top of a block: the loaded area and the force
// are the ring's, pi (R^2 - r^2) p, whatever the mesh; a whole-face pressure would load the faces' area.
TEST(RingPressure, LoadsTheRingsAreaOnEveryMesh) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  test::box_surface(12, 12, 2, pts, tris);
  Selector bottom, top;
  bottom.kind = top.kind = Selector::Kind::plane;
  bottom.direction = top.direction = Vec3::UnitZ();
  top.point = Vec3(0, 0, 2);
  PressureRing ring;
  ring.centre = Vec3(6, 6, 0);
  ring.axis = Vec3::UnitZ();
  ring.inner_radius_mm = 1.5, ring.outer_radius_mm = 3.0;
  ring.along_min_mm = 1.5, ring.along_max_mm = 2.5;
  const double exact = M_PI * (3.0 * 3.0 - 1.5 * 1.5);
  std::vector<double> displacement;
  for (double edge : {1.2, 0.6}) {
    AnalysisSpec spec;
    spec.mesh.max_edge_mm = edge;
    spec.mesh.keep_surface = false;
    spec.cases.emplace_back().fixed = {bottom};
    spec.cases.back().pressure = {{3.0, top, {ring}}};
    const AnalysisResult r = analyze_surface(pts, tris, spec);
    EXPECT_NEAR(r.governing().loaded_area_mm2, exact, 0.01 * exact) << edge;
    EXPECT_NEAR(r.solution().applied_force.z(), -3.0 * r.governing().loaded_area_mm2, 1e-9 * exact) << edge;
    EXPECT_NEAR(r.solution().applied_force.x(), 0.0, 1e-9);
    EXPECT_LT(r.solution().equilibrium_error, 1e-9);
    displacement.push_back(r.max_displacement_mm);
  }
  // The two meshes carry the same load: their answers differ by the discretisation only.
  EXPECT_NEAR(displacement[1], displacement[0], 0.02 * displacement[0]);
}


TEST(Analysis, SolvesNamedCasesTogetherAndReportsTheirEnvelope) {
  // A 20 x 2 x 2 mm bar: clamped at x = 0 under a tip force and a tip torque on x = 20, and clamped at both
  // ends under a pressure on top. One mesh, one factorization (the supports nest).
  auto [pts, tris, spec, clamp, tip, top] = bar();
  LoadCaseSpec both{"pressed", "hole_pressure", {clamp, tip}, {}, {{0.5, top}}, {}};
  LoadCaseSpec force{"bent", "rim_force", {clamp}, {}, {}, {{tip, Vec3(0, 0, -2), 0, Vec3::UnitX()}}};
  LoadCaseSpec torque{"twisted", "rim_torque", {clamp}, {}, {}, {{tip, Vec3::Zero(), 20, Vec3::UnitX()}}};
  spec.cases = {both, force, torque};
  const AnalysisResult r = analyze_surface(pts, tris, spec);
  ASSERT_EQ(r.cases.size(), 3u);
  EXPECT_EQ(r.factorizations, 1);
  EXPECT_EQ(r.cases[1].name, "bent");
  EXPECT_NEAR(r.cases[1].solution.applied_force.z(), -2.0, 1e-9);
  // About the clamp's centroid (0, 1, 1): the tip force's moment is r x F = (20, 0, 0) x (0, 0, -2).
  EXPECT_NEAR(r.cases[1].solution.applied_moment.y(), 40.0, 1e-9);
  EXPECT_NEAR(r.cases[2].solution.applied_moment.x(), 20.0, 1e-9);
  EXPECT_LT(r.cases[2].solution.applied_force.norm(), 1e-9);
  double worst = 0, lowest = 1e9;
  for (const CaseResult& c : r.cases) {
    EXPECT_LT(c.solution.equilibrium_error + c.solution.moment_equilibrium_error, 1e-9) << c.name;
    worst = std::max(worst, c.max_von_mises_nodal_mpa);
    lowest = std::min(lowest, c.min_safety_factor);
  }
  EXPECT_EQ(r.max_von_mises_nodal_mpa, worst);
  EXPECT_EQ(r.min_safety_factor, lowest);
  EXPECT_EQ(r.governing().min_safety_factor, lowest);
  // The same case alone gives the same answer.
  spec.cases = {force};
  const AnalysisResult alone = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(alone.max_displacement_mm, r.cases[1].max_displacement_mm, 1e-9 * alone.max_displacement_mm);
  spec.cases = {{"idle", "custom", {clamp}, {}, {}, {}}};
  EXPECT_THROW(analyze_surface(pts, tris, spec), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::fem
