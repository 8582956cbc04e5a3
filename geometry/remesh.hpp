// Stage 5: even the triangle size of the flared surface before offsetting (CGAL isotropic remeshing).
#pragma once

#include <functional>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

struct RemeshParams {
  double target_edge_mm = 1.0;  ///< target edge length, mm; ~ half the thickness keeps the offset smooth
  int iterations = 3;           ///< split / collapse / flip / relax / project rounds
};

/// Isotropic remeshing (Botsch & Kobbelt, CGAL::Polygon_mesh_processing::isotropic_remeshing) to
/// `target_edge_mm`. Boundary rims are split to the target length first and stay on the input rims
/// (rim vertices only move along the rim), so planar end rims stay planar.
/// @pre mesh is an oriented 2-manifold with boundary.
/// @throws std::invalid_argument if target_edge_mm <= 0 or iterations < 1.
SurfaceMesh remesh_isotropic(const SurfaceMesh& mesh, const RemeshParams& params,
                             const std::function<void(double)>& progress = {});

}  // namespace orthocast::geometry
