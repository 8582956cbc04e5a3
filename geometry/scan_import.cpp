#include "geometry/scan_import.hpp"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "geometry/cgal_types.hpp"
#include "geometry/clip.hpp"
#include "geometry/remesh.hpp"

namespace orthocast::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Polygons = std::vector<std::vector<std::size_t>>;

// The soup as triangles in mm: polygons fanned, triangles repeating a vertex dropped (counted).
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
        ++stats.repairs.triangles_dropped_degenerate;
        continue;
      }
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty())
    throw std::invalid_argument("the scan has no usable triangles; export it as a triangle mesh");
  return mesh;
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

// How far `p` lies outside the region's slab expanded by its margin (> 0: beyond it).
double beyond_region(const ScanRegion& region, const Vec3& p) {
  return -std::min(region.first.signed_distance(p), region.second.signed_distance(p)) - region.margin_mm;
}

// The triangles with a vertex inside the expanded slab: nothing else can reach the clip stages.
SurfaceMesh crop_to_region(const SurfaceMesh& mesh, const ScanRegion& region) {
  std::vector<bool> keep(mesh.triangles.size(), false);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int v : mesh.triangles[f]) keep[f] = keep[f] || beyond_region(region, mesh.vertices[v]) < 0;
  SurfaceMesh cropped = extract_triangles(mesh, keep);
  if (cropped.triangles.empty())
    throw std::invalid_argument(
        "the two clip planes leave nothing of the scan between them; place both planes across the limb, "
        "each normal pointing towards the other plane");
  return cropped;
}

Vec3 polygon_normal(const std::vector<Point3>& points, const std::vector<std::size_t>& poly) {
  const Vec3 a = to_vec(points[poly[0]]), b = to_vec(points[poly[1]]), c = to_vec(points[poly[2]]);
  return (b - a).cross(c - a);
}

// Whether a triangle soup already is a consistently oriented 2-manifold (with borders): every directed edge
// used once (so an edge has at most two triangles, turned opposite ways) and every vertex's triangles one fan.
// That is the question CGAL's orient_polygon_soup asks first, but it builds a map per vertex: most of the
// bundled scan's import time (validation/README, design_benchmark). One sort of the triangles' corners answers it,
// and a scan that is already an oriented manifold - most are - needs no orienting.
bool is_oriented_manifold(const Polygons& polygons) {
  struct Corner {
    std::size_t vertex, next, previous;  // triangle (vertex, next, previous), counter-clockwise
    auto operator<=>(const Corner&) const = default;
  };
  std::vector<Corner> corners;
  corners.reserve(3 * polygons.size());
  for (const std::vector<std::size_t>& p : polygons) {
    if (p.size() != 3 || p[0] == p[1] || p[1] == p[2] || p[2] == p[0]) return false;
    for (int k = 0; k < 3; ++k) corners.push_back({p[k], p[(k + 1) % 3], p[(k + 2) % 3]});
  }
  std::sort(corners.begin(), corners.end());
  for (std::size_t i = 1; i < corners.size(); ++i)
    if (corners[i].vertex == corners[i - 1].vertex && corners[i].next == corners[i - 1].next)
      return false;  // the directed edge vertex -> next in two triangles
  // Round one vertex, next -> previous links its triangles; with unique directed edges the links form disjoint
  // chains and cycles, one fan when there is a single one: one chain (a border vertex) or one cycle (inside).
  std::vector<std::size_t> previous_ends;
  for (std::size_t begin = 0, end = 0; begin < corners.size(); begin = end) {
    while (end < corners.size() && corners[end].vertex == corners[begin].vertex) ++end;
    previous_ends.clear();
    for (std::size_t i = begin; i < end; ++i) previous_ends.push_back(corners[i].previous);
    std::sort(previous_ends.begin(), previous_ends.end());
    std::size_t start = begin, chain_starts = 0;
    for (std::size_t i = begin; i < end; ++i)
      if (!std::binary_search(previous_ends.begin(), previous_ends.end(), corners[i].next)) {
        start = i;
        ++chain_starts;
      }
    if (chain_starts > 1) return false;
    std::size_t walked = 1;
    for (std::size_t at = start;; ++walked) {
      const auto it = std::lower_bound(corners.begin() + begin, corners.begin() + end,
                                       Corner{corners[at].vertex, corners[at].previous, 0});
      if (it == corners.begin() + end || it->next != corners[at].previous) break;  // the chain's end
      at = static_cast<std::size_t>(it - corners.begin());
      if (at == start) break;  // round the cycle
    }
    if (walked != end - begin) return false;  // more than one chain or cycle: a pinched vertex
  }
  return true;
}

