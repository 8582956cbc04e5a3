// A closed surface cut to an axis-aligned box and closed again on the box's faces: the part a submodel
// analyses round a hot spot (fem::check_hot_spot_on_submodel).
#pragma once

#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

/// The part of a closed surface inside a box, and per triangle the input triangle it lies in (-1: on the
/// cut, a cap on one of the box's faces inside the solid).
struct BoxCut {
  SurfaceMesh mesh;
  std::vector<int> source;
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();  ///< the box cut with (its faces moved off vertices)
};

/// The closed part of `closed` inside [box_min, box_max], its caps on the box's faces (CGAL's
/// Polygon_mesh_processing::clip with clip_volume), only the connected piece nearest `keep_near` (a box round
/// one spot of a cast's wall may also hold a bit of the wall across a gap or a fold). Made for meshing: each
/// box face is moved (by up to half the median edge) to pass farthest from the vertices near it, the caps are
/// remeshed isotropically to the median edge, and needles left are collapsed (edges below 1 % of it).
/// @pre `closed` is a closed oriented 2-manifold without self-intersections.
/// @throws std::invalid_argument when the box holds nothing of the surface; std::runtime_error when the
///         clip fails.
BoxCut cut_to_box(const SurfaceMesh& closed, const Vec3& box_min, const Vec3& box_max, const Vec3& keep_near);

}  // namespace orthocast::geometry
