#include "geometry/solid.hpp"

#include "geometry/cgal_types.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/extrude.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace orthocast::geometry {
namespace {

using AabbPrimitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, AabbPrimitive>>;

// Offsets positions in `steps` equal steps along recomputed normals (eq. 3 applied repeatedly).
std::vector<Vec3> offset_positions(const SurfaceMesh& surface, double thickness, int steps, int smoothing) {
  SurfaceMesh shell = surface;
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(surface);
  // Rim vertices offset within their loop's plane, so the stitched end faces are planar.
  std::vector<Vec3> rim_axis(surface.vertices.size(), Vec3::Zero());
  std::vector<char> on_rim(surface.vertices.size(), 0);
  for (const std::vector<int>& loop : boundary_loops(surface)) {
    std::vector<Vec3> pts;
    for (int v : loop) pts.push_back(surface.vertices[v]);
    const Vec3 axis = fit_plane(pts).normal;
    for (int v : loop) rim_axis[v] = axis, on_rim[v] = 1;
  }
  const double h = thickness / steps;
  for (int s = 0; s < steps; ++s) {
    std::vector<Vec3> n = vertex_normals(shell);
    for (std::size_t v = 0; v < n.size(); ++v)
      if (on_rim[v]) {
        n[v] -= n[v].dot(rim_axis[v]) * rim_axis[v];
        if (n[v].norm() > 0) n[v].normalize();
      }
    for (std::size_t v = 0; v < n.size(); ++v) shell.vertices[v] += h * n[v];  // eq. (3), one step
    // Tangential Laplacian smoothing: evens the vertex spacing where the offset converges (concave
    // regions) without shrinking the shell, since the normal component of the update is removed.
    for (int it = 0; it < smoothing; ++it) {
      std::vector<Vec3> next = shell.vertices;
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t v = 0; v < static_cast<std::ptrdiff_t>(n.size()); ++v) {
        if (on_rim[v] || neighbours[v].empty()) continue;
        Vec3 mean = Vec3::Zero();
        for (int w : neighbours[v]) mean += shell.vertices[w];
        Vec3 d = mean / static_cast<double>(neighbours[v].size()) - shell.vertices[v];
        d -= d.dot(n[v]) * n[v];
        next[v] = shell.vertices[v] + 0.5 * d;
      }
      shell.vertices.swap(next);
    }
  }
  return shell.vertices;
}

}  // namespace

CastSolid build_solid(const SurfaceMesh& surface, const SolidParams& params) {
  if (!(params.thickness_mm > 0) || !std::isfinite(params.thickness_mm))
    throw std::invalid_argument("solid.thickness_mm must be > 0");
  if (!(params.step_mm > 0) || !std::isfinite(params.step_mm)) throw std::invalid_argument("solid.step_mm must be > 0");
  if (params.smoothing_iterations < 0) throw std::invalid_argument("solid.smoothing_iterations must be >= 0");

  CastSolid result;
  result.steps = std::max(1, static_cast<int>(std::ceil(params.thickness_mm / params.step_mm - 1e-9)));
  const std::vector<Vec3> outer = offset_positions(surface, params.thickness_mm, result.steps, params.smoothing_iterations);

  // Stitch: the inner shell is the surface itself, the outer shell the offset copy, and extrude_mesh
  // joins every boundary loop of the two with a band of quads split into triangles.
  const CgalMesh inner = to_cgal(surface);
  CgalMesh solid;
  auto solid_points = get(CGAL::vertex_point, solid);
  CGAL::Polygon_mesh_processing::extrude_mesh(
      inner, solid, [&](CgalMesh::Vertex_index, CgalMesh::Vertex_index) {},
      [&](CgalMesh::Vertex_index vin, CgalMesh::Vertex_index vout) { put(solid_points, vout, to_point(outer[vin.idx()])); });
  result.mesh = from_cgal(solid);
  if (signed_volume(result.mesh) < 0) reverse_orientation(result.mesh);

  // Achieved thickness: distance of each outer vertex to the inner shell.
  AabbTree tree(faces(inner).first, faces(inner).second, inner);
  tree.accelerate_distance_queries();
  double lo = std::numeric_limits<double>::infinity(), hi = 0, sum = 0;
  for (const Vec3& p : outer) {
    const double d = std::sqrt(tree.squared_distance(to_point(p)));
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    sum += d;
  }
  result.thickness_min_mm = lo;
  result.thickness_max_mm = hi;
  result.thickness_mean_mm = outer.empty() ? 0 : sum / outer.size();
  result.report = inspect_solid(result.mesh);
  return result;
}

}  // namespace orthocast::geometry