// The soup made an oriented 2-manifold: duplicate points merged, degenerate and duplicate triangles
// dropped, pinched vertices and non-manifold edges split (orient_polygon_soup duplicates their points),
// every triangle turned to agree with its neighbours.
CgalMesh repair_soup(const SurfaceMesh& mesh, ScanRepairs& repairs) {
  std::vector<Point3> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) points.push_back(to_point(p));
  Polygons polygons;
  polygons.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles)
    polygons.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});

  const std::size_t points_before = points.size(), polygons_before = polygons.size();
  PMP::repair_polygon_soup(points, polygons);
  repairs.points_merged += points_before - points.size();  // the input has no unused points
  repairs.triangles_dropped_degenerate += polygons_before - polygons.size();

  std::vector<Vec3> normals(polygons.size());
  for (std::size_t f = 0; f < polygons.size(); ++f) normals[f] = polygon_normal(points, polygons[f]);
  const std::size_t points_oriented = points.size();
  if (!is_oriented_manifold(polygons)) PMP::orient_polygon_soup(points, polygons);
  repairs.vertices_split_non_manifold += points.size() - points_oriented;
  for (std::size_t f = 0; f < polygons.size(); ++f)
    if (normals[f].dot(polygon_normal(points, polygons[f])) < 0) ++repairs.triangles_flipped;

  CgalMesh out;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, out);
  repairs.vertices_split_non_manifold += PMP::duplicate_non_manifold_vertices(out);
  return out;
}

bool is_needle_or_cap(CgalMesh::Face_index f, const CgalMesh& mesh, double needle_ratio, double cap_cos) {
  return PMP::is_needle_triangle_face(f, mesh, needle_ratio) != CgalMesh::null_halfedge() ||
         PMP::is_cap_triangle_face(f, mesh, cap_cos) != CgalMesh::null_halfedge();
}

