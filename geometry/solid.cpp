#include "geometry/solid.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "geometry/cgal_types.hpp"
#include "geometry/round_rims.hpp"
#include "geometry/self_union.hpp"

namespace orthocast::geometry {
namespace {

using AabbPrimitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, AabbPrimitive>>;

// The offset directions of one step: area-weighted vertex normals of the current shell, boundary vertices
// square to their boundary curve (a normal tilted along the edge - a gap running down a steep flare - would
// shear the wall quads until neighbouring ones fold over each other) and rim vertices within their rim plane
// (flat end faces).
std::vector<Vec3> step_directions(const SurfaceMesh& shell, const std::vector<Vec3>& rim_axis,
                                  const std::vector<std::vector<int>>& loops) {
  std::vector<Vec3> n = vertex_normals(shell);
  for (const std::vector<int>& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec3 t = shell.vertices[loop[(i + 1) % loop.size()]] -
                     shell.vertices[loop[(i + loop.size() - 1) % loop.size()]];
      if (t.norm() == 0) continue;
      const Vec3 u = t.normalized();
      Vec3& nv = n[loop[i]];
      nv -= nv.dot(u) * u;
      if (nv.norm() > 0) nv.normalize();
    }
  for (std::size_t v = 0; v < n.size(); ++v)
    if (rim_axis[v].squaredNorm() > 0) {
      n[v] -= n[v].dot(rim_axis[v]) * rim_axis[v];
      if (n[v].norm() > 0) n[v].normalize();
    }
  return n;
}

// One Jacobi pass of neighbour averaging of the directions of the vertices in `which` (all when empty);
// boundary directions are held.
void smooth_directions(std::vector<Vec3>& n, const std::vector<std::vector<int>>& neighbours,
                       const std::vector<char>& boundary, const std::vector<char>& which) {
  std::vector<Vec3> averaged = n;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t v = 0; v < static_cast<std::ptrdiff_t>(n.size()); ++v) {
    if (boundary[v] || (!which.empty() && !which[v])) continue;
    Vec3 sum = n[v];
    for (int w : neighbours[v]) sum += n[w];
    if (sum.norm() > 0) averaged[v] = sum.normalized();
  }
  n.swap(averaged);
}

// The vertices of every place where the offset of one step (height h) would fold locally:
// - a triangle whose prism (the triangle swept along its vertices' directions) inverts or collapses on the
//   way: the offset triangle's normal must keep pointing the way the original's does (checked at h/4, h/2,
//   3h/4, h);
// - a triangle on a boundary edge a-b whose third vertex crosses that edge's wall (the plane through a and b
//   and their mean direction): the outer shell would fold back over the wall of a hole or the gap;
// - a boundary loop corner a-b-c whose turn flips on the way up: the walls of its two edges would cross
//   (small polygonal holes, the gap meeting a rim).
// These are the local conditions for the offset not to fold: a place that fails them has directions
// converging faster than its triangles are wide.
// Only triangles with a vertex in `where` (and loop corners in it) are checked, all when it is empty.
std::vector<int> folding_vertices(const SurfaceMesh& shell, const std::vector<Vec3>& n, double h,
                                  const std::vector<unsigned char>& boundary_edge_bits,
                                  const std::vector<std::vector<int>>& loops,
                                  const std::vector<char>& where) {
  const double heights[] = {0.25 * h, 0.5 * h, 0.75 * h, h};
  auto at = [&](int v, double s) -> Vec3 { return shell.vertices[v] + s * n[v]; };
  auto checked = [&](int v) { return where.empty() || where[v]; };
  std::vector<int> bad;
#pragma omp parallel
  {
    std::vector<int> local;
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t f = 0; f < static_cast<std::ptrdiff_t>(shell.triangles.size()); ++f) {
      const Triangle& t = shell.triangles[f];
      if (!checked(t[0]) && !checked(t[1]) && !checked(t[2])) continue;
      const Vec3 n0 = (at(t[1], 0) - at(t[0], 0)).cross(at(t[2], 0) - at(t[0], 0));
      // A degenerate triangle has no orientation to keep (and no smoothing could give it one).
      if (n0.squaredNorm() <=
          1e-12 * (at(t[1], 0) - at(t[0], 0)).squaredNorm() * (at(t[2], 0) - at(t[0], 0)).squaredNorm())
        continue;
      bool folds = false;
      for (double s : heights) {
        const Vec3 ns = (at(t[1], s) - at(t[0], s)).cross(at(t[2], s) - at(t[0], s));
        folds |= ns.dot(n0) <= 0.05 * n0.squaredNorm();
        for (int k = 0; k < 3 && !folds; ++k) {
          const int i = t[k], j = t[(k + 1) % 3], o = t[(k + 2) % 3];
          if (!(boundary_edge_bits[f] & (1 << k))) continue;
          const Vec3 up = n[i] + n[j];
          const double side0 = (at(o, 0) - at(i, 0)).dot((at(j, 0) - at(i, 0)).cross(up));
          if (side0 * side0 <=
              1e-12 * n0.squaredNorm() * (at(j, 0) - at(i, 0)).squaredNorm() * up.squaredNorm())
            continue;  // the third vertex lies in the wall's plane: no side to keep
          const double side = (at(o, s) - at(i, s)).dot((at(j, s) - at(i, s)).cross(up));
          folds |= side * side0 <= 0.05 * side0 * side0;
        }
        if (folds) break;
      }
      if (folds) local.insert(local.end(), t.begin(), t.end());
    }
#pragma omp critical
    bad.insert(bad.end(), local.begin(), local.end());
  }
  for (const std::vector<int>& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[(i + loop.size() - 1) % loop.size()], b = loop[i], c = loop[(i + 1) % loop.size()];
      if (!checked(a) && !checked(b) && !checked(c)) continue;
      const double turn0 = (at(b, 0) - at(a, 0)).cross(at(c, 0) - at(b, 0)).dot(n[b]);
      if (std::abs(turn0) < 1e-12) continue;
      for (double s : heights)
        if ((at(b, s) - at(a, s)).cross(at(c, s) - at(b, s)).dot(n[b]) * turn0 <= 0) {
          bad.insert(bad.end(), {a, b, c});
          break;
        }
    }
  return bad;
}

