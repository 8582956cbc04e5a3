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

TEST(Solid, ShellsMeetingInACreaseSharperThanTheWallAreJoinedIntoTheirUnion) {
  // A funnel (eq. 1) whose radius grows 1.3x over a 2 mm band that runs obliquely round the tube, as at an
  // elbow end, under a 4 mm wall: the crease is sharper than the wall is thick, and the outer shell offset
  // from its two sides passes through itself.
  const double r = 20, L = 60, band = 2, t = 4;
  SurfaceMesh tube = remesh_isotropic(test::open_cylinder(r, L, 120, 60, 1e-3), {1.0, 3});
  for (Vec3& v : tube.vertices) {
    const double along = v.z() - 0.3 * v.x();  // distance into the band, measured obliquely
    if (along < band) v.head<2>() *= 1.0 + 0.3 * (1.0 - std::max(along, 0.0) / band);
  }
  const CastSolid s = build_solid(tube, {t, 1.0, 3});
  EXPECT_GT(s.overlapping_pairs_resolved, 0u);  // the case this test is for
  EXPECT_TRUE(s.report.valid()) << s.report.self_intersections << " self-intersections";
  EXPECT_EQ(s.report.components, 1);
  EXPECT_EQ(s.report.genus, 1);
  EXPECT_GT(s.thickness_min_mm, 0.5 * t);
  EXPECT_NEAR(s.thickness_mean_mm, t, 0.05 * t);
  // The union holds at least the plain tube's wall and less than the funnel's wall counted twice.
  const double plain = M_PI * ((r + t) * (r + t) - r * r) * L;
  EXPECT_GT(s.report.volume_mm3, plain);
  EXPECT_LT(s.report.volume_mm3, 1.1 * plain);
  ASSERT_EQ(s.face_kind.size(), s.mesh.triangles.size());
  ASSERT_EQ(s.wall_loop.size(), s.mesh.triangles.size());
  for (std::size_t f = 0; f < s.face_kind.size(); ++f)
    if (s.face_kind[f] == SolidFace::wall) {
      ASSERT_GE(s.wall_loop[f], 0);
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
