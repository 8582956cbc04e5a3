// The submodel's part: a closed surface cut to a box and closed on the box's faces.
#include "geometry/box_cut.hpp"

#include <gtest/gtest.h>

#include "geometry/mesh_checks.hpp"
#include "geometry/remesh.hpp"
#include "geometry/solid.hpp"
#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

// A 2 mm tube wall (r 20 -> 22, 80 long, about z) cut by a 20 mm box on one side of the wall: one closed
// piece, its volume the wall's inside the box (annulus sector x height, to the facets' error), its caps on
// the box's faces and every other triangle on the wall's surface it came from.
TEST(BoxCut, CutsOneSideOfATubeWallIntoAClosedPieceWithItsCapsOnTheBox) {
  const double r = 20, L = 80, t = 2;
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(r, L, 120, 60, 1e-3), {1.0, 3});
  const CastSolid wall = build_solid(tube, {t, 1.0, 3});
  const Vec3 lo(10, -10, 30), hi(30, 10, 50);
  const BoxCut cut = cut_to_box(wall.mesh, lo, hi, Vec3(21, 0, 40));
  const SolidReport report = inspect_solid(cut.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_TRUE(report.outward);
  EXPECT_EQ(report.components, 1);
  // The box it cut with: within half an edge of the one asked for.
  EXPECT_LT((cut.box_min - lo).cwiseAbs().maxCoeff(), 0.5 + 1e-9);
  EXPECT_LT((cut.box_max - hi).cwiseAbs().maxCoeff(), 0.5 + 1e-9);
  // The wall inside it: the annulus r..r+t (x > 0) between the chords y = y0 and y = y1, z1 - z0 high.
  const double y0 = cut.box_min.y(), y1 = cut.box_max.y(), height = cut.box_max.z() - cut.box_min.z();
  auto primitive = [](double R, double y) { return 0.5 * (y * std::sqrt(R * R - y * y) + R * R * std::asin(y / R)); };
  auto band = [&](double R) { return primitive(R, y1) - primitive(R, y0); };
  const double expected = (band(r + t) - band(r)) * height;
  EXPECT_NEAR(report.volume_mm3, expected, 0.01 * expected);
  ASSERT_EQ(cut.source.size(), cut.mesh.triangles.size());
  double cap_area = 0;
  for (std::size_t i = 0; i < cut.source.size(); ++i) {
    const Triangle& f = cut.mesh.triangles[i];
    const Vec3 c = (cut.mesh.vertices[f[0]] + cut.mesh.vertices[f[1]] + cut.mesh.vertices[f[2]]) / 3.0;
    if (cut.source[i] < 0) {
      cap_area += triangle_area(cut.mesh.vertices[f[0]], cut.mesh.vertices[f[1]], cut.mesh.vertices[f[2]]);
      continue;
    }
    ASSERT_LT(cut.source[i], static_cast<int>(wall.mesh.triangles.size()));
    const Triangle& s = wall.mesh.triangles[cut.source[i]];
    const Vec3 n = (wall.mesh.vertices[s[1]] - wall.mesh.vertices[s[0]])
                       .cross(wall.mesh.vertices[s[2]] - wall.mesh.vertices[s[0]])
                       .normalized();
    // In its source's plane, to the needle repair's moves (1 % of the 1 mm edge).
    EXPECT_LT(std::abs(n.dot(c - wall.mesh.vertices[s[0]])), 1e-2);
  }
  // Caps: two wall sections y = y0, y1 and two annulus sectors z = z0, z1.
  auto section = [&](double y) { return height * (std::sqrt((r + t) * (r + t) - y * y) - std::sqrt(r * r - y * y)); };
  const double sections = section(y0) + section(y1);
  const double sectors = 2 * (band(r + t) - band(r));
  EXPECT_NEAR(cap_area, sections + sectors, 0.02 * (sections + sectors));
}

// A box through both sides of the tube holds two pieces of wall: the one nearest the given point is kept.
// A box beside the solid holds nothing; an empty box is refused.
TEST(BoxCut, KeepsThePieceNearestThePointAndRefusesAnEmptyBox) {
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(20, 80, 120, 60, 1e-3), {1.5, 3});
  const CastSolid wall = build_solid(tube, {2, 1.0, 3});
  const BoxCut cut = cut_to_box(wall.mesh, Vec3(-30, -5, 30), Vec3(30, 5, 45), Vec3(-21, 0, 38));
  for (const Vec3& v : cut.mesh.vertices) EXPECT_LT(v.x(), 0);
  EXPECT_EQ(inspect_solid(cut.mesh).components, 1);
  EXPECT_THROW(cut_to_box(wall.mesh, Vec3(100, 100, 0), Vec3(110, 110, 10), Vec3(105, 105, 5)),
               std::invalid_argument);
  EXPECT_THROW(cut_to_box(wall.mesh, Vec3(0, 0, 0), Vec3(0, 10, 10), Vec3::Zero()), std::invalid_argument);
}

// The same surface and box give the same part on every call (a submodel's answer must be reproducible).
TEST(BoxCut, GivesTheSamePartOnEveryCall) {
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(20, 80, 120, 60, 1e-3), {1.0, 3});
  const CastSolid wall = build_solid(tube, {2, 1.0, 3});
  const BoxCut first = cut_to_box(wall.mesh, Vec3(10, -10, 30), Vec3(30, 10, 50), Vec3(21, 0, 40));
  for (int call = 0; call < 3; ++call) {
    const BoxCut again = cut_to_box(wall.mesh, Vec3(10, -10, 30), Vec3(30, 10, 50), Vec3(21, 0, 40));
    ASSERT_EQ(again.mesh.vertices.size(), first.mesh.vertices.size());
    ASSERT_EQ(again.mesh.triangles, first.mesh.triangles);
    for (std::size_t i = 0; i < first.mesh.vertices.size(); ++i)
      ASSERT_EQ(again.mesh.vertices[i], first.mesh.vertices[i]) << "vertex " << i;
  }
}

}  // namespace
}  // namespace orthocast::geometry
