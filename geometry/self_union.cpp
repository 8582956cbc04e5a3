#include "geometry/self_union.hpp"

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/cgal_types.hpp"
#include "geometry/mesh_checks.hpp"

namespace orthocast::geometry {
namespace {

using FaceTagMap = CgalMesh::Property_map<CgalMesh::Face_index, int>;

// Carries a split triangle's tag to each of its pieces. The corefinement copies its visitor, so the state
// it shares lives in the caller.
struct TagInheritance : CGAL::Polygon_mesh_processing::Corefinement::Default_visitor<CgalMesh> {
  FaceTagMap* tags = nullptr;
  int* current = nullptr;
  void before_subface_creations(CgalMesh::Face_index split, CgalMesh&) { *current = (*tags)[split]; }
  void after_subface_created(CgalMesh::Face_index created, CgalMesh&) { (*tags)[created] = *current; }
};

// Where the intersection curve of two overlapping sheets ends (the cusp of a fold), the union's boundary
// pinches: two fans of triangles share one vertex. Each fan gets its own copy of the vertex, moved a
// thousandth of its edge length into its own fan, so the boundary is a 2-manifold that touches nowhere;
// the solid changes by less than the input's rounding.
void separate_pinched_vertices(CgalMesh& mesh) {
  std::vector<std::vector<CgalMesh::Vertex_index>> pinched;
  CGAL::Polygon_mesh_processing::duplicate_non_manifold_vertices(
      mesh, CGAL::parameters::output_iterator(std::back_inserter(pinched)));
  for (const std::vector<CgalMesh::Vertex_index>& copies : pinched)
    for (CgalMesh::Vertex_index v : copies) {
      Vec3 centroid = Vec3::Zero();
      int count = 0;
      for (CgalMesh::Vertex_index w : vertices_around_target(mesh.halfedge(v), mesh)) {
        centroid += to_vec(mesh.point(w));
        ++count;
      }
      if (count == 0) continue;
      const Vec3 p = to_vec(mesh.point(v));
      mesh.point(v) = to_point(p + 1e-3 * (centroid / count - p));
    }
}

// The mesh in CGAL's form with each face's tag in a property map (faces CGAL adds get -1).
CgalMesh tagged_cgal_mesh(const SurfaceMesh& mesh, const std::vector<int>& face_tag, FaceTagMap& tags) {
  CgalMesh cgal = to_cgal(mesh);
  tags = cgal.add_property_map<CgalMesh::Face_index, int>("f:tag", -1).first;
  for (CgalMesh::Face_index f : cgal.faces()) tags[f] = face_tag[f.idx()];
  return cgal;
}

// Back to the plain mesh, the tags following the faces (from_cgal compacts in face order, as this does).
void take_tagged_cgal_mesh(const CgalMesh& cgal, const FaceTagMap& tags, SurfaceMesh& mesh,
                           std::vector<int>& face_tag) {
  mesh = from_cgal(cgal);
  face_tag.clear();
  face_tag.reserve(mesh.triangles.size());
  for (CgalMesh::Face_index f : cgal.faces()) face_tag.push_back(tags[f]);
}

}  // namespace

bool remove_self_overlaps(SurfaceMesh& mesh, std::vector<int>& face_tag) {
  if (face_tag.size() != mesh.triangles.size())
    throw std::invalid_argument("remove_self_overlaps needs one tag per triangle");
  FaceTagMap tags;
  CgalMesh cgal = tagged_cgal_mesh(mesh, face_tag, tags);
  int current = -1;
  TagInheritance visitor;
  visitor.tags = &tags;
  visitor.current = &current;
  try {
    if (!CGAL::Polygon_mesh_processing::experimental::autorefine_and_remove_self_intersections(
            cgal, CGAL::parameters::visitor(visitor)))
      return false;
  } catch (const std::exception&) {
    // CGAL 5.5's autorefinement gives up on three triangles crossing at one point ("non-handled triple
    // intersection"): the overlap stays unresolved and the caller reports it.
    return false;
  }
  separate_pinched_vertices(cgal);
  take_tagged_cgal_mesh(cgal, tags, mesh, face_tag);
  return true;
}

bool repair_self_intersections_locally(SurfaceMesh& mesh, std::vector<int>& face_tag) {
  if (face_tag.size() != mesh.triangles.size())
    throw std::invalid_argument("repair_self_intersections_locally needs one tag per triangle");
  FaceTagMap tags;
  CgalMesh cgal = tagged_cgal_mesh(mesh, face_tag, tags);
  try {
    if (!CGAL::Polygon_mesh_processing::experimental::remove_self_intersections(
            cgal, CGAL::parameters::preserve_genus(true)))
      return false;
  } catch (const std::exception&) {
    return false;
  }
  // The refilled patches take the tag of a neighbour, spreading inward from their borders.
  for (bool changed = true; changed;) {
    changed = false;
    for (CgalMesh::Face_index f : cgal.faces()) {
      if (tags[f] >= 0) continue;
      for (CgalMesh::Halfedge_index h : halfedges_around_face(cgal.halfedge(f), cgal)) {
        const CgalMesh::Face_index g = cgal.face(cgal.opposite(h));
        if (g != CgalMesh::null_face() && tags[g] >= 0) {
          tags[f] = tags[g];
          changed = true;
          break;
        }
      }
    }
  }
  take_tagged_cgal_mesh(cgal, tags, mesh, face_tag);
  return true;
}

std::size_t flip_caps(SurfaceMesh& mesh) {
  if (count_caps(mesh) == 0) return 0;  // the usual case: no conversion to CGAL's mesh
  CgalMesh cgal = to_cgal(mesh);
  CGAL::Polygon_mesh_processing::experimental::remove_almost_degenerate_faces(
      cgal, std::cos(kCapAngleDegrees * CGAL_PI / 180.0), std::numeric_limits<double>::infinity(), 0.0);
  mesh = from_cgal(cgal);
  return count_caps(mesh);
}

}  // namespace orthocast::geometry
