#include "geometry/fine_clip.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace orthocast::geometry {
namespace {

// The plane at centerline point k, its normal the mean of `count` tangents walking in direction `dir`.
Plane plane_at(const Centerline& c, const std::vector<Vec3>& tangents, std::size_t k, int dir, int count) {
  Vec3 n = Vec3::Zero();
  for (int i = 0; i < count; ++i) {
    const long j = static_cast<long>(k) + dir * i;
    if (j < 0 || j >= static_cast<long>(tangents.size())) break;
    n += tangents[j];
  }
  return {c.points[k], (dir > 0 ? n : -n).normalized()};
}

}  // namespace

FineClip fine_clip(const SurfaceMesh& scan, const TubeClip& raw, const Centerline& centerline,
                   const FineClipParams& params) {
  if (params.tangent_points < 1) throw std::invalid_argument("fine_clip.tangent_points must be at least 1");
  const std::size_t n = centerline.points.size();
  if (n < 3) throw std::invalid_argument("the centerline is too short for a fine clip (fewer than 3 points)");
  std::vector<std::vector<int>> loops = boundary_loops(raw.mesh);
  if (loops.size() < 2) throw std::invalid_argument("the raw clip has fewer than two open ends");
  loops.resize(2);

  // Match each raw rim to the centerline end it surrounds.
  auto centroid = [&](const std::vector<int>& loop) {
    Vec3 c = Vec3::Zero();
    for (int v : loop) c += raw.mesh.vertices[v];
    return Vec3(c / static_cast<double>(loop.size()));
  };
  if ((centroid(loops[0]) - centerline.points.front()).norm() > (centroid(loops[1]) - centerline.points.front()).norm())
    std::swap(loops[0], loops[1]);

  const std::vector<Vec3> tangents = centerline.tangents();
  const double margin = 0.5 * mean_edge_length(raw.mesh);
  auto clears_rim = [&](const Plane& p, const std::vector<int>& rim) {
    for (int v : rim)
      if (p.signed_distance(raw.mesh.vertices[v]) > -margin) return false;
    return true;
  };
  std::size_t first = 0, last = n - 1;
  Plane first_plane, last_plane;
  for (; first < n; ++first) {
    first_plane = plane_at(centerline, tangents, first, +1, params.tangent_points);
    if (clears_rim(first_plane, loops[0])) break;
  }
  for (; last > first; --last) {
    last_plane = plane_at(centerline, tangents, last, -1, params.tangent_points);
    if (clears_rim(last_plane, loops[1])) break;
  }
  if (first >= n || last <= first + 1)
    throw std::invalid_argument("no plane perpendicular to the centerline fits between the raw clip planes; move the "
                                "clip planes further apart or make them less oblique to the limb");

  FineClip result;
  result.ends = {first_plane, last_plane};
  result.centerline.points.assign(centerline.points.begin() + first, centerline.points.begin() + last + 1);
  result.centerline.radius_mm.assign(centerline.radius_mm.begin() + first, centerline.radius_mm.begin() + last + 1);
  result.centerline.voronoi_vertices = centerline.voronoi_vertices;
  for (std::size_t i = 1; i < result.centerline.points.size(); ++i)
    result.centerline.length_mm += (result.centerline.points[i] - result.centerline.points[i - 1]).norm();
  double s_first = 0, s_last = 0;
  for (std::size_t i = 1; i <= first; ++i) s_first += (centerline.points[i] - centerline.points[i - 1]).norm();
  for (std::size_t i = last + 1; i < n; ++i) s_last += (centerline.points[i] - centerline.points[i - 1]).norm();
  result.trimmed_mm[0] = s_first;
  result.trimmed_mm[1] = s_last;
  const Vec3 middle = result.centerline.points[result.centerline.points.size() / 2];
  result.tube = clip_tube(scan, result.ends.first, result.ends.second, middle);
  return result;
}

}  // namespace orthocast::geometry
