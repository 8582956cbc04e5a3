// Solid checks: closed, manifold, outward, self-intersections, genus, volume.
#include "geometry/mesh_checks.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(MeshChecks, AClosedBoxIsAValidGenusZeroSolid) {
  const SolidReport r = inspect_solid(test::box(2, 3, 4));
  EXPECT_TRUE(r.valid());
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_NEAR(r.volume_mm3, 24.0, 1e-12);
  EXPECT_NEAR(r.surface_area_mm2, 52.0, 1e-12);
}

TEST(MeshChecks, OpenInvertedAndIntersectingMeshesAreFlagged) {
  SurfaceMesh open = test::box(1, 1, 1);
  open.triangles.pop_back();
  EXPECT_FALSE(inspect_solid(open).closed);

  SurfaceMesh inverted = test::box(1, 1, 1);
  reverse_orientation(inverted);
  const SolidReport inv = inspect_solid(inverted);
  EXPECT_TRUE(inv.closed);
  EXPECT_FALSE(inv.outward);

  SurfaceMesh two = test::box(2, 2, 2);  // a second box poking through the first
  const SurfaceMesh other = test::box(2, 2, 2);
  const int base = static_cast<int>(two.vertices.size());
  for (const Vec3& v : other.vertices) two.vertices.push_back(v + Vec3(1, 1, 1));
  for (const Triangle& t : other.triangles) two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const SolidReport both = inspect_solid(two);
  EXPECT_EQ(both.components, 2);
  EXPECT_GT(both.self_intersections, 0u);
  EXPECT_FALSE(both.self_intersection_sites.empty());
  EXPECT_FALSE(both.valid());
}

}  // namespace
}  // namespace orthocast::geometry
