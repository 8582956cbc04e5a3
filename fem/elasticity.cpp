#include "fem/elasticity.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "fem/elasticity_internal.hpp"
#include "fem/tet_element.hpp"

namespace orthocast::fem {
using detail::DofMap;
using detail::group_by_supports;
using detail::number_for_group;
using detail::SupportGroup;
using detail::unknown_geometry;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Rejects a load case whose constraints leave a rigid-body mode: the six modes u = t + ω × x, restricted to
// the constrained directions d (rows [d, x × d]), must have full rank.
void check_rigid_body_modes(const TetMesh& mesh, const std::vector<std::pair<int, Vec3>>& constrained) {
  if (constrained.empty())
    throw std::invalid_argument(
        "too few constraints: nothing is fixed, the solid can move freely; add a \"fixed\" "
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
    throw std::invalid_argument(
        "too few constraints: the fixed and roller supports leave a rigid-body mode (the solid "
        "could translate or rotate); fix more faces or faces that are not all on one line");
}

// Axis-aligned roller normals are eliminated exactly; this tells whether n is one.
int axis_of(const Vec3& n) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(n[k]) - 1.0) < 1e-9) return k;
  return -1;
}

// setup: the constraints (fixed nodes, rollers), the rigid-body check, the numbering of the free dofs.
DofMap setup_dofs(const TetMesh& mesh, const LoadCase& load) {
  const std::size_t nodes = mesh.nodes.size(), dofs = 3 * nodes;
  DofMap map;
  map.constrained.assign(dofs, 0);
  std::vector<std::pair<int, Vec3>> directions;  // for the rigid-body check
  for (int v : load.fixed_nodes) {
    if (v < 0 || static_cast<std::size_t>(v) >= nodes)
      throw std::invalid_argument("fixed node index out of range");
    for (int k = 0; k < 3; ++k) {
      map.constrained[3 * v + k] = 1;
      directions.emplace_back(v, Vec3::Unit(k));
    }
  }
  for (const PrescribedNode& p : load.prescribed_nodes) {
    if (p.node < 0 || static_cast<std::size_t>(p.node) >= nodes)
      throw std::invalid_argument("prescribed node index out of range");
    if (!p.displacement_mm.allFinite())
      throw std::invalid_argument("a prescribed displacement is not finite");
    for (int k = 0; k < 3; ++k) {
      map.constrained[3 * p.node + k] = 1;
      directions.emplace_back(p.node, Vec3::Unit(k));
    }
  }
  for (const RollerNode& r : load.roller_nodes) {
    if (r.node < 0 || static_cast<std::size_t>(r.node) >= nodes)
      throw std::invalid_argument("roller node out of range");
    const Vec3 d = r.normal.normalized();
    directions.emplace_back(r.node, d);
    const int k = axis_of(d);
    if (k >= 0)
      map.constrained[3 * r.node + k] = 1;
    else
      map.penalty_rollers.push_back({r.node, d});
  }
  check_rigid_body_modes(mesh, directions);
  map.free_index.assign(dofs, -1);
  for (std::size_t i = 0; i < dofs; ++i)
    if (!map.constrained[i]) map.free_index[i] = map.free_count++;
  return map;
}

// Consistent nodal forces of the pressures and tractions, f_a = ∫ N_a t dA; their sum and moment about the
// case's moment point go to `sol`.
Eigen::VectorXd assemble_loads(const TetMesh& mesh, const LoadCase& load, ElasticSolution& sol) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * mesh.nodes.size());
  auto add = [&](int node, const Vec3& force) {
    f.segment<3>(3 * node) += force;
    sol.applied_force += force;
    sol.applied_moment += (mesh.nodes[node] - load.moment_point).cross(force);
  };
  for (const PressureFace& pf : load.pressure) pressure_face_forces(mesh, load, pf, add);
  for (const TractionLoad& t : load.tractions)
    for (const BoundaryFace& face : t.faces) traction_face_forces(mesh, t, face, add);
  return f;
}

// The prescribed displacements u_p (zero at every other dof; fixed nodes stay at zero) and their lift K u_p,
// which moves to the right-hand side: K_ff u_f = f_f - K_fp u_p. Element by element over the elements that
// touch a prescribed node (a submodel's cut: a thin layer).
Eigen::VectorXd prescribed_displacement(const TetMesh& mesh, const LoadCase& load) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(mesh.nodes.size()));
  for (const PrescribedNode& p : load.prescribed_nodes) u.segment<3>(3 * p.node) = p.displacement_mm;
  for (int v : load.fixed_nodes) u.segment<3>(3 * v).setZero();
  return u;
}

