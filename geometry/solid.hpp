// Stage 6: the cast solid (paper, "Cast solid model", eq. 3): offset the surface outward in small steps
// and stitch the rims of the inner and outer shells into a closed solid.
#pragma once

#include "geometry/mesh.hpp"
#include "geometry/mesh_checks.hpp"

namespace orthocast::geometry {

struct SolidParams {
  double thickness_mm = 2.0;     ///< total wall thickness t of eq. (3), mm
  double step_mm = 1.0;          ///< offset per step, mm; the paper suggests 1 mm steps to avoid folding
  int smoothing_iterations = 3;  ///< tangential smoothing passes after each step (keeps concave regions unfolded)
};

struct CastSolid {
  SurfaceMesh mesh;  ///< closed, outward-oriented solid: inner shell (reversed), outer shell, end rims
  SolidReport report;
  int steps = 0;                 ///< offset steps taken
  double thickness_min_mm = 0;   ///< distance from outer-shell vertices to the inner shell
  double thickness_mean_mm = 0;
  double thickness_max_mm = 0;
};

/// Offsets `surface` (outward-oriented open tube: skin side) along its vertex normals,
/// p' = p + t n (eq. 3), in ceil(thickness/step) equal steps with normals recomputed and tangential
/// smoothing in between; rim vertices move within their rim's best-fit plane, so the end faces are flat
/// annuli. The shells are stitched along every boundary loop (CGAL PMP::extrude_mesh).
/// @pre surface is an oriented 2-manifold with boundary, normals pointing out of the limb.
/// @throws std::invalid_argument for thickness <= 0 or step <= 0; the returned report says whether the
///         solid is closed and free of self-intersections (the caller decides whether that is fatal).
CastSolid build_solid(const SurfaceMesh& surface, const SolidParams& params);

}  // namespace orthocast::geometry
