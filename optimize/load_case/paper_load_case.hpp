// The paper's load case ("Engineering analysis"): 3 MPa on the outer surface near the ventilation holes,
// the opening edges (the end rims) fixed. The paper does not give the loaded area: `load.ring_mm` and
// `load.holes` choose it.
#pragma once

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

/// Rings of outer-shell triangles around the loaded holes (centroid within r + ring_mm of the hole axis and
/// within a thickness of the hole centre along it), the `config.load.holes` holes nearest
/// `config.load.center` (default: the middle of the centerline) or all; the end-rim walls fixed.
PaperLoadCase paper_load_case(const geometry::CastSolid& fea_model, const std::vector<geometry::Hole>& holes,
                              const geometry::Centerline& centerline, const DesignConfig& config);

/// The load case as `orthocast analyze` takes it (loads.json): material, FE mesh as config.fea says
/// (finer at the loaded holes' edges if hole_edge_mm > 0; with a refined surface and fea.round_holes every
/// hole's wall mapped onto its circle), the fixed rims and the pressure rings.
fem::AnalysisSpec paper_analysis_spec(const DesignConfig& config, const PaperLoadCase& load,
                                      const std::vector<geometry::Hole>& holes);

}  // namespace orthocast::optimize
