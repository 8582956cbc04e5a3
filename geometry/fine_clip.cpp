#include "geometry/fine_clip.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>

#include "geometry/polyline.hpp"

namespace orthocast::geometry {
namespace {

// The centerline by arc length, with its tangents and radii, so that the end planes can be placed
// continuously rather than snapped to the 1 mm sample points (a snap would make the cast's length, and
// its volume, jump with the scan's pose).
class Arc {
 public:
  explicit Arc(const Centerline& c) : c_(c), arc_(c.points), t_(c.tangents()) {}
  double length() const { return arc_.length(); }
  double spacing() const { return length() / static_cast<double>(c_.points.size() - 1); }
  double arc(std::size_t i) const { return arc_.at(i); }
  Vec3 point(double s) const { return arc_.interpolate(c_.points, s); }
  Vec3 tangent(double s) const { return arc_.interpolate(t_, s).normalized(); }
  double radius(double s) const { return arc_.interpolate(c_.radius_mm, s); }
  // The plane at arc length s; its normal is the mean of `count` tangents one spacing apart, walking
  // into the tube (direction dir = +1 from the first end, -1 from the second): the paper's 5 tangents.
  Plane plane(double s, int dir, int count) const {
    Vec3 n = Vec3::Zero();
    for (int i = 0; i < count; ++i) n += tangent(std::clamp(s + dir * i * spacing(), 0.0, length()));
    return {point(s), (dir > 0 ? n : Vec3(-n)).normalized()};
  }

 private:
  const Centerline& c_;
  ArcLength arc_;
  std::vector<Vec3> t_;
};

// The first arc length, walking from `start` by `step`, whose plane clears the rim, refined by bisection.
double first_clear(const Arc& arc, double start, double step, int dir, int count,
                   const std::function<bool(const Plane&)>& clears) {
  double prev = start, s = start;
  while (!clears(arc.plane(s, dir, count))) {
    prev = s;
    s += step;
    if (s < 0 || s > arc.length()) return -1;
  }
  if (s == start) return s;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (prev + s);
    (clears(arc.plane(mid, dir, count)) ? s : prev) = mid;
  }
  return s;
}

// The fine tube's border must be its two rims: a boundary vertex off both end planes belongs to an
// opening of the scan inside the cast region (a hole too large for the scan repair to fill, or the scan's
// own open end reaching between the planes), and the cast would have a hole there.
void require_only_rims(const TubeClip& tube, const EndPlanes& ends) {
  const double tol = 1e-6 * std::max(1.0, bounding_box(tube.mesh).extent().maxCoeff());
  Eigen::AlignedBox3d opening;
  for (const std::vector<int>& loop : boundary_loops(tube.mesh))
    for (int v : loop) {
      const Vec3& p = tube.mesh.vertices[v];
      if (std::abs(ends.first.signed_distance(p)) > tol && std::abs(ends.second.signed_distance(p)) > tol)
        opening.extend(p);
    }
  if (opening.isEmpty()) return;
  const Vec3 c = opening.center();
  throw std::invalid_argument(fmt::format(
      "the scan has an opening {:.0f} mm across at ({:.1f}, {:.1f}, {:.1f}) mm inside the cast region; fill "
      "it "
      "in the scan (or raise scan.max_hole_mm to fill it on import), or move the clip planes off it",
      opening.diagonal().norm(), c.x(), c.y(), c.z()));
}

}  // namespace

FineClip fine_clip(const SurfaceMesh& scan, const TubeClip& raw, const Centerline& centerline,
                   const FineClipParams& params) {
  if (params.tangent_points < 1) throw std::invalid_argument("fine_clip.tangent_points must be at least 1");
  const std::size_t n = centerline.points.size();
  if (n < 3) throw std::invalid_argument("the centerline is too short for a fine clip (fewer than 3 points)");
  const std::array<std::vector<int>, 2> loops = end_rims(raw.mesh, centerline, "the fine clip");  // raw rims

  const Arc arc(centerline);
  const double margin = 0.25 * mean_edge_length(raw.mesh);  // keeps the fine rim off the raw rim: no slivers
  auto clears_rim = [&](const std::vector<int>& rim) {
    return [&, rim](const Plane& p) {
      for (int v : rim)
        if (p.signed_distance(raw.mesh.vertices[v]) > -margin) return false;
      return true;
    };
  };
  const int count = params.tangent_points;
  const double s_first = first_clear(arc, 0.0, arc.spacing(), +1, count, clears_rim(loops[0]));
  const double s_last =
      s_first < 0 ? -1 : first_clear(arc, arc.length(), -arc.spacing(), -1, count, clears_rim(loops[1]));
  if (s_first < 0 || s_last < 0 || s_last - s_first < 2 * arc.spacing())
    throw std::invalid_argument(
        "no plane perpendicular to the centerline fits between the raw clip planes; move the "
        "clip planes further apart or make them less oblique to the limb");

  FineClip result;
  result.ends = {arc.plane(s_first, +1, count), arc.plane(s_last, -1, count)};
  Centerline& trimmed = result.centerline;
  trimmed.voronoi_vertices = centerline.voronoi_vertices;
  auto add = [&](double s) {
    trimmed.points.push_back(arc.point(s));
    trimmed.radius_mm.push_back(arc.radius(s));
  };
  add(s_first);
  for (std::size_t i = 0; i < n; ++i)
    if (arc.arc(i) > s_first + 1e-9 && arc.arc(i) < s_last - 1e-9) add(arc.arc(i));
  add(s_last);
  trimmed.length_mm = polyline_length(trimmed.points);
  result.trimmed_mm[0] = s_first;
  result.trimmed_mm[1] = arc.length() - s_last;
  const Vec3 middle = result.centerline.points[result.centerline.points.size() / 2];
  result.tube = clip_tube(scan, result.ends.first, result.ends.second, middle);
  require_only_rims(result.tube, result.ends);
  return result;
}

}  // namespace orthocast::geometry
