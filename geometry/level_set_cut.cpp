#include "geometry/level_set_cut.hpp"

#include <cmath>
#include <unordered_map>

namespace orthocast::geometry {

SurfaceMesh cut_where_negative(const SurfaceMesh& mesh, const std::function<double(const Vec3&)>& f,
                               double snap_mm) {
  SurfaceMesh out;
  out.vertices = mesh.vertices;
  std::vector<double> value(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) value[v] = f(mesh.vertices[v]);

  // Snap: a vertex just beside the zero set is treated as lying on it (f = 0). The cut then runs through
  // the vertex instead of creating an edge point a hair away from it, which would leave a sliver.
  for (double& fv : value)
    if (std::abs(fv) < snap_mm) fv = 0.0;

  // One new vertex per crossed edge, shared by the two triangles of that edge.
  std::unordered_map<std::uint64_t, int> edge_point;
  auto crossing = [&](int a, int b) {
    auto [it, inserted] = edge_point.emplace(edge_key(a, b), static_cast<int>(out.vertices.size()));
    if (inserted) {
      const double t = value[a] / (value[a] - value[b]);
      out.vertices.push_back(mesh.vertices[a] + t * (mesh.vertices[b] - mesh.vertices[a]));
    }
    return it->second;
  };

  for (const Triangle& t : mesh.triangles) {
    int positive = 0, negative = 0;
    for (int v : t) positive += value[v] > 0, negative += value[v] < 0;
    if (negative == 0) {
      if (positive > 0) out.triangles.push_back(t);  // kept whole (a triangle with only zeros is dropped)
      continue;
    }
    if (positive == 0) continue;  // removed whole
    // Walk the triangle's corners in order, emitting kept corners and edge crossings: the kept polygon
    // (triangle or quad) in the triangle's own orientation.
    std::vector<int> polygon;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (value[a] >= 0) polygon.push_back(a);
      if ((value[a] > 0 && value[b] < 0) || (value[a] < 0 && value[b] > 0)) polygon.push_back(crossing(a, b));
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      out.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  return extract_triangles(out, std::vector<bool>(out.triangles.size(), true));
}

}  // namespace orthocast::geometry
