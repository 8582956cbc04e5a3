// The conversions between SurfaceMesh and CGAL's Surface_mesh: exact round trip, compaction after removals,
// and a clear refusal of non-manifold connectivity.
#include "geometry/cgal_types.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(CgalTypes, RoundTripKeepsVerticesAndTrianglesInOrder) {
  const SurfaceMesh m = test::open_cylinder(10, 30, 16, 6);
  const CgalMesh c = to_cgal(m);
  EXPECT_EQ(c.number_of_vertices(), m.vertices.size());
  EXPECT_EQ(c.number_of_faces(), m.triangles.size());
  const SurfaceMesh back = from_cgal(c);
  ASSERT_EQ(back.vertices.size(), m.vertices.size());
  ASSERT_EQ(back.triangles.size(), m.triangles.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) EXPECT_EQ(back.vertices[v], m.vertices[v]);
  // The same triangle, its corners perhaps rotated (CGAL starts each face at its halfedge), same orientation.
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Triangle& a = m.triangles[t];
    const Triangle& b = back.triangles[t];
    const bool same = (a == b) || (a == Triangle{b[1], b[2], b[0]}) || (a == Triangle{b[2], b[0], b[1]});
    EXPECT_TRUE(same) << "triangle " << t;
  }
}

TEST(CgalTypes, FromCgalCompactsRemovedElements) {
  CgalMesh c = to_cgal(test::box(10, 20, 30));
  const std::size_t faces = c.number_of_faces();
  c.remove_face(*c.faces().begin());
  const SurfaceMesh back = from_cgal(c);  // removed faces are skipped; every index is in range
  EXPECT_EQ(back.triangles.size(), faces - 1);
  for (const Triangle& t : back.triangles)
    for (int v : t) EXPECT_TRUE(v >= 0 && v < static_cast<int>(back.vertices.size()));
}

TEST(CgalTypes, RefusesATriangleThatBreaksTheManifold) {
  SurfaceMesh m = test::box(10, 20, 30);
  m.triangles.push_back(m.triangles.front());  // the same face twice: its halfedges are taken
  EXPECT_THROW(to_cgal(m), std::runtime_error);
}

}  // namespace
}  // namespace orthocast::geometry
