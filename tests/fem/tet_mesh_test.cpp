// Tetrahedral meshes on plain arrays: boundary faces, quadratic nodes, uniform refinement.
#include "fem/tet_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

TEST(TetMesh, BoundaryFacesAreOutwardAndCloseTheVolume) {
  const test::GridMesh g = test::box_mesh(3, 2, 1, 3, 2, 2, 0.2);
  for (int order : {4, 10}) {
    const TetMesh m = order == 10 ? make_quadratic(g.nodes, g.tets) : make_linear(g.nodes, g.tets);
    EXPECT_NEAR(mesh_volume(m), 6.0, 1e-12);
    double flux = 0;  // ∫ x·n dA / 3 = volume
    for (const BoundaryFace& f : boundary_faces(m)) {
      const Vec3 &a = m.nodes[f.nodes[0]], &b = m.nodes[f.nodes[1]], &c = m.nodes[f.nodes[2]];
      flux += ((a + b + c) / 3.0).dot(0.5 * (b - a).cross(c - a)) / 3.0;
      if (order == 10) {
        EXPECT_LT((m.nodes[f.nodes[3]] - 0.5 * (a + b)).norm(), 1e-12);
      }
    }
    EXPECT_NEAR(flux, 6.0, 1e-12);
  }
}

TEST(TetMesh, UniformRefinementKeepsTheVolumeAndMakesEightTimesTheTets) {
  const test::GridMesh g = test::box_mesh(2, 1, 1, 2, 1, 1, 0.1);
  const RefinedTets r = refine_uniformly(g.nodes, g.tets);
  EXPECT_EQ(r.tets.size(), 8 * g.tets.size());
  EXPECT_NEAR(mesh_volume(make_linear(r.nodes, r.tets)), mesh_volume(make_linear(g.nodes, g.tets)), 1e-12);
  const auto& t = g.tets.front();
  EXPECT_LT((r.nodes[r.midpoint(t[0], t[1])] - 0.5 * (g.nodes[t[0]] + g.nodes[t[1]])).norm(), 1e-14);
  EXPECT_EQ(r.midpoint(t[0], t[1]), r.midpoint(t[1], t[0]));
}

TEST(TetMesh, ElementShapesGiveTheDihedralAnglesOfARegularTetAndFindASliver) {
  // A regular tetrahedron: every dihedral angle is arccos(1/3) = 70.53°.
  const std::vector<Vec3> regular = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const ElementShapes r = element_shapes(make_linear(regular, {{0, 1, 2, 3}}));
  EXPECT_NEAR(r.min_dihedral_deg, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(r.max_dihedral_deg, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_EQ(r.below_5_deg, 0u);
  // A sliver beside it: the corners of a unit square, two of them lifted 0.01 (dihedral angles near 0° and
  // 180°), and the right angle of the corner tet (0, e1, e2, e3) at its edges along the axes.
  std::vector<Vec3> nodes = regular;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0.01), Vec3(1, 1, 0), Vec3(0, 1, 0.01)}) nodes.push_back(p);
  for (const Vec3& p : {Vec3(5, 0, 0), Vec3(6, 0, 0), Vec3(5, 1, 0), Vec3(5, 0, 1)}) nodes.push_back(p);
  const ElementShapes s = element_shapes(make_quadratic(nodes, {{0, 1, 2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11}}));
  EXPECT_LT(s.min_dihedral_deg, 2.0);
  EXPECT_GT(s.max_dihedral_deg, 178.0);
  EXPECT_EQ(s.worst_element, 1);
  EXPECT_EQ(s.below_5_deg, 1u);
}

TEST(TetMesh, EdgeKeyIgnoresDirectionAndSeparatesEdges) {
  EXPECT_EQ(edge_key(3, 9), edge_key(9, 3));
  EXPECT_NE(edge_key(3, 9), edge_key(3, 10));
  EXPECT_NE(edge_key(1, 0), edge_key(0, 2));
  EXPECT_NEAR(triangle_area(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 3, 0)), 3.0, 1e-15);
}

}  // namespace
}  // namespace orthocast::fem
