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
  /// What the ring stands for, for the caller's outputs (loads.json's "label"; orthocast: "hole feature N",
  /// the pattern feature it is round); the solver does not read it.
  std::string label;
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

/// A traction on boundary faces, affine in position: t(x) = uniform_mpa + gradient (x - origin), MPa. A
/// uniform traction F / A carries a force F over faces of area A; t = (T / J) axis × (x - c), with c the
/// faces' centroid and J = ∫ |r⊥|² dA their polar moment about the axis, a torque T and no net force.
struct TractionLoad {
  std::vector<BoundaryFace> faces;
  Vec3 uniform_mpa = Vec3::Zero();
  Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();  ///< MPa/mm
  Vec3 origin = Vec3::Zero();
};

/// A node whose displacement is given (all three components): a submodel's cut boundary, which carries the
/// displacement of a coarser analysis of the whole part (submodeling by cut-boundary interpolation).
struct PrescribedNode {
  int node = -1;
  Vec3 displacement_mm = Vec3::Zero();
};

struct LoadCase {
  std::vector<int> fixed_nodes;          ///< all three displacement components zero
  std::vector<RollerNode> roller_nodes;  ///< one component zero
  /// All three components given (a fixed node among them stays fixed). A case with any shares no
  /// factorization: its lift K u_p is its own.
  std::vector<PrescribedNode> prescribed_nodes;
  std::vector<PressureFace> pressure;
  std::vector<std::vector<PressureRing>> pressure_regions;  ///< see PressureFace::region
  std::vector<TractionLoad> tractions;
  Vec3 moment_point = Vec3::Zero();  ///< the applied and reaction moments are taken about it
};

/// Sub-triangles per side with which a face partly in a ring is integrated (midpoint rule on each: the
/// loaded area to about 1 % of a ring 0.5 mm wide on faces of 0.6 mm).
constexpr int kPressureRingSubdivision = 16;

/// The consistent nodal forces f_a = ∫ N_a (-p n) dA of a pressure face (over its part inside the region's
/// rings when it has one), passed to `add(node, force)`; returns the loaded area, mm². Flat faces.
double pressure_face_forces(const TetMesh& mesh, const LoadCase& load, const PressureFace& face,
                            const std::function<void(int node, const Vec3& force)>& add);

/// The traction on `faces` (flat) whose resultant is `force_n` and whose moment about `axis` (unit) through
/// the faces' centroid c is `torque_nmm`: uniform F / A plus (T / J) axis × (x - c), J = ∫ |r⊥|² dA. Why this
/// distribution: it is the exact shear of a tube's end under torsion and the mean of any bending stress
/// distribution, and by Saint-Venant's principle how the resultant is spread matters only near the faces.
/// @throws std::invalid_argument for no faces (or zero area / polar moment with a non-zero load).
TractionLoad resultant_traction(const TetMesh& mesh, std::vector<BoundaryFace> faces, const Vec3& force_n,
                                const Vec3& axis, double torque_nmm);

/// The consistent nodal forces f_a = ∫ N_a t(x) dA of a traction on one flat face (exact: t is affine),
/// passed to `add(node, force)`; returns the face's area, mm².
double traction_face_forces(const TetMesh& mesh, const TractionLoad& traction, const BoundaryFace& face,
                            const std::function<void(int node, const Vec3& force)>& add);

/// The part of the triangle (a, b, c) inside any of the rings, mm² (the same quadrature).
double area_inside_rings(const Vec3& a, const Vec3& b, const Vec3& c, const std::vector<PressureRing>& rings);

struct ElasticSolution {
  Eigen::VectorXd displacement;         ///< 3 x #N, mm (node-major: ux0, uy0, uz0, ux1, ...)
  std::vector<double> von_mises_gauss;  ///< #E x Gauss points, MPa
  std::vector<Vec3> gauss_points;       ///< positions of those Gauss points, mm
  std::vector<double> gauss_volumes;    ///< volume each Gauss point stands for (|det J| x weight), mm³
  std::vector<double> von_mises_nodal;  ///< #N, element-averaged nodal values, MPa
  /// The layer criterion's equivalent stress (fem/layer_strength.hpp), per Gauss point and node as the von
  /// Mises ones; empty without a layer criterion.
  std::vector<double> layer_stress_gauss, layer_stress_nodal;
  Eigen::VectorXd reaction;             ///< 3 x #N, N (non-zero at constrained nodes only)
  Vec3 applied_force = Vec3::Zero();    ///< sum of the consistent pressure and traction loads, N
  Vec3 reaction_force = Vec3::Zero();   ///< sum of the support reactions, N
  Vec3 applied_moment = Vec3::Zero();   ///< of the loads about LoadCase::moment_point, N·mm
  Vec3 reaction_moment = Vec3::Zero();  ///< of the reactions about it, N·mm
  /// |applied + reaction force| / Σ |f_a| (the nodal loads' magnitudes: a torque has no net force), and
  /// |applied + reaction moment| / (Σ |f_a| x the mesh's size): 0 when balanced.
  double equilibrium_error = 0, moment_equilibrium_error = 0;
  double relative_residual = 0;  ///< ||K u - f|| / ||f|| of the solved system
  /// The loads' work f·u, N·mm: 2 x the strain energy without prescribed displacements (converges under
  /// refinement)
  double compliance_nmm = 0;
  std::size_t dofs = 0, free_dofs = 0;
  int gauss_points_per_element = 0;
  std::string solver;         ///< e.g. "CHOLMOD supernodal LLT"
  int solver_iterations = 0;  ///< Krylov iterations of this case's solve (0: direct)
  int solver_ranks = 1;       ///< MPI processes that shared it
  /// Which factorization of the call solved this case (cases share one when their supports allow) and its
  /// time; assemble_s is that factorization's stiffness assembly, solve_s this case's solve alone, recover_s
  /// its share of the one stress recovery of all cases.
  int factorization = 0;
  double factorize_s = 0;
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

/// Several load cases on one mesh, one solution each. Cases with the same rollers whose fixed node sets
/// nest (each contains or is contained in every other: the paper's case fixes both rims, a bending case one
/// of them) share one assembly and one factorization: the dofs that only some cases fix are numbered last,
/// and LinearSolver holds them at zero for those cases. Other cases get a factorization of their own.
/// @throws as solve_elasticity, naming the case ("case 'name': ...") when `names` is given.
std::vector<ElasticSolution> solve_elasticity_cases(const TetMesh& mesh, const Material& material,
                                                    const std::vector<LoadCase>& cases,
                                                    const std::vector<std::string>& names = {},
                                                    LinearSolver* solver = nullptr);

}  // namespace orthocast::fem