// CGAL's almost-degenerate repair (edge collapses and flips) on a mesh with borders, the border kept as it
// is. Why not on the open mesh: CGAL 5.5's implementation can collapse an edge next to the border and then
// read the face of a halfedge that became a border halfedge - a null face, a crash (fixed upstream by CGAL
// PR 6931, "Purge to-be-border halfedges", in 5.5.2 / 5.6; a fuzzed scan found it). So each border loop is
// closed by a cone to a new apex at the loop's centroid, the loops' edges and the apexes constrained (the
// repair then neither collapses, flips nor removes anything on the border, and with no border the bug's
// path does not exist), the repair runs, and the cones (flips can only exchange cone faces among
// themselves) are taken out again.
void repair_almost_degenerate_faces(CgalMesh& mesh, double cap_cos, double needle_ratio, double collapse_below) {
  std::vector<CgalMesh::Halfedge_index> loops;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(loops));
  auto is_cone = mesh.add_property_map<CgalMesh::Face_index, bool>("f:orthocast_cone", false).first;
  auto constrained_edge = mesh.add_property_map<CgalMesh::Edge_index, bool>("e:orthocast_border", false).first;
  auto constrained_vertex = mesh.add_property_map<CgalMesh::Vertex_index, bool>("v:orthocast_apex", false).first;
  for (const CgalMesh::Halfedge_index start : loops) {
    std::vector<CgalMesh::Halfedge_index> loop;
    Kernel::Vector_3 sum(0, 0, 0);
    for (const CgalMesh::Halfedge_index h : CGAL::halfedges_around_face(start, mesh)) {
      loop.push_back(h);
      sum = sum + (mesh.point(mesh.source(h)) - CGAL::ORIGIN);
    }
    const CgalMesh::Vertex_index apex = mesh.add_vertex(CGAL::ORIGIN + sum / static_cast<double>(loop.size()));
    constrained_vertex[apex] = true;
    for (const CgalMesh::Halfedge_index h : loop) constrained_edge[mesh.edge(h)] = true;
    for (const CgalMesh::Halfedge_index h : loop) {
      const CgalMesh::Face_index f = mesh.add_face(mesh.source(h), mesh.target(h), apex);
      if (f == CgalMesh::null_face())
        throw std::logic_error("closing a border loop for the needle repair failed (a non-manifold border)");
      is_cone[f] = true;
    }
  }
  PMP::experimental::remove_almost_degenerate_faces(
      mesh, cap_cos, needle_ratio, collapse_below,
      CGAL::parameters::edge_is_constrained_map(constrained_edge).vertex_is_constrained_map(constrained_vertex));
  // The mesh without the cones, rebuilt (removing them face by face could pass through a non-manifold apex
  // once flips have reordered them); from_cgal lists the faces in mesh.faces() order.
  std::vector<bool> keep;
  for (const CgalMesh::Face_index f : mesh.faces()) keep.push_back(!is_cone[f]);
  mesh = to_cgal(extract_triangles(from_cgal(mesh), keep));
}

// Zero-area triangles collapsed away, then needles and caps (CGAL's almost-degenerate repair: edge collapses
// and flips) away from the border; counted as the change in their number.
void remove_degenerate_triangles(CgalMesh& mesh, const ScanRepairParams& params, ScanRepairs& repairs) {
  const std::size_t before = mesh.number_of_faces();
  PMP::remove_degenerate_faces(mesh);
  mesh.collect_garbage();
  repairs.triangles_dropped_degenerate += before - mesh.number_of_faces();
  const double cap_cos = std::cos(params.cap_angle_deg * std::numbers::pi / 180.0);
  const auto count_bad = [&] {
    std::size_t bad = 0;
    for (CgalMesh::Face_index f : mesh.faces()) bad += is_needle_or_cap(f, mesh, params.needle_ratio, cap_cos);
    return bad;
  };
  const std::size_t bad = count_bad();
  if (bad == 0) return;
  // Collapse only edges shorter than a tenth of the mean edge: the repair never coarsens the skin.
  double length_sum = 0;
  for (CgalMesh::Edge_index e : mesh.edges()) length_sum += PMP::edge_length(e, mesh);
  const double collapse_below = 0.1 * length_sum / std::max<std::size_t>(1, mesh.number_of_edges());
  repair_almost_degenerate_faces(mesh, cap_cos, params.needle_ratio, collapse_below);
  mesh.collect_garbage();
  const std::size_t left = count_bad();
  repairs.needles_and_caps_removed += bad > left ? bad - left : 0;
}

// Pieces much smaller than the largest (scanner noise, a stray finger tip) are dropped; the clip then keeps
// the tube that reaches both planes among the rest.
void drop_islands(CgalMesh& mesh, const ScanRepairParams& params, ImportStats& stats) {
  auto component = mesh.add_property_map<CgalMesh::Face_index, std::size_t>("f:component", 0).first;
  const std::size_t count = PMP::connected_components(mesh, component);
  stats.components_found = static_cast<int>(count);
  if (count <= 1) return;
  std::vector<double> area(count, 0.0);
  std::vector<std::size_t> faces(count, 0);
  for (CgalMesh::Face_index f : mesh.faces()) {
    area[component[f]] += PMP::face_area(f, mesh);
    ++faces[component[f]];
  }
  const double largest = *std::max_element(area.begin(), area.end());
  std::vector<std::size_t> islands;
  for (std::size_t c = 0; c < count; ++c)
    if (area[c] < params.island_area_fraction * largest) {
      islands.push_back(c);
      stats.repairs.island_triangles_removed += faces[c];
    }
  stats.repairs.islands_removed = static_cast<int>(islands.size());
  if (!islands.empty()) PMP::remove_connected_components(mesh, islands, component);
  mesh.remove_property_map(component);
  mesh.collect_garbage();
}

