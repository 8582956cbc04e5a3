#include "geometry/cut_feature.hpp"

#include <algorithm>
#include <limits>

#include "geometry/level_set_cut.hpp"
#include "geometry/polyline.hpp"

namespace orthocast::geometry {

double SweptTube::signed_distance(const Vec3& x) const {
  return closest_on_polyline(path_, x).distance_mm - radius_mm_;
}

double union_signed_distance(const std::vector<const CutFeature*>& features, const Vec3& x) {
  double f = std::numeric_limits<double>::infinity();
  for (const CutFeature* feature : features) f = std::min(f, feature->signed_distance(x));
  return f;
}

SurfaceMesh cut_features(const SurfaceMesh& surface, const std::vector<const CutFeature*>& features,
                         double snap_mm) {
  if (features.empty()) return surface;
  return cut_where_negative(
      surface, [&](const Vec3& x) { return union_signed_distance(features, x); }, snap_mm);
}

}  // namespace orthocast::geometry
