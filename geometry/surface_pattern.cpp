#include "geometry/surface_pattern.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/cgal_types.hpp"
#include "geometry/concurrent.hpp"
#include "geometry/cut_feature.hpp"
#include "geometry/polyline.hpp"
#include "geometry/shortest_path.hpp"

namespace orthocast::geometry {
namespace {

using AabbPrimitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, AabbPrimitive>>;
using Slicer = CGAL::Polygon_mesh_slicer<CgalMesh, Kernel>;

constexpr double kDeg = M_PI / 180.0;

// First hit of the ray origin + t d (t > 0, d in the loop's plane) with the closed polyline; falls back
// to the loop point nearest the ray when the ray misses (a loop that does not surround the origin).
Vec3 ray_hit(const std::vector<Vec3>& loop, const Vec3& origin, const Vec3& d, const Vec3& normal) {
  const Vec3 e = normal.cross(d).normalized();  // in-plane, perpendicular to d
  double best_t = std::numeric_limits<double>::infinity();
  Vec3 best = loop.front();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3& p = loop[i];
    const Vec3& q = loop[(i + 1) % loop.size()];
    const double hp = e.dot(p - origin), hq = e.dot(q - origin);  // signed offsets from the ray's line
    if ((hp > 0) == (hq > 0) || hp == hq) continue;
    const double u = hp / (hp - hq);
    const Vec3 x = p + u * (q - p);
    const double t = d.dot(x - origin);
    if (t > 0 && t < best_t) best_t = t, best = x;
  }
  if (std::isfinite(best_t)) return best;
  double best_dist = std::numeric_limits<double>::infinity();
  for (const Vec3& p : loop) {
    const double t = std::max(0.0, d.dot(p - origin));
    const double dist = (p - (origin + t * d)).norm();
    if (dist < best_dist) best_dist = dist, best = p;
  }
  return best;
}

int nearest_vertex(const SurfaceMesh& m, const Vec3& p) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    const double d = (m.vertices[v] - p).squaredNorm();
    if (d < best_d) best_d = d, best = static_cast<int>(v);
  }
  return best;
}

}  // namespace

namespace {

void check_ventilation(const VentilationParams& vp) {
  if (vp.holes_per_row < 2)
    throw std::invalid_argument("ventilation.holes_per_row must be at least 2 (eq. 2 divides by m - 1)");
  if (!(vp.blank_angle_deg >= 0 && vp.blank_angle_deg < 180))
    throw std::invalid_argument(
        "ventilation.blank_angle_deg must be in [0, 180): it is the half-width of the blank strip");
  if (!(vp.hole_diameter_mm > 0)) throw std::invalid_argument("ventilation.hole_diameter_mm must be > 0");
  if (!(vp.row_spacing_mm > 0)) throw std::invalid_argument("ventilation.row_spacing_mm must be > 0");
  if (vp.min_rim_edges < 3)
    throw std::invalid_argument("ventilation.min_rim_edges must be at least 3 (edges round a hole's rim)");
  if (vp.rim_segments < vp.min_rim_edges)
    throw std::invalid_argument(
        "ventilation.rim_segments must be at least ventilation.min_rim_edges (a refined rim is finer)");
  if (vp.row_spacing_mm < vp.hole_diameter_mm + vp.min_ligament_mm)
    throw std::invalid_argument(
        fmt::format("ventilation: rows {:.3g} mm apart leave no ligament between {:.3g} mm holes "
                    "(need row_spacing_mm >= hole_diameter_mm + min_ligament_mm = {:.3g} mm)",
                    vp.row_spacing_mm, vp.hole_diameter_mm, vp.hole_diameter_mm + vp.min_ligament_mm));
}

// The polyline loop the cutting plane through c cuts from the surface that surrounds c: of all the loops,
// the one whose centroid is nearest c (a tube gives exactly one). Empty when the plane misses.
std::vector<Vec3> slice_loop(const Slicer& slicer, const Vec3& c, const Vec3& axis) {
  std::vector<std::vector<Point3>> polylines;
  slicer(Kernel::Plane_3(to_point(c), Vector3(axis.x(), axis.y(), axis.z())), std::back_inserter(polylines));
  std::vector<Vec3> loop;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& pl : polylines) {
    if (pl.size() < 3) continue;
    Vec3 centroid = Vec3::Zero();
    for (const Point3& p : pl) centroid += to_vec(p);
    centroid /= static_cast<double>(pl.size());
    const double d = (centroid - c).norm();
    if (d < best) {
      best = d;
      loop.clear();
      for (const Point3& p : pl) loop.push_back(to_vec(p));
      if (loop.size() > 1 && (loop.front() - loop.back()).norm() < 1e-12) loop.pop_back();
    }
  }
  return loop;
}

