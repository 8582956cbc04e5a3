// The reference element: stiffness invariants, shape functions.
#include "fem/tet_element.hpp"

#include <gtest/gtest.h>

#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

const Material kPP{"PP", 0.90, 1300.0, 0.42, 35.0};

class ElementStiffness : public ::testing::TestWithParam<int> {};

TEST_P(ElementStiffness, IsSymmetricAndAnnihilatesRigidBodyModes) {
  const std::vector<Vec3> x = {Vec3(0.1, 0.0, 0.2), Vec3(1.3, 0.2, -0.1), Vec3(0.2, 1.1, 0.3),
                               Vec3(0.3, 0.4, 1.7)};
  const TetMesh m = GetParam() == 10 ? make_quadratic(x, {{0, 1, 2, 3}}) : make_linear(x, {{0, 1, 2, 3}});
  const Eigen::MatrixXd K = element_stiffness(m, 0, kPP);
  const int n = m.nodes_per_element;
  EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
  for (int mode = 0; mode < 6; ++mode) {
    Eigen::VectorXd r(3 * n);
    for (int a = 0; a < n; ++a) {
      const Vec3& p = m.nodes[m.element(0)[a]];
      r.segment<3>(3 * a) = mode < 3 ? Vec3(Vec3::Unit(mode)) : Vec3(Vec3::Unit(mode - 3).cross(p));
    }
    EXPECT_LT((K * r).norm(), 1e-10 * K.norm() * r.norm()) << "mode " << mode;
  }
  // Positive semi-definite with exactly six zero eigenvalues.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  const double top = eig.eigenvalues().maxCoeff();
  int zeros = 0;
  for (int i = 0; i < 3 * n; ++i) {
    EXPECT_GT(eig.eigenvalues()(i), -1e-10 * top);
    zeros += eig.eigenvalues()(i) < 1e-9 * top;
  }
  EXPECT_EQ(zeros, 6);
}
INSTANTIATE_TEST_SUITE_P(LinearAndQuadratic, ElementStiffness, ::testing::Values(4, 10));

TEST(ShapeFunctions, PartitionUnityAndAreOneAtTheirOwnNode) {
  for (int n : {4, 10}) {
    for (int a = 0; a < n; ++a) {
      const Eigen::VectorXd N = shape_values(n, node_naturals()[a]);
      EXPECT_NEAR(N.sum(), 1.0, 1e-14);
      for (int b = 0; b < n; ++b)
        EXPECT_NEAR(N[b], a == b ? 1.0 : 0.0, 1e-14) << n << " nodes, node " << a << ", N_" << b;
    }
    EXPECT_NEAR(shape_values(n, Vec3(0.2, 0.3, 0.1)).sum(), 1.0, 1e-14);
  }
}

TEST(VonMises, OfUniaxialAndPureShearStress) {
  Vec6 s = Vec6::Zero();
  s[0] = 7.0;
  EXPECT_NEAR(von_mises(s), 7.0, 1e-12);
  s.setZero();
  s[3] = 2.0;  // τ_xy: von Mises = √3 τ
  EXPECT_NEAR(von_mises(s), 2.0 * std::sqrt(3.0), 1e-12);
  s << 5, 5, 5, 0, 0, 0;  // hydrostatic: none
  EXPECT_NEAR(von_mises(s), 0.0, 1e-12);
}

}  // namespace
}  // namespace orthocast::fem
