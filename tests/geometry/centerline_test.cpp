// Stage 2: the VMTK-style centerline on shapes whose medial axis is known.
#include "geometry/centerline.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(Centerline, OfACylinderIsItsAxis) {
  const SurfaceMesh tube = test::open_cylinder(15, 120, 48, 40, 1e-3);
  const Centerline c = compute_centerline(tube, {});
  ASSERT_GT(c.points.size(), 10u);
  for (const Vec3& p : c.points) EXPECT_LT(std::hypot(p.x(), p.y()), 0.5) << p.transpose();
  EXPECT_NEAR(c.points.front().z(), 0, 0.5);
  EXPECT_NEAR(c.points.back().z(), 120, 0.5);
  EXPECT_NEAR(c.length_mm, 120, 1.0);
  // The inscribed-sphere radius is the cylinder radius away from the ends (the polygon's inradius).
  for (std::size_t i = c.points.size() / 4; i < 3 * c.points.size() / 4; ++i)
    EXPECT_NEAR(c.radius_mm[i], 15 * std::cos(M_PI / 48), 0.05);
  // Spacing is uniform.
  for (std::size_t i = 1; i < c.points.size(); ++i)
    EXPECT_NEAR((c.points[i] - c.points[i - 1]).norm(), 1.0, 0.05);
}

TEST(Centerline, IsPoseInvariant) {
  const auto T = test::some_rigid_motion();
  const SurfaceMesh tube = test::open_cylinder(15, 120, 48, 40, 1e-3);
  const Centerline c = compute_centerline(test::transformed(tube, T), {});
  const Eigen::Isometry3d Ti = T.inverse();
  for (const Vec3& p : c.points) {
    const Vec3 q = Ti * p;
    EXPECT_LT(std::hypot(q.x(), q.y()), 0.5);
  }
}

TEST(Centerline, FollowsABentTube) {
  // A quarter torus: the centerline is the circle of radius 100 in the xy plane.
  SurfaceMesh m;
  const int around = 40, along = 60;
  const double R = 100, r = 12;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double phi = 0.5 * M_PI * j / along, a = 2 * M_PI * (i + 0.5 * (j % 2)) / around;
      const double rr = R + r * std::cos(a);
      m.vertices.emplace_back(rr * std::cos(phi), rr * std::sin(phi),
                              r * std::sin(a) + 1e-3 * std::sin(7.0 * i * j));
    }
  auto id = [&](int i, int j) { return j * around + ((i % around) + around) % around; };
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j)});
        m.triangles.push_back({id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
      }
    }
  SurfaceMesh capped = m;
  cap_boundary_loops(capped);
  if (signed_volume(capped) < 0) reverse_orientation(m);
  const Centerline c = compute_centerline(m, {});
  for (const Vec3& p : c.points) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), R, 1.0) << p.transpose();
    EXPECT_NEAR(p.z(), 0, 0.5);
  }
  EXPECT_NEAR(c.length_mm, 0.5 * M_PI * R, 0.02 * 0.5 * M_PI * R);
}

TEST(Centerline, ClosedSurfaceIsAnError) {
  EXPECT_THROW(compute_centerline(test::box(50, 50, 50), {}), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
