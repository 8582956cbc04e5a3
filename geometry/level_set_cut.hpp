// Cutting a surface along the zero set of a function: the booleans of the surface pattern.
#pragma once

#include <functional>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

/// Keeps the part of `mesh` where f >= 0, splitting every triangle that f's zero set crosses at a zero of f
/// on each crossed edge: the linearly interpolated edge point where f vanishes there (to snap_mm), else a
/// zero searched on the edge from it (a feature narrow against the edge, or an edge across the ligament
/// between two features, put that point well inside the feature or in the ligament's material). With
/// f(x) = |x - c| - r this is the boolean difference of the surface and a ball (the paper's sphere holes,
/// Fig. 4); with f = distance to a curve - w/2, the difference with a swept tube (the opening gap, Fig. 5).
/// The cut is exact for the function, not an approximation of a meshed sphere or tube, and takes one pass
/// over the triangles however many balls f describes.
/// Vertices with |f| < snap_mm are treated as lying on the zero set (the cut runs through them), so that the
/// cut leaves no slivers; the cut curve is then off the exact zero set by less than snap_mm there.
/// Edges whose two ends lie on the same side of the zero set but whose interior does not (the feature is
/// narrower than the edge) are split first (split_hidden_crossings), so that the cut sees them.
/// @pre mesh is an oriented 2-manifold; f is 1-Lipschitz (|f(x) - f(y)| <= |x - y|: a signed distance, or
/// the min of several, as cut_features passes).
SurfaceMesh cut_where_negative(const SurfaceMesh& mesh, const std::function<double(const Vec3&)>& f,
                               double snap_mm);

/// Splits, in up to `max_rounds` rounds, every edge whose ends have the same sign of f but whose interior
/// has the other, deeper than a tenth of the edge's length, at its deepest point (searched by bisection with
/// the Lipschitz bound, to 1/128 of the edge); the triangles of split edges are subdivided conformingly in
/// their own orientation. The surface's shape is unchanged (new vertices lie on its edges). @pre f is
/// 1-Lipschitz (edges whose ends are far enough from the zero set to rule a crossing out are not searched).
SurfaceMesh split_hidden_crossings(const SurfaceMesh& mesh, const std::function<double(const Vec3&)>& f,
                                   int max_rounds);

}  // namespace orthocast::geometry
