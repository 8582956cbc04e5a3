#include "geometry/mesh_checks.hpp"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <cmath>
#include <vector>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {

namespace PMP = CGAL::Polygon_mesh_processing;

std::size_t count_caps(const SurfaceMesh& mesh, double angle_degrees) {
  // A cap: an angle whose cosine is below the threshold angle's.
  const double cap_cosine = std::cos(angle_degrees * M_PI / 180.0);
  std::size_t caps = 0;
  for (const Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]];
      const Vec3 w = mesh.vertices[t[(k + 2) % 3]] - mesh.vertices[t[k]];
      const double lengths = u.norm() * w.norm();
      if (lengths > 0 && u.dot(w) < cap_cosine * lengths) {
        ++caps;
        break;
      }
    }
  }
  return caps;
}

SolidReport inspect_solid(const SurfaceMesh& mesh) {
  SolidReport r;
  r.vertices = mesh.vertices.size();
  r.triangles = mesh.triangles.size();
  const EdgeTopology topology = edge_topology(mesh);
  r.manifold = topology.non_manifold_edges == 0 && topology.misoriented_edges == 0;
  r.closed = topology.boundary_edges == 0;
  r.components = 0;
  triangle_components(mesh, &r.components);
  r.volume_mm3 = signed_volume(mesh);
  r.outward = r.volume_mm3 > 0;
  r.surface_area_mm2 = surface_area(mesh);
  r.caps = count_caps(mesh);
  r.flat_caps = r.caps > 0 ? count_caps(mesh, kFlatCapAngleDegrees) : 0;
  if (r.closed && r.manifold) {
    const long long e = static_cast<long long>(topology.edges);
    const long long chi = static_cast<long long>(r.vertices) - e + static_cast<long long>(r.triangles);
    r.genus = static_cast<int>(r.components - chi / 2);
  }
  if (r.manifold) {
    const CgalMesh cgal = to_cgal(mesh);
    if (PMP::does_self_intersect<CGAL::Parallel_if_available_tag>(cgal)) {
      std::vector<std::pair<CgalMesh::Face_index, CgalMesh::Face_index>> pairs;
      PMP::self_intersections<CGAL::Parallel_if_available_tag>(faces(cgal), cgal, std::back_inserter(pairs));
      r.self_intersections = pairs.size();
      for (std::size_t i = 0; i < pairs.size() && i < 10; ++i) {
        Vec3 c = Vec3::Zero();
        for (auto f : {pairs[i].first, pairs[i].second})
          for (auto v : vertices_around_face(cgal.halfedge(f), cgal)) c += to_vec(cgal.point(v)) / 6.0;
        r.self_intersection_sites.push_back(c);
        r.self_intersection_pairs.push_back(
            {static_cast<int>(pairs[i].first), static_cast<int>(pairs[i].second)});
      }
    }
  }
  return r;
}

}  // namespace orthocast::geometry
