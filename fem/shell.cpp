#include "fem/shell.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "fem/linear_solver.hpp"

namespace orthocast::fem {
namespace {

using Vec2 = Eigen::Vector2d;
using Matrix18 = Eigen::Matrix<double, 18, 18>;
constexpr int kDofsPerPoint = 6;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Plane-stress elasticity E / (1 - ν²) [1 ν 0; ν 1 0; 0 0 (1 - ν) / 2].
Eigen::Matrix3d plane_stress(const Material& m) {
  Eigen::Matrix3d c;
  c << 1, m.nu, 0, m.nu, 1, 0, 0, 0, 0.5 * (1 - m.nu);
  return c * (m.E_mpa / (1 - m.nu * m.nu));
}

double twice_area(const std::array<Vec2, 3>& p) {
  return (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) - (p[2].x() - p[0].x()) * (p[1].y() - p[0].y());
}

// CST: ε = B u for (u1, v1, u2, v2, u3, v3), and the rigid in-plane rotation ω = g·u.
struct Membrane {
  Eigen::Matrix<double, 3, 6> B;
  Eigen::Matrix<double, 1, 6> rotation;
};
Membrane membrane(const std::array<Vec2, 3>& p) {
  const double a2 = twice_area(p);
  Membrane m;
  m.B.setZero();
  for (int i = 0; i < 3; ++i) {
    const Vec2& pj = p[(i + 1) % 3];
    const Vec2& pk = p[(i + 2) % 3];
    const double b = (pj.y() - pk.y()) / a2, c = (pk.x() - pj.x()) / a2;  // ∂N_i/∂x, ∂N_i/∂y
    m.B(0, 2 * i) = b;
    m.B(1, 2 * i + 1) = c;
    m.B(2, 2 * i) = c;
    m.B(2, 2 * i + 1) = b;
    m.rotation(0, 2 * i) = -0.5 * c;
    m.rotation(0, 2 * i + 1) = 0.5 * b;
  }
  return m;
}

// Where a corner's dofs sit in the facet's 18: membrane (u, v), bending (w, θx, θy), drilling θz.
constexpr int membrane_dof(int k) { return kDofsPerPoint * (k / 2) + k % 2; }
constexpr int bending_dof(int k) { return kDofsPerPoint * (k / 3) + 2 + k % 3; }
constexpr int drilling_dof(int corner) { return kDofsPerPoint * corner + 5; }

// The facet's frame: rows e1 (first edge), e2, n (the facet's normal), and its corners in it.
struct FacetFrame {
  Eigen::Matrix3d R;
  std::array<Vec2, 3> local;
};
FacetFrame facet_frame(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = (b - a).normalized();
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 e2 = n.cross(e1);
  FacetFrame f;
  f.R.row(0) = e1;
  f.R.row(1) = e2;
  f.R.row(2) = n;
  for (int i = 0; i < 3; ++i) {
    const Vec3 d = (i == 0 ? a : i == 1 ? b : c) - a;
    f.local[static_cast<std::size_t>(i)] = Vec2(d.dot(e1), d.dot(e2));
  }
  return f;
}

// K_global = Tᵀ K_local T, T = diag(R, R, R, R, R, R): block by 3 x 3 block.
Matrix18 to_global(const Matrix18& k, const Eigen::Matrix3d& R) {
  Matrix18 g;
  for (int bi = 0; bi < 6; ++bi)
    for (int bj = 0; bj < 6; ++bj)
      g.block<3, 3>(3 * bi, 3 * bj).noalias() = R.transpose() * k.block<3, 3>(3 * bi, 3 * bj) * R;
  return g;
}

double von_mises(const Eigen::Matrix3d& s) {
  const double d = (s(0, 0) - s(1, 1)) * (s(0, 0) - s(1, 1)) + (s(1, 1) - s(2, 2)) * (s(1, 1) - s(2, 2)) +
                   (s(2, 2) - s(0, 0)) * (s(2, 2) - s(0, 0));
  return std::sqrt(0.5 * d + 3 * (s(0, 1) * s(0, 1) + s(1, 2) * s(1, 2) + s(0, 2) * s(0, 2)));
}

// The consistent nodal forces of an edge load (exact: the line load is affine along each edge).
void add_edge_load(const ShellMesh& mesh, const ShellEdgeLoad& load, Eigen::VectorXd& f) {
  double length = 0;
  Vec3 centroid = Vec3::Zero();
  for (const auto& e : load.edges) {
    const double l = (mesh.points[e[1]] - mesh.points[e[0]]).norm();
    length += l;
    centroid += 0.5 * l * (mesh.points[e[0]] + mesh.points[e[1]]);
  }
  if (!(length > 0)) throw std::invalid_argument("a shell edge load has no edges of positive length");
  centroid /= length;
  const Vec3 axis = load.axis.normalized();
  auto across = [&](const Vec3& x) {
    const Vec3 r = x - centroid;
    return Vec3(r - r.dot(axis) * axis);
  };
  double polar = 0;
  for (const auto& e : load.edges) {
    const Vec3 ra = across(mesh.points[e[0]]), rb = across(mesh.points[e[1]]);
    polar += (mesh.points[e[1]] - mesh.points[e[0]]).norm() / 3 * (ra.squaredNorm() + ra.dot(rb) + rb.squaredNorm());
  }
  if (load.torque_nmm != 0 && !(polar > 0)) throw std::invalid_argument("a shell torque's edges have no polar moment");
  auto q = [&](const Vec3& x) -> Vec3 {
    Vec3 v = load.force_n / length;
    if (load.torque_nmm != 0) v += load.torque_nmm / polar * axis.cross(across(x));
    return v;
  };
  for (const auto& e : load.edges) {
    const Vec3 &a = mesh.points[e[0]], &b = mesh.points[e[1]];
    const double l = (b - a).norm();
    const Vec3 qa = q(a), qb = q(b);
    f.segment<3>(kDofsPerPoint * e[0]) += l / 6 * (2 * qa + qb);
    f.segment<3>(kDofsPerPoint * e[1]) += l / 6 * (qa + 2 * qb);
  }
}

void check_inputs(const ShellMesh& mesh, const std::vector<ShellLoadCase>& cases) {
  if (mesh.points.empty() || mesh.triangles.empty()) throw std::invalid_argument("the shell mesh is empty");
  if (!(mesh.thickness_mm > 0)) throw std::invalid_argument("the shell thickness must be positive");
  const int n = static_cast<int>(mesh.points.size());
  auto in_range = [n](int i) { return i >= 0 && i < n; };
  for (const auto& t : mesh.triangles)
    if (!in_range(t[0]) || !in_range(t[1]) || !in_range(t[2]))
      throw std::invalid_argument("a shell triangle's point index is out of range");
  for (const ShellLoadCase& c : cases) {
    if (c.clamped_points.empty())
      throw std::invalid_argument("shell load case '" + c.name + "' clamps no point: the shell would be free");
    for (int p : c.clamped_points)
      if (!in_range(p)) throw std::invalid_argument("shell load case '" + c.name + "': clamped point out of range");
    for (const ShellEdgeLoad& l : c.edge_loads)
      for (const auto& e : l.edges)
        if (!in_range(e[0]) || !in_range(e[1]))
          throw std::invalid_argument("shell load case '" + c.name + "': loaded edge out of range");
  }
}

// The lower triangle of K in compressed columns, laid out in 6 x 6 node blocks: the column of dof a of point
// j holds rows a..5 of j, then all six rows of each neighbour i > j (ascending), so each column's rows are
// sorted with the diagonal first. Element entries are added in place (no triplet sort).
class BlockMatrix {
 public:
  BlockMatrix(std::size_t points, const std::vector<std::array<int, 3>>& triangles) : upper_(points) {
    for (const auto& t : triangles)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (t[i] > t[j]) upper_[t[j]].push_back(t[i]);
    K.size = kDofsPerPoint * static_cast<int>(points);
    K.column_start.assign(static_cast<std::size_t>(K.size) + 1, 0);
    for (std::size_t j = 0; j < points; ++j) {
      auto& n = upper_[j];
      std::sort(n.begin(), n.end());
      n.erase(std::unique(n.begin(), n.end()), n.end());
      for (int a = 0; a < kDofsPerPoint; ++a) {
        const int c = kDofsPerPoint * static_cast<int>(j) + a;
        K.column_start[c + 1] = K.column_start[c] + (kDofsPerPoint - a) + kDofsPerPoint * static_cast<int>(n.size());
        for (int b = a; b < kDofsPerPoint; ++b) K.row_index.push_back(c + b - a);
        for (int i : n)
          for (int b = 0; b < kDofsPerPoint; ++b) K.row_index.push_back(kDofsPerPoint * i + b);
      }
    }
    K.value.assign(K.row_index.size(), 0.0);
  }
  // Adds the facet's global 18 x 18 matrix (corners `t`).
  void add(const std::array<int, 3>& t, const Matrix18& k) {
    for (int ci = 0; ci < 3; ++ci)
      for (int cj = 0; cj < 3; ++cj) {
        const int i = t[ci], j = t[cj];
        if (i < j) continue;
        const int rank = i == j ? -1
                                : static_cast<int>(std::lower_bound(upper_[j].begin(), upper_[j].end(), i) -
                                                   upper_[j].begin());
        for (int a = 0; a < kDofsPerPoint; ++a) {
          const int start = K.column_start[kDofsPerPoint * j + a];
          for (int b = i == j ? a : 0; b < kDofsPerPoint; ++b) {
            const int offset = i == j ? b - a : (kDofsPerPoint - a) + kDofsPerPoint * rank + b;
            K.value[static_cast<std::size_t>(start + offset)] += k(6 * ci + b, 6 * cj + a);
          }
        }
      }
  }
  SymmetricSparseMatrix K;