// Keeps every step on the kept side of the end planes: near a flared rim the skin's normal leans past the
// end, and a vertex moved along it would poke through the flat end face (or the gap's wall through it
// where the gap meets the rim). The direction's component along the plane normal is raised just enough
// that p + h n stays on the plane's side (rim vertices already move within their plane). With `which`, only
// those vertices.
void keep_behind_end_planes(const SurfaceMesh& shell, std::vector<Vec3>& n, double h,
                            const std::vector<Plane>& ends, const std::vector<char>& which = {}) {
  for (std::size_t v = 0; v < n.size(); ++v)
    for (const Plane& end : ends) {
      if (!which.empty() && !which[v]) continue;
      const double d = end.signed_distance(shell.vertices[v]);
      if (d < 0) continue;          // beyond this (infinite) plane already: it is not this vertex's end
      const double least = -d / h;  // n·N must be >= least
      for (int it = 0; it < 2 && n[v].dot(end.normal) < least; ++it) {
        n[v] += (least - n[v].dot(end.normal)) * end.normal;
        n[v].normalize();
      }
    }
}

// Local untangling: smooths the directions around folding triangles (their vertices and one ring more),
// widening the region every few rounds, until no prism folds or the rounds run out. Boundary directions
// (hole, gap and rim walls square to the skin) are held at first, so the interior next to them adapts;
// a fold whose triangle lies on the boundary itself (a gap's wall meeting a rim at a corner) releases the
// boundary vertices in the region too, rim vertices staying within their rim plane so the end faces stay
// flat.
void untangle_directions(const SurfaceMesh& shell, std::vector<Vec3>& n, double h,
                         const std::vector<std::vector<int>>& neighbours, const std::vector<char>& boundary,
                         const std::vector<Vec3>& rim_axis,
                         const std::vector<unsigned char>& boundary_edge_bits,
                         const std::vector<std::vector<int>>& loops, const std::vector<Plane>& ends) {
  std::vector<char> region(n.size(), 0);
  const std::vector<char> hold_none(n.size(), 0), check_all;
  for (int round = 0; round < 60; ++round) {
    // After the first full check only the region can change: its directions are the only ones smoothed.
    const std::vector<int> bad =
        folding_vertices(shell, n, h, boundary_edge_bits, loops, round == 0 ? check_all : region);
    if (bad.empty()) return;
    for (int v : bad) {
      region[v] = 1;
      for (int w : neighbours[v]) region[w] = 1;
    }
    if (round % 10 == 9) {  // grow the region: a fold that persists needs a wider transition
      std::vector<char> grown = region;
      for (std::size_t v = 0; v < n.size(); ++v)
        if (region[v])
          for (int w : neighbours[v]) grown[w] = 1;
      region.swap(grown);
    }
    smooth_directions(n, neighbours, round < 5 ? boundary : hold_none, region);
    for (std::size_t v = 0; v < n.size(); ++v)
      if (region[v] && rim_axis[v].squaredNorm() > 0) {
        n[v] -= n[v].dot(rim_axis[v]) * rim_axis[v];
        if (n[v].norm() > 0) n[v].normalize();
      }
    keep_behind_end_planes(shell, n, h, ends, region);  // averaging must not lead a vertex past an end
  }
}

