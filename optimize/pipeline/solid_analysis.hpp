// `orthocast analyze`: a closed solid file and a load case in, the analysis and its result files out.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fem/analysis.hpp"
#include "geometry/mesh.hpp"

namespace orthocast::optimize {

struct SolidAnalysis {
  fem::AnalysisResult fea;
  std::optional<fem::HotSpotCheck> hot_spot;  ///< the safety factor's error bar (spec.hot_spot_check)
  /// With several cases, each case's own check on a submodel (check_cases_on_submodels), in the cases' order;
  /// `hot_spot` is then the governing case's.
  std::vector<fem::HotSpotCheck> case_hot_spots;
  std::string hot_spot_skipped;  ///< why the check was not run although asked for (its mesh cannot fit)
  std::size_t surface_triangles = 0;
  double solid_volume_mm3 = 0;
};

/// Reads a closed solid (STL/OBJ/PLY/OFF), checks it (closed, manifold, no self-intersections) and analyzes
/// it; with spec.hot_spot_check also at the mesh halved at the hot spot, for the safety factor's error - with
/// several load cases at each case's own hot spot, on submodels (check_cases_on_submodels).
/// @throws std::invalid_argument for a bad file, an open or self-intersecting solid, or a bad load case;
///         std::runtime_error if TetGen fails.
SolidAnalysis analyze_solid_file(const std::filesystem::path& solid, const fem::AnalysisSpec& spec);

/// How a case's submodel is cut round its hot spot: a box reaching `reach_mm` past the check's ball on every
/// side, its outer `band_mm` left to the coarse answer (fem::check_hot_spot_on_submodel).
struct SubmodelReach {
  double reach_mm = 12;
  double band_mm = 4.5;
};
/// From the solid's mean wall t = 2 V / A: reach 4 t, band 1.5 t - past the distance over which a thin wall's
/// stress round a local feature settles (a few wall thicknesses, Saint-Venant), and the band far enough in
/// that the coarse field at the cut no longer shows.
SubmodelReach submodel_reach(const geometry::SurfaceMesh& solid);

/// Every case's hot-spot check on a submodel round its own hot spot, in the analysis's case order: the
/// part cut from `solid` (geometry::cut_to_box), meshed as `spec` with the element halved in the ball (or
/// `refined_edge_mm` there when > 0), driven by `fea`'s displacement of that case at the cut. When the
/// refined peak falls below the case's unrefined peak elsewhere, that spot is refined in turn (up to three
/// spots; the case's figure is the largest refined peak or, beyond three, the unrefined one outside them). A
/// part that cannot be cut or meshed is cut again 1.25 and 1.5 times as far; a case whose first part still
/// fails gets the whole-model check instead (fem::check_hot_spot, one for all such cases: its mesh is finer at
/// the governing hot spot), its method saying so.
std::vector<fem::HotSpotCheck> check_cases_on_submodels(const geometry::SurfaceMesh& solid,
                                                       const fem::AnalysisSpec& spec,
                                                       const fem::AnalysisResult& fea, const SubmodelReach& reach,
                                                       double refined_edge_mm = 0);

/// `spec` with every ball the checks refined added to its mesh.local (spheres at their edges): the mesh a
/// re-analysis of the same solid needs to refine where the checks did (best/loads.json of `optimize`).
fem::AnalysisSpec with_refined_balls(fem::AnalysisSpec spec, const std::vector<fem::HotSpotCheck>& checks);

/// fea.json's content.
std::string fea_report_json(const std::filesystem::path& solid, const fem::AnalysisSpec& spec,
                            const SolidAnalysis& a);

/// Writes fea.json and fea.vtu (and model.inp with export_ccx) atomically into outdir.
void write_analysis_outputs(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                            const fem::AnalysisSpec& spec, const SolidAnalysis& a, bool export_ccx);

}  // namespace orthocast::optimize
