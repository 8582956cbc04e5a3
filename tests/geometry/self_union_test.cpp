// The union of a self-overlapping closed mesh (the solid stage's fallback for shells that pass through
// each other).
#include "geometry/self_union.hpp"

#include <gtest/gtest.h>

#include "geometry/mesh_checks.hpp"
#include "geometry/remesh.hpp"
#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

// Two 2 mm cubes in one mesh, the second shifted by (1, 1, 1) mm: they overlap in a 1 mm cube.
SurfaceMesh overlapping_cubes() {
  SurfaceMesh m = test::box(2, 2, 2);
  const SurfaceMesh b = test::box(2, 2, 2);
  const int n = static_cast<int>(m.vertices.size());
  for (const Vec3& v : b.vertices) m.vertices.push_back(v + Vec3(1, 1, 1));
  for (const Triangle& t : b.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  return m;
}

TEST(SelfUnion, OfTwoOverlappingCubesIsTheirUnionAndEveryPieceKeepsItsTag) {
  SurfaceMesh m = overlapping_cubes();
  ASSERT_GT(inspect_solid(m).self_intersections, 0u);
  std::vector<int> tag(m.triangles.size());
  for (std::size_t f = 0; f < tag.size(); ++f) tag[f] = f < 12 ? 0 : 1;
  ASSERT_TRUE(remove_self_overlaps(m, tag));
  const SolidReport r = inspect_solid(m);
  EXPECT_TRUE(r.valid());
  EXPECT_EQ(r.components, 1);
  EXPECT_NEAR(r.volume_mm3, 8 + 8 - 1, 1e-9);
  EXPECT_NEAR(r.surface_area_mm2, 2 * 24 - 2 * 3, 1e-9);  // each cube loses the 3 mm2 inside the other
  ASSERT_EQ(tag.size(), m.triangles.size());
  double area_of_first = 0;
  for (std::size_t f = 0; f < tag.size(); ++f) {
    ASSERT_TRUE(tag[f] == 0 || tag[f] == 1);
    const Triangle& t = m.triangles[f];
    if (tag[f] == 0) area_of_first += triangle_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
  }
  EXPECT_NEAR(area_of_first, 24 - 3, 1e-9);
}

TEST(SelfUnion, LeavesAMeshWithoutOverlapsAsItIs) {
  SurfaceMesh m = test::box(3, 2, 1);
  const SurfaceMesh before = m;
  std::vector<int> tag(m.triangles.size(), 5);
  ASSERT_TRUE(remove_self_overlaps(m, tag));
  EXPECT_EQ(m.triangles.size(), before.triangles.size());
  EXPECT_NEAR(inspect_solid(m).volume_mm3, 6, 1e-12);
  for (int t : tag) EXPECT_EQ(t, 5);
}

TEST(SelfUnion, LocalRepairRemovesASpikeThroughTheOppositeFaceAndKeepsTheGenus) {
  // A 10 mm cube whose top-centre vertex is pulled 1 mm through the bottom: a spike crossing the bottom
  // face, an intersection curve the union cannot close. The local repair cuts the spike's faces away and
  // refills the hole.
  SurfaceMesh m = remesh_isotropic(test::box(10, 10, 10), {1.0, 3});
  int top = 0;
  for (std::size_t v = 1; v < m.vertices.size(); ++v)
    if ((m.vertices[v] - Vec3(5, 5, 10)).norm() < (m.vertices[top] - Vec3(5, 5, 10)).norm())
      top = static_cast<int>(v);
  m.vertices[top] = Vec3(5, 5, -1);
  ASSERT_GT(inspect_solid(m).self_intersections, 0u);
  std::vector<int> tag(m.triangles.size());
  for (std::size_t f = 0; f < tag.size(); ++f) {
    const Triangle& t = m.triangles[f];
    tag[f] = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]).z() / 3 > 5 ? 1 : 0;
  }
  ASSERT_TRUE(repair_self_intersections_locally(m, tag));
  const SolidReport r = inspect_solid(m);
  EXPECT_TRUE(r.valid()) << r.self_intersections << " self-intersections";
  EXPECT_EQ(r.genus, 0);
  EXPECT_NEAR(r.volume_mm3, 1000, 50);  // the cube, less the spike's dent
  ASSERT_EQ(tag.size(), m.triangles.size());
  for (int t : tag) EXPECT_TRUE(t == 0 || t == 1);
}

// A tetrahedron whose face (a, b, c) is split at m, a point 1e-9 mm off the middle of edge ab, with the cap
// (a, b, m) closing the gap to the face (b, a, d) on the other side of ab: closed, manifold, outward, and
// one zero-area triangle of the kind a self-intersection repair next to a crease leaves.
SurfaceMesh tetrahedron_with_a_cap() {
  SurfaceMesh m;
  m.vertices = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, 4}, {2, -1e-9, 0}};  // a b c d m
  // Outward faces of the tetrahedron: (a, c, b), (a, b, d), (a, d, c), (b, c, d); (a, c, b) is split at m.
  m.triangles = {{0, 2, 4}, {4, 2, 1}, {0, 4, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(SelfUnion, FlipCapsRemovesAZeroAreaCapWithoutMovingAVertex) {
  SurfaceMesh m = tetrahedron_with_a_cap();
  const SolidReport before = inspect_solid(m);
  ASSERT_TRUE(before.closed && before.manifold && before.outward);
  ASSERT_EQ(before.caps, 1u);
  EXPECT_EQ(flip_caps(m), 0u);
  const SolidReport after = inspect_solid(m);
  EXPECT_TRUE(after.valid());
  EXPECT_EQ(after.caps, 0u);
  EXPECT_EQ(after.triangles, before.triangles);
  EXPECT_EQ(after.genus, 0);
  EXPECT_NEAR(after.volume_mm3, 64.0 / 6.0, 1e-6);
  EXPECT_EQ(m.vertices, tetrahedron_with_a_cap().vertices);
}

TEST(SelfUnion, AReportCountsCapsAndTheFlatOnesTetGenCannotRecover) {
  // The same tetrahedron with m 1e-9 mm off edge ab (a 180° cap) and 8.7 um off it (179.5°: a cap, which the
  // solid stage flips where it can, but one TetGen recovers).
  SurfaceMesh flat = tetrahedron_with_a_cap();
  const SolidReport f = inspect_solid(flat);
  EXPECT_EQ(f.caps, 1u);
  EXPECT_EQ(f.flat_caps, 1u);
  SurfaceMesh blunt = tetrahedron_with_a_cap();
  blunt.vertices[4].y() = 2 * std::tan(0.25 * M_PI / 180);  // inside abc; the angle at m: 180° - 2 atan(y / 2)
  const SolidReport b = inspect_solid(blunt);
  ASSERT_TRUE(b.valid());
  EXPECT_EQ(b.caps, 1u);
  EXPECT_EQ(b.flat_caps, 0u);
}

TEST(SelfUnion, FlipCapsLeavesAMeshWithoutCapsAsItIs) {
  SurfaceMesh m = remesh_isotropic(test::box(4, 3, 2), {1.0, 3});
  const SurfaceMesh before = m;
  EXPECT_EQ(flip_caps(m), 0u);
  EXPECT_EQ(m.triangles, before.triangles);
}

TEST(SelfUnion, NeedsOneTagPerTriangle) {
  SurfaceMesh m = test::box(1, 1, 1);
  std::vector<int> tag(3, 0);
  EXPECT_THROW(remove_self_overlaps(m, tag), std::invalid_argument);
  EXPECT_THROW(repair_self_intersections_locally(m, tag), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