// Offsets positions in `steps` equal steps of height h along directions recomputed at each step (eq. 3
// applied repeatedly): each step's direction field is smoothed `smoothing` times, then untangled wherever a
// prism of that step would fold. boundary[v] marks every boundary vertex.
std::vector<Vec3> offset_positions(const SurfaceMesh& surface, double thickness, int steps, int smoothing,
                                   const std::vector<Vec3>& rim_axis, const std::vector<char>& boundary,
                                   const std::vector<std::vector<int>>& loops,
                                   const std::vector<Plane>& ends) {
  SurfaceMesh shell = surface;
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(surface);
  // Bit k of a triangle: its edge t[k] - t[k+1] is a boundary edge.
  std::unordered_set<std::uint64_t> boundary_edges;
  for (const std::vector<int>& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i)
      boundary_edges.insert(edge_key(loop[i], loop[(i + 1) % loop.size()]));
  std::vector<unsigned char> boundary_edge_bits(surface.triangles.size(), 0);
  for (std::size_t f = 0; f < surface.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (boundary_edges.count(edge_key(surface.triangles[f][k], surface.triangles[f][(k + 1) % 3])))
        boundary_edge_bits[f] |= static_cast<unsigned char>(1 << k);
  const double h = thickness / steps;
  for (int s = 0; s < steps; ++s) {
    std::vector<Vec3> n = step_directions(shell, rim_axis, loops);
    for (int pass = 0; pass < smoothing; ++pass) smooth_directions(n, neighbours, boundary, {});
    keep_behind_end_planes(shell, n, h, ends);
    untangle_directions(shell, n, h, neighbours, boundary, rim_axis, boundary_edge_bits, loops, ends);
    for (std::size_t v = 0; v < n.size(); ++v) shell.vertices[v] += h * n[v];  // eq. (3), one step
  }
  return shell.vertices;
}

void check_offset_params(const SolidParams& params) {
  if (!(params.thickness_mm > 0) || !std::isfinite(params.thickness_mm))
    throw std::invalid_argument("solid.thickness_mm must be > 0");
  if (!(params.step_mm > 0) || !std::isfinite(params.step_mm))
    throw std::invalid_argument("solid.step_mm must be > 0");
  if (params.smoothing_iterations < 0) throw std::invalid_argument("solid.smoothing_iterations must be >= 0");
}

// What the offset needs to know about the surface's border: its loops, the flat rim planes (normals into
// the tube), and per vertex whether it is on the border and, on a rim, that rim's axis.
struct OffsetBorder {
  std::vector<std::vector<int>> loops;
  std::vector<Plane> flat_rims;
  std::vector<Vec3> rim_axis;
  std::vector<char> boundary;
  std::vector<bool> loop_is_rim;
};

OffsetBorder offset_border(const SurfaceMesh& surface, const std::vector<Plane>& flat_rims_in) {
  OffsetBorder b;
  b.loops = boundary_loops(surface);
  b.flat_rims = flat_rims_in;
  if (b.flat_rims.empty())
    for (std::size_t l = 0; l < b.loops.size() && l < 2; ++l) {
      std::vector<Vec3> pts;
      for (int v : b.loops[l]) pts.push_back(surface.vertices[v]);
      b.flat_rims.push_back(fit_plane(pts));
    }
  // Normals into the tube (a fitted plane's sign is arbitrary): the offset keeps to that side of each rim.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& v : surface.vertices) centroid += v;
  centroid /= static_cast<double>(std::max<std::size_t>(1, surface.vertices.size()));
  for (Plane& p : b.flat_rims)
    if (p.signed_distance(centroid) < 0) p.normal = -p.normal;
  const double tol = 1e-6 * std::max(1.0, bounding_box(surface).extent().maxCoeff());
  b.rim_axis.assign(surface.vertices.size(), Vec3::Zero());
  b.boundary.assign(surface.vertices.size(), 0);
  b.loop_is_rim.assign(b.loops.size(), false);
  for (std::size_t l = 0; l < b.loops.size(); ++l)
    for (int v : b.loops[l]) {
      b.boundary[v] = 1;
      for (const Plane& p : b.flat_rims)
        if (std::abs(p.signed_distance(surface.vertices[v])) < tol) {
          b.rim_axis[v] = p.normal.normalized();
          b.loop_is_rim[l] = true;
        }
    }
  return b;
}

int offset_steps(const SolidParams& params) {
  return std::max(1, static_cast<int>(std::ceil(params.thickness_mm / params.step_mm - 1e-9)));
}

// Offset and stitch (eq. 3), without the thickness measurement and the checks.
CastSolid stitched_solid(const SurfaceMesh& surface, const SolidParams& params,
                         const std::vector<Plane>& flat_rims_in) {
  check_offset_params(params);
  CastSolid result;
  const OffsetBorder border = offset_border(surface, flat_rims_in);
  const std::vector<std::vector<int>>& loops = border.loops;
  result.loop_is_rim = border.loop_is_rim;
  result.steps = offset_steps(params);
  const std::vector<Vec3> outer =
      offset_positions(surface, params.thickness_mm, result.steps, params.smoothing_iterations,
                       border.rim_axis, border.boundary, loops, border.flat_rims);

  // Stitch: inner shell = the surface reversed (its normals then point out of the solid, into the limb),
  // outer shell = the offset copy, and one wall quad per boundary edge a -> b: (a, b, b', a').
  const int n = static_cast<int>(surface.vertices.size());
  SurfaceMesh& solid = result.mesh;
  solid.vertices = surface.vertices;
  solid.vertices.insert(solid.vertices.end(), outer.begin(), outer.end());
  for (const Triangle& t : surface.triangles) {
    solid.triangles.push_back({t[0], t[2], t[1]});
    result.face_kind.push_back(SolidFace::inner);
  }
  for (const Triangle& t : surface.triangles) {
    solid.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
    result.face_kind.push_back(SolidFace::outer);
  }
  result.wall_loop.assign(solid.triangles.size(), -1);
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (std::size_t i = 0; i < loops[l].size(); ++i) {
      const int a = loops[l][i], b = loops[l][(i + 1) % loops[l].size()];
      solid.triangles.push_back({a, b, b + n});
      solid.triangles.push_back({a, b + n, a + n});
      for (int k = 0; k < 2; ++k) {
        result.face_kind.push_back(SolidFace::wall);
        result.wall_loop.push_back(static_cast<int>(l));
      }
    }
  return result;
}

// A global collision (two distant parts of the wall meeting in a crease sharper than the wall is thick,
// which no local check of the offset sees): the cast is the union of what the shells enclose, so the
// patches inside it are cut away. Where the crossing curve ends on an edge both sheets share (the outer
// shell folding over a hole's wall) the union is not defined by closed curves and CGAL's cannot be
// trusted; the local repair (remove the crossing triangles, refill, fair) takes over. A result is kept
// only when it is a valid solid without flat caps (after flip_caps; kFlatCapAngleDegrees), of the same
// topology and within 1 % of the volume (an overlap that closed a hole would silently change the pattern);
// otherwise the solid and its report stay as they are and the caller reports the self-intersection.
void join_overlapping_shells(CastSolid& solid) {
  if (!solid.report.closed || !solid.report.manifold) return;
  for (auto resolve : {&remove_self_overlaps, &repair_self_intersections_locally}) {
    std::vector<int> origin(solid.mesh.triangles.size());
    for (std::size_t f = 0; f < origin.size(); ++f) origin[f] = static_cast<int>(f);
    SurfaceMesh joined = solid.mesh;
    SolidReport report;
    try {
      if (!resolve(joined, origin)) continue;
      flip_caps(joined);  // a flat cap left by the repair would abort TetGen on the fea model
      report = inspect_solid(joined);
    } catch (const std::runtime_error&) {
      continue;  // a connectivity that could not be made manifold
    }
    if (!report.valid() || report.flat_caps > 0 || report.components != solid.report.components ||
        report.genus != solid.report.genus ||
        std::abs(report.volume_mm3 - solid.report.volume_mm3) > 0.01 * solid.report.volume_mm3)
      continue;
    std::vector<SolidFace> kind(origin.size());
    std::vector<int> loop(origin.size());
    for (std::size_t f = 0; f < origin.size(); ++f) {
      kind[f] = solid.face_kind[origin[f]];
      loop[f] = solid.wall_loop[origin[f]];
    }
    solid.overlapping_pairs_resolved = solid.report.self_intersections;
    solid.mesh = std::move(joined);
    solid.face_kind = std::move(kind);
    solid.wall_loop = std::move(loop);
    solid.report = report;
    return;
  }
}

}  // namespace

