// TetGen wrapper and the one-call analysis on closed surfaces.
#include "fem/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace orthocast::fem {
namespace {

// A closed, outward box surface [0,a]x[0,b]x[0,c] with each face split into 2 x 2 quads.
void box_surface(double a, double b, double c, std::vector<Vec3>& pts, std::vector<std::array<int, 3>>& tris) {
  pts.clear();
  tris.clear();
  const int n = 2;
  auto grid = [&](const Vec3& o, const Vec3& u, const Vec3& v) {
    const int base = static_cast<int>(pts.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) pts.push_back(o + u * (double(i) / n) + v * (double(j) / n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int p = base + j * (n + 1) + i;
        tris.push_back({p, p + 1, p + n + 2});
        tris.push_back({p, p + n + 2, p + n + 1});
      }
  };
  const Vec3 X(a, 0, 0), Y(0, b, 0), Z(0, 0, c), O = Vec3::Zero();
  grid(O, Y, X);      // z = 0, normal -z
  grid(Z, X, Y);      // z = c, normal +z
  grid(O, X, Z);      // y = 0, normal -y
  grid(Y, Z, X);      // y = b, normal +y
  grid(O, Z, Y);      // x = 0, normal -x
  grid(X, Y, Z);      // x = a, normal +x
  // Merge the duplicated edge points so that the surface is closed.
  std::vector<int> remap(pts.size());
  std::vector<Vec3> unique;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int found = -1;
    for (std::size_t k = 0; k < unique.size() && found < 0; ++k)
      if ((unique[k] - pts[i]).norm() < 1e-12) found = static_cast<int>(k);
    if (found < 0) found = static_cast<int>(unique.size()), unique.push_back(pts[i]);
    remap[i] = found;
  }
  for (auto& t : tris)
    for (int& v : t) v = remap[v];
  pts = unique;
}

TEST(Tetgen, MeshesABoxKeepingItsSurface) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  const TetgenResult r = tetrahedralize(pts, tris, {1.0, 1.414, true});
  ASSERT_EQ(r.status, TetgenStatus::ok) << r.message;
  EXPECT_EQ(r.surface.size(), tris.size());  // -Y: every input triangle kept, none split
  for (int s : r.surface_source) EXPECT_TRUE(s >= 0 && s < static_cast<int>(tris.size()));
  const TetMesh m = make_quadratic(r.nodes, r.tets);
  EXPECT_NEAR(mesh_volume(m), 80.0, 1e-9);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(r.nodes[i], pts[i]);  // input points keep their index
  for (const auto& t : r.tets) {  // every tet has a positive volume
    const Vec3 &a = r.nodes[t[0]], &b = r.nodes[t[1]], &c = r.nodes[t[2]], &d = r.nodes[t[3]];
    EXPECT_GT(std::abs((b - a).dot((c - a).cross(d - a))), 1e-12);
  }
}

TEST(Tetgen, AnOpenSurfaceFailsWithoutCrashingTheCaller) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  tris.resize(tris.size() - 8);  // remove one face of the box
  const TetgenResult r = tetrahedralize(pts, tris, {1.0, 1.414, true});
  EXPECT_NE(r.status, TetgenStatus::ok);
  EXPECT_FALSE(r.message.empty());
}

TEST(Analysis, CompressedBlockGivesTheUniaxialAnswer) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  AnalysisSpec spec;
  spec.mesh.max_edge_mm = 1.0;
  Selector x0, y0, z0, xa;
  x0.kind = y0.kind = z0.kind = xa.kind = Selector::Kind::plane;
  x0.direction = Vec3::UnitX(), y0.direction = Vec3::UnitY(), z0.direction = Vec3::UnitZ();
  xa.point = Vec3(10, 0, 0), xa.direction = Vec3::UnitX();
  spec.roller = {x0, y0, z0};
  spec.pressure = {{2.0, xa}};
  spec.probes = {Vec3(5, 2, 1), Vec3(50, 0, 0)};
  const AnalysisResult r = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(r.loaded_area_mm2, 8.0, 1e-9);
  EXPECT_NEAR(r.solution.applied_force.x(), -16.0, 1e-9);
  EXPECT_NEAR(r.max_von_mises_gauss_mpa, 2.0, 1e-8);
  EXPECT_NEAR(r.min_safety_factor, spec.material.yield_mpa / 2.0, 1e-6);
  const double E = spec.material.E_mpa, nu = spec.material.nu;
  EXPECT_NEAR(r.max_displacement_mm, std::hypot(2.0 * 10 / E, nu * 2.0 * 4 / E, nu * 2.0 * 2 / E), 1e-9);
  ASSERT_EQ(r.probes.size(), 2u);
  EXPECT_TRUE(r.probes[0].inside);
  EXPECT_NEAR(r.probes[0].displacement_mm.x(), -2.0 * 5 / E, 1e-10);
  EXPECT_NEAR(r.probes[0].von_mises_mpa, 2.0, 1e-8);
  EXPECT_FALSE(r.probes[1].inside);
  EXPECT_LT(r.solution.equilibrium_error, 1e-10);
}

TEST(Analysis, UniformRefinementKeepsTheGeometryAndTheLoad) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  const TetgenResult coarse = tetrahedralize(pts, tris, {1.0, 1.414, true});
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
  spec.fixed = {fixed};
  spec.pressure = {{1.0, end}};
  const AnalysisResult r0 = analyze_surface(pts, tris, spec);
  spec.mesh.refine_levels = 1;
  const AnalysisResult r1 = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(r1.loaded_area_mm2, r0.loaded_area_mm2, 1e-12);
  EXPECT_NEAR(r1.solution.applied_force.x(), r0.solution.applied_force.x(), 1e-9);
  EXPECT_GT(r1.solution.dofs, 4 * r0.solution.dofs);
  EXPECT_GE(r1.max_displacement_mm, r0.max_displacement_mm * (1 - 1e-9));  // a finer mesh is not stiffer
}

TEST(Analysis, ASelectorThatSelectsNothingIsNamed) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  AnalysisSpec spec;
  Selector fixed, miss;
  fixed.kind = Selector::Kind::plane, fixed.direction = Vec3::UnitX();
  miss.kind = Selector::Kind::sphere, miss.point = Vec3(100, 100, 100), miss.radius_mm = 1, miss.label = "pressure[0].faces";
  spec.fixed = {fixed};
  spec.pressure = {{1.0, miss}};
  try {
    analyze_surface(pts, tris, spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'pressure[0].faces' selects no triangle"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orthocast::fem
