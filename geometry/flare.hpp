// Stage 4: funnel-shaped flare ends (paper, "Generation of flare edges", eq. 1).
#pragma once

#include "geometry/centerline.hpp"
#include "geometry/mesh.hpp"

namespace orthocast::geometry {

struct FlareParams {
  double band_mm = 5.0;           ///< width of the flared band at each end, mm (paper: 3-5 mm)
  double max_coefficient = 1.15;  ///< b at the end rim (paper: 1.15); b = 1 means no flare
};

/// Extending coefficient b of eq. (1) for a vertex `distance_mm` from the end plane: 1 at the band's inner
/// edge, rising linearly to max_coefficient at the end, 1 beyond the band.
double flare_coefficient(double distance_mm, const FlareParams& params);

/// Applies eq. (1), A' = C + b (A - C), to every vertex A within band_mm of an end plane, with C the
/// nearest point of the centerline. Only the component of A - C perpendicular to the centerline is
/// scaled, so rim vertices stay on their end plane.
/// @throws std::invalid_argument if band_mm <= 0 or max_coefficient < 1 (or > 2, which folds the end).
SurfaceMesh flare_ends(const SurfaceMesh& tube, const Centerline& centerline, const EndPlanes& ends,
                       const FlareParams& params);

}  // namespace orthocast::geometry
