// Polylines: arc length, the nearest point, uniform resampling.
#include "geometry/polyline.hpp"

#include <gtest/gtest.h>

namespace orthocast::geometry {
namespace {

const std::vector<Vec3> kElbow = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)};

TEST(Polyline, ResampleKeepsEndsAndSpacing) {
  const std::vector<Vec3> line = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)};
  const auto r = resample_polyline(line, 0.5);
  EXPECT_EQ(r.front(), line.front());
  EXPECT_EQ(r.back(), line.back());
  EXPECT_EQ(r.size(), 41u);
}

TEST(Polyline, ArcLengthInterpolatesAndClamps) {
  const ArcLength arc(kElbow);
  EXPECT_DOUBLE_EQ(arc.length(), 20.0);
  EXPECT_DOUBLE_EQ(arc.at(1), 10.0);
  EXPECT_LT((arc.point(15.0) - Vec3(10, 5, 0)).norm(), 1e-12);
  EXPECT_LT((arc.point(-3.0) - kElbow.front()).norm(), 1e-12);
  EXPECT_LT((arc.point(99.0) - kElbow.back()).norm(), 1e-12);
  const std::vector<double> radius = {1.0, 2.0, 4.0};
  EXPECT_DOUBLE_EQ(arc.interpolate(radius, 5.0), 1.5);
  EXPECT_DOUBLE_EQ(polyline_length(kElbow), 20.0);
}

TEST(Polyline, ClosestPointGivesFootDistanceAndArc) {
  const PolylineFoot inner = closest_on_polyline(kElbow, Vec3(4, 3, 0));
  EXPECT_LT((inner.point - Vec3(4, 0, 0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(inner.distance_mm, 3.0);
  EXPECT_DOUBLE_EQ(inner.arc_mm, 4.0);
  const PolylineFoot second = closest_on_polyline(kElbow, Vec3(13, 6, 0));
  EXPECT_DOUBLE_EQ(second.arc_mm, 16.0);
  EXPECT_DOUBLE_EQ(second.distance_mm, 3.0);
  const PolylineFoot beyond = closest_on_polyline(kElbow, Vec3(-4, -3, 0));  // past the first end
  EXPECT_DOUBLE_EQ(beyond.distance_mm, 5.0);
  EXPECT_DOUBLE_EQ(beyond.arc_mm, 0.0);
  EXPECT_DOUBLE_EQ(closest_on_polyline({Vec3(1, 1, 1)}, Vec3(1, 1, 3)).distance_mm, 2.0);
}

}  // namespace
}  // namespace orthocast::geometry
