#include "fem/elasticity.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace orthocast::fem {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- reference element -------------------------------------------------------------------------

struct QuadraturePoint {
  Vec3 natural;
  double weight;  // on the reference tetrahedron (volume 1/6)
};

// Degree-2 rule (exact for the quadratic B^T D B of 10-node tets) and the 1-point rule for 4-node tets.
const std::vector<QuadraturePoint>& quadrature(int nodes_per_element) {
  static const std::vector<QuadraturePoint> four = [] {
    const double a = 0.5854101966249685, b = 0.1381966011250105;
    return std::vector<QuadraturePoint>{{Vec3(b, b, b), 1.0 / 24}, {Vec3(a, b, b), 1.0 / 24},
                                        {Vec3(b, a, b), 1.0 / 24}, {Vec3(b, b, a), 1.0 / 24}};
  }();
  static const std::vector<QuadraturePoint> one = {{Vec3(0.25, 0.25, 0.25), 1.0 / 6}};
  return nodes_per_element == 10 ? four : one;
}

// Natural coordinates of the element's nodes (corners, then mid-edges in C3D10 order).
const std::array<Vec3, 10>& node_naturals() {
  static const std::array<Vec3, 10> x = {Vec3(0, 0, 0),     Vec3(1, 0, 0),     Vec3(0, 1, 0),   Vec3(0, 0, 1),
                                         Vec3(0.5, 0, 0),   Vec3(0.5, 0.5, 0), Vec3(0, 0.5, 0), Vec3(0, 0, 0.5),
                                         Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  return x;
}

// Shape-function derivatives with respect to the natural coordinates: row a = dN_a/d(xi, eta, zeta).
Eigen::MatrixXd shape_derivatives(int nodes_per_element, const Vec3& xi) {
  Eigen::MatrixXd d(nodes_per_element, 3);
  if (nodes_per_element == 4) {
    d << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    return d;
  }
  // Barycentric L0 = 1 - xi - eta - zeta, L1 = xi, L2 = eta, L3 = zeta; dL/dnatural rows:
  const double L[4] = {1 - xi.sum(), xi.x(), xi.y(), xi.z()};
  const Vec3 dL[4] = {Vec3(-1, -1, -1), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  for (int i = 0; i < 4; ++i) d.row(i) = (4 * L[i] - 1) * dL[i].transpose();  // N_i = L_i (2 L_i - 1)
  static constexpr int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  for (int m = 0; m < 6; ++m) {  // N = 4 L_i L_j
    const int i = kEdge[m][0], j = kEdge[m][1];
    d.row(4 + m) = 4 * (L[i] * dL[j] + L[j] * dL[i]).transpose();
  }
  return d;
}

// Gradients of the shape functions in physical space (row a = grad N_a) and det J at a natural point.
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

// Strain-displacement matrix, Voigt order (xx, yy, zz, xy, yz, zx) with engineering shear strains.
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

// Isotropic elasticity matrix: the λ (∇·u)(∇·v) and 2μ ε:ε terms of the weak form.
Mat6 elasticity_matrix(const Material& m) {
  const double lambda = m.lambda_mpa(), mu = m.mu_mpa();
  Mat6 D = Mat6::Zero();
  D.topLeftCorner<3, 3>().setConstant(lambda);           // λ (∇·u)(∇·v)
  D.topLeftCorner<3, 3>().diagonal().array() += 2 * mu;  // 2μ ε_ii ε_ii
  D.bottomRightCorner<3, 3>().diagonal().setConstant(mu);  // 2μ ε_ij ε_ij, i≠j, with γ = 2ε
  return D;
}

// ---- constraints -------------------------------------------------------------------------------

// Rejects a load case whose constraints leave a rigid-body mode: the six modes u = t + ω × x, restricted to
// the constrained directions d (rows [d, x × d]), must have full rank.
void check_rigid_body_modes(const TetMesh& mesh, const std::vector<std::pair<int, Vec3>>& constrained) {
  if (constrained.empty())
    throw std::invalid_argument("too few constraints: nothing is fixed, the solid can move freely; add a \"fixed\" "
                                "selector");
  Vec3 centre = Vec3::Zero();
  for (const auto& [node, d] : constrained) centre += mesh.nodes[node];
  centre /= static_cast<double>(constrained.size());
  double scale = 0;
  for (const auto& [node, d] : constrained) scale = std::max(scale, (mesh.nodes[node] - centre).norm());
  scale = std::max(scale, 1e-12);
  Mat6 M = Mat6::Zero();
  for (const auto& [node, d] : constrained) {
    Vec6 row;
    row << d, ((mesh.nodes[node] - centre) / scale).cross(d);
    M += row * row.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat6> eig(M);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
  if (!(lo > 1e-9 * hi))
    throw std::invalid_argument("too few constraints: the fixed and roller supports leave a rigid-body mode (the solid "
                                "could translate or rotate); fix more faces or faces that are not all on one line");
}

// Axis-aligned roller normals are eliminated exactly; this tells whether n is one.
int axis_of(const Vec3& n) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(n[k]) - 1.0) < 1e-9) return k;
  return -1;
}

}  // namespace

