// The paper's load case ("Engineering analysis"): 3 MPa on the outer surface near the ventilation holes,
// the opening edges (the end rims) fixed. The paper does not give the loaded area: `load.ring_mm` and
// `load.holes` choose it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fem/analysis.hpp"
#include "geometry/centerline.hpp"
#include "geometry/solid.hpp"
#include "geometry/surface_pattern.hpp"
#include "optimize/config/config.hpp"

namespace orthocast::optimize {

/// The load case on a design's fea model, as triangle indices of that model.
struct PaperLoadCase {
  std::vector<int> fixed_triangles;      ///< the end-rim walls
  std::vector<int> pressure_triangles;   ///< outer-shell triangles reaching into a ring (candidates)
  std::vector<fem::PressureRing> rings;  ///< per loaded hole: the outer surface within ring_mm of its edge
  std::vector<int> loaded_holes;         ///< indices into the pattern's holes
  std::vector<std::vector<int>> hole_walls;  ///< per pattern hole: its wall triangles in the fea model
  double loaded_area_mm2 = 0;                ///< inside the rings, on the fea model's triangles
  double total_force_n = 0;                  ///< pressure x loaded area
};

/// The holes the load case loads: the `config.load.holes` nearest `config.load.center` (default: the
/// middle of the centerline), nearest first, or all.
std::vector<int> loaded_hole_indices(const std::vector<geometry::Hole>& holes,
                                     const geometry::Centerline& centerline, const DesignConfig& config);
/// The same for the holes and centre of `load` (a case on the holes in config.load_cases).
std::vector<int> loaded_hole_indices(const std::vector<geometry::Hole>& holes,
                                     const geometry::Centerline& centerline, const DesignConfig& config,
                                     const LoadParams& load);

/// Rings of outer-shell triangles around the loaded holes (centroid within r + ring_mm of the hole axis and
/// within a thickness of the hole centre along it), the `config.load.holes` holes nearest
/// `config.load.center` (default: the middle of the centerline) or all; the end-rim walls fixed.
PaperLoadCase paper_load_case(const geometry::CastSolid& fea_model, const std::vector<geometry::Hole>& holes,
                              const geometry::Centerline& centerline, const DesignConfig& config);

/// The same with the pressure, ring and holes of `load` (a case on the holes in config.load_cases).
PaperLoadCase paper_load_case(const geometry::CastSolid& fea_model, const std::vector<geometry::Hole>& holes,
                              const geometry::Centerline& centerline, const DesignConfig& config,
                              const LoadParams& load);

/// The cast's frame for the rim cases: which end plane is proximal (config.proximal_rim's clip plane: fixed)
/// and which distal (loaded), the axis from the proximal to the distal end and the marker's direction.
struct CastFrame {
  geometry::Plane proximal, distal;
  geometry::Vec3 axis = geometry::Vec3::UnitZ();  ///< unit, proximal to distal: the distal end plane's normal
  std::optional<geometry::Vec3> toward_marker;    ///< unit, across the axis; none without a marker
};
CastFrame cast_frame(const geometry::Centerline& centerline, const geometry::EndPlanes& ends,
                     const DesignConfig& config);

/// The cast's frame and the two end rims' walls of the fea model, where the rim cases fix (proximal) and
/// load (distal) it.
struct RimLoads : CastFrame {
  std::vector<int> proximal_triangles, distal_triangles;
};
/// @throws std::invalid_argument naming `case_name` when the fea model has no proximal or no distal rim wall.
void require_rim_walls(const RimLoads& rims, const std::string& case_name);

RimLoads rim_loads(const geometry::CastSolid& fea_model, const geometry::Centerline& centerline,
                   const geometry::EndPlanes& ends, const DesignConfig& config);

/// One load case of a design on its fea model: the case and, for a case on the holes, its rings.
struct DesignLoadCase {
  LoadCaseParams params;
  PaperLoadCase holes;  ///< a case on the holes only (LoadCaseParams::loads_hole_rings)
};
std::vector<DesignLoadCase> design_load_case_set(const geometry::CastSolid& fea_model,
                                                 const std::vector<geometry::Hole>& holes,
                                                 const geometry::Centerline& centerline, const DesignConfig& config);

/// Every case as `orthocast analyze` takes it: paper_analysis_spec's material, mesh (finer at every hole
/// case's loaded holes) and round holes, with one fem::LoadCaseSpec per case, as its kind builds it
/// (LoadCaseKind::build).
/// @throws std::invalid_argument as the kinds' build.
fem::AnalysisSpec design_cases_spec(const DesignConfig& config, const std::vector<DesignLoadCase>& cases,
                                    const RimLoads& rims, const PaperLoadCase& base,
                                    const std::vector<geometry::Hole>& holes);

/// The load case as `orthocast analyze` takes it (loads.json): material, FE mesh as config.fea says
/// (finer at the loaded holes' edges if hole_edge_mm > 0; with a refined surface and fea.round_holes every
/// hole's wall mapped onto its circle), the fixed rims and the pressure rings.
fem::AnalysisSpec paper_analysis_spec(const DesignConfig& config, const PaperLoadCase& load,
                                      const std::vector<geometry::Hole>& holes);

}  // namespace orthocast::optimize
