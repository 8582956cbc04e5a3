// One call from a closed surface and a load case to the FEA results: TetGen mesh, elasticity solve,
// maxima, safety factor and probes (the paper's "Engineering analysis", Table 1).
#pragma once

#include "fem/elasticity.hpp"
#include "fem/material.hpp"
#include "fem/tet_mesh.hpp"
#include "fem/tetgen_mesher.hpp"

#include <array>
#include <string>
#include <vector>

namespace orthocast::fem {

/// Picks triangles of the input surface. Geometric selectors test vertices (plane, cylinder: all three
/// within tolerance) or centroids (sphere, box).
struct Selector {
  enum class Kind { plane, cylinder, sphere, box, triangles, any };
  Kind kind = Kind::plane;
  Vec3 point = Vec3::Zero();    ///< plane point, cylinder axis point, sphere centre
  Vec3 direction = Vec3::UnitZ();  ///< plane normal, cylinder axis
  double radius_mm = 0;         ///< cylinder / sphere radius
  double tolerance_mm = 0.01;   ///< plane / cylinder distance tolerance
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();
  std::vector<int> triangles;   ///< explicit triangle indices
  std::vector<Selector> any;    ///< union of these
  std::string label;            ///< how the config names it, for error messages
};

/// Indices of the triangles a selector picks (sorted, unique).
std::vector<int> select_triangles(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                                  const Selector& selector);

struct PressureLoad {
  double mpa = 0;  ///< positive pushes into the solid
  Selector faces;
};

/// A finer target edge length on and near the selected surface triangles (their vertices get it in
/// TetGen's sizing field), e.g. at the edges of loaded holes where the stress concentrates.
struct LocalSize {
  Selector faces;
  double max_edge_mm = 0.5;
};

/// Which stress the safety factor divides the yield stress by.
enum class SafetyBasis {
  gauss_peak,    ///< max von Mises at the Gauss points: the paper's measure; grows without bound under
                 ///< refinement at a sharp re-entrant edge (a polygonal hole's corners)
  ball_average,  ///< max of the von Mises stress averaged over a ball of stress_average_radius_mm: converges
};
/// "gauss_peak" / "ball_average", and a sentence for reports.
const char* safety_basis_name(SafetyBasis basis);
std::string safety_basis_description(SafetyBasis basis, double radius_mm);

struct AnalysisSpec {
  Material material;
  TetgenParams mesh;             ///< (point_edge_mm is filled from local_size)
  std::vector<LocalSize> local_size;  ///< needs mesh.keep_surface = false
  /// Radius of the sphere over which the von Mises stress is volume-averaged for the averaged peak: the
  /// pointwise peak at a sharp corner grows without bound under refinement, the average converges.
  double stress_average_radius_mm = 0.5;
  SafetyBasis safety_factor_basis = SafetyBasis::gauss_peak;
  int element_nodes = 10;  ///< 10 (quadratic, default) or 4 (linear, locks in bending: for comparisons)
  std::vector<Selector> fixed, roller;
  std::vector<PressureLoad> pressure;
  std::vector<Vec3> probes;
};

struct ProbeResult {
  Vec3 point;
  bool inside = false;
  Vec3 displacement_mm = Vec3::Zero();
  double von_mises_mpa = 0;
};

struct AnalysisResult {
  TetgenResult meshing;  ///< (nodes, tets copied into `mesh`; arrays cleared to save memory)
  TetMesh mesh;
  std::vector<BoundaryFace> surface;  ///< boundary faces of `mesh`
  LoadCase load;                      ///< the load case on `mesh` (for the CalculiX export)
  ElasticSolution solution;
  double loaded_area_mm2 = 0, fixed_area_mm2 = 0;
  double max_displacement_mm = 0;
  Vec3 max_displacement_at = Vec3::Zero();
  double max_von_mises_gauss_mpa = 0, max_von_mises_nodal_mpa = 0;
  Vec3 max_von_mises_gauss_at = Vec3::Zero(), max_von_mises_nodal_at = Vec3::Zero();
  double min_safety_factor = 0;  ///< yield / the stress spec.safety_factor_basis names
  /// Max over the Gauss points of the von Mises stress volume-averaged over the solid within
  /// stress_average_radius_mm of the point, and where it sits.
  double max_von_mises_averaged_mpa = 0;
  Vec3 max_von_mises_averaged_at = Vec3::Zero();
  std::vector<ProbeResult> probes;
  double mesh_s = 0, total_s = 0;
};

/// Max over the Gauss points of the volume-weighted mean von Mises stress within `radius` of each one
/// (a uniform hash grid of cell `radius`); returns the index of the Gauss point where it is largest.
std::size_t max_averaged_von_mises(const ElasticSolution& solution, double radius_mm, double* value_mpa);

/// Meshes the closed surface with TetGen, applies the load case and solves.
/// @throws std::invalid_argument for a selector that selects nothing (naming it), too few constraints,
///         bad parameters; std::runtime_error if TetGen fails or crashes (its message).
AnalysisResult analyze_surface(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                               const AnalysisSpec& spec);

}  // namespace orthocast::fem