double von_mises(const Vec6& s) {
  return std::sqrt(0.5 * ((s[0] - s[1]) * (s[0] - s[1]) + (s[1] - s[2]) * (s[1] - s[2]) + (s[2] - s[0]) * (s[2] - s[0])) +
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

ElasticSolution solve_elasticity(const TetMesh& mesh, const Material& material, const LoadCase& load) {
  validate(material);
  const int n = mesh.nodes_per_element;
  if (n != 4 && n != 10) throw std::invalid_argument("elements must have 4 or 10 nodes");
  if (mesh.element_count() == 0) throw std::invalid_argument("the mesh has no elements");
  const std::size_t nodes = mesh.nodes.size(), dofs = 3 * nodes;
  ElasticSolution sol;
  sol.dofs = dofs;
  sol.gauss_points_per_element = static_cast<int>(quadrature(n).size());

  // ---- setup: constraints, dof numbering ----
  std::vector<char> constrained(dofs, 0);
  std::vector<std::pair<int, Vec3>> directions;  // for the rigid-body check
  std::vector<RollerNode> penalty_rollers;
  for (int v : load.fixed_nodes) {
    if (v < 0 || static_cast<std::size_t>(v) >= nodes) throw std::invalid_argument("fixed node index out of range");
    for (int k = 0; k < 3; ++k) {
      constrained[3 * v + k] = 1;
      directions.emplace_back(v, Vec3::Unit(k));
    }
  }
  for (const RollerNode& r : load.roller_nodes) {
    if (r.node < 0 || static_cast<std::size_t>(r.node) >= nodes) throw std::invalid_argument("roller node out of range");
    const Vec3 d = r.normal.normalized();
    directions.emplace_back(r.node, d);
    const int k = axis_of(d);
    if (k >= 0)
      constrained[3 * r.node + k] = 1;
    else
      penalty_rollers.push_back({r.node, d});
  }
  check_rigid_body_modes(mesh, directions);
  std::vector<int> free_index(dofs, -1);
  int nfree = 0;
  for (std::size_t i = 0; i < dofs; ++i)
    if (!constrained[i]) free_index[i] = nfree++;
  sol.free_dofs = static_cast<std::size_t>(nfree);

  // ---- load vector: consistent nodal forces of the pressure, f_a = ∫ N_a (-p n) dA ----
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs);
  for (const PressureFace& pf : load.pressure) {
    const auto& v = pf.face.nodes;
    const Vec3 &x0 = mesh.nodes[v[0]], &x1 = mesh.nodes[v[1]], &x2 = mesh.nodes[v[2]];
    const Vec3 area_normal = 0.5 * (x1 - x0).cross(x2 - x0);  // |.| = area, direction outward
    const Vec3 force = -pf.pressure_mpa * area_normal;        // total force on the face, N
    if (n == 10) {
      // On a flat 6-node triangle ∫ N_corner dA = 0 and ∫ N_mid dA = A/3: the load goes to the mid-sides.
      for (int k = 3; k < 6; ++k) f.segment<3>(3 * v[k]) += force / 3.0;
    } else {
      for (int k = 0; k < 3; ++k) f.segment<3>(3 * v[k]) += force / 3.0;
    }
    sol.applied_force += force;
  }

  // ---- sparsity pattern of the reduced system (lower triangle, column-major) ----
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<int>> node_neighbours(nodes);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* el = mesh.element(e);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) node_neighbours[el[a]].push_back(el[b]);
  }
  for (auto& list : node_neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::vector<int> outer(nfree + 1, 0);
  for (std::size_t c = 0; c < dofs; ++c) {
    if (free_index[c] < 0) continue;
    int count = 0;
    for (int w : node_neighbours[c / 3])
      for (int k = 0; k < 3; ++k) {
        const int r = free_index[3 * w + k];
        count += r >= free_index[c];
      }
    outer[free_index[c] + 1] = count;
  }
  for (int c = 0; c < nfree; ++c) outer[c + 1] += outer[c];
  std::vector<int> inner(outer.back());
  for (std::size_t c = 0; c < dofs; ++c) {
    if (free_index[c] < 0) continue;
    int pos = outer[free_index[c]];
    for (int w : node_neighbours[c / 3])
      for (int k = 0; k < 3; ++k) {
        const int r = free_index[3 * w + k];
        if (r >= free_index[c]) inner[pos++] = r;
      }
    std::sort(inner.begin() + outer[free_index[c]], inner.begin() + pos);
  }
  node_neighbours = {};
  std::vector<double> values(inner.size(), 0.0);
  auto slot = [&](int row, int col) {  // row >= col, both free
    const auto begin = inner.begin() + outer[col], end = inner.begin() + outer[col + 1];
    return static_cast<std::size_t>(std::lower_bound(begin, end, row) - inner.begin());
  };

  // ---- assemble: K = Σ_e Σ_q Bᵀ D B JxW into the reduced matrix (elimination of constrained dofs) ----
  std::string first_error;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t e = 0; e < static_cast<std::ptrdiff_t>(mesh.element_count()); ++e) {
    Eigen::MatrixXd Ke;
    try {
      Ke = element_stiffness(mesh, e, material);
    } catch (const std::invalid_argument& ex) {
#pragma omp critical
      if (first_error.empty()) first_error = ex.what();
      continue;
    }
    const int* el = mesh.element(e);
    for (int a = 0; a < n; ++a)
      for (int i = 0; i < 3; ++i) {
        const int col = free_index[3 * el[a] + i];
        if (col < 0) continue;
        for (int b = 0; b < n; ++b)
          for (int j = 0; j < 3; ++j) {
            const int row = free_index[3 * el[b] + j];
            if (row < col) continue;  // constrained (row < 0) or upper triangle
            const std::size_t s = slot(row, col);
#pragma omp atomic
            values[s] += Ke(3 * b + j, 3 * a + i);
          }
      }
  }
  if (!first_error.empty()) throw std::invalid_argument(first_error);
  // Rollers with oblique normals: a stiff spring along the normal (penalty), 1e8 x the largest diagonal.
  if (!penalty_rollers.empty()) {
    double diag = 0;
    for (int c = 0; c < nfree; ++c) diag = std::max(diag, values[outer[c]]);
    const double k = 1e8 * diag;
    for (const RollerNode& r : penalty_rollers)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j <= i; ++j) {
          const int row = free_index[3 * r.node + i], col = free_index[3 * r.node + j];
          if (row < 0 || col < 0) continue;
          values[slot(std::max(row, col), std::min(row, col))] += k * r.normal[i] * r.normal[j];
        }
  }
  Eigen::Map<const SparseMatrix> K(nfree, nfree, static_cast<int>(values.size()), outer.data(), inner.data(),
                                   values.data());
  Eigen::VectorXd f_free(nfree);
  for (std::size_t i = 0; i < dofs; ++i)
    if (free_index[i] >= 0) f_free[free_index[i]] = f[i];
  sol.assemble_s = seconds_since(t0);

  // ---- solve: sparse Cholesky (CHOLMOD, supernodal, on the optimized BLAS) ----
  t0 = std::chrono::steady_clock::now();
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> cholesky;
  cholesky.cholmod().print = 0;  // its errors are reported below, in one line
  cholesky.analyzePattern(K);
  // CHOLMOD's int interface refuses factors with more than 2^31 entries ("problem too large") and leaves no
  // factor, which Eigen's factorize() would then dereference: stop here with the reason instead.
  if (cholesky.cholmod().status != CHOLMOD_OK)
    throw std::runtime_error("the system (" + std::to_string(nfree) + " free dofs) is too large for the direct solver " +
                             (cholesky.cholmod().status == CHOLMOD_OUT_OF_MEMORY ? "(out of memory)" : "(factor too large)") +
                             "; use a larger mesh.max_edge_mm or coarser mesh.local sizes");
  cholesky.factorize(K);
  if (cholesky.info() != Eigen::Success)
    throw std::invalid_argument("too few constraints or a disconnected mesh: the stiffness matrix is not positive "
                                "definite; fix every separate piece of the solid");
  const Eigen::VectorXd u_free = cholesky.solve(f_free);
  sol.solver = "CHOLMOD supernodal LLT";
  const Eigen::VectorXd r = K.selfadjointView<Eigen::Lower>() * u_free - f_free;
  sol.relative_residual = f_free.norm() > 0 ? r.norm() / f_free.norm() : r.norm();
  sol.displacement = Eigen::VectorXd::Zero(dofs);
  for (std::size_t i = 0; i < dofs; ++i)
    if (free_index[i] >= 0) sol.displacement[i] = u_free[free_index[i]];
  sol.compliance_nmm = f.dot(sol.displacement);
  sol.solve_s = seconds_since(t0);

  // ---- recover stresses (Gauss points, nodal averages) and internal forces for the reactions ----
  t0 = std::chrono::steady_clock::now();
  const Mat6 D = elasticity_matrix(material);
  const auto& qp = quadrature(n);
  const std::size_t ne = mesh.element_count();
  sol.von_mises_gauss.assign(ne * qp.size(), 0.0);
  sol.gauss_points.assign(ne * qp.size(), Vec3::Zero());
  sol.gauss_volumes.assign(ne * qp.size(), 0.0);
  std::vector<double> nodal_sum(nodes, 0.0);
  std::vector<int> nodal_count(nodes, 0);
  Eigen::VectorXd internal = Eigen::VectorXd::Zero(dofs);
