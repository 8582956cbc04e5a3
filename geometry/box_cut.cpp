#include "geometry/box_cut.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>

#include <limits>
#include <stdexcept>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using AabbPrimitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, AabbPrimitive>>;

// Whether the triangle's three corners lie on one face of the box (a cap of the cut).
bool on_box_face(const SurfaceMesh& m, const Triangle& t, const Vec3& lo, const Vec3& hi, double eps) {
  for (int k = 0; k < 3; ++k)
    for (double bound : {lo[k], hi[k]}) {
      bool all = true;
      for (int v : t) all = all && std::abs(m.vertices[v][k] - bound) <= eps;
      if (all) return true;
    }
  return false;
}

}  // namespace

BoxCut cut_to_box(const SurfaceMesh& closed, const Vec3& box_min, const Vec3& box_max, const Vec3& keep_near) {
  if (!(box_min.array() < box_max.array()).all())
    throw std::invalid_argument("the cut box is empty: its min corner must lie below its max corner");
  const CgalMesh solid = to_cgal(closed);  // face i is triangle i
  CgalMesh part = solid;
  const Kernel::Iso_cuboid_3 box(to_point(box_min), to_point(box_max));
  if (!PMP::clip(part, box, CGAL::parameters::clip_volume(true)))
    throw std::runtime_error("clipping the surface to the submodel's box failed (the surface self-intersects?)");
  if (part.number_of_faces() == 0)
    throw std::invalid_argument("the submodel's box holds nothing of the surface: centre it on the solid");

  // The connected piece with the face nearest keep_near.
  auto component = part.add_property_map<CgalMesh::Face_index, std::size_t>("f:component", 0).first;
  PMP::connected_components(part, component);
  double nearest = std::numeric_limits<double>::infinity();
  std::size_t keep = 0;
  for (CgalMesh::Face_index f : part.faces()) {
    Vec3 c = Vec3::Zero();
    for (CgalMesh::Vertex_index v : vertices_around_face(part.halfedge(f), part)) c += to_vec(part.point(v)) / 3.0;
    if (const double d = (c - keep_near).squaredNorm(); d < nearest) nearest = d, keep = component[f];
  }
  PMP::keep_connected_components(part, std::vector<std::size_t>{keep}, component);
  part.collect_garbage();

  BoxCut cut;
  cut.mesh = from_cgal(part);
  const AabbTree tree(faces(solid).first, faces(solid).second, solid);
  const double eps = 1e-9 * (box_max - box_min).norm();
  cut.source.reserve(cut.mesh.triangles.size());
  for (const Triangle& t : cut.mesh.triangles) {
    if (on_box_face(cut.mesh, t, box_min, box_max, eps)) {
      cut.source.push_back(-1);
      continue;
    }
    const Vec3 c = (cut.mesh.vertices[t[0]] + cut.mesh.vertices[t[1]] + cut.mesh.vertices[t[2]]) / 3.0;
    cut.source.push_back(static_cast<int>(tree.closest_point_and_primitive(to_point(c)).second.idx()));
  }
  return cut;
}

}  // namespace orthocast::geometry
