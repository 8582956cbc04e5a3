// The iterative solver (PETSc CG + two-level p-multigrid) against the direct one on the same systems. Built
// into fem_tests (one process) and into fem_parallel_tests, which ctest runs under `mpirun -n 2` (rank 1
// serves the solves).
#include <gtest/gtest.h>

#include <cmath>

#include "fem/elasticity.hpp"
#include "fem/fem_meshes.hpp"
#include "fem/linear_solver.hpp"

namespace orthocast::fem {
namespace {

const Material kPP{"PP", 0.90, 1300.0, 0.42, 35.0};

std::vector<int> nodes_at_z(const TetMesh& m, double z) {
  std::vector<int> out;
  for (std::size_t v = 0; v < m.nodes.size(); ++v)
    if (std::abs(m.nodes[v].z() - z) < 1e-9) out.push_back(static_cast<int>(v));
  return out;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// A thin tube (wall 1/20 of its radius: the shape on which aggregation multigrid is known to struggle)
// clamped at one end, under a pressure inside and a torque on its free end; and the same tube clamped at
// both ends, so that the second case holds trailing unknowns at zero.
struct ThinTube {
  TetMesh mesh;
  LoadCase one_end, both_ends;
};

ThinTube thin_tube() {
  const test::GridMesh g = test::tube_mesh(9.5, 10, 40, 28, 1, 10);
  ThinTube t{make_quadratic(g.nodes, g.tets), {}, {}};
  t.one_end.fixed_nodes = nodes_at_z(t.mesh, 0);
  std::vector<BoundaryFace> end;
  for (const BoundaryFace& f : boundary_faces(t.mesh)) {
    bool on_end = true, inside = true;
    for (int k = 0; k < 3; ++k) {
      const Vec3& x = t.mesh.nodes[f.nodes[k]];
      on_end = on_end && std::abs(x.z() - 40) < 1e-9;
      inside = inside && std::hypot(x.x(), x.y()) < 9.51;
    }
    if (on_end) end.push_back(f);
    if (inside) t.one_end.pressure.push_back({f, 0.5});
  }
  t.one_end.tractions.push_back(resultant_traction(t.mesh, end, Vec3(0, 20, 0), Vec3::UnitZ(), 800));
  t.both_ends = t.one_end;
  t.both_ends.tractions.clear();
  for (int v : nodes_at_z(t.mesh, 40)) t.both_ends.fixed_nodes.push_back(v);
  return t;
}

TEST(IterativeSolver, AgreesWithTheDirectSolverOnAThinTube) {
  const ThinTube t = thin_tube();
  const std::vector<LoadCase> cases = {t.one_end, t.both_ends};
  const std::vector<ElasticSolution> direct = solve_elasticity_cases(t.mesh, kPP, cases);
  const auto solver = make_linear_solver(LinearSolverKind::iterative);
  const std::vector<ElasticSolution> iterative = solve_elasticity_cases(t.mesh, kPP, cases, {}, solver.get());
  for (int c = 0; c < 2; ++c) {
    const ElasticSolution &d = direct[c], &i = iterative[c];
    EXPECT_NE(i.solver.find("PETSc CG + two-level"), std::string::npos) << i.solver;
    EXPECT_GT(i.solver_iterations, 0) << c;
    EXPECT_LT(i.solver_iterations, 300) << c;  // the rigid-body modes make the multigrid work here
    EXPECT_LT(i.relative_residual, 2e-10) << c;
    EXPECT_EQ(i.free_dofs, d.free_dofs) << c;
    EXPECT_LT((i.displacement - d.displacement).norm(), 1e-7 * d.displacement.norm()) << c;
    EXPECT_NEAR(max_abs(i.von_mises_nodal), max_abs(d.von_mises_nodal), 1e-7 * max_abs(d.von_mises_nodal))
        << c;
    EXPECT_NEAR(max_abs(i.von_mises_gauss), max_abs(d.von_mises_gauss), 1e-7 * max_abs(d.von_mises_gauss))
        << c;
    EXPECT_LT(i.equilibrium_error, 1e-7) << c;
  }
}

// One case, no held unknowns: the assembly gives K to the solver, which frees it once PETSc holds its copy;
// the equilibrium check (relative residual) is then PETSc's true residual b - A x, not CG's recursive one.
TEST(IterativeSolver, ASingleCaseTakesItsResidualFromTheSolversOwnMatrix) {
  const ThinTube t = thin_tube();
  const ElasticSolution direct = solve_elasticity(t.mesh, kPP, t.one_end);
  const auto solver = make_linear_solver(LinearSolverKind::iterative);
  ASSERT_TRUE(solver->keeps_its_own_matrix());
  const ElasticSolution iterative = solve_elasticity(t.mesh, kPP, t.one_end, solver.get());
  const SolveStats stats = solver->last_solve();
  EXPECT_GT(stats.true_residual_norm, 0);
  EXPECT_GT(iterative.relative_residual, 0);
  EXPECT_LT(iterative.relative_residual, 2e-10);
  EXPECT_LT(iterative.equilibrium_error, 1e-7);  // from the internal forces: independent of either residual
  EXPECT_LT((iterative.displacement - direct.displacement).norm(), 1e-7 * direct.displacement.norm());
  EXPECT_FALSE(make_linear_solver(LinearSolverKind::direct)->keeps_its_own_matrix());
}

TEST(IterativeSolver, SolvesLinearElementsWithNestedSupportsByAggregation) {
  // Linear elements have no coarser element space: GAMG preconditions them, also for the held case.
  const test::GridMesh g = test::tube_mesh(8, 10, 30, 16, 2, 8);
  const TetMesh mesh = make_linear(g.nodes, g.tets);
  LoadCase one_end, both_ends;
  one_end.fixed_nodes = nodes_at_z(mesh, 0);
  for (const BoundaryFace& f : boundary_faces(mesh))
    if (std::hypot(mesh.nodes[f.nodes[0]].x(), mesh.nodes[f.nodes[0]].y()) < 8.01 &&
        std::hypot(mesh.nodes[f.nodes[1]].x(), mesh.nodes[f.nodes[1]].y()) < 8.01 &&
        std::hypot(mesh.nodes[f.nodes[2]].x(), mesh.nodes[f.nodes[2]].y()) < 8.01)
      one_end.pressure.push_back({f, 1.0});
  both_ends = one_end;
  for (int v : nodes_at_z(mesh, 30)) both_ends.fixed_nodes.push_back(v);
  const std::vector<ElasticSolution> direct = solve_elasticity_cases(mesh, kPP, {one_end, both_ends});
  const auto solver = make_linear_solver(LinearSolverKind::iterative);
  const std::vector<ElasticSolution> iterative =
      solve_elasticity_cases(mesh, kPP, {one_end, both_ends}, {}, solver.get());
  for (int c = 0; c < 2; ++c) {
    EXPECT_NE(iterative[c].solver.find("GAMG"), std::string::npos) << iterative[c].solver;
    EXPECT_LT((iterative[c].displacement - direct[c].displacement).norm(),
              1e-7 * direct[c].displacement.norm())
        << c;
  }
}

// The solver interface alone: the system with trailing unknowns held, then the whole one again (each held
// level is its own system, set up when asked for and released when another is), against CHOLMOD on the same
// matrix.
TEST(IterativeSolver, SolvesHeldLevelsInAnyOrder) {
  const int n = 60, trailing = 12;
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    entries.emplace_back(i, i, 2.5);
    if (i + 3 < n) entries.emplace_back(i + 3, i, -1.0);  // node i/3 coupled to the next node, per component
  }
  Eigen::SparseMatrix<double> lower(n, n);
  lower.setFromTriplets(entries.begin(), entries.end());
  SymmetricSparseMatrix K;
  K.size = n;
  K.column_start.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + n + 1);
  K.row_index.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  K.value.assign(lower.valuePtr(), lower.valuePtr() + lower.nonZeros());
  UnknownGeometry geometry;
  geometry.rigid_body_modes = Eigen::MatrixXd::Zero(n, 6);
  for (int i = 0; i < n; ++i) {
    geometry.rigid_body_modes(i, i % 3) = 1.0;                    // translations
    geometry.rigid_body_modes(i, 3 + i % 3) = 0.1 * (i / 3 + 1);  // a linear field per component
  }
  orthonormalize_columns(geometry.rigid_body_modes);
  geometry.block_size = 3;
  const auto direct = make_linear_solver(LinearSolverKind::direct);
  direct->factorize(K, trailing);
  const auto iterative = make_linear_solver(LinearSolverKind::iterative);
  iterative->set_unknown_geometry(geometry);
  iterative->factorize(K, trailing);
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  for (int held : {0, trailing, 0, 6}) {
    const Eigen::VectorXd expected = direct->solve(f, held), got = iterative->solve(f, held);
    EXPECT_LT((got - expected).norm(), 1e-8 * expected.norm()) << "held " << held;
    EXPECT_EQ(got.tail(held).norm(), 0.0) << "held " << held;
  }
}

TEST(IterativeSolver, ReportsAnIterationThatDoesNotConvergeAndNamesTheFix) {
  const ThinTube t = thin_tube();
  IterativeParams params;
  params.max_iterations = 2;
  const auto solver = make_linear_solver(LinearSolverKind::iterative, params);
  try {
    solve_elasticity(t.mesh, kPP, t.one_end, solver.get());
    ADD_FAILURE() << "two iterations converged";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not converge"), std::string::npos) << what;
    EXPECT_NE(what.find("\"solver\": \"direct\""), std::string::npos) << what;
  }
  params.relative_tolerance = 0;
  EXPECT_THROW(make_linear_solver(LinearSolverKind::iterative, params), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::fem
