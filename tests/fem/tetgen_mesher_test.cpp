// TetGen wrapper: meshes that keep or split the surface, the sizing field, the in-plane split, failures.
#include "fem/tetgen_mesher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

using test::box_surface;

double area(const std::vector<Vec3>& x, const std::array<int, 3>& t) {
  return triangle_area(x[t[0]], x[t[1]], x[t[2]]);
}

TetgenParams tetgen_params(double max_edge_mm, bool keep_surface = true) {
  TetgenParams p;
  p.max_edge_mm = max_edge_mm;
  p.keep_surface = keep_surface;
  return p;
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
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_EQ(r.nodes[i], pts[i]);  // input points keep their index
  for (const auto& t : r.tets) {    // every tet has a positive volume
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
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (r.nodes[r.surface[f][k]] - r.nodes[r.surface[f][(k + 1) % 3]]).norm());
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
    return std::count_if(r.nodes.begin(), r.nodes.end(),
                         [&](const Vec3& p) { return p.x() >= x0 && p.x() <= x1; });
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
// surface kept (-Y) and with TetGen splitting it (the load then sits on the pieces of the selected
// triangles).
}  // namespace
}  // namespace orthocast::fem
