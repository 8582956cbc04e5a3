// The search's model of the paper's load case: the fea model cut to balls round the loaded holes, the
// cut wall clamped. The pressure on a few holes is a local load: its peak stress sits at the loaded hole's
// edge and what the far cast adds is support, which a clamped cut far enough away stands in for
// (Saint-Venant: validation/README.md measures how far is far enough). The ball holds a tenth of the
// cast, so its analysis costs a tenth of the whole.
#pragma once

#include <array>
#include <vector>

#include "geometry/centerline.hpp"
#include "geometry/solid.hpp"
#include "geometry/surface_pattern.hpp"
#include "optimize/config/config.hpp"
#include "optimize/load_case/paper_load_case.hpp"

namespace orthocast::optimize {

struct SearchPatch {
  geometry::CastSolid solid;  ///< the fea model inside the ball, closed by a wall along the cut
  PaperLoadCase load;         ///< the paper's load case on it; fixed: the cut wall and any end rim inside
  std::vector<geometry::Vec3> centres;  ///< the balls' centres: the loaded holes'
  double radius_mm = 0;                 ///< the balls' radius
  std::size_t cut_wall_triangles = 0;   ///< of load.fixed_triangles, those closing the cut
};

/// The patch of the pattern's fea surface (`pattern.with_holes`) within `radius_mm` of a loaded hole's
/// centre (paper_load_case's choice of holes; the pieces round them), made solid as build_solid makes the
/// whole fea model.
/// @throws std::invalid_argument when no hole is loaded (load.holes = 0 means all: use the whole cast).
/// @throws std::runtime_error when the cut leaves no closed, clean solid (callers fall back to the whole).
SearchPatch search_patch(const geometry::SurfacePattern& pattern, const geometry::Centerline& centerline,
                         const std::array<geometry::Plane, 2>& rims, const DesignConfig& config,
                         double radius_mm);

}  // namespace orthocast::optimize
