// Stage 4: the flare of eq. (1).
#include "geometry/flare.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

Centerline axis(double length) {
  Centerline c;
  for (int i = 0; i <= static_cast<int>(length); ++i) {
    c.points.emplace_back(0, 0, i);
    c.radius_mm.push_back(10);
  }
  c.length_mm = length;
  return c;
}

TEST(Flare, CoefficientProfileIsLinearInTheBand) {
  const FlareParams p{5.0, 1.15};
  EXPECT_DOUBLE_EQ(flare_coefficient(0.0, p), 1.15);
  EXPECT_DOUBLE_EQ(flare_coefficient(2.5, p), 1.075);
  EXPECT_DOUBLE_EQ(flare_coefficient(5.0, p), 1.0);
  EXPECT_DOUBLE_EQ(flare_coefficient(40.0, p), 1.0);
  EXPECT_DOUBLE_EQ(flare_coefficient(-1.0, p), 1.15);
}

TEST(Flare, CylinderEndsWidenByTheCoefficient) {
  const SurfaceMesh tube = test::open_cylinder(10, 60, 40, 60, 0.0);
  const EndPlanes ends{{Vec3(0, 0, 0), Vec3::UnitZ()}, {Vec3(0, 0, 60), -Vec3::UnitZ()}};
  const FlareParams p{4.0, 1.15};
  const SurfaceMesh flared = flare_ends(tube, axis(60), ends, p);
  for (std::size_t i = 0; i < tube.vertices.size(); ++i) {
    const Vec3& a = tube.vertices[i];
    const Vec3& b = flared.vertices[i];
    const double d = std::min(a.z(), 60 - a.z());
    EXPECT_NEAR(std::hypot(b.x(), b.y()), 10 * flare_coefficient(d, p), 1e-9);
    EXPECT_DOUBLE_EQ(b.z(), a.z());  // stays in its cross-section: rims stay on their planes
  }
}

TEST(Flare, RejectsBadParameters) {
  const SurfaceMesh tube = test::open_cylinder(10, 60, 16, 6);
  const EndPlanes ends{{Vec3(0, 0, 0), Vec3::UnitZ()}, {Vec3(0, 0, 60), -Vec3::UnitZ()}};
  EXPECT_THROW(flare_ends(tube, axis(60), ends, {0.0, 1.15}), std::invalid_argument);
  EXPECT_THROW(flare_ends(tube, axis(60), ends, {-1.0, 1.15}), std::invalid_argument);
  EXPECT_THROW(flare_ends(tube, axis(60), ends, {5.0, 0.9}), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
