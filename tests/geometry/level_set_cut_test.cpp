// The level-set boolean: a ball cut out of a flat sheet leaves a round hole of the right area.
#include "geometry/level_set_cut.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

SurfaceMesh sheet(double size, int n) {
  SurfaceMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(size * i / n - size / 2, size * j / n - size / 2, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.triangles.push_back({a, a + 1, a + n + 2});
      m.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  return m;
}

TEST(LevelSetCut, BallLeavesARoundHoleOfTheRightArea) {
  const SurfaceMesh s = sheet(20, 40);
  const double r = 3.0;
  const SurfaceMesh cut = cut_where_negative(
      s, [&](const Vec3& x) { return x.norm() - r; }, 0.05);
  EXPECT_NEAR(surface_area(cut), 400 - M_PI * r * r, 0.02 * M_PI * r * r);
  const auto loops = boundary_loops(cut);
  ASSERT_EQ(loops.size(), 2u);                                          // the sheet's border and the hole
  for (int v : loops[1]) EXPECT_NEAR(cut.vertices[v].norm(), r, 0.05);  // on the circle (within the snap)
  EXPECT_EQ(edge_topology(cut).non_manifold_edges, 0u);
  EXPECT_EQ(edge_topology(cut).misoriented_edges, 0u);
}

TEST(LevelSetCut, AStripNarrowerThanTheEdgesStillCutsTheSheetInTwo) {
  // A 1 mm slot across a sheet of 2.5 mm triangles, placed between two columns of vertices: every vertex
  // is outside it, so only the split of the edges it crosses unseen can cut the sheet apart.
  const SurfaceMesh s = sheet(20, 8);
  const auto slot = [](const Vec3& x) { return std::abs(x.x() - 1.25) - 0.5; };
  for (const Vec3& v : s.vertices) ASSERT_GT(slot(v), 0.0);
  const SurfaceMesh cut = cut_where_negative(s, slot, 1e-9);
  int components = 0;
  triangle_components(cut, &components);
  EXPECT_EQ(components, 2);
  EXPECT_NEAR(surface_area(cut), 400 - 20, 1.0);  // the slot's area removed (to the triangles' linear cut)
  EXPECT_EQ(edge_topology(cut).non_manifold_edges, 0u);
  EXPECT_EQ(edge_topology(cut).misoriented_edges, 0u);
}

TEST(LevelSetCut, NothingNegativeKeepsTheMeshAndAllNegativeRemovesIt) {
  const SurfaceMesh s = sheet(10, 5);
  EXPECT_EQ(cut_where_negative(
                s, [](const Vec3&) { return 1.0; }, 0.0)
                .triangles.size(),
            s.triangles.size());
  EXPECT_TRUE(cut_where_negative(
                  s, [](const Vec3&) { return -1.0; }, 0.0)
                  .triangles.empty());
}

}  // namespace
}  // namespace orthocast::geometry
