// Linear elasticity on tetrahedral meshes, the paper's "Engineering analysis" done in-house.
//
// Weak form (small strain, isotropic): find u with u = 0 on the fixed nodes such that for all v
//   a(u, v) = ∫ λ (∇·u)(∇·v) + 2μ ε(u):ε(v) dV  =  ∫_Γp (-p n)·v dA  =  l(v),
// discretised with 10-node (quadratic) or 4-node (linear) tetrahedra, full Gauss integration.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "fem/linear_solver.hpp"
#include "fem/material.hpp"
#include "fem/tet_element.hpp"
#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

/// One pressure-loaded boundary face. Positive pressure pushes into the solid (along the inward normal).
struct PressureFace {
  BoundaryFace face;
  double pressure_mpa = 0;
};

/// A node whose displacement along `normal` is zero (symmetry / roller support).
struct RollerNode {
  int node = -1;
  Vec3 normal = Vec3::UnitZ();
};

struct LoadCase {
  std::vector<int> fixed_nodes;          ///< all three displacement components zero
  std::vector<RollerNode> roller_nodes;  ///< one component zero
  std::vector<PressureFace> pressure;
};

struct ElasticSolution {
  Eigen::VectorXd displacement;         ///< 3 x #N, mm (node-major: ux0, uy0, uz0, ux1, ...)
  std::vector<double> von_mises_gauss;  ///< #E x Gauss points, MPa
  std::vector<Vec3> gauss_points;       ///< positions of those Gauss points, mm
  std::vector<double> gauss_volumes;    ///< volume each Gauss point stands for (|det J| x weight), mm³
  std::vector<double> von_mises_nodal;  ///< #N, element-averaged nodal values, MPa
  Eigen::VectorXd reaction;             ///< 3 x #N, N (non-zero at constrained nodes only)
  Vec3 applied_force = Vec3::Zero();    ///< sum of the consistent pressure loads, N
  Vec3 reaction_force = Vec3::Zero();   ///< sum of the support reactions, N
  double equilibrium_error = 0;         ///< |applied + reaction| / |applied|
  double relative_residual = 0;         ///< ||K u - f|| / ||f|| of the solved system
  double compliance_nmm = 0;  ///< external work f·u = 2 x strain energy, N·mm (converges under refinement)
  std::size_t dofs = 0, free_dofs = 0;
  int gauss_points_per_element = 0;
  std::string solver;  ///< e.g. "CHOLMOD supernodal LLT"
  double assemble_s = 0, solve_s = 0, recover_s = 0;
};

/// Solves the load case. The steps are deal.II step-8's: setup (constraints, dof numbering, rigid-body
/// check), assemble (pressure loads, sparsity, stiffness), constraints (elimination; penalty springs for
/// oblique rollers), solve (`solver`, default: the direct solver), recover (stresses, reactions).
/// @throws std::invalid_argument if the constraints leave a rigid-body mode (name: "too few constraints"),
///         the material is invalid, or an element is inverted/degenerate; std::runtime_error if the system
///         does not fit the solver.
ElasticSolution solve_elasticity(const TetMesh& mesh, const Material& material, const LoadCase& load,
                                 LinearSolver* solver = nullptr);

}  // namespace orthocast::fem
