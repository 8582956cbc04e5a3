// TetGen wrapper and the one-call analysis on closed surfaces.
#include "fem/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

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

TetgenParams tetgen_params(double max_edge_mm, bool keep_surface = true) {
  TetgenParams p;
  p.max_edge_mm = max_edge_mm;
  p.keep_surface = keep_surface;
  return p;
}

double area(const std::vector<Vec3>& x, const std::array<int, 3>& t) {
  return 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
}

TEST(Tetgen, MeshesABoxKeepingItsSurface) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  const TetgenResult r = tetrahedralize(pts, tris, tetgen_params(1.0));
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

TEST(Tetgen, RefinedSurfaceStaysInItsSourceTriangles) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);  // surface edges up to 5.4 mm
  const TetgenResult r = tetrahedralize(pts, tris, tetgen_params(0.8, false));
  ASSERT_EQ(r.status, TetgenStatus::ok) << r.message;
  EXPECT_EQ(r.switches.find('Y'), std::string::npos);
  EXPECT_GT(r.surface.size(), 10 * tris.size());
  EXPECT_NEAR(mesh_volume(make_linear(r.nodes, r.tets)), 80.0, 1e-9);  // the same polyhedron
  // Every boundary face lies in the plane of its source triangle, and the pieces tile it exactly.
  std::vector<double> covered(tris.size(), 0.0);
  double longest = 0;
  for (std::size_t f = 0; f < r.surface.size(); ++f) {
    const int t = r.surface_source[f];
    ASSERT_TRUE(t >= 0 && t < static_cast<int>(tris.size()));
    const Vec3 n = (pts[tris[t][1]] - pts[tris[t][0]]).cross(pts[tris[t][2]] - pts[tris[t][0]]).normalized();
    for (int v : r.surface[f]) EXPECT_NEAR(n.dot(r.nodes[v] - pts[tris[t][0]]), 0.0, 1e-9);
    covered[t] += area(r.nodes, r.surface[f]);
    for (int k = 0; k < 3; ++k) longest = std::max(longest, (r.nodes[r.surface[f][k]] - r.nodes[r.surface[f][(k + 1) % 3]]).norm());
  }
  for (std::size_t t = 0; t < tris.size(); ++t) EXPECT_NEAR(covered[t], area(pts, tris[t]), 1e-9);
  EXPECT_LT(longest, 2.0);  // the 5.4 mm input edges were split
}

double mean_tet_edge(const TetgenResult& r) {
  double sum = 0;
  for (const auto& t : r.tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) sum += (r.nodes[t[i]] - r.nodes[t[j]]).norm();
  return sum / (6.0 * r.tets.size());
}

TEST(Tetgen, ASizingFieldSetsTheEdgeLengthAndRefinesWhereAsked) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  TetgenParams uniform = tetgen_params(1.5, false), local = uniform;
  uniform.point_edge_mm.assign(pts.size(), 1.5);
  local.point_edge_mm = uniform.point_edge_mm;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].x() > 9.99) local.point_edge_mm[i] = 0.3;  // fine at the x = 10 end only
  const TetgenResult a = tetrahedralize(pts, tris, uniform), b = tetrahedralize(pts, tris, local);
  ASSERT_EQ(a.status, TetgenStatus::ok) << a.message;
  ASSERT_EQ(b.status, TetgenStatus::ok) << b.message;
  EXPECT_NE(b.switches.find('m'), std::string::npos);
  // The sizing field is met on average (a bare volume bound -a gives edges about half its regular-tet edge).
  EXPECT_NEAR(mean_tet_edge(a), 1.5, 0.3);
  auto nodes_near = [](const TetgenResult& r, double x0, double x1) {
    return std::count_if(r.nodes.begin(), r.nodes.end(), [&](const Vec3& p) { return p.x() >= x0 && p.x() <= x1; });
  };
  // 0.3 mm on the 4 x 2 mm end face: ~(4/0.3)(2/0.3) nodes there, against a handful at 1.5 mm.
  EXPECT_GT(nodes_near(b, 9.999, 10.0), 60);
  EXPECT_GT(nodes_near(b, 9.999, 10.0), 5 * nodes_near(a, 9.999, 10.0));
  EXPECT_LT(nodes_near(b, 0.0, 3.0), 2 * nodes_near(a, 0.0, 3.0) + 10);  // about as coarse far from it
  TetgenParams bad = local;
  bad.point_edge_mm.pop_back();
  EXPECT_EQ(tetrahedralize(pts, tris, bad).status, TetgenStatus::failed);
}

