// Stage 5: isotropic remeshing before the offset.
#include "geometry/remesh.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

TEST(Remesh, ReachesTargetEdgeAndKeepsRimsPlanar) {
  const SurfaceMesh tube = test::open_cylinder(15, 60, 120, 100, 1e-3);  // ~0.8 mm edges
  const SurfaceMesh r = remesh_isotropic(tube, {1.5, 3});
  EXPECT_NEAR(mean_edge_length(r), 1.5, 0.3);
  const auto loops = boundary_loops(r);
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& loop : loops) {
    const double z0 = r.vertices[loop[0]].z();
    for (int v : loop) EXPECT_NEAR(r.vertices[v].z(), z0, 1e-9);
  }
  EXPECT_NEAR(surface_area(r), surface_area(tube), 0.01 * surface_area(tube));
}

TEST(Remesh, RejectsBadParameters) {
  const SurfaceMesh tube = test::open_cylinder(15, 60, 16, 6);
  EXPECT_THROW(remesh_isotropic(tube, {0.0, 3}), std::invalid_argument);
  EXPECT_THROW(remesh_isotropic(tube, {1.0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
