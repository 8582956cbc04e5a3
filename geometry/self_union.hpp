// The outer hull of a closed mesh that overlaps itself: where distant parts of a solid's boundary pass
// through each other (an offset shell meeting itself in a crease sharper than the wall is thick), the solid
// they bound is the union of the overlapping parts. Private to geometry/ (used by the solid stage).
#pragma once

#include <cstddef>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

/// Replaces `mesh` by the boundary of the union of the volume it encloses: the triangles are split along
/// their mutual intersections (exact predicates, CGAL's autorefinement) and the patches that lie inside the
/// volume are dropped. `face_tag` holds one value per triangle; each piece of a split triangle inherits its
/// triangle's value. Returns false (and leaves both unchanged) when the intersections could not all be
/// resolved (e.g. coplanar overlaps).
/// @pre mesh is a closed, oriented 2-manifold (it may self-intersect); face_tag.size() == triangles.
bool remove_self_overlaps(SurfaceMesh& mesh, std::vector<int>& face_tag);

/// Local repair where the union cannot be formed (a crossing curve that ends on an edge both crossing
/// sheets share, as where the outer shell folds over a hole's wall): the triangles around the
/// self-intersections are removed and the holes refilled and faired, keeping the genus (CGAL's
/// experimental remove_self_intersections). Refilled triangles take a neighbour's tag. Returns false (and
/// leaves both unchanged) when CGAL could not remove every intersection.
/// @pre as remove_self_overlaps.
bool repair_self_intersections_locally(SurfaceMesh& mesh, std::vector<int>& face_tag);

/// Flips the longest edge of every cap (a triangle with an angle above kCapAngleDegrees, a vertex almost
/// on its opposite edge) where the flip keeps the mesh manifold: CGAL's almost-degenerate repair, flips
/// only (no edge is collapsed, needles are left alone). Why: a self-intersection repair next to a crease
/// can leave caps of zero area, which TetGen cannot recover as boundary facets (it aborts). No vertex
/// moves and the faces keep their indices (a flip re-uses its two faces), so per-face tags stay valid.
/// Returns the number of caps left (0 unless a flip was impossible).
/// @pre mesh is a closed, oriented 2-manifold.
std::size_t flip_caps(SurfaceMesh& mesh);

}  // namespace orthocast::geometry
