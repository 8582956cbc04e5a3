// The geometry of the reduced unknowns the multigrid is given: orthonormal rigid-body modes that are the
// rigid motions on the free dofs, the block size, and the quadratic -> linear prolongation (vertex unknowns
// injected, mid-edge ones the mean of their edge's ends), which reproduces a linear field exactly.
#include <gtest/gtest.h>

#include "fem/elasticity_internal.hpp"
#include "fem/fem_meshes.hpp"

namespace orthocast::fem::detail {
namespace {

// Every dof free but node 0's x (a partly held node: unknowns no longer in whole nodes).
DofMap free_but_one(std::size_t nodes, bool partial) {
  DofMap map;
  map.constrained.assign(3 * nodes, 0);
  map.free_index.assign(3 * nodes, -1);
  if (partial) map.constrained[0] = 1;
  for (std::size_t i = 0; i < 3 * nodes; ++i)
    if (!map.constrained[i]) map.free_index[i] = map.free_count++;
  return map;
}

TEST(UnknownGeometry, RigidBodyModesAreOrthonormalRigidMotions) {
  const test::GridMesh g = test::box_mesh(10, 6, 4, 2, 2, 1);
  const TetMesh mesh = make_linear(g.nodes, g.tets);
  const UnknownGeometry geometry = unknown_geometry(mesh, free_but_one(mesh.nodes.size(), false));
  const Eigen::MatrixXd& R = geometry.rigid_body_modes;
  ASSERT_EQ(R.cols(), 6);
  EXPECT_LT((R.transpose() * R - Eigen::MatrixXd::Identity(6, 6)).norm(), 1e-10);
  EXPECT_EQ(geometry.block_size, 3);
  EXPECT_EQ(geometry.coarse_prolongation.cols(), 0);  // linear elements: no coarse space
  // A rotation about z, u = ω × x, lies in the span of the modes.
  Eigen::VectorXd u(R.rows());
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    const Vec3 r = Vec3::UnitZ().cross(mesh.nodes[n]);
    for (int k = 0; k < 3; ++k) u[3 * n + k] = r[k];
  }
  EXPECT_LT((u - R * (R.transpose() * u)).norm(), 1e-9 * u.norm());
}

TEST(UnknownGeometry, QuadraticProlongationReproducesALinearField) {
  const test::GridMesh g = test::box_mesh(10, 6, 4, 2, 2, 1);
  const TetMesh mesh = make_quadratic(g.nodes, g.tets);
  const DofMap map = free_but_one(mesh.nodes.size(), true);
  const UnknownGeometry geometry = unknown_geometry(mesh, map);
  EXPECT_EQ(geometry.block_size, 1);  // node 0's x is held
  const auto& P = geometry.coarse_prolongation;
  ASSERT_GT(P.cols(), 0);
  ASSERT_EQ(P.rows(), map.free_count);
  // The linear field u = A x on the vertices, prolonged, is A x at every free unknown.
  std::vector<char> vertex(mesh.nodes.size(), 0);
  for (std::size_t e = 0; e < mesh.element_count(); ++e)
    for (int k = 0; k < 4; ++k) vertex[mesh.connectivity[10 * e + k]] = 1;
  Eigen::Matrix3d A;
  A << 0.1, -0.2, 0.3, 0.05, 0.4, -0.1, 0.2, 0.1, -0.3;
  Eigen::VectorXd coarse(P.cols()), fine(map.free_count);
  int next = 0;
  for (std::size_t i = 0; i < map.free_index.size(); ++i) {
    if (map.free_index[i] < 0) continue;
    const Vec3 field = A * mesh.nodes[i / 3];
    const double value = field[static_cast<Eigen::Index>(i % 3)];
    fine[map.free_index[i]] = value;
    if (vertex[i / 3]) coarse[next++] = value;
  }
  ASSERT_EQ(next, P.cols());
  EXPECT_LT((P * coarse - fine).norm(), 1e-12 * fine.norm());
}

}  // namespace
}  // namespace orthocast::fem::detail
