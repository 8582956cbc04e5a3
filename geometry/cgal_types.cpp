#include "geometry/cgal_types.hpp"

#include <stdexcept>

namespace orthocast::geometry {

CgalMesh to_cgal(const SurfaceMesh& mesh) {
  CgalMesh out;
  out.reserve(mesh.vertices.size(), mesh.triangles.size() * 3 / 2, mesh.triangles.size());
  std::vector<CgalMesh::Vertex_index> vid;
  vid.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) vid.push_back(out.add_vertex(to_point(p)));
  for (const Triangle& t : mesh.triangles) {
    if (out.add_face(vid[t[0]], vid[t[1]], vid[t[2]]) == CgalMesh::null_face())
      throw std::runtime_error("internal: triangle (" + std::to_string(t[0]) + ", " + std::to_string(t[1]) +
                               ", " + std::to_string(t[2]) + ") breaks the manifold connectivity");
  }
  return out;
}

SurfaceMesh from_cgal(const CgalMesh& mesh) {
  SurfaceMesh out;
  std::vector<int> index(mesh.num_vertices(), -1);  // num_vertices() counts removed slots too
  out.vertices.reserve(mesh.number_of_vertices());
  for (CgalMesh::Vertex_index v : mesh.vertices()) {
    index[v.idx()] = static_cast<int>(out.vertices.size());
    out.vertices.push_back(to_vec(mesh.point(v)));
  }
  out.triangles.reserve(mesh.number_of_faces());
  for (CgalMesh::Face_index f : mesh.faces()) {
    Triangle t;
    int k = 0;
    for (CgalMesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k < 3) t[k] = index[v.idx()];
      ++k;
    }
    if (k != 3)
      throw std::runtime_error("internal: CGAL mesh has a face with " + std::to_string(k) + " vertices");
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace orthocast::geometry
