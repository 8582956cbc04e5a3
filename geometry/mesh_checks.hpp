// Quality checks of a closed solid: the facts every exported solid must report (and pass).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

/// A triangle with an angle above this is a cap: a vertex (almost) on its opposite edge. The solid stage flips
/// away the caps the stitched shells or its self-intersection repairs leave (CGAL's almost-degenerate repair),
/// and every solid report counts them.
inline constexpr double kCapAngleDegrees = 179.0;

/// A cap above this angle is too flat for TetGen to recover as a boundary facet: it aborted on a fea model
/// whose cap had 179.998° (a vertex 9 nm off its edge) and meshed one whose repair left three caps it could
/// not flip, at 179.07-179.70°. The solid stage does not accept a repaired solid with such a cap.
inline constexpr double kFlatCapAngleDegrees = 179.8;

struct SolidReport {
  bool closed = false;                 ///< no boundary edges
  bool manifold = false;               ///< every edge in exactly two triangles, consistently oriented
  bool outward = false;                ///< the enclosed volume is positive
  std::size_t self_intersections = 0;  ///< pairs of intersecting triangles (CGAL PMP::self_intersections)
  std::vector<Vec3> self_intersection_sites;  ///< centroids of the first few intersecting pairs, mm
  std::vector<std::array<int, 2>> self_intersection_pairs;  ///< their triangle indices
  int components = 0;
  int genus = -1;  ///< from the Euler characteristic, for closed manifold meshes
  double volume_mm3 = 0;
  double surface_area_mm2 = 0;
  std::size_t vertices = 0, triangles = 0;
  std::size_t caps = 0;       ///< triangles with an angle above kCapAngleDegrees
  std::size_t flat_caps = 0;  ///< ... above kFlatCapAngleDegrees
  bool valid() const { return closed && manifold && outward && self_intersections == 0; }
};

/// Triangles with an angle above `angle_degrees`.
std::size_t count_caps(const SurfaceMesh& mesh, double angle_degrees = kCapAngleDegrees);

/// Inspects a triangle mesh as a solid: closedness, manifoldness, orientation, self-intersections
/// (exact predicates), components, genus, volume and area.
SolidReport inspect_solid(const SurfaceMesh& mesh);

}  // namespace orthocast::geometry
