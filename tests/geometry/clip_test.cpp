// Stage 1: clipping between two planes, with the degenerate cases named one per test.
#include "geometry/clip.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

const SurfaceMesh& tube() {
  static const SurfaceMesh t = test::open_cylinder(20, 100, 48, 25);
  return t;
}

TEST(Clip, KeepsTheSlabBetweenThePlanes) {
  const TubeClip c = clip_tube(tube(), {Vec3(0, 0, 20), Vec3(0, 0, 1)}, {Vec3(0, 0, 70), Vec3(0, 0, -1)});
  EXPECT_EQ(c.boundary_loops, 2);
  EXPECT_EQ(c.components_found, 1);
  const BoundingBox b = bounding_box(c.mesh);
  EXPECT_NEAR(b.min.z(), 20, 1e-9);
  EXPECT_NEAR(b.max.z(), 70, 1e-9);
  EXPECT_NEAR(surface_area(c.mesh), surface_area(tube()) * 0.5, 0.01 * surface_area(tube()));
}

TEST(Clip, ObliquePlaneRimLiesOnThePlane) {
  const Plane a{Vec3(0, 0, 30), Vec3(0.3, 0, 1).normalized()};
  const TubeClip c = clip_tube(tube(), a, {Vec3(0, 0, 90), Vec3(0, 0, -1)});
  const auto loops = boundary_loops(c.mesh);
  ASSERT_EQ(loops.size(), 2u);
  int on_a = 0;
  for (const auto& loop : loops) {
    bool all = true;
    for (int v : loop) all &= std::abs(a.signed_distance(c.mesh.vertices[v])) < 1e-6;
    on_a += all;
  }
  EXPECT_EQ(on_a, 1);
  for (const Vec3& v : c.mesh.vertices) EXPECT_GT(a.signed_distance(v), -1e-6);
}

TEST(Clip, PoseInvariant) {
  const auto T = test::some_rigid_motion();
  const Plane a{Vec3(0, 0, 20), Vec3(0.2, 0.1, 1).normalized()}, b{Vec3(0, 0, 80), Vec3(0, 0, -1)};
  auto move = [&](const Plane& p) { return Plane{T * p.point, T.linear() * p.normal}; };
  const double area = surface_area(clip_tube(tube(), a, b).mesh);
  const double moved = surface_area(clip_tube(test::transformed(tube(), T), move(a), move(b)).mesh);
  EXPECT_NEAR(moved, area, 1e-6 * area);
}

TEST(Clip, PlaneMissingTheScanIsAnError) {
  EXPECT_THROW(clip_tube(tube(), {Vec3(0, 0, 200), Vec3(0, 0, 1)}, {Vec3(0, 0, 70), Vec3(0, 0, -1)}),
               std::invalid_argument);
  EXPECT_THROW(clip_tube(tube(), {Vec3(0, 0, -50), Vec3(0, 0, 1)}, {Vec3(0, 0, 70), Vec3(0, 0, -1)}),
               std::invalid_argument);
}

TEST(Clip, PlaneTangentToTheTubeIsAnError) {
  // Along the tube, just touching its side from outside: the plane misses the scan.
  EXPECT_THROW(clip_tube(tube(), {Vec3(0, 0, 20), Vec3(0, 0, 1)}, {Vec3(20.01, 0, 0), Vec3(1, 0, 0)}),
               std::invalid_argument);
}

TEST(Clip, PlanesFacingAwayLeaveNothing) {
  try {
    clip_tube(tube(), {Vec3(0, 0, 60), Vec3(0, 0, 1)}, {Vec3(0, 0, 40), Vec3(0, 0, -1)});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leave no room"), std::string::npos) << e.what();
  }
}

TEST(Clip, IdenticalPlanesLeaveNothing) {
  EXPECT_THROW(clip_tube(tube(), {Vec3(0, 0, 50), Vec3(0, 0, 1)}, {Vec3(0, 0, 50), Vec3(0, 0, -1)}),
               std::invalid_argument);
}

TEST(Clip, NearestPieceIsKept) {
  // A U-bend made of two parallel tubes: a slab across both keeps the one nearest the hint.
  SurfaceMesh two = tube();
  const SurfaceMesh other = test::transformed(tube(), Eigen::Affine3d(Eigen::Translation3d(100, 0, 0)));
  const int offset = static_cast<int>(two.vertices.size());
  for (const Vec3& v : other.vertices) two.vertices.push_back(v);
  for (Triangle t : other.triangles) two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const TubeClip c =
      clip_tube(two, {Vec3(0, 0, 20), Vec3(0, 0, 1)}, {Vec3(0, 0, 70), Vec3(0, 0, -1)}, Vec3(100, 0, 45));
  EXPECT_EQ(c.components_found, 2);
  EXPECT_GT(bounding_box(c.mesh).min.x(), 50);
}

}  // namespace
}  // namespace orthocast::geometry
