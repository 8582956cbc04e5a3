#include "geometry/mesh_checks.hpp"

#include "geometry/cgal_types.hpp"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <unordered_map>
#include <vector>

namespace orthocast::geometry {

namespace PMP = CGAL::Polygon_mesh_processing;

SolidReport inspect_solid(const SurfaceMesh& mesh) {
  SolidReport r;
  r.vertices = mesh.vertices.size();
  r.triangles = mesh.triangles.size();
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  bool manifold = true;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key = (std::uint64_t(std::uint32_t(t[k])) << 32) | std::uint32_t(t[(k + 1) % 3]);
      manifold &= directed.emplace(key, 1).second;
    }
  bool closed = true;
  for (const auto& [key, unused] : directed) {
    const std::uint64_t twin = (key << 32) | (key >> 32);
    closed &= directed.count(twin) > 0;
  }
  r.manifold = manifold;
  r.closed = closed;
  r.components = 0;
  triangle_components(mesh, &r.components);
  r.volume_mm3 = signed_volume(mesh);
  r.outward = r.volume_mm3 > 0;
  r.surface_area_mm2 = surface_area(mesh);
  if (closed && manifold) {
    const long long e = static_cast<long long>(directed.size() / 2);
    const long long chi = static_cast<long long>(r.vertices) - e + static_cast<long long>(r.triangles);
    r.genus = static_cast<int>(r.components - chi / 2);
  }
  if (manifold) {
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
      }
    }
  }
  return r;
}

}  // namespace orthocast::geometry
