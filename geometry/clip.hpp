// Stages 1 and 3: clip a scan between two planes and keep the tube-like piece between them.
#pragma once

#include <optional>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

struct TubeClip {
  SurfaceMesh mesh;          ///< the kept piece: an open tube whose two end rims lie on the planes
  int components_found = 0;  ///< pieces between the planes before one was chosen
  int boundary_loops = 0;    ///< boundary loops of the kept piece (2 for a clean tube)
};

/// The checks clip_tube makes of its planes, alone (stage 0 makes them on the whole scan before it keeps
/// only the region between the planes).
/// @throws std::invalid_argument if a plane is not finite, misses the scan, or the planes face apart.
void check_clip_planes(const SurfaceMesh& scan, const Plane& a, const Plane& b);

/// Clips `scan` to the slab between planes `a` and `b` (each normal points into the kept part) and keeps
/// one connected piece: the one nearest `near` when given (the fine clip keeps the piece that holds
/// the centerline), otherwise the largest piece that reaches both planes.
/// The cut is exact (CGAL::Polygon_mesh_processing::clip on the triangles crossing each plane).
/// @pre scan is an oriented 2-manifold (import_scan guarantees it).
/// @throws std::invalid_argument if a plane misses the scan, the planes leave nothing between them,
///         or no piece reaches both planes ("no tube between the planes").
TubeClip clip_tube(const SurfaceMesh& scan, const Plane& a, const Plane& b,
                   const std::optional<Vec3>& near = std::nullopt);

}  // namespace orthocast::geometry