 private:
  std::vector<std::vector<int>> upper_;  // per point, its neighbours with a larger index
};

// The whole K (every dof) and each facet's frame (kept for the stress recovery).
struct Assembly {
  std::vector<FacetFrame> frame;
  SymmetricSparseMatrix K;  // the lower triangle
};
Assembly assemble(const ShellMesh& mesh, const ShellOptions& options) {
  Assembly a;
  const std::size_t ne = mesh.triangles.size();
  std::vector<Matrix18> element(ne);  // computed in parallel, then added in order
  a.frame.resize(ne);
#pragma omp parallel for schedule(static)
  for (std::size_t e = 0; e < ne; ++e) {
    const auto& t = mesh.triangles[e];
    a.frame[e] = facet_frame(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
    if (!(twice_area(a.frame[e].local) > 0)) continue;  // a degenerate facet carries nothing (checked below)
    element[e] = to_global(
        shell_facet_stiffness(a.frame[e].local, mesh.thickness_mm, options.material, options.drilling_factor),
        a.frame[e].R);
  }
  BlockMatrix K(mesh.points.size(), mesh.triangles);
  for (std::size_t e = 0; e < ne; ++e) {
    if (!(twice_area(a.frame[e].local) > 0))
      throw std::invalid_argument("shell facet " + std::to_string(e) + " is degenerate (zero area)");
    K.add(mesh.triangles[e], element[e]);
  }
  a.K = std::move(K.K);
  return a;
}

// The lower triangle of K restricted to the free dofs (numbered by `free_index`, -1 for a clamped dof): free
// dofs keep their order, so each column's rows stay sorted with the diagonal first.
SymmetricSparseMatrix reduced(const SymmetricSparseMatrix& full, const std::vector<int>& free_index, int free_count) {
  SymmetricSparseMatrix K;
  K.size = free_count;
  K.column_start.reserve(static_cast<std::size_t>(free_count) + 1);
  K.row_index.reserve(full.row_index.size());
  K.value.reserve(full.value.size());
  K.column_start.push_back(0);
  for (int c = 0; c < full.size; ++c) {
    if (free_index[c] < 0) continue;
    for (int k = full.column_start[c]; k < full.column_start[c + 1]; ++k) {
      const int r = free_index[full.row_index[k]];
      if (r < 0) continue;
      K.row_index.push_back(r);
      K.value.push_back(full.value[k]);
    }
    K.column_start.push_back(static_cast<int>(K.row_index.size()));
  }
  return K;
}

// Nodal von Mises on both faces, the peaks beyond and within the band, and the displacement peak.
void recover(const ShellMesh& mesh, const Assembly& a, const ShellOptions& options,
             const std::vector<char>& near_support, ShellCaseResult& r) {
  const std::size_t np = mesh.points.size();
  const double t = mesh.thickness_mm;
  const Eigen::Matrix3d C = plane_stress(options.material);
  std::vector<Eigen::Matrix3d> top(np, Eigen::Matrix3d::Zero()), bottom(np, Eigen::Matrix3d::Zero());
  std::vector<int> count(np, 0);
  static constexpr std::array<std::array<double, 2>, 3> kCorners{{{0, 0}, {1, 0}, {0, 1}}};
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& tri = mesh.triangles[e];
    const FacetFrame& f = a.frame[e];
    Eigen::Matrix<double, 18, 1> ul;
    for (int i = 0; i < 3; ++i) {
      ul.segment<3>(6 * i) = f.R * r.displacement.segment<3>(kDofsPerPoint * tri[i]);
      ul.segment<3>(6 * i + 3) = f.R * r.displacement.segment<3>(kDofsPerPoint * tri[i] + 3);
    }
    Eigen::Matrix<double, 6, 1> um;
    Eigen::Matrix<double, 9, 1> ub;
    for (int k = 0; k < 6; ++k) um(k) = ul(membrane_dof(k));
    for (int k = 0; k < 9; ++k) ub(k) = ul(bending_dof(k));
    const Eigen::Vector3d membrane_stress = C * (membrane(f.local).B * um);
    auto tensor = [&](const Eigen::Vector3d& s) {
      const Eigen::Matrix3d P = f.R.topRows<2>().transpose() * (Eigen::Matrix2d() << s(0), s(2), s(2), s(1)).finished() *
                                f.R.topRows<2>();
      return P;
    };
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d kappa = dkt_curvature_matrix(f.local, kCorners[i][0], kCorners[i][1]) * ub;
      const Eigen::Vector3d bending_stress = C * kappa * (0.5 * t);  // E z κ / (1 - ν²) at z = ±t/2
      top[tri[i]] += tensor(membrane_stress + bending_stress);
      bottom[tri[i]] += tensor(membrane_stress - bending_stress);
      ++count[tri[i]];
    }
  }
  r.von_mises_top_mpa.assign(np, 0);
  r.von_mises_bottom_mpa.assign(np, 0);
  for (std::size_t p = 0; p < np; ++p) {
    const double u = r.displacement.segment<3>(kDofsPerPoint * p).norm();
    if (u > r.max_displacement_mm) r.max_displacement_mm = u, r.max_displacement_at = mesh.points[p];
    if (count[p] == 0) continue;
    r.von_mises_top_mpa[p] = von_mises(top[p] / count[p]);
    r.von_mises_bottom_mpa[p] = von_mises(bottom[p] / count[p]);
    const double vm = std::max(r.von_mises_top_mpa[p], r.von_mises_bottom_mpa[p]);
    if (near_support[p]) {
      r.max_von_mises_near_supports_mpa = std::max(r.max_von_mises_near_supports_mpa, vm);
    } else if (vm > r.max_von_mises_mpa) {
      r.max_von_mises_mpa = vm, r.max_von_mises_at = mesh.points[p];
    }
  }
  r.min_safety_factor = r.max_von_mises_mpa > 0 ? options.material.allowable() / r.max_von_mises_mpa
                                                 : std::numeric_limits<double>::infinity();
}

// Points within the band of the case's clamped points and loaded edges.
std::vector<char> near_supports(const ShellMesh& mesh, const ShellLoadCase& c, double band_mm) {
  std::vector<char> near(mesh.points.size(), 0);  // char, not bool: written from several threads
  if (!(band_mm > 0)) return near;
  std::vector<Vec3> sources;
  for (int p : c.clamped_points) sources.push_back(mesh.points[p]);
  for (const ShellEdgeLoad& l : c.edge_loads)
    for (const auto& e : l.edges) sources.push_back(mesh.points[e[0]]), sources.push_back(mesh.points[e[1]]);
  const double band2 = band_mm * band_mm;
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < mesh.points.size(); ++p)
    for (const Vec3& s : sources)
      if ((mesh.points[p] - s).squaredNorm() <= band2) {
        near[p] = 1;
        break;
      }
  return near;
}

}  // namespace

