// Features cut through the cast surface: the paper's ventilation holes (sphere booleans, Fig. 4) and
// opening gap (a tube swept along the gap path, Fig. 5); a window or a strap slot is one more class.
// A feature is a signed distance: negative inside the part it removes. The same function serves the cut
// (its zero set, cut_where_negative) and the ligament rule (material kept between features).
#pragma once

#include <memory>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

class CutFeature {
 public:
  virtual ~CutFeature() = default;
  /// mm: < 0 inside the removed region, 0 on its boundary, > 0 outside, and never more than the distance
  /// to the region, so that `signed_distance(x) >= clearance` guarantees that much material at x.
  virtual double signed_distance(const Vec3& x) const = 0;
};

using CutFeatures = std::vector<std::unique_ptr<CutFeature>>;

/// A ventilation hole: the ball of `radius_mm` around `centre` (its intersection with the skin surface is
/// the hole's rim; the offset makes its wall square to the skin).
class SphereHole final : public CutFeature {
 public:
  SphereHole(const Vec3& centre, double radius_mm) : centre_(centre), radius_mm_(radius_mm) {}
  double signed_distance(const Vec3& x) const override { return (x - centre_).norm() - radius_mm_; }

 private:
  Vec3 centre_;
  double radius_mm_;
};

/// The opening gap: a tube of `radius_mm` around a polyline (the gap path, extended past the rims so
/// that it cuts cleanly through them).
class SweptTube final : public CutFeature {
 public:
  /// @pre path has at least one point.
  SweptTube(const std::vector<Vec3>& path, double radius_mm);
  double signed_distance(const Vec3& x) const override;

 private:
  // The path's segments in an AABB tree (CGAL, kept out of this header): the cut asks for the distance at
  // every surface point, and the gap path has hundreds of segments.
  struct SegmentTree;
  std::shared_ptr<const SegmentTree> segments_;
  double radius_mm_;
};

/// min over the features' signed distances (the union of what they remove); +inf for none.
double union_signed_distance(const std::vector<const CutFeature*>& features, const Vec3& x);

/// The surface with everything the features remove cut away, in one level-set pass (cut_where_negative);
/// the surface itself when there is no feature.
SurfaceMesh cut_features(const SurfaceMesh& surface, const std::vector<const CutFeature*>& features,
                         double snap_mm);

}  // namespace orthocast::geometry