Eigen::VectorXd prescribed_lift(const TetMesh& mesh, const Material& material, const Eigen::VectorXd& u_p) {
  const int n = mesh.nodes_per_element;
  Eigen::VectorXd lift = Eigen::VectorXd::Zero(u_p.size());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* el = mesh.element(e);
    Eigen::VectorXd ue(3 * n);
    for (int a = 0; a < n; ++a) ue.segment<3>(3 * a) = u_p.segment<3>(3 * el[a]);
    if (ue.isZero(0)) continue;
    const Eigen::VectorXd fe = element_stiffness(mesh, e, material) * ue;
    for (int a = 0; a < n; ++a) lift.segment<3>(3 * el[a]) += fe.segment<3>(3 * a);
  }
  return lift;
}

// The sparsity pattern of the reduced system's lower triangle: every pair of free dofs of nodes that
// share an element.
SymmetricSparseMatrix make_sparsity_pattern(const TetMesh& mesh, const DofMap& map) {
  const int n = mesh.nodes_per_element;
  std::vector<std::vector<int>> node_neighbours(mesh.nodes.size());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* el = mesh.element(e);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) node_neighbours[el[a]].push_back(el[b]);
  }
  for (auto& list : node_neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  SymmetricSparseMatrix K;
  K.size = map.free_count;
  K.column_start.assign(map.free_count + 1, 0);
  // Rows of column c (dof `dof`, free): the free dofs of neighbouring nodes numbered at or below it.
  auto for_each_row = [&](std::size_t dof, const auto& visit) {
    for (int w : node_neighbours[dof / 3])
      for (int k = 0; k < 3; ++k)
        if (const int r = map.free_index[3 * w + k]; r >= map.free_index[dof]) visit(r);
  };
  for (std::size_t dof = 0; dof < map.free_index.size(); ++dof)
    if (map.free_index[dof] >= 0) for_each_row(dof, [&](int) { ++K.column_start[map.free_index[dof] + 1]; });
  for (int c = 0; c < map.free_count; ++c) K.column_start[c + 1] += K.column_start[c];
  K.row_index.resize(K.column_start.back());
  for (std::size_t dof = 0; dof < map.free_index.size(); ++dof) {
    if (map.free_index[dof] < 0) continue;
    const int begin = K.column_start[map.free_index[dof]];
    int pos = begin;
    for_each_row(dof, [&](int r) { K.row_index[pos++] = r; });
    std::sort(K.row_index.begin() + begin, K.row_index.begin() + pos);
  }
  K.value.assign(K.row_index.size(), 0.0);
  return K;
}

// assemble: K = Σ_e Σ_q Bᵀ D B JxW into the reduced matrix (constrained dofs eliminated: their rows and
// columns are dropped, the supports being homogeneous).
void assemble_stiffness(const TetMesh& mesh, const Material& material, const DofMap& map,
                        SymmetricSparseMatrix& K) {
  const int n = mesh.nodes_per_element;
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
        const int col = map.free_index[3 * el[a] + i];
        if (col < 0) continue;
        for (int b = 0; b < n; ++b)
          for (int j = 0; j < 3; ++j) {
            const int row = map.free_index[3 * el[b] + j];
            if (row < col) continue;  // constrained (row < 0) or upper triangle
            const std::size_t s = K.slot(row, col);
#pragma omp atomic
            K.value[s] += Ke(3 * b + j, 3 * a + i);
          }
      }
  }
  if (!first_error.empty()) throw std::invalid_argument(first_error);
}

// constraints: rollers with oblique normals become a stiff spring along the normal (penalty), 1e8 x the
// largest diagonal entry.
void apply_penalty_rollers(const DofMap& map, SymmetricSparseMatrix& K) {
  if (map.penalty_rollers.empty()) return;
  const double k = 1e8 * K.max_diagonal();
  for (const RollerNode& r : map.penalty_rollers)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) {
        const int row = map.free_index[3 * r.node + i], col = map.free_index[3 * r.node + j];
        if (row < 0 || col < 0) continue;
        K.value[K.slot(std::max(row, col), std::min(row, col))] += k * r.normal[i] * r.normal[j];
      }
}

