// Linear elasticity on tetrahedral meshes, the paper's "Engineering analysis" done in-house.
//
// Weak form (small strain, isotropic): find u with u = 0 on the fixed nodes such that for all v
//   a(u, v) = ∫ λ (∇·u)(∇·v) + 2μ ε(u):ε(v) dV  =  ∫_Γp (-p n)·v dA  =  l(v),
// discretised with 10-node (quadratic) or 4-node (linear) tetrahedra, full Gauss integration.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "fem/linear_solver.hpp"
#include "fem/material.hpp"
#include "fem/tet_element.hpp"
#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

/// A band round an axis where a pressure acts: inner_radius_mm <= distance from the axis <= outer_radius_mm
/// and along_min_mm <= (x - centre)·axis <= along_max_mm. The paper's "area near a hole" is such a ring
/// on the outer surface; a ring makes the loaded area exact whatever the mesh (a selection of whole faces
/// makes it the faces' area).
struct PressureRing {
  Vec3 centre = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  ///< unit
  double inner_radius_mm = 0, outer_radius_mm = 0;
  double along_min_mm = -1e9, along_max_mm = 1e9;
  bool contains(const Vec3& x) const {
    const Vec3 d = x - centre;
    const double along = d.dot(axis);
    const double across = (d - along * axis).norm();
    return along >= along_min_mm && along <= along_max_mm && across >= inner_radius_mm &&
           across <= outer_radius_mm;
  }
};

/// One pressure-loaded boundary face. Positive pressure pushes into the solid (along the inward normal).
struct PressureFace {
  BoundaryFace face;
  double pressure_mpa = 0;
  /// Index into LoadCase::pressure_regions: the pressure acts only on the part of the face inside one of
  /// those rings; -1: on the whole face.
  int region = -1;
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
  std::vector<std::vector<PressureRing>> pressure_regions;  ///< see PressureFace::region
};

/// Sub-triangles per side with which a face partly in a ring is integrated (midpoint rule on each: the
/// loaded area to about 1 % of a ring 0.5 mm wide on faces of 0.6 mm).
constexpr int kPressureRingSubdivision = 16;

/// The consistent nodal forces f_a = ∫ N_a (-p n) dA of a pressure face (over its part inside the region's
/// rings when it has one), passed to `add(node, force)`; returns the loaded area, mm². Flat faces.
double pressure_face_forces(const TetMesh& mesh, const LoadCase& load, const PressureFace& face,
                            const std::function<void(int node, const Vec3& force)>& add);

/// The part of the triangle (a, b, c) inside any of the rings, mm² (the same quadrature).
double area_inside_rings(const Vec3& a, const Vec3& b, const Vec3& c, const std::vector<PressureRing>& rings);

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
