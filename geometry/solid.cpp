#include "geometry/solid.hpp"

#include "geometry/cgal_types.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace orthocast::geometry {
namespace {

using AabbPrimitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, AabbPrimitive>>;

// Offsets positions in `steps` equal steps along recomputed normals (eq. 3 applied repeatedly).
// rim_axis[v] is the normal of the flat rim plane vertex v lies on (zero if none); boundary[v] marks every
// boundary vertex (kept out of the smoothing, which would pull open edges inwards).
std::vector<Vec3> offset_positions(const SurfaceMesh& surface, double thickness, int steps, int smoothing,
                                   const std::vector<Vec3>& rim_axis, const std::vector<char>& boundary,
                                   const std::vector<std::vector<int>>& loops) {
  SurfaceMesh shell = surface;
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(surface);
  const double h = thickness / steps;
  for (int s = 0; s < steps; ++s) {
    std::vector<Vec3> n = vertex_normals(shell);
    // Boundary vertices offset square to their boundary curve: a normal tilted along the edge (a gap running
    // down a steep flare) would shear the wall quads until neighbouring ones fold over each other.
    for (const std::vector<int>& loop : loops)
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const Vec3 t = shell.vertices[loop[(i + 1) % loop.size()]] - shell.vertices[loop[(i + loop.size() - 1) % loop.size()]];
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
    // Blend the corrected boundary directions into the interior: a few Jacobi passes of neighbour averaging
    // on the interior normals (boundary ones held), so the offset direction field has no kink one ring in
    // from a hole or gap edge on a steep flare.
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<Vec3> averaged = n;
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t v = 0; v < static_cast<std::ptrdiff_t>(n.size()); ++v) {
        if (boundary[v]) continue;
        Vec3 sum = n[v];
        for (int w : neighbours[v]) sum += n[w];
        if (sum.norm() > 0) averaged[v] = sum.normalized();
      }
      n.swap(averaged);
    }
    for (std::size_t v = 0; v < n.size(); ++v) shell.vertices[v] += h * n[v];  // eq. (3), one step
    // Tangential Laplacian smoothing: evens the vertex spacing where the offset converges (concave
    // regions) without shrinking the shell, since the normal component of the update is removed.
    for (int it = 0; it < smoothing; ++it) {
      std::vector<Vec3> next = shell.vertices;
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t v = 0; v < static_cast<std::ptrdiff_t>(n.size()); ++v) {
        if (boundary[v] || neighbours[v].empty()) continue;
        Vec3 mean = Vec3::Zero();
        for (int w : neighbours[v]) mean += shell.vertices[w];
        Vec3 d = mean / static_cast<double>(neighbours[v].size()) - shell.vertices[v];
        d -= d.dot(n[v]) * n[v];
        next[v] = shell.vertices[v] + 0.5 * d;
      }
      // Hole and gap edges: the same smoothing along the edge curve (the two loop neighbours), so that an
      // edge crossing a concave crease (the flare band's inner edge) does not fold into a swallowtail.
      // Rim vertices stay, which keeps the end faces flat.
      for (const std::vector<int>& loop : loops)
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const int v = loop[i];
          if (rim_axis[v].squaredNorm() > 0) continue;
          const Vec3& prev = shell.vertices[loop[(i + loop.size() - 1) % loop.size()]];
          const Vec3& succ = shell.vertices[loop[(i + 1) % loop.size()]];
          const Vec3 t = succ - prev;
          if (t.norm() == 0) continue;
          const Vec3 u = t.normalized();
          // Along the edge only: sliding the vertex along the curve evens the spacing without pulling the
          // edge inwards (a hole would shrink).
          next[v] = shell.vertices[v] + 0.5 * (0.5 * (prev + succ) - shell.vertices[v]).dot(u) * u;
        }
      shell.vertices.swap(next);
    }
  }
  return shell.vertices;
}

// Offset and stitch (eq. 3), without the thickness measurement and the checks.
CastSolid stitched_solid(const SurfaceMesh& surface, const SolidParams& params, const std::vector<Plane>& flat_rims_in,
                         std::vector<Vec3>& outer_out) {
  if (!(params.thickness_mm > 0) || !std::isfinite(params.thickness_mm))
    throw std::invalid_argument("solid.thickness_mm must be > 0");
  if (!(params.step_mm > 0) || !std::isfinite(params.step_mm)) throw std::invalid_argument("solid.step_mm must be > 0");
  if (params.smoothing_iterations < 0) throw std::invalid_argument("solid.smoothing_iterations must be >= 0");

  CastSolid result;
  const std::vector<std::vector<int>> loops = boundary_loops(surface);
  std::vector<Plane> flat_rims = flat_rims_in;
  if (flat_rims.empty())
    for (std::size_t l = 0; l < loops.size() && l < 2; ++l) {
      std::vector<Vec3> pts;
      for (int v : loops[l]) pts.push_back(surface.vertices[v]);
      flat_rims.push_back(fit_plane(pts));
    }
  const double tol = 1e-6 * std::max(1.0, bounding_box(surface).extent().maxCoeff());
  std::vector<Vec3> rim_axis(surface.vertices.size(), Vec3::Zero());
  std::vector<char> boundary(surface.vertices.size(), 0);
  result.loop_is_rim.assign(loops.size(), false);
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (int v : loops[l]) {
      boundary[v] = 1;
      for (const Plane& p : flat_rims)
        if (std::abs(p.signed_distance(surface.vertices[v])) < tol) {
          rim_axis[v] = p.normal.normalized();
          result.loop_is_rim[l] = true;
        }
    }

  result.steps = std::max(1, static_cast<int>(std::ceil(params.thickness_mm / params.step_mm - 1e-9)));
  const std::vector<Vec3> outer =
      offset_positions(surface, params.thickness_mm, result.steps, params.smoothing_iterations, rim_axis, boundary, loops);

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
  outer_out = outer;
  return result;
}

}  // namespace

CastSolid build_solid(const SurfaceMesh& surface, const SolidParams& params, const std::vector<Plane>& flat_rims) {
  std::vector<Vec3> outer;
  CastSolid result = stitched_solid(surface, params, flat_rims, outer);
  const CgalMesh inner = to_cgal(surface);

  // Achieved thickness: distance of each outer vertex to the inner shell.
  AabbTree tree(faces(inner).first, faces(inner).second, inner);
  tree.accelerate_distance_queries();
  double lo = std::numeric_limits<double>::infinity(), hi = 0, sum = 0;
  for (const Vec3& p : outer) {
    const double d = std::sqrt(tree.squared_distance(to_point(p)));
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    sum += d;
  }
  result.thickness_min_mm = lo;
  result.thickness_max_mm = hi;
  result.thickness_mean_mm = outer.empty() ? 0 : sum / outer.size();
  result.report = inspect_solid(result.mesh);
  return result;
}

double solid_volume(const SurfaceMesh& surface, const SolidParams& params, const std::vector<Plane>& flat_rims) {
  std::vector<Vec3> outer;
  return signed_volume(stitched_solid(surface, params, flat_rims, outer).mesh);
}

}  // namespace orthocast::geometry
