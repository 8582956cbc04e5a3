// One call from a closed surface and a load case to the FEA results: select the loaded and supported
// faces, mesh (TetGen, optionally split to a sizing field and refined), map the load case onto the mesh,
// solve, and read off maxima, the safety factor and probes (the paper's "Engineering analysis", Table 1).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fem/elasticity.hpp"
#include "fem/linear_solver.hpp"
#include "fem/material.hpp"
#include "fem/round_holes.hpp"
#include "fem/selectors.hpp"
#include "fem/stress_measures.hpp"
#include "fem/tet_mesh.hpp"
#include "fem/tetgen_mesher.hpp"

namespace orthocast::fem {

struct PressureLoad {
  double mpa = 0;  ///< positive pushes into the solid
  Selector faces;
  /// Empty: on the whole selected faces. Else only on their parts inside one of these rings (the faces
  /// are candidates: select every face a ring may reach).
  std::vector<PressureRing> rings;
};

/// A force and a torque on the selected faces, spread as resultant_traction spreads them: the force
/// uniformly, the torque as the shear of a tube's end about `axis` through the faces' centroid.
struct ResultantLoad {
  Selector faces;
  Vec3 force_n = Vec3::Zero();
  double torque_nmm = 0;
  Vec3 axis = Vec3::UnitZ();
};

/// A traction given as a field on the selected faces, t(x) = uniform_mpa + gradient (x - origin): a
/// resultant load's distribution carried onto a part of its faces (a submodel cut through a loaded rim
/// keeps the traction its faces had, not the whole resultant).
struct TractionField {
  Selector faces;
  Vec3 uniform_mpa = Vec3::Zero();
  Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();  ///< MPa/mm
  Vec3 origin = Vec3::Zero();
};

/// A displacement given on the selected faces' nodes (mm, as a function of position): a submodel's cut
/// boundary carrying a coarser analysis's solution (check_hot_spot_on_submodel).
struct PrescribedDisplacement {
  Selector faces;
  std::function<Vec3(const Vec3&)> displacement_mm;
};

/// One load case: its supports and loads, and the name and kind the reports give it.
struct LoadCaseSpec {
  std::string name = "load", kind = "custom";
  std::vector<Selector> fixed, roller;
  std::vector<PressureLoad> pressure;
  std::vector<ResultantLoad> resultants;
  std::vector<PrescribedDisplacement> prescribed;
  std::vector<TractionField> tractions;
};

/// A finer target edge length on and near the selected surface triangles (their vertices get it in
/// TetGen's sizing field), e.g. at the edges of loaded holes where the stress concentrates.
struct LocalSize {
  Selector faces;
  double max_edge_mm = 0.5;
};

struct AnalysisSpec {
  Material material;
  TetgenParams mesh;  ///< (point_edge_mm is filled from local_size)
  /// With mesh.keep_surface the surface is split only on these faces (TetGen keeps the rest as it is).
  std::vector<LocalSize> local_size;
  /// Holes whose walls the split surface puts on their round shape (fem/round_holes.hpp); needs
  /// mesh.keep_surface = false. Supports, loads and local sizes are selected on the faceted input.
  std::vector<RoundHole> round_holes;
  /// Radius of the sphere over which the von Mises stress is volume-averaged for the averaged peak: the
  /// pointwise peak at a sharp corner grows without bound under refinement, the average converges.
  double stress_average_radius_mm = 0.5;
  SafetyBasis safety_factor_basis = SafetyBasis::nodal_peak;
  /// The printer's z axis in the part's frame (loads.json "stress.build_direction"): with a material that has
  /// a cross-layer strength, the safety factor is the smaller of von Mises against the in-layer strength and
  /// the layer criterion (fem/layer_strength.hpp); none: von Mises alone.
  std::optional<Vec3> build_direction;
  /// Gauss points and nodes within this distance of a fixed or roller node, or of a face a resultant loads,
  /// are left out of the safety factor's basis: where a constrained face meets a free one the elastic stress
  /// is singular, an artefact of the idealised support (and an evenly spread traction is an idealised load);
  /// by Saint-Venant's principle the stress a few wall thicknesses away does not depend on how either is
  /// modelled. Their own peak is reported apart. 0 = every point counts.
  double exclude_near_supports_mm = 0;
  int element_nodes = 10;  ///< 10 (quadratic, default) or 4 (linear, locks in bending: for comparisons)
  /// Estimate the safety factor's discretisation error by a second solve with the mesh halved at the hot
  /// spot (check_hot_spot); the callers that write reports run it when set.
  bool hot_spot_check = true;
  /// Solved on one mesh; cases whose supports nest share one factorization (solve_elasticity_cases).
  std::vector<LoadCaseSpec> cases;
  std::vector<Vec3> probes;
  /// The analysis is refused before meshing when its estimated peak memory (estimate_fe_size) exceeds this
  /// (GiB); 0: the memory the machine has available (MemAvailable).
  double max_memory_gib = 0;
  /// The linear solver; none ("auto"): the direct one while its predicted cost fits the memory
  /// (predicted_cost, estimate_fe_size), the iterative one beyond.
  std::optional<LinearSolverKind> solver;
  IterativeParams iterative;
};

/// What an engineer reads off a solution (or, for the envelope of several, the worst of each measure over
/// them and where it is).
struct StressSummary {
  double max_displacement_mm = 0;
  Vec3 max_displacement_at = Vec3::Zero();
  double max_von_mises_gauss_mpa = 0, max_von_mises_nodal_mpa = 0;
  Vec3 max_von_mises_gauss_at = Vec3::Zero(), max_von_mises_nodal_at = Vec3::Zero();
  double min_safety_factor =
      0;  ///< allowable / the stress spec.safety_factor_basis names, away from supports
  /// Max over the Gauss points of the von Mises stress volume-averaged over the solid within
  /// stress_average_radius_mm of the point, and where it sits.
  double max_von_mises_averaged_mpa = 0;
  Vec3 max_von_mises_averaged_at = Vec3::Zero();
  /// The same three peaks over the Gauss points (nodes) beyond spec.exclude_near_supports_mm of the
  /// supports (what the safety factor divides; equal to the above when nothing is excluded), and the Gauss
  /// peak within.
  double max_von_mises_gauss_away_mpa = 0, max_von_mises_averaged_away_mpa = 0,
         max_von_mises_nodal_away_mpa = 0;
  Vec3 max_von_mises_gauss_away_at = Vec3::Zero(), max_von_mises_averaged_away_at = Vec3::Zero(),
       max_von_mises_nodal_away_at = Vec3::Zero();
  double max_von_mises_near_supports_mpa = 0;
  Vec3 max_von_mises_near_supports_at = Vec3::Zero();
  /// The layer criterion's equivalent stress (fem/layer_strength.hpp) on the safety factor's basis beyond the
  /// support band, and where it is; 0 without a layer criterion.
  double max_layer_stress_away_mpa = 0;
  Vec3 max_layer_stress_away_at = Vec3::Zero();
  /// The allowable over the von Mises stress on the basis alone; min_safety_factor is the smaller of it and
  /// the layer criterion's, and safety_factor_criterion says which: "von_mises" or "layers".
  double min_safety_factor_von_mises = 0;
  std::string safety_factor_criterion = "von_mises";
};

/// One load case's solution on the analysis's mesh.
struct CaseResult : StressSummary {
  std::string name, kind;
  LoadCase load;  ///< on the mesh (for the CalculiX export)
  ElasticSolution solution;
  double loaded_area_mm2 = 0, fixed_area_mm2 = 0;  ///< of the mesh's boundary faces (rounded holes' too)
  double pressure_force_n = 0;  ///< Σ |p| x area over the loaded faces (not the net force)
  std::vector<ProbeResult> probes;
};

/// An analysis refused before meshing: its estimated size cannot fit (the message gives the estimate and the
/// fix).
struct ProblemTooLarge : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The FE problem's size predicted from the surface and its sizing field, before any meshing: what decides
/// whether the direct solver can hold it.
struct FeSizeEstimate {
  double tets = 0;
  double dofs = 0;
  double peak_memory_gib = 0;            ///< with the direct solver (predicted_cost)
  double iterative_peak_memory_gib = 0;  ///< with the iterative one, all MPI ranks together
};

/// The mesh, every case's solution, and (the inherited summary) their envelope: the worst of each measure.
struct AnalysisResult : StressSummary {
  TetgenResult meshing;  ///< (nodes, tets copied into `mesh`; arrays cleared to save memory)
  TetMesh mesh;
  ElementShapes shapes;               ///< of `mesh`'s corner tetrahedra
  std::vector<BoundaryFace> surface;  ///< boundary faces of `mesh`
  std::vector<CaseResult> cases;      ///< in the spec's order
  int governing_case = 0;             ///< the case with the lowest safety factor (the first on ties)
  int round_holes = 0, round_holes_skipped = 0;  ///< spec.round_holes rounded / left faceted (no room)
  double round_hole_max_gap_mm = 0;              ///< largest move of a wall from its facets to its circle
  int factorizations = 0;                        ///< how many the cases needed (one when supports nest)
  FeSizeEstimate estimate;                       ///< the size predicted before meshing
  double mesh_s = 0, total_s = 0;
  const CaseResult& governing() const { return cases.at(static_cast<std::size_t>(governing_case)); }
  /// The governing case's solution (the only one's, for a single case).
  const ElasticSolution& solution() const { return governing().solution; }
};

/// The stress the safety factor divides (basis `basis`, beyond the support band) and where it is.
struct BasisPeak {
  double mpa = 0;
  Vec3 at = Vec3::Zero();
};
/// With a layer criterion, the larger of the von Mises peak and the layer criterion's equivalent stress.
BasisPeak safety_basis_peak(const StressSummary& result, SafetyBasis basis);
/// The von Mises stress on the basis alone.
BasisPeak von_mises_basis_peak(const StressSummary& result, SafetyBasis basis);
/// The von Mises peak over the whole solid, the band round the supports included (how much the band decides).
BasisPeak safety_basis_peak_with_band(const StressSummary& result, SafetyBasis basis);

/// A ball a hot-spot check meshed finer: its centre, radius and the target edge inside it.
struct RefinedBall {
  Vec3 centre = Vec3::Zero();
  double radius_mm = 0, edge_mm = 0;
};

/// The discretisation error of a safety factor: the same analysis with the element size halved in a ball
/// around the stress the safety factor divides (its node or Gauss point), everything else as it was.
struct HotSpotCheck {
  Vec3 at = Vec3::Zero();        ///< the first analysis's hot spot (its basis peak)
  double edge_mm = 0;            ///< mean edge of the element there
  double refined_edge_mm = 0;    ///< target edge in the ball: edge_mm / 2
  double radius_mm = 0;          ///< ball radius: 4 x edge_mm, at least 1 mm
  std::size_t dofs = 0;          ///< of the second mesh
  double min_safety_factor = 0;  ///< of the second mesh
  /// Each case's safety factor on the second mesh, in the spec's order (its mesh is finer at the hot spot
  /// and the same elsewhere, so it is every case's better answer).
  std::vector<double> case_safety_factors;
  double basis_mpa = 0;  ///< the stress it divides
  Vec3 basis_at = Vec3::Zero();
  /// |second - first safety factor|: the error bar. For a converging measure the finer result is the
  /// better one and its own error is about this change divided by (2^p - 1), p the observed order (>= 1:
  /// at most the change); the first result's error is larger (about 2^p / (2^p - 1) times the change).
  double safety_factor_change = 0;
  double seconds = 0;
  /// How the check was made when not by check_hot_spot on the analysed model itself (empty then): callers
  /// that estimate it on a part of the model say so here, and the writers print it.
  std::string method;
  /// A submodel's check: its refined region (the box less its cut band), the peak the submodel has inside it
  /// and the first analysis's peak outside it (and outside the other regions it was given); basis_mpa is the
  /// larger. When the outside one is larger, the refinement moved the case's peak elsewhere.
  Eigen::AlignedBox3d refined_region;
  BasisPeak inside, outside;
  /// Every ball the check refined (one; a check that followed its peak to further spots, one a spot): what a
  /// re-analysis refines to reproduce the check's mesh (mesh.local spheres).
  std::vector<RefinedBall> refined;
};

/// tets ~ 16.5 x sum over the surface triangles of [a d / c(h) + a (t/2 - d) / c(H) + 0.15 a / e²]: t = 2 V /
/// A the mean wall, each triangle standing for the half wall behind it; h its target edge (mesh.local, else
/// mesh.max_edge_mm), H = mesh.max_edge_mm the size elsewhere, c(s) = s² min(s, t) the cell of size s (one
/// flat layer where the wall is thinner than s), d = t/2 when h = H and 1.3 h where a local size is finer
/// (TetGen's quality bound grows the tets back to H within a few layers); e the triangle's own edge where
/// that is finer than h (one layer of its size). Then 1.85 nodes per quadratic tet (0.19 per linear one), x 8
/// per refine level, 3 dofs per node; peak memory 3.3 GiB x (dofs / 0.78 M)^1.4 (measured on the bundled
/// cast's analyses, 0.5-2.2 M dofs). Measured against TetGen's meshes: 0.86-2.18x on the bundled cast's fea
/// models (surface remesh 1.0-2.5 mm, 1.0-2.0 mm elements, local sizes 0.075-0.6 mm; validation/README.md
/// "size estimate").
FeSizeEstimate estimate_fe_size(const std::vector<Vec3>& points,
                                const std::vector<std::array<int, 3>>& triangles, const AnalysisSpec& spec);

/// The memory this machine has available now (GiB; /proc/meminfo MemAvailable), 0 when unknown.
double available_memory_gib();

/// Meshes the closed surface with TetGen, applies the load case and solves. Before meshing, an analysis
/// whose estimate_fe_size exceeds twice the memory (max_memory_gib, else what is available) or twice the
/// direct solver's 2^31-entry factor - beyond the estimate's own error - is refused with the estimate and the
/// mesh size that would fit.
/// @throws std::invalid_argument for a selector that selects nothing (naming it), too few constraints,
///         bad parameters, a problem too large (the estimate); std::runtime_error if TetGen fails or crashes.
AnalysisResult analyze_surface(const std::vector<Vec3>& points,
                               const std::vector<std::array<int, 3>>& triangles, const AnalysisSpec& spec);

/// Where one case's safety factor is decided: the point of the stress its basis divides (away from the
/// supports), the mean edge of the element there, and the ball a hot-spot check halves the mesh in.
struct HotSpot {
  Vec3 at = Vec3::Zero();
  double edge_mm = 0;
  double radius_mm = 0;  ///< 4 x edge_mm, at least 1 mm
};
/// @throws std::out_of_range for a case index `first` does not have.
HotSpot find_hot_spot(const AnalysisResult& first, SafetyBasis basis, int case_index);
/// The same for a given point of the case (another peak): the element there and its ball.
HotSpot hot_spot_at(const AnalysisResult& first, int case_index, const Vec3& at);

/// A part of an analysed solid cut out round a hot spot: its closed surface, and per triangle the triangle of
/// the solid's surface it lies in (-1: on the cut, inside the solid).
struct Submodel {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> source;
  Eigen::AlignedBox3d box;  ///< what it was cut with: the cut lies on the box's faces
};

/// The hot-spot check of one case on a submodel (cut-boundary displacement submodeling, e.g. Abaqus'
/// "node-based submodel"): `part`, cut out of the analysed surface (points, triangles) round the case's hot
/// spot, is meshed as `spec` says with the element size halved in the hot spot's ball; its cut carries
/// `first`'s displacement of the case, its own surface the case's supports and loads that reach it (a
/// resultant's traction as `first` spread it over the whole rim). Why it holds: the coarse displacement a few
/// wall thicknesses from a stress raiser is converged long before the stress at it is (the error of a local
/// feature's resolution is itself local). The case's safety factor is the smaller of the submodel's at least
/// `cut_band_mm` inside the box (nearer the cut it only repeats the coarse field) and `first`'s outside that
/// inner box; the change against `first`'s is the error bar, as check_hot_spot's. Round holes are rounded
/// where their whole wall lies in that inner box. `refined_edge_mm` > 0 sets the ball's element size instead
/// of the half (a convergence ladder at given sizes). `hot` (default: find_hot_spot's) is the spot to refine
/// round; `covered`, regions other submodels of this case refined, are left out of the outside peak.
/// @throws std::invalid_argument when the hot spot is not in the inner box, or as analyze_surface.
HotSpotCheck check_hot_spot_on_submodel(const std::vector<Vec3>& points,
                                        const std::vector<std::array<int, 3>>& triangles,
                                        const Submodel& part, const AnalysisSpec& spec,
                                        const AnalysisResult& first, int case_index, double cut_band_mm,
                                        double refined_edge_mm = 0, const HotSpot* hot = nullptr,
                                        const std::vector<Eigen::AlignedBox3d>& covered = {});

/// Re-analyzes with the mesh halved at `first`'s hot spot (the surface split there, kept elsewhere when the
/// spec keeps it; round holes rounded as the spec says) and compares the safety factors.
/// @throws as analyze_surface.
HotSpotCheck check_hot_spot(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                            const AnalysisSpec& spec, const AnalysisResult& first);

}  // namespace orthocast::fem