// The bundle of vector lines of eq. (2) from the reference direction `ref`, θ to 360 - θ in steps of β;
// each hole centre where its line meets the loop. Neighbouring holes must leave a ligament.
void place_row_holes(const VentilationParams& vp, const HoleLayout& layout, const Vec3& c, const Vec3& ref,
                     HoleRow& row) {
  const Vec3 side = layout.axis.cross(ref);
  for (int j = 0; j < vp.holes_per_row; ++j) {
    const double phi = vp.blank_angle_deg + j * layout.beta_deg;  // from θ to 360 - θ
    const Vec3 d = std::cos(phi * kDeg) * ref + std::sin(phi * kDeg) * side;
    row.hole_centres.push_back(ray_hit(row.loop, c, d, layout.axis));
    row.hole_angles_deg.push_back(phi);
  }
  for (std::size_t j = 0; j + 1 < row.hole_centres.size(); ++j) {
    const double gap = (row.hole_centres[j + 1] - row.hole_centres[j]).norm();
    if (gap < vp.hole_diameter_mm + vp.min_ligament_mm)
      throw std::invalid_argument(
          fmt::format("ventilation: {} holes of {:.3g} mm per row are only {:.3g} mm apart on the "
                      "narrowest loop, which leaves no {:.3g} mm ligament; lower "
                      "ventilation.holes_per_row or ventilation.hole_diameter_mm",
                      vp.holes_per_row, vp.hole_diameter_mm, gap, vp.min_ligament_mm));
  }
}

}  // namespace

HoleLayout plan_ventilation(const SurfaceMesh& surface, const Centerline& centerline,
                            const PatternParams& params) {
  const VentilationParams& vp = params.ventilation;
  check_ventilation(vp);
  if (centerline.points.size() < 2) throw std::invalid_argument("the surface pattern needs a centerline");
  const CgalMesh mesh = to_cgal(surface);
  AabbTree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  const double marker_distance = std::sqrt(tree.squared_distance(to_point(params.marker)));
  if (marker_distance > 10.0)
    throw std::invalid_argument(
        fmt::format("the marker lies {:.3g} mm off the cast surface; place it on the limb where "
                    "the opening gap should run (within 10 mm of the skin)",
                    marker_distance));

  // The cutting planes' normal (the mean tangent), β of eq. (2), C_u, and the rows centred in the
  // effective length at exactly row_spacing_mm.
  HoleLayout layout;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& t : centerline.tangents()) mean += t;
  layout.axis = mean.normalized();
  layout.beta_deg = (360.0 - 2.0 * vp.blank_angle_deg) / (vp.holes_per_row - 1);  // eq. (2)
  layout.marker_foot = centerline.closest_point(params.marker);
  const ArcLength arc(centerline.points);
  const double total = arc.length();
  layout.effective_length_mm = total - params.margin_mm[0] - params.margin_mm[1];
  if (layout.effective_length_mm < 0)
    throw std::invalid_argument(
        fmt::format("the margins ({:.3g} + {:.3g} mm) are longer than the centerline ({:.3g} mm); "
                    "reduce margin_mm",
                    params.margin_mm[0], params.margin_mm[1], total));
  const int rows = static_cast<int>(std::floor(layout.effective_length_mm / vp.row_spacing_mm + 1e-9)) + 1;
  const double first =
      params.margin_mm[0] + 0.5 * (layout.effective_length_mm - (rows - 1) * vp.row_spacing_mm);
  // Reference direction: C_u -> marker, carried to every C_ai (parallel), in the cutting plane.
  Vec3 ref = params.marker - layout.marker_foot;
  ref -= ref.dot(layout.axis) * layout.axis;
  if (ref.norm() < 1e-9)
    throw std::invalid_argument("the marker lies on the centerline; place it on the limb's surface");
  ref.normalize();

  const Slicer slicer(mesh);
  for (int k = 0; k < rows; ++k) {
    HoleRow row;
    row.arc_mm = first + k * vp.row_spacing_mm;
    const Vec3 c = arc.point(row.arc_mm);
    row.plane = {c, layout.axis};
    row.loop = slice_loop(slicer, c, layout.axis);
    if (row.loop.empty()) continue;  // a plane that misses the surface (cannot happen inside the margins)
    row.alpha = ray_hit(row.loop, c, ref, layout.axis);
    place_row_holes(vp, layout, c, ref, row);
    layout.rows.push_back(std::move(row));
  }
  if (layout.rows.empty())
    throw std::invalid_argument("no cutting plane crosses the cast surface; check the margins");
  return layout;
}

