// Cutting a surface along the zero set of a function: the booleans of the surface pattern.
#pragma once

#include <functional>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

/// Keeps the part of `mesh` where f >= 0, splitting every triangle that f's zero set crosses at the
/// linearly interpolated edge points. With f(x) = |x - c| - r this is the boolean difference of the surface
/// and a ball (the paper's sphere holes, Fig. 4); with f = distance to a curve - w/2, the difference with a
/// swept tube (the opening gap, Fig. 5). The cut is exact for the function, not an approximation of a
/// meshed sphere or tube, and takes one pass over the triangles however many balls f describes.
/// Vertices with |f| < snap_mm are treated as lying on the zero set (the cut runs through them), so that the
/// cut leaves no slivers; the cut curve is then off the exact zero set by less than snap_mm there.
/// @pre mesh is an oriented 2-manifold; f is continuous.
SurfaceMesh cut_where_negative(const SurfaceMesh& mesh, const std::function<double(const Vec3&)>& f,
                               double snap_mm);

}  // namespace orthocast::geometry
