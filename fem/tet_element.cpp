#include "fem/tet_element.hpp"

#include <sstream>
#include <stdexcept>

namespace orthocast::fem {
namespace {

// C3D10 mid-edge nodes 4..9 sit on these corner pairs.
constexpr int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

std::array<double, 4> barycentric(const Vec3& xi) { return {1 - xi.sum(), xi.x(), xi.y(), xi.z()}; }

// Shape-function derivatives with respect to the natural coordinates: row a = dN_a/d(xi, eta, zeta).
Eigen::MatrixXd shape_derivatives(int nodes_per_element, const Vec3& xi) {
  Eigen::MatrixXd d(nodes_per_element, 3);
  if (nodes_per_element == 4) {
    d << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    return d;
  }
  const std::array<double, 4> L = barycentric(xi);
  const Vec3 dL[4] = {Vec3(-1, -1, -1), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  for (int i = 0; i < 4; ++i) d.row(i) = (4 * L[i] - 1) * dL[i].transpose();  // N_i = L_i (2 L_i - 1)
  for (int m = 0; m < 6; ++m) {                                               // N = 4 L_i L_j
    const int i = kEdge[m][0], j = kEdge[m][1];
    d.row(4 + m) = 4 * (L[i] * dL[j] + L[j] * dL[i]).transpose();
  }
  return d;
}

}  // namespace

const std::vector<QuadraturePoint>& quadrature(int nodes_per_element) {
  static const std::vector<QuadraturePoint> four = [] {
    const double a = 0.5854101966249685, b = 0.1381966011250105;
    return std::vector<QuadraturePoint>{{Vec3(b, b, b), 1.0 / 24},
                                        {Vec3(a, b, b), 1.0 / 24},
                                        {Vec3(b, a, b), 1.0 / 24},
                                        {Vec3(b, b, a), 1.0 / 24}};
  }();
  static const std::vector<QuadraturePoint> one = {{Vec3(0.25, 0.25, 0.25), 1.0 / 6}};
  return nodes_per_element == 10 ? four : one;
}

const std::array<Vec3, 10>& node_naturals() {
  static const std::array<Vec3, 10> x = {
      Vec3(0, 0, 0),     Vec3(1, 0, 0),   Vec3(0, 1, 0),   Vec3(0, 0, 1),     Vec3(0.5, 0, 0),
      Vec3(0.5, 0.5, 0), Vec3(0, 0.5, 0), Vec3(0, 0, 0.5), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  return x;
}

Eigen::VectorXd shape_values(int nodes_per_element, const Vec3& xi) {
  const std::array<double, 4> L = barycentric(xi);
  Eigen::VectorXd N(nodes_per_element);
  if (nodes_per_element == 4) {
    for (int a = 0; a < 4; ++a) N[a] = L[a];
    return N;
  }
  for (int a = 0; a < 4; ++a) N[a] = L[a] * (2 * L[a] - 1);
  for (int m = 0; m < 6; ++m) N[4 + m] = 4 * L[kEdge[m][0]] * L[kEdge[m][1]];
  return N;
}

Eigen::MatrixXd shape_gradients(const TetMesh& mesh, const int* el, const Vec3& xi, double* det_j) {
  const int n = mesh.nodes_per_element;
  const Eigen::MatrixXd dn = shape_derivatives(n, xi);
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();  // J_ij = d x_i / d xi_j
  for (int a = 0; a < n; ++a) J += mesh.nodes[el[a]] * dn.row(a);
  const double det = J.determinant();
  if (!(det > 0)) {
    std::ostringstream s;
    s << "inverted or degenerate element (det J = " << det << ") with first node " << el[0]
      << "; re-mesh the solid (TetGen -q) before the analysis";
    throw std::invalid_argument(s.str());
  }
  *det_j = det;
  return dn * J.inverse();
}

Eigen::MatrixXd strain_displacement(const Eigen::MatrixXd& grad) {
  const int n = static_cast<int>(grad.rows());
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, 3 * n);
  for (int a = 0; a < n; ++a) {
    const double gx = grad(a, 0), gy = grad(a, 1), gz = grad(a, 2);
    B(0, 3 * a) = gx;
    B(1, 3 * a + 1) = gy;
    B(2, 3 * a + 2) = gz;
    B(3, 3 * a) = gy, B(3, 3 * a + 1) = gx;
    B(4, 3 * a + 1) = gz, B(4, 3 * a + 2) = gy;
    B(5, 3 * a) = gz, B(5, 3 * a + 2) = gx;
  }
  return B;
}

// The λ (∇·u)(∇·v) and 2μ ε:ε terms of the weak form.
Mat6 elasticity_matrix(const Material& m) {
  const double lambda = m.lambda_mpa(), mu = m.mu_mpa();
  Mat6 D = Mat6::Zero();
  D.topLeftCorner<3, 3>().setConstant(lambda);             // λ (∇·u)(∇·v)
  D.topLeftCorner<3, 3>().diagonal().array() += 2 * mu;    // 2μ ε_ii ε_ii
  D.bottomRightCorner<3, 3>().diagonal().setConstant(mu);  // 2μ ε_ij ε_ij, i≠j, with γ = 2ε
  return D;
}

Vec3 natural_to_physical(const TetMesh& mesh, const int* el, const Vec3& xi) {
  const std::array<double, 4> L = barycentric(xi);
  Vec3 x = Vec3::Zero();
  for (int a = 0; a < 4; ++a) x += L[a] * mesh.nodes[el[a]];
  return x;
}

double von_mises(const Vec6& s) {
  return std::sqrt(
      0.5 * ((s[0] - s[1]) * (s[0] - s[1]) + (s[1] - s[2]) * (s[1] - s[2]) + (s[2] - s[0]) * (s[2] - s[0])) +
      3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
}

Eigen::MatrixXd element_stiffness(const TetMesh& mesh, std::size_t e, const Material& material) {
  const int n = mesh.nodes_per_element;
  const Mat6 D = elasticity_matrix(material);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (const QuadraturePoint& q : quadrature(n)) {
    double det = 0;
    const Eigen::MatrixXd B = strain_displacement(shape_gradients(mesh, mesh.element(e), q.natural, &det));
    const double JxW = det * q.weight;
    K.noalias() += B.transpose() * D * B * JxW;
  }
  return K;
}

Vec6 element_stress(const TetMesh& mesh, std::size_t e, const Material& material, const Eigen::VectorXd& u,
                    const Vec3& natural) {
  const int n = mesh.nodes_per_element;
  const int* el = mesh.element(e);
  double det = 0;
  const Eigen::MatrixXd B = strain_displacement(shape_gradients(mesh, el, natural, &det));
  Eigen::VectorXd ue(3 * n);
  for (int a = 0; a < n; ++a) ue.segment<3>(3 * a) = u.segment<3>(3 * el[a]);
  return elasticity_matrix(material) * (B * ue);
}

}  // namespace orthocast::fem
