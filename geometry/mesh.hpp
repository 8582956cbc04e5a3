// Plain surface-mesh types shared by every geometry stage, and the few plain-array
// queries (boundary loops, components, normals) that the stages need without CGAL.
#pragma once

#include <Eigen/Dense>  // Geometry module: cross products
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace orthocast::geometry {

using Vec3 = Eigen::Vector3d;
using Triangle = std::array<int, 3>;

/// An indexed triangle mesh. Lengths in millimetres.
/// @note Triangles are counter-clockwise seen from outside (right-hand normal points outward).
struct SurfaceMesh {
  std::vector<Vec3> vertices;       ///< #V positions, mm
  std::vector<Triangle> triangles;  ///< #F vertex-index triples into `vertices`
};

/// An oriented plane; `normal` is unit length and points into the half-space that is kept.
struct Plane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  /// Signed distance (mm), positive on the kept side.
  double signed_distance(const Vec3& p) const { return normal.dot(p - point); }
};

struct BoundingBox {
  Vec3 min = Vec3::Constant(0.0);
  Vec3 max = Vec3::Constant(0.0);
  Vec3 extent() const { return max - min; }
};

/// Axis-aligned bounding box of the vertices (all zero for an empty mesh).
BoundingBox bounding_box(const SurfaceMesh& mesh);

/// Edge-use counts of a triangle soup: the facts that decide whether it is an oriented 2-manifold.
struct EdgeTopology {
  std::size_t edges = 0;               ///< undirected edges
  std::size_t boundary_edges = 0;      ///< used by one triangle
  std::size_t non_manifold_edges = 0;  ///< used by more than two triangles
  std::size_t misoriented_edges = 0;   ///< used twice in the same direction (inconsistent orientation)
  bool closed_manifold() const {
    return boundary_edges == 0 && non_manifold_edges == 0 && misoriented_edges == 0;
  }
};
EdgeTopology edge_topology(const SurfaceMesh& mesh);

/// Boundary loops as ordered vertex-index cycles, each following the orientation of its triangles.
/// @pre the mesh is an oriented 2-manifold with boundary (every edge in at most two triangles,
///      used once in each direction).
std::vector<std::vector<int>> boundary_loops(const SurfaceMesh& mesh);

/// Connected-component label per triangle (triangles sharing a vertex are connected), labels 0..n-1
/// ordered by first appearance; `component_count` receives n.
std::vector<int> triangle_components(const SurfaceMesh& mesh, int* component_count = nullptr);

/// The sub-mesh of the triangles with keep[f] true, with unused vertices dropped and indices compacted.
SurfaceMesh extract_triangles(const SurfaceMesh& mesh, const std::vector<bool>& keep);

/// Area-weighted unit vertex normals (zero for isolated vertices).
std::vector<Vec3> vertex_normals(const SurfaceMesh& mesh);

/// Vertex-to-vertex adjacency lists (each neighbour once).
std::vector<std::vector<int>> vertex_neighbours(const SurfaceMesh& mesh);

/// Area of the triangle (a, b, c), mm².
inline double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}
inline double triangle_area(const SurfaceMesh& mesh, const Triangle& t) {
  return triangle_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
}

/// Key of the undirected edge {a, b}: the same for (a, b) and (b, a).
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

/// Sum of triangle areas, mm².
double surface_area(const SurfaceMesh& mesh);

/// Signed volume enclosed by the triangles (divergence theorem), mm³; positive for a closed,
/// outward-oriented mesh.
double signed_volume(const SurfaceMesh& mesh);

/// Mean edge length, mm (each triangle edge counted once per triangle).
double mean_edge_length(const SurfaceMesh& mesh);

/// Best-fit plane (least squares) through points; normal sign is arbitrary.
Plane fit_plane(const std::vector<Vec3>& points);

/// Reverses the orientation of every triangle.
void reverse_orientation(SurfaceMesh& mesh);

/// Closes every boundary loop with a fan of triangles around the loop's area centroid (used where a closed
/// surface is needed for an inside/outside test, never for output geometry). Returns the centroids, in
/// the order of boundary_loops().
std::vector<Vec3> cap_boundary_loops(SurfaceMesh& mesh);

}  // namespace orthocast::geometry