// solve: the reduced system (its last `held` unknowns held at zero), then the displacement of every dof.
// K empty: given to the solver (LinearSolver::factorize_owning), the residual is the solver's.
void solve_reduced(const SymmetricSparseMatrix& K, const DofMap& map, const Eigen::VectorXd& f, int held,
                   const LinearSolver& solver, ElasticSolution& sol) {
  Eigen::VectorXd f_free(map.free_count);
  for (std::size_t i = 0; i < map.free_index.size(); ++i)
    if (map.free_index[i] >= 0) f_free[map.free_index[i]] = f[i];
  f_free.tail(held).setZero();  // held dofs are supports of this case: their load goes to the reaction
  const Eigen::VectorXd u_free = solver.solve(f_free, held);
  sol.solver = solver.name();
  const SolveStats stats = solver.last_solve();
  sol.solver_iterations = stats.iterations;
  sol.solver_ranks = stats.ranks;
  double residual = stats.true_residual_norm;
  if (K.size > 0) {
    Eigen::VectorXd r = K.multiply(u_free) - f_free;
    r.tail(held).setZero();
    residual = r.norm();
  } else if (residual < 0) {
    throw std::logic_error("K was released, but the solver reports no residual of its own");
  }
  sol.relative_residual = f_free.norm() > 0 ? residual / f_free.norm() : residual;
  sol.displacement = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(map.free_index.size()));
  for (std::size_t i = 0; i < map.free_index.size(); ++i)
    if (map.free_index[i] >= 0) sol.displacement[i] = u_free[map.free_index[i]];
  sol.compliance_nmm = f.dot(sol.displacement);
}

// recover: von Mises at the Gauss points (with their positions and volumes) and averaged at the nodes,
// and the internal forces ∫ Bᵀ σ dV per dof (for the reactions), for every solution at once: the element
// matrices B are the same for every load case, and computing them is most of the work.
std::vector<Eigen::VectorXd> recover_stresses(const TetMesh& mesh, const Material& material,
                                              const std::vector<ElasticSolution*>& sols) {
  const int n = mesh.nodes_per_element;
  const Mat6 D = elasticity_matrix(material);
  const auto& qp = quadrature(n);
  const std::size_t ne = mesh.element_count(), nodes = mesh.nodes.size(), cases = sols.size();
  std::vector<Vec3> gauss_points(ne * qp.size(), Vec3::Zero());
  std::vector<double> gauss_volumes(ne * qp.size(), 0.0);
  for (ElasticSolution* sol : sols) sol->von_mises_gauss.assign(ne * qp.size(), 0.0);
  std::vector<std::vector<double>> nodal_sum(cases, std::vector<double>(nodes, 0.0));
  std::vector<int> nodal_count(nodes, 0);
  std::vector<Eigen::VectorXd> internal(cases, Eigen::VectorXd::Zero(3 * nodes));
  std::string first_error;  // an exception must not leave the parallel region
#pragma omp parallel
  {
    std::vector<std::vector<double>> local_sum(cases, std::vector<double>(nodes, 0.0));
    std::vector<int> local_count(nodes, 0);
    std::vector<Eigen::VectorXd> local_internal(cases, Eigen::VectorXd::Zero(3 * nodes));
    Eigen::MatrixXd ue(3 * n, cases);  // the element's displacements, one column per case
#pragma omp for schedule(static)
    for (std::ptrdiff_t e = 0; e < static_cast<std::ptrdiff_t>(ne); ++e) try {
        const int* el = mesh.element(e);
        for (std::size_t c = 0; c < cases; ++c)
          for (int a = 0; a < n; ++a) ue.block<3, 1>(3 * a, c) = sols[c]->displacement.segment<3>(3 * el[a]);
        for (std::size_t q = 0; q < qp.size(); ++q) {
          double det = 0;
          const Eigen::MatrixXd B = strain_displacement(shape_gradients(mesh, el, qp[q].natural, &det));
          const double JxW = det * qp[q].weight;
          gauss_volumes[e * qp.size() + q] = JxW;
          gauss_points[e * qp.size() + q] = natural_to_physical(mesh, el, qp[q].natural);
          const Eigen::MatrixXd sigma = D * (B * ue);              // 6 x cases
          const Eigen::MatrixXd fe = B.transpose() * sigma * JxW;  // ∫ Bᵀ σ dV, 3n x cases
          for (std::size_t c = 0; c < cases; ++c) {
            sols[c]->von_mises_gauss[e * qp.size() + q] = von_mises(sigma.col(c));
            for (int a = 0; a < n; ++a) local_internal[c].segment<3>(3 * el[a]) += fe.block<3, 1>(3 * a, c);
          }
        }
        for (int a = 0; a < n; ++a) {
          double det = 0;
          const Eigen::MatrixXd B = strain_displacement(shape_gradients(mesh, el, node_naturals()[a], &det));
          const Eigen::MatrixXd sigma = D * (B * ue);
          for (std::size_t c = 0; c < cases; ++c) local_sum[c][el[a]] += von_mises(sigma.col(c));
          ++local_count[el[a]];
        }
      } catch (const std::invalid_argument& ex) {
#pragma omp critical
        if (first_error.empty()) first_error = ex.what();
      }
#pragma omp critical
    {
      for (std::size_t v = 0; v < nodes; ++v) nodal_count[v] += local_count[v];
      for (std::size_t c = 0; c < cases; ++c) {
        for (std::size_t v = 0; v < nodes; ++v) nodal_sum[c][v] += local_sum[c][v];
        internal[c] += local_internal[c];
      }
    }
  }
  if (!first_error.empty()) throw std::invalid_argument(first_error);
  for (std::size_t c = 0; c < cases; ++c) {
    ElasticSolution& sol = *sols[c];
    sol.gauss_points = gauss_points;
    sol.gauss_volumes = gauss_volumes;
    sol.von_mises_nodal.resize(nodes);
    for (std::size_t v = 0; v < nodes; ++v)
      sol.von_mises_nodal[v] = nodal_count[v] ? nodal_sum[c][v] / nodal_count[v] : 0;
  }
  return internal;
}

