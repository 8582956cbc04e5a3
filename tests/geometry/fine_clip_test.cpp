// Stage 3: the fine clip squares the ends of an obliquely cut tube.
#include "geometry/fine_clip.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(FineClip, SquaresObliqueRawCuts) {
  const SurfaceMesh scan = test::open_cylinder(15, 200, 48, 80, 1e-3);
  const Plane a{Vec3(0, 0, 40), Vec3(0.4, 0, 1).normalized()};
  const Plane b{Vec3(0, 0, 160), Vec3(0, 0.3, -1).normalized()};
  const TubeClip raw = clip_tube(scan, a, b);
  const Centerline c = compute_centerline(raw.mesh, {});
  const FineClip fine = fine_clip(scan, raw, c, {});
  EXPECT_GT(fine.ends.first.normal.dot(Vec3::UnitZ()), 0.999);
  EXPECT_GT(fine.ends.second.normal.dot(-Vec3::UnitZ()), 0.999);
  EXPECT_EQ(fine.tube.boundary_loops, 2);
  // Each rim lies on its plane, and the squared ends sit inside the raw region.
  for (const auto& loop : boundary_loops(fine.tube.mesh)) {
    double d1 = 0, d2 = 0;
    for (int v : loop) {
      d1 = std::max(d1, std::abs(fine.ends.first.signed_distance(fine.tube.mesh.vertices[v])));
      d2 = std::max(d2, std::abs(fine.ends.second.signed_distance(fine.tube.mesh.vertices[v])));
    }
    EXPECT_LT(std::min(d1, d2), 1e-6);
  }
  for (const Vec3& v : fine.tube.mesh.vertices) {
    EXPECT_GT(a.signed_distance(v), -1e-6);
    EXPECT_GT(b.signed_distance(v), -1e-6);
  }
  // The first cut has slope 0.4: the square end must move in by at least r * 0.4 past the raw centroid.
  EXPECT_GT(fine.trimmed_mm[0], 15 * 0.4);
  EXPECT_LT(fine.trimmed_mm[0], 15 * 0.4 + 1.5);
  EXPECT_GT(fine.centerline.length_mm, 100);
}

TEST(FineClip, SquareRawCutsNeedNoTrim) {
  const SurfaceMesh scan = test::open_cylinder(15, 200, 48, 80, 1e-3);
  const TubeClip raw = clip_tube(scan, {Vec3(0, 0, 40), Vec3(0, 0, 1)}, {Vec3(0, 0, 160), Vec3(0, 0, -1)});
  const FineClip fine = fine_clip(scan, raw, compute_centerline(raw.mesh, {}), {});
  EXPECT_LT(fine.trimmed_mm[0], 1.5);
  EXPECT_LT(fine.trimmed_mm[1], 1.5);
}

}  // namespace
}  // namespace orthocast::geometry