TEST(Tetgen, SplitSurfaceMeetsTheSizesConformingAndInPlane) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  std::vector<double> size(pts.size(), 10.0);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].x() > 9.99) size[i] = 0.4;  // fine at x = 10 only
  const SplitSurface s = split_surface_to_size(pts, tris, size);
  ASSERT_EQ(s.triangles.size(), s.source.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(s.points[i], pts[i]);
  // Conforming and closed: every edge is shared by exactly two triangles, in opposite directions.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u) << "open edge";
  }
  // Each piece lies in its source triangle's plane and the pieces tile it; the sizes are met.
  std::vector<double> covered(tris.size(), 0.0);
  double longest_at_end = 0;
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    const auto& src = tris[s.source[i]];
    const Vec3 n = (pts[src[1]] - pts[src[0]]).cross(pts[src[2]] - pts[src[0]]).normalized();
    for (int v : s.triangles[i]) EXPECT_NEAR(n.dot(s.points[v] - pts[src[0]]), 0.0, 1e-12);
    covered[s.source[i]] += area(s.points, s.triangles[i]);
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = s.points[s.triangles[i][k]], &b = s.points[s.triangles[i][(k + 1) % 3]];
      if (a.x() > 9.99 && b.x() > 9.99) longest_at_end = std::max(longest_at_end, (a - b).norm());
    }
  }
  for (std::size_t t = 0; t < tris.size(); ++t) EXPECT_NEAR(covered[t], area(pts, tris[t]), 1e-9);
  EXPECT_LE(longest_at_end, 1.1 * 0.4 + 1e-12);
  EXPECT_GT(s.triangles.size(), 4 * tris.size());
  // Far from the fine end nothing needed splitting: the x = 0 face keeps its 8 triangles.
  int at_x0 = 0;
  for (const auto& t : s.triangles)
    if (s.points[t[0]].x() < 1e-9 && s.points[t[1]].x() < 1e-9 && s.points[t[2]].x() < 1e-9) ++at_x0;
  EXPECT_EQ(at_x0, 8);
}

TEST(Tetgen, AnOpenSurfaceFailsWithoutCrashingTheCaller) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  tris.resize(tris.size() - 8);  // remove one face of the box
  const TetgenResult r = tetrahedralize(pts, tris, tetgen_params(1.0));
  EXPECT_NE(r.status, TetgenStatus::ok);
  EXPECT_FALSE(r.message.empty());
}

// Rollers on three faces, pressure on the fourth: uniform uniaxial stress, exact for any mesh. With the
// surface kept (-Y) and with TetGen splitting it (the load then sits on the pieces of the selected triangles).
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
  spec.roller = {x0, y0, z0};
  spec.pressure = {{2.0, xa}};
  spec.probes = {Vec3(5, 2, 1), Vec3(50, 0, 0)};
  const AnalysisResult r = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(r.loaded_area_mm2, 8.0, 1e-9);
  EXPECT_NEAR(r.solution.applied_force.x(), -16.0, 1e-9);
  if (!GetParam()) {
    EXPECT_GT(r.load.pressure.size(), 8u);  // the 8 loaded triangles were split
  }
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
  // Uniform stress: its average over any ball is the same; compliance f.u = F * p L / E.
  EXPECT_NEAR(r.max_von_mises_averaged_mpa, 2.0, 1e-8);
  EXPECT_NEAR(r.solution.compliance_nmm, 16.0 * 2.0 * 10 / E, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(KeptAndRefinedSurface, CompressedBlock, ::testing::Bool());

TEST(Analysis, LocalSizesNeedARefinedSurface) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 4, 2, pts, tris);
  AnalysisSpec spec;
  Selector x0;
  x0.kind = Selector::Kind::plane, x0.direction = Vec3::UnitX();
  spec.fixed = {x0};
  spec.local_size = {{x0, 0.3}};
  EXPECT_THROW(analyze_surface(pts, tris, spec), std::invalid_argument);
}

TEST(Analysis, AveragedStressLiesBetweenTheMeanAndThePeak) {
  // Cantilever: the stress varies, so the ball average is below the pointwise peak; a tiny ball holds
  // only the point itself and gives the peak back.
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(10, 2, 2, pts, tris);
  AnalysisSpec spec;
  spec.mesh = tetgen_params(0.8, false);
  Selector fixed, top;
  fixed.kind = Selector::Kind::plane, fixed.direction = Vec3::UnitX();
  top.kind = Selector::Kind::plane, top.point = Vec3(0, 0, 2), top.direction = Vec3::UnitZ();
  spec.fixed = {fixed};
  spec.pressure = {{0.1, top}};
  spec.stress_average_radius_mm = 0.5;
  const AnalysisResult r = analyze_surface(pts, tris, spec);
  EXPECT_LT(r.max_von_mises_averaged_mpa, r.max_von_mises_gauss_mpa);
  double mean = 0, volume = 0;
  for (std::size_t q = 0; q < r.solution.von_mises_gauss.size(); ++q)
    mean += r.solution.von_mises_gauss[q] * r.solution.gauss_volumes[q], volume += r.solution.gauss_volumes[q];
  EXPECT_NEAR(volume, 40.0, 1e-9);
  EXPECT_GT(r.max_von_mises_averaged_mpa, mean / volume);
  EXPECT_LT(r.max_von_mises_averaged_at.x(), 2.0);  // near the clamped end, where the bending moment peaks
  double tiny = 0;
  max_averaged_von_mises(r.solution, 1e-6, &tiny);
  EXPECT_NEAR(tiny, r.max_von_mises_gauss_mpa, 1e-12);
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
  spec.fixed = {fixed};
  spec.pressure = {{1.0, end}};
  const AnalysisResult r0 = analyze_surface(pts, tris, spec);
  spec.mesh.refine_levels = 1;
  const AnalysisResult r1 = analyze_surface(pts, tris, spec);
  EXPECT_NEAR(r1.loaded_area_mm2, r0.loaded_area_mm2, 1e-12);
  EXPECT_NEAR(r1.solution.applied_force.x(), r0.solution.applied_force.x(), 1e-9);
  EXPECT_GT(r1.solution.dofs, 4 * r0.solution.dofs);
  EXPECT_GE(r1.max_displacement_mm, r0.max_displacement_mm * (1 - 1e-9));  // a finer mesh is not stiffer
  EXPECT_GE(r1.solution.compliance_nmm, r0.solution.compliance_nmm * (1 - 1e-12));  // nested spaces: monotone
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