Eigen::Matrix<double, 3, 9> dkt_curvature_matrix(const std::array<Vec2, 3>& p, double xi, double eta) {
  // Sides k = 4, 5, 6 run 2-3, 3-1, 1-2 (index 0, 1, 2 here); x_ij = x_i - x_j.
  std::array<double, 3> a, b, c, d, e;
  const std::array<std::array<int, 2>, 3> side{{{1, 2}, {2, 0}, {0, 1}}};
  for (int k = 0; k < 3; ++k) {
    const double x = p[side[k][0]].x() - p[side[k][1]].x(), y = p[side[k][0]].y() - p[side[k][1]].y();
    const double l2 = x * x + y * y;
    a[k] = -x / l2;
    b[k] = 0.75 * x * y / l2;
    c[k] = (0.25 * x * x - 0.5 * y * y) / l2;
    d[k] = -y / l2;
    e[k] = (0.25 * y * y - 0.5 * x * x) / l2;
  }
  // Derivatives of the six quadratic shape functions (corners 1-3, mid-sides 4-6) by ξ and η.
  const double L = 1 - xi - eta;
  const std::array<double, 6> dxi{-(4 * L - 1), 4 * xi - 1, 0, 4 * eta, -4 * eta, 4 * (L - xi)};
  const std::array<double, 6> deta{-(4 * L - 1), 0, 4 * eta - 1, 4 * xi, 4 * (L - eta), -4 * xi};
  // Hx, Hy (βx = Hx·U, βy = Hy·U) as combinations of the N's: corner i with its two sides (m: the side
  // before it, n: the side after it in 6, 4, 5 order for corners 1, 2, 3).
  auto rows = [&](const std::array<double, 6>& dN, Eigen::Matrix<double, 1, 9>& hx, Eigen::Matrix<double, 1, 9>& hy) {
    const std::array<std::array<int, 2>, 3> sides{{{2, 1}, {0, 2}, {1, 0}}};  // (side after, side before)
    for (int i = 0; i < 3; ++i) {
      const int s = sides[i][0], r = sides[i][1];
      const double Ns = dN[3 + s], Nr = dN[3 + r];
      hx(3 * i) = 1.5 * (a[s] * Ns - a[r] * Nr);
      hx(3 * i + 1) = b[r] * Nr + b[s] * Ns;
      hx(3 * i + 2) = dN[i] - c[r] * Nr - c[s] * Ns;
      hy(3 * i) = 1.5 * (d[s] * Ns - d[r] * Nr);
      hy(3 * i + 1) = -dN[i] + e[r] * Nr + e[s] * Ns;
      hy(3 * i + 2) = -hx(3 * i + 1);
    }
  };
  Eigen::Matrix<double, 1, 9> hx_xi, hy_xi, hx_eta, hy_eta;
  rows(dxi, hx_xi, hy_xi);
  rows(deta, hx_eta, hy_eta);
  const double x31 = p[2].x() - p[0].x(), x12 = p[0].x() - p[1].x();
  const double y31 = p[2].y() - p[0].y(), y12 = p[0].y() - p[1].y();
  const double a2 = x31 * y12 - x12 * y31;
  Eigen::Matrix<double, 3, 9> B;
  B.row(0) = (y31 * hx_xi + y12 * hx_eta) / a2;
  B.row(1) = (-x31 * hy_xi - x12 * hy_eta) / a2;
  B.row(2) = (-x31 * hx_xi - x12 * hx_eta + y31 * hy_xi + y12 * hy_eta) / a2;
  return B;
}