GapPath plan_gap(const SurfaceMesh& surface, const std::vector<Vec3>& alpha_points,
                 const Centerline& centerline, const Vec3& reference) {
  if (alpha_points.empty()) throw std::invalid_argument("the opening gap needs at least one alpha point");
  GapPath gap;
  // End points: the rim points nearest the first and last alpha points (paper, Fig. 5).
  const auto [rim_first, rim_last] = end_rims(surface, centerline, "the opening gap");
  auto nearest_on = [&](const std::vector<int>& loop, const Vec3& p) {
    int best = loop.front();
    for (int v : loop)
      if ((surface.vertices[v] - p).squaredNorm() < (surface.vertices[best] - p).squaredNorm()) best = v;
    return best;
  };
  auto rim_point = [&](const std::vector<int>& rim) {
    std::vector<Vec3> pts;
    for (int v : rim) pts.push_back(surface.vertices[v]);
    const Plane plane = fit_plane(pts);
    Vec3 dir = reference - reference.dot(plane.normal) * plane.normal;
    return dir.norm() > 1e-9 ? ray_hit(pts, plane.point, dir.normalized(), plane.normal)
                             : surface.vertices[nearest_on(rim, alpha_points.front())];
  };
  gap.control_points.push_back(rim_point(rim_first));
  for (const Vec3& a : alpha_points) gap.control_points.push_back(a);
  gap.control_points.push_back(rim_point(rim_last));

  // Geodesics on the mesh graph between consecutive control points (Dijkstra, as the paper does).
  const std::vector<std::vector<int>> adj = vertex_neighbours(surface);
  std::vector<Vec3> raw;
  int previous = nearest_vertex(surface, gap.control_points.front());
  raw.push_back(surface.vertices[previous]);
  for (std::size_t i = 1; i < gap.control_points.size(); ++i) {
    const int next = nearest_vertex(surface, gap.control_points[i]);
    const std::vector<int> piece = shortest_path(
        static_cast<int>(surface.vertices.size()), previous, next, [&](int v, const auto& visit) {
          for (int w : adj[v]) visit(w, (surface.vertices[v] - surface.vertices[w]).norm());
        });
    for (std::size_t k = 1; k < piece.size(); ++k) raw.push_back(surface.vertices[piece[k]]);
    previous = next;
  }
  // The graph path zigzags along mesh edges: smooth it (ends fixed), keep it on the surface, resample.
  const CgalMesh mesh = to_cgal(surface);
  AabbTree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  std::vector<Vec3> path = resample_polyline(raw, 0.5);
  for (int round = 0; round < 20; ++round) {
    std::vector<Vec3> next = path;
    for (int it = 0; it < 10; ++it) {
      for (std::size_t i = 1; i + 1 < path.size(); ++i)
        next[i] = 0.5 * path[i] + 0.25 * (path[i - 1] + path[i + 1]);
      std::swap(path, next);
    }
    for (std::size_t i = 1; i + 1 < path.size(); ++i) path[i] = to_vec(tree.closest_point(to_point(path[i])));
  }
  gap.path = resample_polyline(path, 0.5);
  gap.length_mm = polyline_length(gap.path);
  return gap;
}

