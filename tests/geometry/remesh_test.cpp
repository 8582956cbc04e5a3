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

// Mean length of the edges whose midpoint lies within [r0, r1) of c.
double mean_edge_between(const SurfaceMesh& m, const Vec3& c, double r0, double r1) {
  double sum = 0;
  int count = 0;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = m.vertices[t[k]], &b = m.vertices[t[(k + 1) % 3]];
      const double d = (0.5 * (a + b) - c).norm();
      if (d >= r0 && d < r1) sum += (a - b).norm(), ++count;
    }
  return count == 0 ? 0 : sum / count;
}

TEST(Remesh, GradesToFinerEdgesRoundTheCentresAndStaysConforming) {
  const SurfaceMesh tube = remesh_isotropic(test::open_cylinder(15, 60, 60, 40, 1e-3), {2.0, 2});
  const Vec3 c(15, 0, 30);
  const LocalEdgeLength finer{{c}, {{3.0, 0.5}, {5.0, 0.8}, {7.0, 1.28}}};
  for (bool only_finer : {false, true}) {
    const SurfaceMesh r = remesh_isotropic(tube, {2.0, 3}, finer, only_finer);
    EXPECT_NEAR(mean_edge_between(r, c, 0, 2.5), 0.5, 0.15) << only_finer;
    EXPECT_NEAR(mean_edge_between(r, c, 12, 1e9), 2.0, 0.4) << only_finer;
    const EdgeTopology topology = edge_topology(r);
    EXPECT_EQ(topology.non_manifold_edges, 0u);
    EXPECT_EQ(topology.misoriented_edges, 0u);
    EXPECT_EQ(boundary_loops(r).size(), 2u);  // no cracks between the parts
    EXPECT_NEAR(surface_area(r), surface_area(tube), 0.01 * surface_area(tube));
  }
  EXPECT_THROW(remesh_isotropic(tube, {2.0, 3}, {{c}, {{3.0, 0.0}}}), std::invalid_argument);
  EXPECT_THROW(remesh_isotropic(tube, {2.0, 3}, {{c}, {{3.0, 0.5}, {2.0, 0.8}}}), std::invalid_argument);
}

TEST(Remesh, RejectsBadParameters) {
  const SurfaceMesh tube = test::open_cylinder(15, 60, 16, 6);
  EXPECT_THROW(remesh_isotropic(tube, {0.0, 3}), std::invalid_argument);
  EXPECT_THROW(remesh_isotropic(tube, {1.0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
