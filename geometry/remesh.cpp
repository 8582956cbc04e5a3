#include "geometry/remesh.hpp"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <array>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {

namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

using Face = CgalMesh::Face_index;

void check(const RemeshParams& params) {
  if (!(params.target_edge_mm > 0) || !std::isfinite(params.target_edge_mm))
    throw std::invalid_argument("remesh.target_edge_mm must be > 0");
  if (params.iterations < 1) throw std::invalid_argument("remesh.iterations must be at least 1");
}

// The mesh's border edges (rims, hole and gap edges) among `patch`'s faces, split to `edge_mm` so that
// the remeshing, which keeps them on the border, starts from edges of the right length.
void split_border(CgalMesh& mesh, const std::vector<Face>& patch, double edge_mm) {
  std::vector<CgalMesh::Edge_index> border;
  for (Face f : patch)
    for (CgalMesh::Halfedge_index h : halfedges_around_face(mesh.halfedge(f), mesh))
      if (mesh.is_border(mesh.opposite(h))) border.push_back(mesh.edge(h));
  PMP::split_long_edges(border, edge_mm, mesh);
}

// Collapses the short edge of every needle (longest edge > 20 x shortest) whose short edge is below
// `length_mm`. Why: a part remeshed alone keeps the edges on its border with the next part, so the
// zero-length edges an exact cut leaves there survive the remeshing; they come out of the offset as
// edges of a few µm, which TetGen must mesh with slivers (and the iterative solver's preconditioner
// then stalls on them). Collapses are CGAL's almost-degenerate repair (link condition, no fold-over).
void collapse_needles(CgalMesh& mesh, double length_mm) {
  PMP::experimental::remove_almost_degenerate_faces(mesh, /*cap_threshold: no flips=*/-1.0,
                                                    /*needle_threshold=*/20.0, length_mm);
}

}  // namespace

SurfaceMesh remesh_isotropic(const SurfaceMesh& input, const RemeshParams& params,
                             const std::function<void(double)>& progress) {
  check(params);
  CgalMesh mesh = to_cgal(input);
  std::vector<CgalMesh::Edge_index> border;
  PMP::border_halfedges(faces(mesh), mesh,
                        boost::make_function_output_iterator(
                            [&](CgalMesh::Halfedge_index h) { border.push_back(mesh.edge(h)); }));
  PMP::split_long_edges(border, params.target_edge_mm, mesh);
  PMP::isotropic_remeshing(faces(mesh), params.target_edge_mm, mesh,
                           CGAL::parameters::number_of_iterations(params.iterations));
  if (progress) progress(1.0);
  mesh.collect_garbage();
  return from_cgal(mesh);
}

SurfaceMesh remesh_isotropic(const SurfaceMesh& input, const RemeshParams& params,
                             const LocalEdgeLength& finer, bool only_finer) {
  check(params);
  double reach = 0;
  for (const LocalEdgeLength::Level& level : finer.levels) {
    if (!(level.edge_mm > 0) || !std::isfinite(level.edge_mm))
      throw std::invalid_argument("a local edge length must be > 0");
    if (!(level.radius_mm >= reach)) throw std::invalid_argument("local radii must grow outward");
    reach = level.radius_mm;
  }
  CgalMesh mesh = to_cgal(input);
  // The level of a face by its centroid's distance to the nearest centre: a hash grid of the centres
  // with cells as wide as the outermost radius.
  const double cell = std::max(reach, 1e-9);
  auto key = [&](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / cell)),
                                    static_cast<long long>(std::floor(p.y() / cell)),
                                    static_cast<long long>(std::floor(p.z() / cell))};
  };
  std::map<std::array<long long, 3>, std::vector<Vec3>> grid;
  for (const Vec3& c : finer.centers) grid[key(c)].push_back(c);
  auto level_of = [&](const Vec3& p) {
    double nearest = std::numeric_limits<double>::infinity();
    const auto k = key(p);
    for (long long i = -1; i <= 1; ++i)
      for (long long j = -1; j <= 1; ++j)
        for (long long l = -1; l <= 1; ++l) {
          const auto it = grid.find({k[0] + i, k[1] + j, k[2] + l});
          if (it == grid.end()) continue;
          for (const Vec3& c : it->second) nearest = std::min(nearest, (c - p).norm());
        }
    for (std::size_t level = 0; level < finer.levels.size(); ++level)
      if (nearest <= finer.levels[level].radius_mm) return static_cast<int>(level);
    return -1;  // the rest
  };
  auto faces_of = [&](int level) {
    std::vector<Face> patch;
    for (Face f : mesh.faces()) {
      Vec3 centroid = Vec3::Zero();
      for (CgalMesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh))
        centroid += to_vec(mesh.point(v)) / 3.0;
      if (level_of(centroid) == level) patch.push_back(f);
    }
    return patch;
  };
  // From the outside in: the rest, then each level to its own length. The faces are taken afresh each
  // time, since splitting a part's border and remeshing it changes the faces along the border it shares
  // with the next.
  std::vector<int> order;
  if (!only_finer) order.push_back(-1);
  for (int level = static_cast<int>(finer.levels.size()) - 1; level >= 0; --level) order.push_back(level);
  for (const int level : order) {
    const double edge_mm = level < 0 ? params.target_edge_mm : finer.levels[level].edge_mm;
    split_border(mesh, faces_of(level), edge_mm);
    const std::vector<Face> patch = faces_of(level);
    if (patch.empty()) continue;
    // One patch id for all of it: CGAL 5.5 numbers the connected parts of a face range and loses one made
    // only of degenerate triangles (the slivers an exact cut leaves), then fails looking it up.
    auto one_patch = mesh.add_property_map<Face, int>("f:orthocast_patch", 0).first;
    PMP::isotropic_remeshing(
        patch, edge_mm, mesh,
        CGAL::parameters::number_of_iterations(params.iterations).face_patch_map(one_patch));
    mesh.remove_property_map(one_patch);
  }
  double finest = params.target_edge_mm;
  for (const LocalEdgeLength::Level& level : finer.levels) finest = std::min(finest, level.edge_mm);
  collapse_needles(mesh, 0.01 * finest);
  mesh.collect_garbage();
  return from_cgal(mesh);
}

}  // namespace orthocast::geometry