namespace {

// The gap path extended past both rims, so that the tube cuts cleanly through the rim edges.
std::vector<Vec3> extended_past_rims(std::vector<Vec3> path, double width_mm) {
  if (path.size() < 2) return path;
  const double reach = 2.0 * width_mm + 2.0;
  const Vec3 t0 = (path[0] - path[1]).normalized(), t1 = (path.back() - path[path.size() - 2]).normalized();
  path.insert(path.begin(), path.front() + reach * t0);
  path.push_back(path.back() + reach * t1);
  return path;
}

// The gap's cut feature: a tube of the gap's width along its path, extended past both rims.
std::unique_ptr<CutFeature> gap_tube(const GapPath& gap, const GapParams& params) {
  return std::make_unique<SweptTube>(extended_past_rims(gap.path, params.width_mm), 0.5 * params.width_mm);
}

// Keeps the planned hole centres that leave min_ligament_mm of material to every feature already kept (the
// gap, earlier holes) and to both rims beyond their band (the flare's); counts the others as dropped.
void place_holes(const SurfaceMesh& surface, const std::array<Plane, 2>& ends, const VentilationParams& vp,
                 double rim_band_mm, const std::vector<const CutFeature*>& keep_clear_of,
                 SurfacePattern& pattern, CutFeatures& hole_features) {
  const double r = 0.5 * vp.hole_diameter_mm, clearance = r + vp.min_ligament_mm;
  const std::vector<Vec3> normals = vertex_normals(surface);
  std::vector<const CutFeature*> kept = keep_clear_of;
  for (std::size_t k = 0; k < pattern.layout.rows.size(); ++k)
    for (const Vec3& c : pattern.layout.rows[k].hole_centres) {
      bool ok = true;
      for (const Plane& end : ends) ok &= std::abs(end.signed_distance(c)) >= rim_band_mm + clearance;
      ok &= union_signed_distance(kept, c) >= clearance;
      if (!ok) {
        ++pattern.holes_dropped;
        continue;
      }
      pattern.holes.push_back({c, normals[nearest_vertex(surface, c)], static_cast<int>(k), r});
      hole_features.push_back(std::make_unique<SphereHole>(c, r));
      kept.push_back(hole_features.back().get());
    }
}

// Where the surface (mean edge `edge`) leaves a hole's rim fewer than min_rim_edges edges: about
// rim_segments edges at the rim, within the hole and two of its edges beyond, then rings whose edges grow
// 1.6x each, each two of its edges wide, up to the surface's (graded, so the triangles between stay well
// shaped). No levels where the surface resolves the holes.
LocalEdgeLength round_hole_refinement(const std::vector<Hole>& holes, const VentilationParams& vp,
                                      double edge) {
  LocalEdgeLength rims;
  const double rim_edge = M_PI * vp.hole_diameter_mm / vp.rim_segments;
  if (holes.empty() || M_PI * vp.hole_diameter_mm / edge >= vp.min_rim_edges || rim_edge >= 0.8 * edge)
    return rims;
  double radius = 0.5 * vp.hole_diameter_mm;
  for (double e = rim_edge; e < 0.8 * edge; e *= 1.6) {
    radius += 2 * e;
    rims.levels.push_back({radius, e});
  }
  for (const Hole& h : holes) rims.centers.push_back(h.centre);
  return rims;
}

// Each loop's vertices as points.
std::vector<std::vector<Vec3>> points_of(const SurfaceMesh& mesh, const std::vector<std::vector<int>>& loops) {
  std::vector<std::vector<Vec3>> points;
  for (const std::vector<int>& loop : loops) {
    std::vector<Vec3>& p = points.emplace_back();
    for (int v : loop) p.push_back(mesh.vertices[v]);
  }
  return points;
}

// The cut places a rim corner on the ball's sphere, off the circle about the hole's axis where the skin
// curves, and the remesh after it collapses short rim edges onto chords: corners end up as far as a third of
// the radius inside the circle (the hole smaller and lopsided). Each hole's rim corner goes back onto the circle
// (radially about the hole's axis, keeping its angle and its height along the axis: the skin's sag over that
// move is ~Δr r / R, a few hundredths of a mm); a hole whose move would turn one of its triangles by more
// than 60° keeps its rim as cut.
void put_rims_on_circles(SurfaceMesh& mesh, const std::vector<Hole>& holes) {
  std::vector<std::vector<int>> triangles_of(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int v : mesh.triangles[t]) triangles_of[v].push_back(static_cast<int>(t));
  auto normal = [&](const Triangle& t, const std::vector<Vec3>& x) {
    return Vec3((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]));
  };
  const std::vector<std::vector<int>> loops = boundary_loops(mesh);
  const std::vector<int> hole_of = hole_of_loops(points_of(mesh, loops), holes);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const std::vector<int>& loop = loops[l];
    if (hole_of[l] < 0) continue;  // an end rim (or the gap)
    const Hole* hole = &holes[hole_of[l]];
    const double radius_mm = hole->radius_mm;
    std::vector<Vec3> moved = mesh.vertices;
    for (int v : loop) {
      const Vec3 d = mesh.vertices[v] - hole->centre;
      const double along = d.dot(hole->normal);
      const Vec3 across = d - along * hole->normal;
      if (across.norm() < 1e-9 * radius_mm) continue;
      moved[v] = hole->centre + along * hole->normal + radius_mm / across.norm() * across;
    }
    bool folds = false;
    for (int v : loop)
      for (int t : triangles_of[v]) {
        const Vec3 before = normal(mesh.triangles[t], mesh.vertices),
                   after = normal(mesh.triangles[t], moved);
        folds |= !(after.dot(before) > 0.5 * after.norm() * before.norm());
      }
    if (folds) continue;
    for (int v : loop) mesh.vertices[v] = moved[v];
  }
}

}  // namespace

