#include "geometry/cut_feature.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/level_set_cut.hpp"
#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {

using SegmentIterator = std::vector<Kernel::Segment_3>::const_iterator;

struct SweptTube::SegmentTree {
  std::vector<Kernel::Segment_3> segments;  // the tree refers to these
  CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_segment_primitive<Kernel, SegmentIterator>>> tree;
};

SweptTube::SweptTube(const std::vector<Vec3>& path, double radius_mm) : radius_mm_(radius_mm) {
  if (path.empty()) throw std::invalid_argument("a swept tube needs a path of at least one point");
  auto tree = std::make_shared<SegmentTree>();
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    tree->segments.emplace_back(to_point(path[i]), to_point(path[i + 1]));
  if (tree->segments.empty()) tree->segments.emplace_back(to_point(path[0]), to_point(path[0]));
  tree->tree.insert(tree->segments.begin(), tree->segments.end());
  tree->tree.build();
  tree->tree.accelerate_distance_queries();
  segments_ = std::move(tree);
}

double SweptTube::signed_distance(const Vec3& x) const {
  return std::sqrt(segments_->tree.squared_distance(to_point(x))) - radius_mm_;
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
