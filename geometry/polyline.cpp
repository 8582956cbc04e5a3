#include "geometry/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace orthocast::geometry {

ArcLength::ArcLength(const std::vector<Vec3>& points) : points_(points), s_(points.size(), 0.0) {
  for (std::size_t i = 1; i < s_.size(); ++i) s_[i] = s_[i - 1] + (points[i] - points[i - 1]).norm();
}

std::pair<std::size_t, double> ArcLength::locate(double s) const {
  s = std::clamp(s, 0.0, length());
  const std::size_t i = std::min<std::size_t>(
      s_.size() - 2, static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1);
  const double len = s_[i + 1] - s_[i];
  return {i, len > 0 ? (s - s_[i]) / len : 0.0};
}

double polyline_length(const std::vector<Vec3>& points) {
  double len = 0;
  for (std::size_t i = 1; i < points.size(); ++i) len += (points[i] - points[i - 1]).norm();
  return len;
}

PolylineFoot closest_on_polyline(const std::vector<Vec3>& line, const Vec3& p) {
  PolylineFoot foot;
  foot.point = line.front();
  double best_d2 =
      line.size() == 1 ? (p - line.front()).squaredNorm() : std::numeric_limits<double>::infinity();
  double s = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec3 d = line[i + 1] - line[i];
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((p - line[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (p - line[i] - u * d).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      foot.point = line[i] + u * d;
      foot.arc_mm = s + u * std::sqrt(len2);
    }
    s += std::sqrt(len2);
  }
  foot.distance_mm = std::sqrt(best_d2);
  return foot;
}

std::vector<Vec3> resample_polyline(const std::vector<Vec3>& input, double spacing_mm) {
  // Drop repeated points, which would give zero-length parameter intervals.
  std::vector<Vec3> pts;
  for (const Vec3& p : input)
    if (pts.empty() || (p - pts.back()).norm() > 1e-9) pts.push_back(p);
  if (pts.size() < 2) return pts;
  const ArcLength arc(pts);
  const double total = arc.length();
  const int n = std::max(1, static_cast<int>(std::round(total / spacing_mm)));
  std::vector<Vec3> out;
  out.reserve(n + 1);
  std::size_t seg = 0;
  for (int k = 0; k <= n; ++k) {
    const double target = total * k / n;
    while (seg + 2 < pts.size() && arc.at(seg + 1) < target) ++seg;
    const double u = std::clamp((target - arc.at(seg)) / (arc.at(seg + 1) - arc.at(seg)), 0.0, 1.0);
    // Catmull-Rom segment between pts[seg] and pts[seg+1] (end tangents mirrored).
    const Vec3& p1 = pts[seg];
    const Vec3& p2 = pts[seg + 1];
    const Vec3 p0 = seg > 0 ? pts[seg - 1] : 2 * p1 - p2;
    const Vec3 p3 = seg + 2 < pts.size() ? pts[seg + 2] : 2 * p2 - p1;
    const double u2 = u * u, u3 = u2 * u;
    out.push_back(0.5 * ((2 * p1) + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u2 +
                         (-p0 + 3 * p1 - 3 * p2 + p3) * u3));
  }
  out.front() = pts.front();
  out.back() = pts.back();
  return out;
}

}  // namespace orthocast::geometry
