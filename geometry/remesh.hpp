// Stage 5: even the triangle size of the flared surface before offsetting (CGAL isotropic remeshing).
#pragma once

#include <functional>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

struct RemeshParams {
  double target_edge_mm = 1.0;  ///< target edge length, mm; ~ half the thickness keeps the offset smooth
  int iterations = 3;           ///< split / collapse / flip / relax / project rounds
};

/// Finer edge lengths round a set of points (e.g. the ventilation holes, whose rims are polygons of the
/// surface's edges): a triangle whose centroid lies within levels[k].radius_mm of a centre gets
/// levels[k].edge_mm, the innermost level winning; levels run from the finest, innermost, outward.
struct LocalEdgeLength {
  struct Level {
    double radius_mm = 0;
    double edge_mm = 0;
  };
  std::vector<Vec3> centers;
  std::vector<Level> levels;
};

/// Isotropic remeshing (Botsch & Kobbelt, CGAL::Polygon_mesh_processing::isotropic_remeshing) to
/// `target_edge_mm`. Boundary rims are split to the target length first and stay on the input rims
/// (rim vertices only move along the rim), so planar end rims stay planar.
/// @pre mesh is an oriented 2-manifold with boundary.
/// @throws std::invalid_argument if target_edge_mm <= 0 or iterations < 1.
SurfaceMesh remesh_isotropic(const SurfaceMesh& mesh, const RemeshParams& params,
                             const std::function<void(double)>& progress = {});

/// The same, with the triangles of each level of `finer` remeshed to its edge length and the rest to
/// `params.target_edge_mm`, from the outside in; the borders between the parts stay conforming. With
/// `only_finer`, the rest is left as it is (refinement before a cut).
/// @throws std::invalid_argument if an edge length is <= 0 or the radii do not grow outward.
SurfaceMesh remesh_isotropic(const SurfaceMesh& mesh, const RemeshParams& params,
                             const LocalEdgeLength& finer, bool only_finer = false);

}  // namespace orthocast::geometry