#pragma omp parallel
  {
    std::vector<double> local_sum(nodes, 0.0);
    std::vector<int> local_count(nodes, 0);
    Eigen::VectorXd local_internal = Eigen::VectorXd::Zero(dofs);
#pragma omp for schedule(static)
    for (std::ptrdiff_t e = 0; e < static_cast<std::ptrdiff_t>(ne); ++e) {
      const int* el = mesh.element(e);
      Eigen::VectorXd ue(3 * n);
      for (int a = 0; a < n; ++a) ue.segment<3>(3 * a) = sol.displacement.segment<3>(3 * el[a]);
      for (std::size_t q = 0; q < qp.size(); ++q) {
        double det = 0;
        const Eigen::MatrixXd B = strain_displacement(shape_gradients(mesh, el, qp[q].natural, &det));
        const Vec6 sigma = D * (B * ue);
        sol.von_mises_gauss[e * qp.size() + q] = von_mises(sigma);
        sol.gauss_volumes[e * qp.size() + q] = det * qp[q].weight;
        const Eigen::VectorXd fe = B.transpose() * sigma * (det * qp[q].weight);  // ∫ Bᵀ σ dV
        for (int a = 0; a < n; ++a) local_internal.segment<3>(3 * el[a]) += fe.segment<3>(3 * a);
      }
      // Gauss point positions: x(ξ) with linear geometry (straight-edged elements).
      for (std::size_t q = 0; q < qp.size(); ++q) {
        const Vec3& xi = qp[q].natural;
        const double L[4] = {1 - xi.sum(), xi.x(), xi.y(), xi.z()};
        Vec3 x = Vec3::Zero();
        for (int a = 0; a < 4; ++a) x += L[a] * mesh.nodes[el[a]];
        sol.gauss_points[e * qp.size() + q] = x;
      }
      for (int a = 0; a < n; ++a) {
        double det = 0;
        const Eigen::MatrixXd B = strain_displacement(shape_gradients(mesh, el, node_naturals()[a], &det));
        local_sum[el[a]] += von_mises(D * (B * ue));
        ++local_count[el[a]];
      }
    }
#pragma omp critical
    {
      for (std::size_t v = 0; v < nodes; ++v) {
        nodal_sum[v] += local_sum[v];
        nodal_count[v] += local_count[v];
      }
      internal += local_internal;
    }
  }
  sol.von_mises_nodal.resize(nodes);
  for (std::size_t v = 0; v < nodes; ++v) sol.von_mises_nodal[v] = nodal_count[v] ? nodal_sum[v] / nodal_count[v] : 0;
  // Reactions: what the supports push back with, R = K u - f at the constrained dofs (and penalty rollers).
  sol.reaction = Eigen::VectorXd::Zero(dofs);
  for (std::size_t i = 0; i < dofs; ++i)
    if (constrained[i]) sol.reaction[i] = internal[i] - f[i];
  for (const RollerNode& r : penalty_rollers)
    sol.reaction.segment<3>(3 * r.node) += (internal.segment<3>(3 * r.node) - f.segment<3>(3 * r.node));
  for (std::size_t v = 0; v < nodes; ++v) sol.reaction_force += sol.reaction.segment<3>(3 * v);
  const double applied = sol.applied_force.norm();
  sol.equilibrium_error = applied > 0 ? (sol.applied_force + sol.reaction_force).norm() / applied : 0;
  sol.recover_s = seconds_since(t0);
  return sol;
}

}  // namespace orthocast::fem