Eigen::Matrix<double, 18, 18> shell_facet_stiffness(const std::array<Vec2, 3>& p, double t, const Material& m,
                                                    double drilling_factor) {
  const double area = 0.5 * twice_area(p);
  const Eigen::Matrix3d C = plane_stress(m);
  Matrix18 k = Matrix18::Zero();
  const Membrane mem = membrane(p);
  const Eigen::Matrix<double, 6, 6> km = area * t * mem.B.transpose() * C * mem.B;
  // DKT: the curvature is linear, so the 3-point (mid-side) rule integrates Bᵀ D B exactly.
  Eigen::Matrix<double, 9, 9> kb = Eigen::Matrix<double, 9, 9>::Zero();
  const Eigen::Matrix3d D = C * (t * t * t / 12);
  static constexpr std::array<std::array<double, 2>, 3> kMidSides{{{0.5, 0}, {0.5, 0.5}, {0, 0.5}}};
  for (const auto& q : kMidSides) {
    const Eigen::Matrix<double, 3, 9> B = dkt_curvature_matrix(p, q[0], q[1]);
    kb += (area / 3) * B.transpose() * D * B;
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) k(membrane_dof(i), membrane_dof(j)) += km(i, j);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) k(bending_dof(i), bending_dof(j)) += kb(i, j);
  // Drilling: (γ t A / 3) Σ_corners (θz_i - ω)², γ = drilling_factor G.
  const double gamma = drilling_factor * m.mu_mpa() * t * area / 3;
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix<double, 18, 1> g = Eigen::Matrix<double, 18, 1>::Zero();
    g(drilling_dof(i)) = 1;
    for (int j = 0; j < 6; ++j) g(membrane_dof(j)) -= mem.rotation(0, j);
    k += gamma * g * g.transpose();
  }
  return k;
}