// Holes up to max_hole_mm are filled and faired (Liepa's triangulate, refine and fair): a missing patch of
// skin would be a missing patch of cast. The crop's own border and larger openings are left (the scan's
// open ends: the clip stages cut them off or name them).
void fill_small_holes(CgalMesh& mesh, const std::optional<ScanRegion>& region, const ScanRepairParams& params,
                      ScanRepairs& repairs) {
  std::vector<CgalMesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(cycles));
  for (CgalMesh::Halfedge_index h : cycles) {
    Eigen::AlignedBox3d box;
    bool on_crop_border = false, inside_slab = false;
    for (CgalMesh::Halfedge_index e : CGAL::halfedges_around_face(h, mesh)) {
      const Vec3 p = to_vec(mesh.point(mesh.target(e)));
      box.extend(p);
      if (region) {
        on_crop_border = on_crop_border || beyond_region(*region, p) >= -1e-9;
        inside_slab =
            inside_slab || (region->first.signed_distance(p) > 0 && region->second.signed_distance(p) > 0);
      }
    }
    if (on_crop_border) continue;
    const double size = box.diagonal().norm();
    if (size > params.max_hole_mm) {
      if (!region || inside_slab) ++repairs.holes_left_open;
      continue;
    }
    std::vector<CgalMesh::Face_index> patch;
    std::vector<CgalMesh::Vertex_index> added;
    PMP::triangulate_refine_and_fair_hole(mesh, h, std::back_inserter(patch), std::back_inserter(added));
    if (patch.empty()) {
      ++repairs.holes_left_open;
      continue;
    }
    ++repairs.holes_filled;
    repairs.largest_hole_filled_mm = std::max(repairs.largest_hole_filled_mm, size);
  }
}

// Outward: each piece, its open ends closed by fans, must enclose a positive volume.
void orient_outward(SurfaceMesh& mesh, ImportStats& stats) {
  int count = 0;
  const std::vector<int> component = triangle_components(mesh, &count);
  for (int c = 0; c < count; ++c) {
    std::vector<bool> keep(mesh.triangles.size());
    for (std::size_t f = 0; f < keep.size(); ++f) keep[f] = component[f] == c;
    SurfaceMesh piece = extract_triangles(mesh, keep);
    cap_boundary_loops(piece);
    if (signed_volume(piece) >= 0) continue;
    for (std::size_t f = 0; f < keep.size(); ++f)
      if (keep[f]) std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
    stats.repairs.orientation_flipped_outward = true;
  }
}

// Taubin smoothing, after refining a coarse scan so that its facets have vertices to move. The distance
// moved is measured along the vertex normal of the surface before smoothing (to first order, the distance
// from the smoothed skin to the scanned one; tangential sliding is not a change of shape).
void smooth_skin(SurfaceMesh& mesh, const ScanSmoothingParams& params, ImportStats& stats) {
  if (params.steps <= 0) return;
  int steps = params.steps;
  if (stats.mean_edge_mm > params.refine_edge_mm) {
    mesh = remesh_isotropic(mesh, {params.refine_edge_mm, 3});
    stats.smoothing.refined_to_edge_mm = params.refine_edge_mm;
    // Smoothing diffuses over ~edge x sqrt(steps): (coarse / fine edge)² times the steps reach as many of the
    // scan's own facets as `steps` do on a scan at its own resolution.
    const double ratio = stats.mean_edge_mm / params.refine_edge_mm;
    steps = static_cast<int>(std::ceil(params.steps * std::min(ratio * ratio, 10.0)));
  }
  const std::vector<Vec3> before = mesh.vertices;
  const std::vector<Vec3> normals = vertex_normals(mesh);
  taubin_smooth(mesh, steps);
  stats.smoothing.steps = steps;
  double sum = 0, max = 0;
  for (std::size_t v = 0; v < before.size(); ++v) {
    const double d = std::abs((mesh.vertices[v] - before[v]).dot(normals[v]));
    sum += d;
    max = std::max(max, d);
  }
  stats.smoothing.moved_max_mm = max;
  stats.smoothing.moved_mean_mm = before.empty() ? 0 : sum / double(before.size());
}

}  // namespace

