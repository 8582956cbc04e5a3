#include "geometry/remesh.hpp"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <stdexcept>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {

namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh remesh_isotropic(const SurfaceMesh& input, const RemeshParams& params,
                             const std::function<void(double)>& progress) {
  if (!(params.target_edge_mm > 0) || !std::isfinite(params.target_edge_mm))
    throw std::invalid_argument("remesh.target_edge_mm must be > 0");
  if (params.iterations < 1) throw std::invalid_argument("remesh.iterations must be at least 1");
  CgalMesh mesh = to_cgal(input);

  std::vector<CgalMesh::Edge_index> border;
  PMP::border_halfedges(faces(mesh), mesh,
                        boost::make_function_output_iterator(
                            [&](CgalMesh::Halfedge_index h) { border.push_back(mesh.edge(h)); }));
  PMP::split_long_edges(border, params.target_edge_mm, mesh);

  // One round per call, so that long remeshes report progress.
  for (int it = 0; it < params.iterations; ++it) {
    PMP::isotropic_remeshing(faces(mesh), params.target_edge_mm, mesh,
                             CGAL::parameters::number_of_iterations(1));
    if (progress) progress(static_cast<double>(it + 1) / params.iterations);
  }
  mesh.collect_garbage();
  return from_cgal(mesh);
}

}  // namespace orthocast::geometry
