// Cut features: signed distances, their union, and the cut of a surface by them.
#include "geometry/cut_feature.hpp"

#include <gtest/gtest.h>

#include "geometry/mesh_checks.hpp"
#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(CutFeature, SphereAndTubeAreSignedDistances) {
  const SphereHole hole(Vec3(0, 0, 0), 2.0);
  EXPECT_DOUBLE_EQ(hole.signed_distance(Vec3(5, 0, 0)), 3.0);
  EXPECT_DOUBLE_EQ(hole.signed_distance(Vec3(0, 1, 0)), -1.0);
  const SweptTube tube({Vec3(0, 0, 0), Vec3(0, 0, 10)}, 1.0);
  EXPECT_DOUBLE_EQ(tube.signed_distance(Vec3(4, 0, 5)), 3.0);
  EXPECT_DOUBLE_EQ(tube.signed_distance(Vec3(0, 0, 5)), -1.0);
  EXPECT_DOUBLE_EQ(union_signed_distance({&hole, &tube}, Vec3(3, 0, 5)), 2.0);
  EXPECT_TRUE(std::isinf(union_signed_distance({}, Vec3(0, 0, 0))));
}

TEST(CutFeature, CuttingACylinderMakesOneBoundaryLoopPerFeature) {
  const SurfaceMesh tube = test::open_cylinder(15, 60, 96, 80, 1e-3);
  const SphereHole a(Vec3(15, 0, 20), 3.0), b(Vec3(-15, 0, 40), 3.0);
  const SweptTube slot({Vec3(0, 15, 25), Vec3(0, 15, 35)},
                       1.0);  // a slot along the wall, not through the rims
  const SurfaceMesh cut = cut_features(tube, {&a, &b, &slot}, 1e-9);
  EXPECT_EQ(boundary_loops(cut).size(), 2u + 3u);  // the two rims and one loop per feature
  // Cut points are interpolated along edges (~1 mm), so they sit inside a curved zero set by at most the
  // chord's sagitta, edge² / (8 r) = 0.125 mm for the 1 mm tube; nothing deeper is kept.
  for (const Vec3& v : cut.vertices) EXPECT_GE(union_signed_distance({&a, &b, &slot}, v), -0.13);
  // Removed area: two spherical caps of a 3 mm ball on a 15 mm cylinder (about π r² each) and a 2 x 10 mm
  // slot with round ends (about 20 + π).
  const double removed = surface_area(tube) - surface_area(cut);
  EXPECT_NEAR(removed, 2 * M_PI * 9 + 20 + M_PI, 0.1 * removed);
  EXPECT_EQ(cut_features(tube, {}, 1e-9).triangles.size(), tube.triangles.size());
}

}  // namespace
}  // namespace orthocast::geometry
