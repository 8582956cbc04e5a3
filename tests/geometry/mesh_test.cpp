#include "geometry/mesh.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(Mesh, OpenCylinderHasTwoBoundaryLoops) {
  const SurfaceMesh tube = test::open_cylinder(10, 30, 24, 6);
  const auto loops = boundary_loops(tube);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].size(), 24u);
  EXPECT_EQ(loops[1].size(), 24u);
  const EdgeTopology topo = edge_topology(tube);
  EXPECT_EQ(topo.boundary_edges, 48u);
  EXPECT_EQ(topo.non_manifold_edges, 0u);
  EXPECT_EQ(topo.misoriented_edges, 0u);
}

TEST(Mesh, BoxIsClosedWithExactVolumeAndArea) {
  const SurfaceMesh b = test::box(2, 3, 4);
  EXPECT_TRUE(edge_topology(b).closed_manifold());
  EXPECT_TRUE(boundary_loops(b).empty());
  EXPECT_NEAR(signed_volume(b), 24.0, 1e-12);
  EXPECT_NEAR(surface_area(b), 2 * (6 + 8 + 12), 1e-12);
  SurfaceMesh flipped = b;
  reverse_orientation(flipped);
  EXPECT_NEAR(signed_volume(flipped), -24.0, 1e-12);
  EXPECT_EQ(edge_topology(flipped).misoriented_edges, 0u);
}

TEST(Mesh, CappingClosesTheTubeAndGivesCylinderVolume) {
  SurfaceMesh tube = test::open_cylinder(10, 30, 64, 6, 0.0);
  const auto centres = cap_boundary_loops(tube);
  ASSERT_EQ(centres.size(), 2u);
  EXPECT_TRUE(edge_topology(tube).closed_manifold());
  // Rows are staggered, so the side facets cut slightly inside the circle: within 0.5 % of pi r^2 L.
  EXPECT_NEAR(signed_volume(tube), M_PI * 100 * 30, 0.005 * M_PI * 100 * 30);
}

TEST(Mesh, ComponentsAndExtraction) {
  SurfaceMesh two = test::box(1, 1, 1);
  const SurfaceMesh other = test::transformed(test::box(1, 1, 1), test::some_rigid_motion());
  const int offset = static_cast<int>(two.vertices.size());
  for (const Vec3& v : other.vertices) two.vertices.push_back(v);
  for (Triangle t : other.triangles) two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  int n = 0;
  const auto labels = triangle_components(two, &n);
  EXPECT_EQ(n, 2);
  std::vector<bool> keep(labels.size());
  for (std::size_t f = 0; f < labels.size(); ++f) keep[f] = labels[f] == 1;
  const SurfaceMesh second = extract_triangles(two, keep);
  EXPECT_EQ(second.vertices.size(), 8u);
  EXPECT_NEAR(signed_volume(second), 1.0, 1e-9);
}

TEST(Mesh, NonManifoldEdgeIsCounted) {
  SurfaceMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // edge 0-1 in three triangles
  EXPECT_EQ(edge_topology(m).non_manifold_edges, 1u);
}

TEST(Mesh, FitPlaneRecoversTiltedPlane) {
  std::vector<Vec3> pts;
  const Vec3 n = Vec3(1, 2, 2).normalized();
  const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
  for (int i = 0; i < 20; ++i) pts.push_back(Vec3(5, 5, 5) + std::cos(i) * 3 * u + std::sin(i * 1.3) * 4 * w);
  const Plane p = fit_plane(pts);
  EXPECT_NEAR(std::abs(p.normal.dot(n)), 1.0, 1e-12);
}

}  // namespace
}  // namespace orthocast::geometry
