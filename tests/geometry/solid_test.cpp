// Stage 7: the offset solid of eq. (3).
#include "geometry/solid.hpp"

#include <gtest/gtest.h>

#include "geometry/cut_feature.hpp"
#include "geometry/remesh.hpp"
#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(Solid, OfACylinderHasTheAnalyticVolume) {
  const double r = 20, L = 80, t = 2;
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(r, L, 120, 60, 1e-3), {1.0, 3});
  const CastSolid s = build_solid(tube, {t, 1.0, 3});
  EXPECT_TRUE(s.report.closed);
  EXPECT_TRUE(s.report.manifold);
  EXPECT_TRUE(s.report.outward);
  EXPECT_EQ(s.report.self_intersections, 0u);
  EXPECT_EQ(s.report.components, 1);
  EXPECT_EQ(s.report.genus, 1);  // a tube wall is a solid torus
  EXPECT_EQ(s.steps, 2);
  const double analytic = M_PI * ((r + t) * (r + t) - r * r) * L;
  EXPECT_NEAR(s.report.volume_mm3, analytic, 0.01 * analytic);
  EXPECT_NEAR(s.thickness_mean_mm, t, 0.02 * t);
  EXPECT_GT(s.thickness_min_mm, 0.95 * t);
}

TEST(Solid, ThickWallsAroundSmallHolesAndAGapThroughTheRimsDoNotFold) {
  // The places a plain normal offset folds: a gap cutting through both rims (a wall meeting a rim at a
  // corner), holes spanning few edges, and a wall thicker than the holes are wide.
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(20, 60, 120, 60, 1e-3), {1.5, 3});
  const SweptTube gap({Vec3(20, 0, -10), Vec3(20, 0, 70)}, 1.2);
  std::vector<SphereHole> holes;
  for (int k = 1; k < 8; ++k)
    holes.emplace_back(Vec3(20 * std::cos(0.8 * k), 20 * std::sin(0.8 * k), 30), 2.0);
  std::vector<const CutFeature*> features{&gap};
  for (const SphereHole& h : holes) features.push_back(&h);
  const SurfaceMesh cut = remesh_isotropic(cut_features(tube, features, 1e-9), {1.5, 2});
  const std::vector<Plane> rims = {{Vec3(0, 0, 0), Vec3::UnitZ()}, {Vec3(0, 0, 60), -Vec3::UnitZ()}};
  for (double t : {1.5, 3.5}) {
    const CastSolid s = build_solid(cut, {t, 1.0, 3}, rims);
    EXPECT_TRUE(s.report.valid()) << "t " << t << ": " << s.report.self_intersections
                                  << " self-intersections";
    EXPECT_EQ(s.report.genus, 7) << "t " << t;  // the gap opens the tube: one handle per hole
    EXPECT_NEAR(s.thickness_mean_mm, t, 0.03 * t);
  }
}

TEST(Solid, IsPoseInvariant) {
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(20, 80, 120, 60, 1e-3), {1.5, 2});
  const double v0 = build_solid(tube, {2.0, 1.0, 3}).report.volume_mm3;
  const double v1 =
      build_solid(test::transformed(tube, test::some_rigid_motion()), {2.0, 1.0, 3}).report.volume_mm3;
  EXPECT_NEAR(v1, v0, 1e-6 * v0);
}

TEST(Solid, ScalesWithTheUnit) {
  // The same tube at 1e3 and 1e-3 of the size (in consistent units) gives volumes scaled by the cube.
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(20, 80, 120, 60, 1e-3), {1.5, 2});
  const double v = build_solid(tube, {2.0, 1.0, 3}).report.volume_mm3;
  for (double k : {1e3, 1e-3}) {
    const SurfaceMesh scaled = test::transformed(tube, test::scaling(k));
    const double vk = build_solid(scaled, {2.0 * k, 1.0 * k, 3}).report.volume_mm3;
    EXPECT_NEAR(vk / (k * k * k), v, 1e-6 * v);
  }
}

TEST(Solid, RejectsBadParameters) {
  const SurfaceMesh tube = test::open_cylinder(15, 60, 16, 6);
  EXPECT_THROW(build_solid(tube, {0.0, 1.0, 3}), std::invalid_argument);
  EXPECT_THROW(build_solid(tube, {-2.0, 1.0, 3}), std::invalid_argument);
  EXPECT_THROW(build_solid(tube, {2.0, 0.0, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