CastSolid build_solid(const SurfaceMesh& surface, const SolidParams& params,
                      const std::vector<Plane>& flat_rims, const RoundRims& round_rims) {
  CastSolid result = stitched_solid(surface, params, flat_rims);
  split_hole_walls(result, round_rims, static_cast<int>(surface.vertices.size()));
  result.report = inspect_solid(result.mesh);
  // A cap (a vertex almost on its opposite edge, left by the offset or the stitching) is a boundary facet TetGen
  // cannot recover: it aborts on the fea model. Flipping its longest edge removes it; no vertex moves.
  if (result.report.caps > 0 && result.report.closed && result.report.manifold) {
    flip_caps(result.mesh);
    result.report = inspect_solid(result.mesh);
  }
  if (result.report.self_intersections > 0) join_overlapping_shells(result);

  // Achieved thickness: distance of each outer-shell vertex to the inner shell.
  std::vector<char> on_outer(result.mesh.vertices.size(), 0);
  for (std::size_t f = 0; f < result.mesh.triangles.size(); ++f)
    if (result.face_kind[f] == SolidFace::outer)
      for (int v : result.mesh.triangles[f]) on_outer[v] = 1;
  const CgalMesh inner = to_cgal(surface);
  AabbTree tree(faces(inner).first, faces(inner).second, inner);
  tree.accelerate_distance_queries();
  double lo = std::numeric_limits<double>::infinity(), hi = 0, sum = 0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < on_outer.size(); ++v) {
    if (!on_outer[v]) continue;
    const double d = std::sqrt(tree.squared_distance(to_point(result.mesh.vertices[v])));
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    sum += d;
    ++count;
  }
  result.thickness_min_mm = count == 0 ? 0 : lo;
  result.thickness_max_mm = hi;
  result.thickness_mean_mm = count == 0 ? 0 : sum / count;
  return result;
}

SurfaceMesh offset_surface(const SurfaceMesh& surface, double distance_mm, const SolidParams& params,
                           const std::vector<Plane>& flat_rims) {
  SolidParams p = params;
  p.thickness_mm = distance_mm;
  check_offset_params(p);
  const OffsetBorder border = offset_border(surface, flat_rims);
  SurfaceMesh shell = surface;
  shell.vertices = offset_positions(surface, distance_mm, offset_steps(p), p.smoothing_iterations,
                                    border.rim_axis, border.boundary, border.loops, border.flat_rims);
  return shell;
}

double solid_volume(const SurfaceMesh& surface, const SolidParams& params,
                    const std::vector<Plane>& flat_rims) {
  return signed_volume(stitched_solid(surface, params, flat_rims).mesh);
}

}  // namespace orthocast::geometry