// Reactions: what the supports push back with, R = K u - f at the case's constrained dofs (and penalty
// rollers), their moment, and the equilibrium checks.
void compute_reactions(const TetMesh& mesh, const LoadCase& load, const std::vector<char>& constrained,
                       const std::vector<RollerNode>& penalty_rollers, const Eigen::VectorXd& internal,
                       const Eigen::VectorXd& f, ElasticSolution& sol) {
  const std::size_t dofs = constrained.size();
  sol.reaction = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs));
  for (std::size_t i = 0; i < dofs; ++i)
    if (constrained[i]) sol.reaction[i] = internal[i] - f[i];
  for (const RollerNode& r : penalty_rollers)
    sol.reaction.segment<3>(3 * r.node) += (internal.segment<3>(3 * r.node) - f.segment<3>(3 * r.node));
  for (std::size_t v = 0; v < dofs / 3; ++v) {
    const Vec3 r = sol.reaction.segment<3>(3 * v);
    sol.reaction_force += r;
    sol.reaction_moment += (mesh.nodes[v] - load.moment_point).cross(r);
  }
  // Relative to the load's size, Σ |f_a| (not |Σ f_a|: a torque or an inner pressure has no net force).
  double magnitude = 0;
  for (std::size_t v = 0; v < dofs / 3; ++v) magnitude += f.segment<3>(3 * v).norm();
  Eigen::AlignedBox3d box;
  for (const Vec3& x : mesh.nodes) box.extend(x);
  sol.equilibrium_error = magnitude > 0 ? (sol.applied_force + sol.reaction_force).norm() / magnitude : 0;
  sol.moment_equilibrium_error =
      magnitude > 0 ? (sol.applied_moment + sol.reaction_moment).norm() / (magnitude * box.diagonal().norm())
                    : 0;
}

}  // namespace

ElasticSolution solve_elasticity(const TetMesh& mesh, const Material& material, const LoadCase& load,
                                 LinearSolver* solver) {
  return std::move(solve_elasticity_cases(mesh, material, {load}, {}, solver).front());
}

namespace {

// A support group's stiffness, assembled and factorized with its `held` trailing unknowns held at zero; K is
// kept for the residuals unless the solver keeps its own copy (the iterative one: K is its then, freed once
// its distributed copy is made unless a held level needs it, and the residuals come from that copy).
struct GroupSystem {
  SymmetricSparseMatrix K;
  double assemble_s = 0, factorize_s = 0;
};
GroupSystem factorize_group(const TetMesh& mesh, const Material& material, const DofMap& map, int held,
                            LinearSolver& solver) {
  GroupSystem system;
  auto t0 = std::chrono::steady_clock::now();
  system.K = make_sparsity_pattern(mesh, map);
  assemble_stiffness(mesh, material, map, system.K);
  apply_penalty_rollers(map, system.K);
  system.assemble_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  if (solver.needs_unknown_geometry()) solver.set_unknown_geometry(unknown_geometry(mesh, map));
  if (solver.keeps_its_own_matrix()) {
    solver.factorize_owning(std::move(system.K), held);
    system.K = SymmetricSparseMatrix{};
  } else {
    solver.factorize(system.K, held);
  }
  system.factorize_s = seconds_since(t0);
  return system;
}

}  // namespace

