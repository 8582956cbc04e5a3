#include "geometry/scan_import.hpp"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {
namespace {

// The soup as triangles in mm: polygons fanned, degenerate triangles dropped (counted).
SurfaceMesh triangulate_soup(const PolygonSoup& soup, double unit_scale_to_mm, ImportStats& stats) {
  SurfaceMesh mesh;
  mesh.vertices.reserve(soup.points.size());
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Vec3& p = soup.points[i];
    if (!p.allFinite())
      throw std::invalid_argument("vertex " + std::to_string(i) +
                                  " has a NaN or infinite coordinate; repair or re-export the scan");
    mesh.vertices.push_back(p * unit_scale_to_mm);
  }
  for (const auto& poly : soup.polygons) {
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      const Triangle t{poly[0], poly[k], poly[k + 1]};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++stats.triangles_dropped_degenerate;
        continue;
      }
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty())
    throw std::invalid_argument("the scan has no usable triangles; export it as a triangle mesh");
  return mesh;
}

// One connected piece: the only one, or (when allowed) the largest; unused points dropped.
SurfaceMesh single_component(const SurfaceMesh& mesh, bool keep_largest, ImportStats& stats) {
  int ncomp = 0;
  const std::vector<int> comp = triangle_components(mesh, &ncomp);
  stats.components_found = ncomp;
  if (ncomp <= 1) return extract_triangles(mesh, std::vector<bool>(mesh.triangles.size(), true));
  std::vector<std::size_t> size(ncomp, 0);
  for (int c : comp) ++size[c];
  const int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  if (!keep_largest)
    throw std::invalid_argument(
        "the scan has " + std::to_string(ncomp) + " separate pieces (largest " +
        std::to_string(size[largest]) + " of " + std::to_string(mesh.triangles.size()) +
        " triangles); clean it, or pass --largest-component to keep the largest only");
  std::vector<bool> keep(comp.size());
  for (std::size_t f = 0; f < comp.size(); ++f) keep[f] = comp[f] == largest;
  stats.triangles_dropped_components = mesh.triangles.size() - size[largest];
  return extract_triangles(mesh, keep);
}

// Consistent orientation (every interior edge used once in each direction), by CGAL's soup orientation.
void orient_consistently(SurfaceMesh& mesh, ImportStats& stats) {
  std::vector<Point3> pts;
  pts.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) pts.push_back(to_point(p));
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles)
    polys.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});
  const bool orientable = CGAL::Polygon_mesh_processing::orient_polygon_soup(pts, polys);
  if (!orientable || pts.size() != mesh.vertices.size())
    throw std::invalid_argument(
        "the scan is not an orientable manifold surface (pinched vertices or a Moebius "
        "band); repair it (e.g. meshfix) first");
  for (std::size_t f = 0; f < polys.size(); ++f)
    mesh.triangles[f] = {int(polys[f][0]), int(polys[f][1]), int(polys[f][2])};
  stats.orientation_repaired = true;
}

// A limb spans 100-2000 mm: anything else is a scan in another unit.
void check_extent(const ImportParams& params, ImportStats& stats, const SurfaceMesh& mesh) {
  stats.bbox = bounding_box(mesh);
  const double extent = stats.bbox.extent().maxCoeff();
  if (extent < params.min_extent_mm)
    throw std::invalid_argument(
        fmt::format("the scan spans only {:.4g} mm, but a limb spans 100-2000 mm: it is not in mm "
                    "(metres? inches?); set \"units\" in the config to the scan's unit",
                    extent));
  if (extent > params.max_extent_mm)
    throw std::invalid_argument(
        fmt::format("the scan spans {:.4g} mm, more than a limb; it is not in mm (micrometres?) - "
                    "set \"units\" in the config to the scan's unit",
                    extent));
}

// Outward: with the open ends closed by fans, the enclosed volume must be positive.
void orient_outward(SurfaceMesh& mesh, ImportStats& stats) {
  SurfaceMesh capped = mesh;
  const std::vector<Vec3> centroids = cap_boundary_loops(capped);
  stats.boundary_loops = static_cast<int>(centroids.size());
  if (signed_volume(capped) < 0) {
    reverse_orientation(mesh);
    stats.orientation_flipped_outward = true;
  }
}

}  // namespace

ImportedScan import_scan(const PolygonSoup& soup, const ImportParams& params) {
  if (!(params.unit_scale_to_mm > 0) || !std::isfinite(params.unit_scale_to_mm))
    throw std::invalid_argument("unit scale must be a positive number");
  ImportedScan result;
  ImportStats& stats = result.stats;
  stats.format = soup.format;
  stats.file_polygons = soup.polygons.size();
  SurfaceMesh mesh = triangulate_soup(soup, params.unit_scale_to_mm, stats);
  // Non-manifold edges make every later stage ill-defined: refuse them, naming how many.
  const EdgeTopology topology = edge_topology(mesh);
  if (topology.non_manifold_edges)
    throw std::invalid_argument(
        "the scan is non-manifold: " + std::to_string(topology.non_manifold_edges) +
        " edges are shared by more than two triangles; repair it (e.g. admesh, meshfix) first");
  mesh = single_component(mesh, params.keep_largest_component, stats);
  if (topology.misoriented_edges != 0) orient_consistently(mesh, stats);
  check_extent(params, stats, mesh);
  orient_outward(mesh, stats);
  stats.triangles = mesh.triangles.size();
  stats.vertices = mesh.vertices.size();
  stats.mean_edge_mm = mean_edge_length(mesh);
  result.mesh = std::move(mesh);
  return result;
}

ImportedScan import_scan(const std::filesystem::path& path, const ImportParams& params) {
  return import_scan(read_polygon_soup(path), params);
}

}  // namespace orthocast::geometry
