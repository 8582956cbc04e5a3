// Thin-shell finite elements on a triangulated mid-surface: the search model of the whole-cast load cases.
//
// Why a shell: the cast is a thin tube (t / R ~ 0.07), and under a force at the hand or a twist it works as a
// shell - membrane forces carry the beam bending of the tube, plate bending the ovalisation and the flare's
// crease. A solid model pays for the wall's thickness everywhere (quadratic tets a fraction of the wall
// across: ~0.8 M dofs on the bundled cast); a shell has six unknowns per mid-surface vertex.
//
// The element is the flat facet triangle of the field: the constant-strain membrane (CST) plus the Discrete
// Kirchhoff Triangle for bending (DKT; Batoz, Bathe & Ho 1980: Kirchhoff's hypothesis imposed at the corners
// and mid-sides of a quadratic rotation field, so it passes the constant-curvature patch test and does not
// lock as the shell thins), assembled in global axes with six dofs per node (ux, uy, uz, rx, ry, rz). A flat
// facet has no stiffness for the rotation about its own normal; a weak penalty ties that rotation to the
// membrane's rigid in-plane rotation ω = (∂v/∂x - ∂u/∂y) / 2 (Hughes & Brezzi's drilling idea with a small
// factor: it removes the singularity of coplanar facets and does no work in a rigid motion).
//
// Stresses: membrane N / t plus bending ±6 M / t² on the two faces, von Mises in plane stress, averaged at
// the nodes over the facets that share them (each face separately). Supports and line loads are singular
// for a shell as for a solid, so a band round them is left out of the safety factor (Saint-Venant).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "fem/material.hpp"
#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

/// The mid-surface: triangles counter-clockwise seen from the side the `top` face of the wall looks to.
struct ShellMesh {
  std::vector<Vec3> points;  ///< mm
  std::vector<std::array<int, 3>> triangles;
  double thickness_mm = 2.0;
};

/// A resultant on boundary edges of the mid-surface, spread as fem::resultant_traction spreads one on faces:
/// the force uniformly per unit length, the torque as the shear flow (T / J) axis × r of a tube's end about
/// `axis` through the edges' centroid (J = ∫ |r⊥|² ds).
struct ShellEdgeLoad {
  std::vector<std::array<int, 2>> edges;  ///< point indices
  Vec3 force_n = Vec3::Zero();
  double torque_nmm = 0;
  Vec3 axis = Vec3::UnitZ();  ///< unit
};

struct ShellLoadCase {
  std::string name = "load", kind = "custom";
  std::vector<int> clamped_points;  ///< all six dofs zero
  std::vector<ShellEdgeLoad> edge_loads;
};

struct ShellOptions {
  Material material;
  /// Nodes within this distance of a clamped point or a loaded edge's point are left out of the safety
  /// factor (their own peak is reported apart). 0: every node counts.
  double exclude_near_supports_mm = 0;
  /// Drilling penalty as a fraction of the shear modulus (see the header comment).
  double drilling_factor = 1e-3;
};

struct ShellCaseResult {
  std::string name, kind;
  double max_displacement_mm = 0;
  Vec3 max_displacement_at = Vec3::Zero();
  /// Nodal (facet-averaged) von Mises peak over both faces beyond the band, and where.
  double max_von_mises_mpa = 0;
  Vec3 max_von_mises_at = Vec3::Zero();
  double max_von_mises_near_supports_mpa = 0;  ///< within the band
  double min_safety_factor = 0;                ///< allowable / max_von_mises_mpa
  Vec3 applied_force = Vec3::Zero(), reaction_force = Vec3::Zero();
  Vec3 applied_moment = Vec3::Zero(), reaction_moment = Vec3::Zero();  ///< about the origin
  /// |applied + reaction| over Σ |nodal loads| (force), and over that times the mesh's size (moment).
  double equilibrium_error = 0, moment_equilibrium_error = 0;
  double compliance_nmm = 0;  ///< f·u
  /// 6 x #points: ux, uy, uz (mm), rx, ry, rz (rad) of each point in turn.
  Eigen::VectorXd displacement;
  std::vector<double> von_mises_top_mpa, von_mises_bottom_mpa;  ///< #points, nodal
};

struct ShellAnalysisResult {
  std::vector<ShellCaseResult> cases;  ///< in the given order
  int governing_case = 0;              ///< lowest safety factor (first on ties)
  std::size_t dofs = 0, free_dofs = 0;
  int factorizations = 0;  ///< one per distinct clamped set
  double assemble_s = 0, solve_s = 0, recover_s = 0;
  const ShellCaseResult& governing() const { return cases.at(static_cast<std::size_t>(governing_case)); }
};

/// The stiffness of one facet in its own frame, dofs (u, v, w, θx, θy, θz) per corner: CST membrane, DKT
/// bending (3-point rule, exact), drilling penalty. `local` are the corners' (x, y) in the facet's plane.
/// Exposed for the element tests.
Eigen::Matrix<double, 18, 18> shell_facet_stiffness(const std::array<Eigen::Vector2d, 3>& local, double t,
                                                    const Material& material, double drilling_factor);

/// DKT's curvature-displacement matrix at (ξ, η): κ = (∂βx/∂x, ∂βy/∂y, ∂βx/∂y + ∂βy/∂x) from the corners'
/// (w, θx, θy), with θx = ∂w/∂y and θy = -∂w/∂x (right-hand rotations) and βx = -∂w/∂x, βy = -∂w/∂y.
Eigen::Matrix<double, 3, 9> dkt_curvature_matrix(const std::array<Eigen::Vector2d, 3>& local, double xi,
                                                 double eta);

/// Solves every case; cases with the same clamped set share one sparse Cholesky factorization.
/// @throws std::invalid_argument for an empty mesh, a non-positive thickness, an index out of range, a
///         case without clamped points, or a singular system (a piece not held).
ShellAnalysisResult analyze_shell(const ShellMesh& mesh, const std::vector<ShellLoadCase>& cases,
                                  const ShellOptions& options);

}  // namespace orthocast::fem