ShellAnalysisResult analyze_shell(const ShellMesh& mesh, const std::vector<ShellLoadCase>& cases,
                                  const ShellOptions& options) {
  check_inputs(mesh, cases);
  validate(options.material);
  ShellAnalysisResult result;
  double t0 = now_s();
  const Assembly a = assemble(mesh, options);
  const SymmetricSparseMatrix& K_all = a.K;
  result.assemble_s = now_s() - t0;
  const int n = K_all.size;
  result.dofs = static_cast<std::size_t>(n);
  result.cases.resize(cases.size());

  // Cases with the same clamped set share a factorization.
  std::map<std::vector<int>, std::vector<std::size_t>> groups;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::vector<int> key = cases[c].clamped_points;
    std::sort(key.begin(), key.end());
    key.erase(std::unique(key.begin(), key.end()), key.end());
    groups[key].push_back(c);
  }
  double size = 0;  // the mesh's size, for the moment equilibrium's scale
  for (const Vec3& p : mesh.points) size = std::max(size, (p - mesh.points.front()).norm());
  for (const auto& [clamped, members] : groups) {
    t0 = now_s();
    std::vector<int> free_index(static_cast<std::size_t>(n), 0);
    for (int p : clamped)
      for (int k = 0; k < kDofsPerPoint; ++k) free_index[kDofsPerPoint * p + k] = -1;
    int free_count = 0;
    for (int& f : free_index)
      if (f == 0) f = free_count++;
    const std::unique_ptr<LinearSolver> solver = make_cholmod_solver();
    solver->factorize(reduced(K_all, free_index, free_count), 0);
    ++result.factorizations;
    result.free_dofs = std::max(result.free_dofs, static_cast<std::size_t>(free_count));
    for (std::size_t c : members) {
      ShellCaseResult& r = result.cases[c];
      r.name = cases[c].name;
      r.kind = cases[c].kind;
      Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
      for (const ShellEdgeLoad& l : cases[c].edge_loads) add_edge_load(mesh, l, f);
      Eigen::VectorXd rhs(free_count);
      for (int i = 0; i < n; ++i)
        if (free_index[i] >= 0) rhs(free_index[i]) = f(i);
      const Eigen::VectorXd u_free = solver->solve(rhs, 0);
      r.displacement = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n; ++i)
        if (free_index[i] >= 0) r.displacement(i) = u_free(free_index[i]);
      // Reactions: K u - f at the clamped dofs; equilibrium of forces and moments about the origin.
      const Eigen::VectorXd residual = K_all.multiply(r.displacement) - f;
      double load_scale = 0;
      for (std::size_t p = 0; p < mesh.points.size(); ++p) {
        const Vec3 fp = f.segment<3>(kDofsPerPoint * p);
        load_scale += fp.norm();
        r.applied_force += fp;
        r.applied_moment += mesh.points[p].cross(fp);
      }
      for (int p : clamped) {
        const Vec3 rf = residual.segment<3>(kDofsPerPoint * p);
        r.reaction_force += rf;
        r.reaction_moment += mesh.points[p].cross(rf) + Vec3(residual.segment<3>(kDofsPerPoint * p + 3));
      }
      if (load_scale > 0) {
        r.equilibrium_error = (r.applied_force + r.reaction_force).norm() / load_scale;
        r.moment_equilibrium_error =
            (r.applied_moment + r.reaction_moment).norm() / (load_scale * std::max(size, 1.0));
      }
      r.compliance_nmm = f.dot(r.displacement);
    }
    result.solve_s += now_s() - t0;
  }
  t0 = now_s();
#pragma omp parallel for schedule(dynamic)
  for (std::size_t c = 0; c < cases.size(); ++c)
    recover(mesh, a, options, near_supports(mesh, cases[c], options.exclude_near_supports_mm), result.cases[c]);
  result.recover_s = now_s() - t0;
  for (std::size_t c = 1; c < result.cases.size(); ++c)
    if (result.cases[c].min_safety_factor < result.governing().min_safety_factor)
      result.governing_case = static_cast<int>(c);
  return result;
}

}  // namespace orthocast::fem
