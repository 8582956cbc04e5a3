// Selectors on a box surface: each kind picks exactly the faces it names; explicit indices are checked.
#include "fem/selectors.hpp"

#include <gtest/gtest.h>

#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

class Selectors : public ::testing::Test {
 protected:
  void SetUp() override { test::box_surface(4, 2, 1, pts_, tris_); }  // 8 triangles per face
  std::vector<int> pick(const Selector& s) const { return select_triangles(pts_, tris_, s); }
  std::vector<Vec3> pts_;
  std::vector<std::array<int, 3>> tris_;
};

TEST_F(Selectors, PlanePicksOneFace) {
  Selector s;
  s.point = Vec3(4, 0, 0), s.direction = Vec3::UnitX();
  const auto picked = pick(s);
  EXPECT_EQ(picked.size(), 8u);
  for (int t : picked)
    for (int v : tris_[t]) EXPECT_NEAR(pts_[v].x(), 4.0, 1e-12);
}

TEST_F(Selectors, SphereAndBoxTestCentroids) {
  Selector sphere;
  sphere.kind = Selector::Kind::sphere, sphere.point = Vec3(0, 1, 0.5),
  sphere.radius_mm = 0.6;  // the x = 0 face's centre
  EXPECT_GE(pick(sphere).size(), 1u);
  EXPECT_LE(pick(sphere).size(), 8u);
  Selector box;
  box.kind = Selector::Kind::box, box.box_min = Vec3(-1, -1, 0.99), box.box_max = Vec3(5, 3, 2);  // the top
  EXPECT_EQ(pick(box).size(), 8u);
}

TEST_F(Selectors, CylinderPicksTrianglesOnItsSurfaceOnly) {
  Selector s;
  s.kind = Selector::Kind::cylinder, s.point = Vec3(0, 0, 0), s.direction = Vec3::UnitZ(), s.radius_mm = 1.0;
  EXPECT_TRUE(pick(s).empty());  // no face of the box lies on that cylinder
}

TEST_F(Selectors, AnyIsTheUnionWithoutRepeats) {
  Selector a, b, any;
  a.point = Vec3(4, 0, 0), a.direction = Vec3::UnitX();
  b.kind = Selector::Kind::triangles, b.triangles = {0, 1, 0};
  any.kind = Selector::Kind::any, any.any = {a, b, a};
  const auto picked = pick(any);
  EXPECT_EQ(picked.size(), 10u);
  EXPECT_TRUE(std::is_sorted(picked.begin(), picked.end()));
}

TEST_F(Selectors, OutOfRangeIndicesAndEmptySelectionsAreNamed) {
  Selector bad;
  bad.kind = Selector::Kind::triangles, bad.triangles = {999}, bad.label = "fixed[0]";
  EXPECT_THROW(pick(bad), std::invalid_argument);
  Selector far;
  far.point = Vec3(100, 0, 0), far.direction = Vec3::UnitX(), far.label = "pressure[0].faces";
  try {
    select_required(pts_, tris_, far, "pressure");
    FAIL() << "an empty selection must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'pressure[0].faces' selects no triangle"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace orthocast::fem
