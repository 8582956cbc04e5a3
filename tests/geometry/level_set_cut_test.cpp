// The level-set boolean: a ball cut out of a flat sheet leaves a round hole of the right area.
#include "geometry/level_set_cut.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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

// f at the corners of the cut's boundary off the sheet's own border (the sheet of sheet(20, n)).
template <class F>
std::vector<double> f_at_cut_corners(const SurfaceMesh& cut, const F& f) {
  std::vector<double> values;
  for (const std::vector<int>& loop : boundary_loops(cut))
    for (int v : loop)
      if (std::abs(cut.vertices[v].x()) < 9.99 && std::abs(cut.vertices[v].y()) < 9.99)
        values.push_back(f(cut.vertices[v]));
  return values;
}

// The signed distance of a straight slot across the sheet: half_width either side of the line at `shift` along
// `across` (a unit vector in the sheet), the opening gap's shape where its path is straight.
auto slot(const Vec3& across, double shift, double half_width) {
  return [=](const Vec3& x) { return std::abs(across.dot(x) - shift) - half_width; };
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
  const auto strip = slot(Vec3::UnitX(), 1.25, 0.5);
  for (const Vec3& v : s.vertices) ASSERT_GT(strip(v), 0.0);
  const SurfaceMesh cut = cut_where_negative(s, strip, 1e-9);
  int components = 0;
  triangle_components(cut, &components);
  EXPECT_EQ(components, 2);
  EXPECT_NEAR(surface_area(cut), 400 - 20, 1.0);  // the slot's area removed (to the triangles' linear cut)
  EXPECT_EQ(edge_topology(cut).non_manifold_edges, 0u);
  EXPECT_EQ(edge_topology(cut).misoriented_edges, 0u);
}

TEST(LevelSetCut, AnEdgeAcrossALigamentBetweenTwoBallsGetsItsCornerOnABallNotInTheLigament) {
  // Two 3 mm balls 7 mm apart (a 1 mm ligament) on a sheet of 2.5 mm triangles: edges run from inside one
  // ball across the ligament to just outside the other, where the min of the two distances is not convex
  // and interpolating the end values would put the hole's corner in the ligament (a notch).
  const SurfaceMesh s = sheet(20, 8);
  const double r = 3.0;
  double worst = 0;  // the largest |f| at a hole corner
  for (double shift = 0; shift < 2.5; shift += 0.25) {
    const Vec3 c1(-3.5 + shift, 0.3 * shift, 0), c2(3.5 + shift, 0.3 * shift, 0);
    const auto balls = [&](const Vec3& x) { return std::min((x - c1).norm(), (x - c2).norm()) - r; };
    const SurfaceMesh cut = cut_where_negative(s, balls, 1e-9);
    for (double f : f_at_cut_corners(cut, balls)) worst = std::max(worst, std::abs(f));
    EXPECT_EQ(edge_topology(cut).non_manifold_edges, 0u);
  }
  // No hole corner in the ligament's material (nor inside a ball): each is on a ball's circle.
  EXPECT_LT(worst, 1e-6);
}

TEST(LevelSetCut, ASlotNarrowerThanTheEdgesKeepsItsFullWidth) {
  // A 1.1 mm slot (the sweep's narrowest opening gaps) slanted across a sheet of 2.5 mm triangles: an edge
  // from just inside one side of the slot to well beyond the other interpolates its end values to a point
  // deep inside the slot (f is V-shaped along it), so the cut's edge would stand into the slot and narrow it.
  const SurfaceMesh s = sheet(20, 8);
  double deepest = 0;  // the most negative f at a corner of the slot's edges
  for (double shift = 0; shift < 2.5; shift += 0.25) {
    const auto f = slot(Vec3(1, 0.35, 0).normalized(), shift, 0.55);
    const SurfaceMesh cut = cut_where_negative(s, f, 1e-9);
    for (double corner : f_at_cut_corners(cut, f)) deepest = std::min(deepest, corner);
    EXPECT_EQ(edge_topology(cut).non_manifold_edges, 0u);
  }
  // Every corner on the slot's edge lines: the slot keeps its width.
  EXPECT_GT(deepest, -1e-6);
}

TEST(LevelSetCut, ASlantedSlotNarrowerThanTheEdgesCutsTheSheetInTwoWhereverItLies) {
  // The same 1.1 mm slot, placed at every offset and at several slants: wherever an edge runs from one side
  // of it to the other with both ends outside, the edge must be split inside the slot, or it bridges it.
  const SurfaceMesh s = sheet(20, 8);
  for (double slant : {0.0, 0.2, 0.35, 0.6, 1.0})
    for (double shift = 0; shift < 2.5; shift += 0.125) {
      int components = 0;
      triangle_components(cut_where_negative(s, slot(Vec3(1, slant, 0).normalized(), shift, 0.55), 1e-9),
                          &components);
      EXPECT_EQ(components, 2) << "slant " << slant << ", shift " << shift;
    }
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