bool cuts(const PatternFeature& feature, PatternCut which) {
  return feature.kind != PatternFeature::Kind::gap || which == PatternCut::holes_and_gap;
}

int pattern_genus(const SurfacePattern& pattern, PatternCut which) {
  int genus = 1;  // the tube
  for (const PatternFeature& f : pattern.features)
    if (cuts(f, which)) genus += f.kind == PatternFeature::Kind::gap ? -1 : 1;  // rim to rim, or an opening in the wall
  return genus;
}

std::vector<int> hole_of_loops(const std::vector<std::vector<Vec3>>& loops, const std::vector<Hole>& holes) {
  std::vector<int> hole_of(loops.size(), -1);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (loops[l].empty()) continue;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t h = 0; h < holes.size(); ++h) {
      double off = 0;  // mean distance of the loop's points from the hole's sphere
      for (const Vec3& x : loops[l]) off += std::abs((x - holes[h].centre).norm() - holes[h].radius_mm);
      off /= static_cast<double>(loops[l].size());
      if (off < 0.5 * holes[h].radius_mm && off < best) best = off, hole_of[l] = static_cast<int>(h);
    }
  }
  return hole_of;
}

std::vector<int> hole_of_boundary_loops(const SurfaceMesh& mesh, const std::vector<Hole>& holes) {
  return hole_of_loops(points_of(mesh, boundary_loops(mesh)), holes);
}

