#include "geometry/box_cut.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using AabbPrimitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, AabbPrimitive>>;

// Which face of the box (2 k + 0 for lo[k], 2 k + 1 for hi[k]) the face's three corners lie on: a cap of the
// cut; -1 for none.
int box_face_of(const CgalMesh& m, CgalMesh::Face_index f, const Vec3& lo, const Vec3& hi, double eps) {
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      const double bound = side ? hi[k] : lo[k];
      bool all = true;
      for (CgalMesh::Vertex_index v : vertices_around_face(m.halfedge(f), m))
        all = all && std::abs(to_vec(m.point(v))[k] - bound) <= eps;
      if (all) return 2 * k + side;
    }
  return -1;
}

// The median edge length of a triangle soup.
double median_edge(const SurfaceMesh& m) {
  std::vector<double> lengths;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) lengths.push_back((m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]).norm());
  if (lengths.empty()) return 0;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return lengths[lengths.size() / 2];
}

// Each box face moved (by at most half an edge) to where it passes farthest from the surface's vertices near
// it: a face that passes a few µm from a vertex cuts the edges there into needles that TetGen cannot mesh.
void move_off_vertices(const SurfaceMesh& m, double edge, Vec3& lo, Vec3& hi) {
  const int steps = 20;
  for (int k = 0; k < 3; ++k)
    for (double* bound : {&lo[k], &hi[k]}) {
      std::vector<double> near;
      for (const Vec3& v : m.vertices) {
        bool inside = std::abs(v[k] - *bound) <= edge;
        for (int j = 0; j < 3 && inside; ++j)
          if (j != k) inside = v[j] >= lo[j] - edge && v[j] <= hi[j] + edge;
        if (inside) near.push_back(v[k]);
      }
      double best = *bound, best_gap = -1;
      for (int i = -steps; i <= steps; ++i) {
        const double candidate = *bound + 0.5 * edge * i / steps;
        double gap = std::numeric_limits<double>::infinity();
        for (double x : near) gap = std::min(gap, std::abs(x - candidate));
        if (gap > best_gap) best_gap = gap, best = candidate;
      }
      *bound = best;
    }
}

}  // namespace

BoxCut cut_to_box(const SurfaceMesh& closed, const Vec3& box_min, const Vec3& box_max, const Vec3& keep_near) {
  if (!(box_min.array() < box_max.array()).all())
    throw std::invalid_argument("the cut box is empty: its min corner must lie below its max corner");
  const double edge = median_edge(closed);
  Vec3 lo = box_min, hi = box_max;
  move_off_vertices(closed, edge, lo, hi);
  const CgalMesh solid = to_cgal(closed);  // face i is triangle i
  CgalMesh part = solid;
  const Kernel::Iso_cuboid_3 box(to_point(lo), to_point(hi));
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
  // The clip gives the same vertices and faces on every call but not always the same halfedges (CGAL's
  // corefinement identifies its intersection boxes by address, ID_FROM_BOX_ADDRESS), and the remeshing below
  // walks halfedges: rebuilt from its faces, the part is the same mesh on every call, and so are its caps and
  // a submodel's answer.
  part = to_cgal(from_cgal(part));

  // The caps are the clipper's faces triangulated round the cut's polylines: long needles. Remeshed to the
  // surface's edge, each box face a patch of its own (the box's edges stay), the polylines kept (patch
  // borders: split or collapsed, never moved off the surface).
  const double eps = 1e-9 * (hi - lo).norm();
  auto plane = part.add_property_map<CgalMesh::Face_index, int>("f:plane", -1).first;
  std::vector<CgalMesh::Face_index> caps;
  for (CgalMesh::Face_index f : part.faces())
    if ((plane[f] = box_face_of(part, f, lo, hi, eps)) >= 0) caps.push_back(f);
  PMP::isotropic_remeshing(caps, edge, part, CGAL::parameters::number_of_iterations(3).face_patch_map(plane));
  // Needles left where the surface's own edges cross a box face near a vertex: collapsed below 1 % of the
  // median edge (CGAL's almost-degenerate repair, keeping the link condition). The surface moves by less
  // than that, at the cut, away from the hot spot the part is cut round.
  PMP::experimental::remove_almost_degenerate_faces(part, std::cos(179.0 * CGAL_PI / 180.0), 20.0, 0.01 * edge);
  part.collect_garbage();

  BoxCut cut;
  cut.mesh = from_cgal(part);  // faces in part.faces() order
  const AabbTree tree(faces(solid).first, faces(solid).second, solid);
  cut.source.reserve(cut.mesh.triangles.size());
  for (CgalMesh::Face_index f : part.faces()) {
    if (box_face_of(part, f, lo, hi, eps) >= 0) {
      cut.source.push_back(-1);
      continue;
    }
    Vec3 c = Vec3::Zero();
    for (CgalMesh::Vertex_index v : vertices_around_face(part.halfedge(f), part)) c += to_vec(part.point(v)) / 3.0;
    cut.source.push_back(static_cast<int>(tree.closest_point_and_primitive(to_point(c)).second.idx()));
  }
  cut.box_min = lo;
  cut.box_max = hi;
  return cut;
}

}  // namespace orthocast::geometry
