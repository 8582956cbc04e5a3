#include "geometry/clip.hpp"

#include <CGAL/Polygon_mesh_processing/clip.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

std::string describe(const char* name, const Plane& p) {
  std::ostringstream s;
  s.precision(5);
  s << name << " clip plane (point " << p.point.x() << ", " << p.point.y() << ", " << p.point.z()
    << "; normal " << p.normal.x() << ", " << p.normal.y() << ", " << p.normal.z() << ")";
  return s.str();
}

// Keeps triangles with at least one vertex strictly on the kept side of both planes: the rest cannot
// contribute to the result, and CGAL's clip then works on the crossing band only.
SurfaceMesh drop_outside(const SurfaceMesh& mesh, const Plane& a, const Plane& b) {
  std::vector<bool> keep(mesh.triangles.size(), false);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    bool any_a = false, any_b = false;
    for (int v : mesh.triangles[f]) {
      any_a |= a.signed_distance(mesh.vertices[v]) > 0;
      any_b |= b.signed_distance(mesh.vertices[v]) > 0;
    }
    keep[f] = any_a && any_b;
  }
  return extract_triangles(mesh, keep);
}

void clip_by(CgalMesh& mesh, const Plane& plane) {
  // PMP::clip keeps the negative side; our normal points into the kept side, so flip it.
  const Kernel::Plane_3 cgal_plane(to_point(plane.point),
                                   Vector3(-plane.normal.x(), -plane.normal.y(), -plane.normal.z()));
  PMP::clip(mesh, cgal_plane, CGAL::parameters::clip_volume(false));
}

void check_plane(const char* name, const Plane& p, const SurfaceMesh& scan) {
  if (!p.point.allFinite() || !p.normal.allFinite() || p.normal.norm() < 1e-12)
    throw std::invalid_argument(describe(name, p) +
                                " is not a valid plane; give a finite point and a non-zero normal");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& v : scan.vertices) {
    const double d = p.signed_distance(v);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (lo >= 0 || hi <= 0)
    throw std::invalid_argument(describe(name, p) + " misses the scan (the scan lies " +
                                (lo >= 0 ? "entirely on its kept side" : "entirely on its removed side") +
                                "); move the plane so that it cuts across the limb");
}

}  // namespace

void check_clip_planes(const SurfaceMesh& scan, const Plane& a_in, const Plane& b_in) {
  Plane a = a_in, b = b_in;
  if (a.normal.norm() > 0) a.normal.normalize();
  if (b.normal.norm() > 0) b.normal.normalize();
  check_plane("first", a, scan);
  check_plane("second", b, scan);
  if (a.signed_distance(b.point) <= 0 || b.signed_distance(a.point) <= 0)
    throw std::invalid_argument(
        "the two clip planes leave no room between them: each normal must point from its "
        "plane towards the other plane");
}

TubeClip clip_tube(const SurfaceMesh& scan, const Plane& a_in, const Plane& b_in,
                   const std::optional<Vec3>& near) {
  check_clip_planes(scan, a_in, b_in);
  Plane a = a_in, b = b_in;
  a.normal.normalize();
  b.normal.normalize();
  SurfaceMesh band = drop_outside(scan, a, b);
  if (band.triangles.empty())
    throw std::invalid_argument(
        "the two clip planes leave nothing of the scan between them; check that each normal "
        "points towards the other plane");

  CgalMesh mesh = to_cgal(band);
  clip_by(mesh, a);
  clip_by(mesh, b);
  mesh.collect_garbage();
  SurfaceMesh clipped = from_cgal(mesh);
  if (clipped.triangles.empty())
    throw std::invalid_argument(
        "the two clip planes leave nothing of the scan between them; move them apart");

  int ncomp = 0;
  const std::vector<int> comp = triangle_components(clipped, &ncomp);
  TubeClip result;
  result.components_found = ncomp;

  // Per component: does it reach plane a, plane b; its size; its distance to `near`.
  const double tol = 1e-6 * std::max(1.0, bounding_box(clipped).extent().maxCoeff());
  std::vector<char> on_a(ncomp, 0), on_b(ncomp, 0);
  std::vector<std::size_t> size(ncomp, 0);
  std::vector<double> dist(ncomp, std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < clipped.triangles.size(); ++f) {
    const int c = comp[f];
    ++size[c];
    for (int v : clipped.triangles[f]) {
      const Vec3& p = clipped.vertices[v];
      on_a[c] |= std::abs(a.signed_distance(p)) < tol;
      on_b[c] |= std::abs(b.signed_distance(p)) < tol;
      if (near) dist[c] = std::min(dist[c], (p - *near).squaredNorm());
    }
  }
  int chosen = -1;
  for (int c = 0; c < ncomp; ++c) {
    if (near) {
      if (chosen < 0 || dist[c] < dist[chosen]) chosen = c;
    } else if (on_a[c] && on_b[c] && (chosen < 0 || size[c] > size[chosen])) {
      chosen = c;
    }
  }
  if (chosen < 0)
    throw std::invalid_argument(
        "no tube lies between the clip planes: no piece of the scan reaches both planes; "
        "place both planes across the same limb segment");
  std::vector<bool> keep(comp.size());
  for (std::size_t f = 0; f < comp.size(); ++f) keep[f] = comp[f] == chosen;
  result.mesh = extract_triangles(clipped, keep);
  result.boundary_loops = static_cast<int>(boundary_loops(result.mesh).size());
  return result;
}

}  // namespace orthocast::geometry
