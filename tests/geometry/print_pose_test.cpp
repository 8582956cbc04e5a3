// The print pose: the cast stands on the rim that needs less support, that rim on z = 0, the rest above.
#include "geometry/print_pose.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

// A mushroom: a 2 x 2 x 10 mm stem under a 10 x 10 x 2 mm cap (two closed boxes; the pose reads triangles
// only). On the stem's foot the cap's 100 mm² underside overhangs; on the cap the stem's 4 mm² top does.
SurfaceMesh mushroom() {
  SurfaceMesh m = test::transformed(test::box(2, 2, 10), Eigen::Isometry3d::Identity());
  const SurfaceMesh cap =
      test::transformed(test::box(10, 10, 2), Eigen::Isometry3d(Eigen::Translation3d(-4, -4, 10)));
  const int offset = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), cap.vertices.begin(), cap.vertices.end());
  for (Triangle t : cap.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return m;
}

// The mushroom in some pose: its foot on `first`, its cap's top on `second`.
struct Posed {
  SurfaceMesh mesh;
  EndPlanes ends;
};
Posed posed_mushroom() {
  const Eigen::Isometry3d T = test::some_rigid_motion();
  return {
      test::transformed(mushroom(), T),
      {{T * Vec3(1, 1, 0), T.linear() * Vec3::UnitZ()}, {T * Vec3(1, 1, 12), T.linear() * -Vec3::UnitZ()}}};
}

TEST(PrintPose, StandsOnTheRimThatNeedsLessSupportOnTheBed) {
  const Posed m = posed_mushroom();
  const PrintPose pose = pose_for_printing(m.mesh, m.ends, {});
  EXPECT_NEAR(pose.support_area_mm2[0], 100.0, 1e-9);  // on the foot: the cap's underside
  EXPECT_NEAR(pose.support_area_mm2[1], 4.0, 1e-9);    // on the cap: the stem's top
  EXPECT_EQ(pose.rim, 1);
  EXPECT_NEAR(pose.bed_contact_mm2, 100.0, 1e-9);
  EXPECT_NEAR(pose.height_mm, 12.0, 1e-9);
  double lowest = 1e9;
  for (const Vec3& p : pose.mesh.vertices) lowest = std::min(lowest, p.z());
  EXPECT_EQ(lowest, 0.0);
  // A rigid motion: the transform maps the input onto the output, and its rotation is orthonormal.
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = pose.transform[4 * r + c];
  const Eigen::Matrix3d R = T.topLeftCorner(3, 3);
  const Vec3 t = T.topRightCorner(3, 1);
  EXPECT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  for (std::size_t v = 0; v < m.mesh.vertices.size(); ++v)
    EXPECT_NEAR((R * m.mesh.vertices[v] + t - pose.mesh.vertices[v]).norm(), 0.0, 1e-9);
}

TEST(PrintPose, TheConfigCanChooseTheRimAndBadSettingsAreRefused) {
  const Posed m = posed_mushroom();
  PrintPoseParams first;
  first.rim = 0;
  const PrintPose pose = pose_for_printing(m.mesh, m.ends, first);
  EXPECT_EQ(pose.rim, 0);
  EXPECT_NEAR(pose.bed_contact_mm2, 4.0, 1e-9);
  PrintPoseParams bad;
  bad.overhang_deg = 90;
  EXPECT_THROW(pose_for_printing(m.mesh, m.ends, bad), std::invalid_argument);
  bad = {};
  bad.rim = 2;
  EXPECT_THROW(pose_for_printing(m.mesh, m.ends, bad), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