SurfacePattern plan_surface_pattern(const SurfaceMesh& surface, const Centerline& centerline,
                                    const std::array<Plane, 2>& ends, const PatternParams& params) {
  SurfacePattern pattern;
  const bool holes = params.ventilation.enabled, gap = params.gap.enabled;
  if (gap && !(params.gap.width_mm > 0)) throw std::invalid_argument("gap.width_mm must be > 0");
  pattern.layout = plan_ventilation(surface, centerline, params);
  CutFeatures gap_feature, hole_features;
  if (gap) {
    std::vector<Vec3> alphas;
    for (const HoleRow& row : pattern.layout.rows) alphas.push_back(row.alpha);
    Vec3 reference = params.marker - pattern.layout.marker_foot;
    reference -= reference.dot(pattern.layout.axis) * pattern.layout.axis;
    pattern.gap = plan_gap(surface, alphas, centerline, reference.normalized());
    gap_feature.push_back(gap_tube(pattern.gap, params.gap));
  }
  std::vector<const CutFeature*> keep_clear_of;
  for (const auto& f : gap_feature) keep_clear_of.push_back(f.get());
  if (holes)
    place_holes(surface, ends, params.ventilation, params.rim_band_mm, keep_clear_of, pattern, hole_features);
  for (auto& f : gap_feature)
    pattern.features.push_back({PatternFeature::Kind::gap, static_cast<int>(pattern.features.size()), -1,
                                std::shared_ptr<const CutFeature>(std::move(f))});
  for (std::size_t h = 0; h < hole_features.size(); ++h) {
    pattern.holes[h].feature = static_cast<int>(pattern.features.size());
    pattern.features.push_back({PatternFeature::Kind::hole, pattern.holes[h].feature, static_cast<int>(h),
                                std::shared_ptr<const CutFeature>(std::move(hole_features[h]))});
  }
  const double edge = mean_edge_length(surface);
  // The rims get the edges of the remesh after the cut (its target, when coarser than the surface's mean
  // edge): that is what decides whether a hole would be left a triangle or a square.
  pattern.hole_rims =
      round_hole_refinement(pattern.holes, params.ventilation, std::max(edge, params.remesh_edge_mm));
  if (!pattern.hole_rims.levels.empty())
    pattern.refined = remesh_isotropic(surface, {edge, 3}, pattern.hole_rims, /*only_finer=*/true);
  return pattern;
}

SurfaceMesh cut_surface_pattern(const SurfaceMesh& surface, const SurfacePattern& plan,
                                const PatternParams& params, PatternCut which) {
  const bool refined = !plan.hole_rims.levels.empty();
  const SurfaceMesh& cut_surface = refined ? plan.refined : surface;
  const double edge = mean_edge_length(surface);
  if (plan.features.size() < plan.holes.size())
    throw std::logic_error("cut_surface_pattern needs the plan's features (plan_surface_pattern makes them)");
  std::vector<const CutFeature*> removed;
  for (const PatternFeature& f : plan.features)
    if (cuts(f, which)) removed.push_back(f.shape.get());
  // No snapping beyond round-off: snapping a vertex onto a hole's edge can leave it between two removed
  // triangles (a pinched vertex) when holes are small against the edges; the remesh after the cut takes
  // care of the slivers the exact cut leaves.
  const double snap = 1e-9 * edge;
  const RemeshParams clean{params.remesh_edge_mm > 0 ? params.remesh_edge_mm : edge, 2};
  const SurfaceMesh cut = cut_features(cut_surface, removed, snap);
  SurfaceMesh out = refined ? remesh_isotropic(cut, clean, plan.hole_rims) : remesh_isotropic(cut, clean);
  put_rims_on_circles(out, plan.holes);
  return out;
}

SurfacePattern make_surface_pattern(const SurfaceMesh& surface, const Centerline& centerline,
                                    const std::array<Plane, 2>& ends, const PatternParams& params) {
  SurfacePattern pattern = plan_surface_pattern(surface, centerline, ends, params);
  // The fea model's surface (holes) and the cast's (holes and gap) are independent cuts of one surface.
  std::vector<std::function<void()>> cuts = {
      [&] { pattern.with_holes = cut_surface_pattern(surface, pattern, params, PatternCut::holes); }};
  if (params.gap.enabled)
    cuts.push_back([&] {
      pattern.with_holes_and_gap = cut_surface_pattern(surface, pattern, params, PatternCut::holes_and_gap);
    });
  run_concurrently(cuts);
  if (!params.gap.enabled) pattern.with_holes_and_gap = pattern.with_holes;
  return pattern;
}

}  // namespace orthocast::geometry