void taubin_smooth(SurfaceMesh& mesh, int steps) {
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(mesh);
  std::vector<bool> fixed(mesh.vertices.size(), false);
  for (const std::vector<int>& loop : boundary_loops(mesh))
    for (int v : loop) fixed[v] = true;
  std::vector<Vec3> next(mesh.vertices.size());
  const auto pass = [&](double factor) {
    const int n = static_cast<int>(mesh.vertices.size());
#pragma omp parallel for schedule(static)
    for (int v = 0; v < n; ++v) {
      const std::vector<int>& ring = neighbours[v];
      if (fixed[v] || ring.empty()) {
        next[v] = mesh.vertices[v];
        continue;
      }
      Vec3 mean = Vec3::Zero();
      for (int w : ring) mean += mesh.vertices[w];
      mean /= double(ring.size());
      next[v] = mesh.vertices[v] + factor * (mean - mesh.vertices[v]);
    }
    mesh.vertices.swap(next);
  };
  // lambda > 0 shrinks, mu < -lambda inflates back; 1/lambda + 1/mu = 0.113 is the pass band (Taubin 1995).
  for (int s = 0; s < steps; ++s) {
    pass(0.5);
    pass(-0.53);
  }
}

ImportedScan import_scan(const PolygonSoup& soup, const ImportParams& params) {
  if (!(params.unit_scale_to_mm > 0) || !std::isfinite(params.unit_scale_to_mm))
    throw std::invalid_argument("unit scale must be a positive number");
  ImportedScan result;
  ImportStats& stats = result.stats;
  stats.format = soup.format;
  stats.file_polygons = soup.polygons.size();
  SurfaceMesh whole = triangulate_soup(soup, params.unit_scale_to_mm, stats);
  stats.file_triangles = whole.triangles.size();
  check_extent(params, stats, whole);
  std::optional<ScanRegion> slab = params.region;
  if (slab) {
    check_clip_planes(whole, slab->first, slab->second);
    slab->first.normal.normalize();  // distances in mm
    slab->second.normal.normalize();
  }
  SurfaceMesh region = slab ? crop_to_region(whole, *slab)
                            : extract_triangles(whole, std::vector<bool>(whole.triangles.size(), true));
  whole = {};
  stats.region_triangles = region.triangles.size();

  CgalMesh mesh = repair_soup(region, stats.repairs);
  if (params.repair_geometry) {
    remove_degenerate_triangles(mesh, params.repair, stats.repairs);
    drop_islands(mesh, params.repair, stats);
    fill_small_holes(mesh, slab, params.repair, stats.repairs);
    mesh.collect_garbage();
  }
  region = from_cgal(mesh);
  if (region.triangles.empty())
    throw std::invalid_argument(
        "nothing of the scan is left between the clip planes after its repair; "
        "check the scan and the clip planes");
  orient_outward(region, stats);
  stats.mean_edge_mm = mean_edge_length(region);
  if (params.repair_geometry) smooth_skin(region, params.smoothing, stats);
  stats.boundary_loops = static_cast<int>(boundary_loops(region).size());
  stats.triangles = region.triangles.size();
  stats.vertices = region.vertices.size();
  result.mesh = std::move(region);
  return result;
}

ImportedScan import_scan(const std::filesystem::path& path, const ImportParams& params) {
  return import_scan(read_polygon_soup(path), params);
}

}  // namespace orthocast::geometry
