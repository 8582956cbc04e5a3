// Polylines (centerlines, slice loops, gap paths): arc-length parametrisation, the nearest point, and
// uniform resampling.
#pragma once

#include <utility>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

/// Arc-length access to an open polyline: positions (and any per-point value) anywhere along it by the
/// distance from its first point, so that planes and rows can be placed continuously rather than snapped
/// to the sample points.
class ArcLength {
 public:
  /// @pre at least two points.
  explicit ArcLength(const std::vector<Vec3>& points);
  double length() const { return s_.back(); }
  /// Arc length at point i.
  double at(std::size_t i) const { return s_[i]; }
  /// The segment holding arc length s (clamped to [0, length]) and the fraction along it.
  std::pair<std::size_t, double> locate(double s) const;
  /// Linear interpolation of per-point values at arc length s.
  template <class T>
  T interpolate(const std::vector<T>& values, double s) const {
    const auto [i, u] = locate(s);
    return (1 - u) * values[i] + u * values[i + 1];
  }
  /// The point at arc length s (on the segment from point i towards point i + 1).
  Vec3 point(double s) const {
    const auto [i, u] = locate(s);
    return points_[i] + u * (points_[i + 1] - points_[i]);
  }

 private:
  const std::vector<Vec3>& points_;
  std::vector<double> s_;
};

/// Total length of a polyline, mm.
double polyline_length(const std::vector<Vec3>& points);

/// The point of an open polyline nearest to p.
struct PolylineFoot {
  Vec3 point = Vec3::Zero();
  double distance_mm = 0;
  double arc_mm = 0;  ///< arc length from the first point to `point`
};
/// @pre at least one point (a single point is its own foot).
PolylineFoot closest_on_polyline(const std::vector<Vec3>& line, const Vec3& p);

/// Resamples a polyline at uniform arc length `spacing_mm` (Catmull-Rom through the input points),
/// keeping both end points.
std::vector<Vec3> resample_polyline(const std::vector<Vec3>& points, double spacing_mm);

}  // namespace orthocast::geometry