std::vector<ElasticSolution> solve_elasticity_cases(const TetMesh& mesh, const Material& material,
                                                    const std::vector<LoadCase>& cases,
                                                    const std::vector<std::string>& names,
                                                    LinearSolver* solver) {
  validate(material);
  if (mesh.nodes_per_element != 4 && mesh.nodes_per_element != 10)
    throw std::invalid_argument("elements must have 4 or 10 nodes");
  if (mesh.element_count() == 0) throw std::invalid_argument("the mesh has no elements");
  if (cases.empty()) throw std::invalid_argument("no load case to solve");
  auto named = [&](int c, const std::exception& e) {
    return c < static_cast<int>(names.size()) ? "case '" + names[c] + "': " + e.what()
                                              : std::string(e.what());
  };
  std::unique_ptr<LinearSolver> own_solver;
  if (!solver) solver = (own_solver = make_linear_solver()).get();
  std::vector<ElasticSolution> solutions(cases.size());
  std::vector<Eigen::VectorXd> loads(cases.size());
  std::vector<std::vector<char>> constrained(cases.size());
  std::vector<std::vector<RollerNode>> penalty_rollers(cases.size());
  const std::vector<SupportGroup> groups = group_by_supports(cases, mesh.nodes.size());
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const SupportGroup& g = groups[gi];
    const int base = g.cases.front();
    DofMap map;
    try {
      map = setup_dofs(mesh, cases[base]);  // the rigid-body check: the others fix more
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(named(base, e));
    }
    const std::vector<int> held = number_for_group(g, map);

    GroupSystem system;
    try {
      system = factorize_group(mesh, material, map, held.back(), *solver);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(named(base, e));
    }
    const SymmetricSparseMatrix& K = system.K;
    const double assemble_s = system.assemble_s, factorize_s = system.factorize_s;
    auto t0 = std::chrono::steady_clock::now();

    for (std::size_t level = 0; level < g.cases.size(); ++level) {
      const int c = g.cases[level];
      ElasticSolution& sol = solutions[c];
      sol.dofs = 3 * mesh.nodes.size();
      sol.free_dofs = static_cast<std::size_t>(map.free_count - held[level]);
      sol.gauss_points_per_element = static_cast<int>(quadrature(mesh.nodes_per_element).size());
      sol.factorization = static_cast<int>(gi);
      sol.assemble_s = assemble_s;
      sol.factorize_s = factorize_s;
      loads[c] = assemble_loads(mesh, cases[c], sol);
      t0 = std::chrono::steady_clock::now();
      if (cases[c].prescribed_nodes.empty()) {
        solve_reduced(K, map, loads[c], held[level], *solver, sol);
      } else {  // its own group (group_by_supports): nothing held
        const Eigen::VectorXd u_p = prescribed_displacement(mesh, cases[c]);
        solve_reduced(K, map, loads[c] - prescribed_lift(mesh, material, u_p), 0, *solver, sol);
        sol.displacement += u_p;  // zero at every free dof
        sol.compliance_nmm = loads[c].dot(sol.displacement);
      }
      sol.solve_s = seconds_since(t0);
      constrained[c] = map.constrained;
      for (std::size_t i = 0; i < constrained[c].size(); ++i)
        if (map.free_index[i] >= map.free_count - held[level]) constrained[c][i] = 1;
      penalty_rollers[c] = map.penalty_rollers;
    }
  }
  // Stresses of every case in one pass, then each case's reactions.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ElasticSolution*> all;
  for (ElasticSolution& s : solutions) all.push_back(&s);
  const std::vector<Eigen::VectorXd> internal = recover_stresses(mesh, material, all);
  const double recover_s = seconds_since(t0) / static_cast<double>(cases.size());
  for (std::size_t c = 0; c < cases.size(); ++c) {
    compute_reactions(mesh, cases[c], constrained[c], penalty_rollers[c], internal[c], loads[c],
                      solutions[c]);
    solutions[c].recover_s = recover_s;
  }
  return solutions;
}

}  // namespace orthocast::fem
