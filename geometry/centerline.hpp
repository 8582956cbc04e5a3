// Stage 2: the centerline of a tube-like surface, computed as VMTK does (the paper's "geometric
// reference"): the minimal path between the two end-cap centres on the interior Voronoi diagram,
// with cost 1/R (R = radius of the maximal inscribed sphere), smoothed and resampled.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

struct CenterlineParams {
  int max_surface_points =
      40000;                ///< surface samples fed to the Delaunay triangulation (subsampled above this)
  double spacing_mm = 1.0;  ///< arc-length spacing of the output points, mm
  int smoothing_iterations = 100;  ///< Laplacian smoothing passes on the Voronoi path (end points fixed)
  double smoothing_factor = 0.5;   ///< Laplacian step, 0 < factor <= 1
};

struct Centerline {
  std::vector<Vec3> points;       ///< from the first end to the second, spacing_mm apart, mm
  std::vector<double> radius_mm;  ///< distance from each point to the surface (inscribed-sphere radius), mm
  double length_mm = 0;           ///< integrated arc length, mm
  std::size_t voronoi_vertices = 0;  ///< interior Voronoi vertices in the graph (diagnostic)

  /// Unit tangents (central differences; one-sided at the ends), pointing from first to last point.
  std::vector<Vec3> tangents() const;
  /// Nearest point on the polyline to p, and the arc-length parameter (mm from the first point) there.
  Vec3 closest_point(const Vec3& p, double* arc_length_mm = nullptr) const;
};

/// Computes the centerline of an open tube.
/// @param tube an outward-oriented open surface whose two longest boundary loops are the tube's ends
///        (further, smaller loops are holes in the scan; they are capped for the inside test).
/// @param progress optional callback receiving the completed fraction in [0, 1].
/// @throws std::invalid_argument if the tube has fewer than two boundary loops or no interior path
///         connects the ends.
Centerline compute_centerline(const SurfaceMesh& tube, const CenterlineParams& params,
                              const std::function<void(double)>& progress = {});

/// The tube's two longest boundary loops (its end rims), ordered so that the first surrounds the
/// centerline's first point (matched by loop centroid).
/// @throws std::invalid_argument if the tube has fewer than two boundary loops (`what` names the caller).
std::array<std::vector<int>, 2> end_rims(const SurfaceMesh& tube, const Centerline& centerline,
                                         const char* what);

/// The two fine-clip planes (paper, "Computing geometric reference" ii), normals into the tube;
/// fine_clip() places them.
struct EndPlanes {
  Plane first;
  Plane second;
};

}  // namespace orthocast::geometry
