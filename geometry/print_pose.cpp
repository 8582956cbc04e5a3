#include "geometry/print_pose.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace orthocast::geometry {
namespace {

struct Standing {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  double support_mm2 = 0;
  double bed_mm2 = 0;
  double height_mm = 0;
};

// The cast standing on `rim`: the rim's inward normal onto +z, its centre (of the vertices on it) onto the
// origin.
Standing stand_on(const SurfaceMesh& cast, const Plane& rim, double overhang_deg) {
  const Vec3 n = rim.normal.normalized();
  const double tol = 1e-6 * std::max(1.0, bounding_box(cast).extent().maxCoeff());
  Vec3 centre = Vec3::Zero();
  int on_rim = 0;
  for (const Vec3& p : cast.vertices)
    if (std::abs(n.dot(p - rim.point)) < tol) centre += p, ++on_rim;
  centre = on_rim > 0 ? Vec3(centre / on_rim) : rim.point;
  Standing s;
  s.transform.linear() = Eigen::Quaterniond::FromTwoVectors(n, Vec3::UnitZ()).toRotationMatrix();
  s.transform.translation() = -(s.transform.linear() * centre);
  const double limit = std::sin(overhang_deg * std::numbers::pi / 180.0);
  for (const Triangle& t : cast.triangles) {
    const Vec3 a = s.transform * cast.vertices[t[0]], b = s.transform * cast.vertices[t[1]],
               c = s.transform * cast.vertices[t[2]];
    const Vec3 normal = (b - a).cross(c - a);
    const double area = 0.5 * normal.norm();
    if (area <= 0) continue;
    s.height_mm = std::max({s.height_mm, a.z(), b.z(), c.z()});
    if (std::max({a.z(), b.z(), c.z()}) < tol) {
      s.bed_mm2 += area;
      continue;
    }
    if (normal.z() / (2 * area) < -limit) s.support_mm2 += area;
  }
  return s;
}

}  // namespace

PrintPose pose_for_printing(const SurfaceMesh& cast, const EndPlanes& ends, const PrintPoseParams& params) {
  if (!(params.overhang_deg > 0 && params.overhang_deg < 90))
    throw std::invalid_argument("print.overhang_deg must lie in (0, 90) degrees");
  if (params.rim < -1 || params.rim > 1)
    throw std::invalid_argument("print.rim must be \"first\", \"second\" or \"auto\"");
  const std::array<Standing, 2> standing = {stand_on(cast, ends.first, params.overhang_deg),
                                            stand_on(cast, ends.second, params.overhang_deg)};
  PrintPose pose;
  pose.rim = params.rim >= 0 ? params.rim : (standing[1].support_mm2 < standing[0].support_mm2 ? 1 : 0);
  const Standing& chosen = standing[pose.rim];
  pose.support_area_mm2 = {standing[0].support_mm2, standing[1].support_mm2};
  pose.height_mm = chosen.height_mm;
  pose.bed_contact_mm2 = chosen.bed_mm2;
  const Eigen::Matrix4d m = chosen.transform.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pose.transform[4 * r + c] = m(r, c);
  pose.mesh = cast;
  for (Vec3& p : pose.mesh.vertices) {
    p = chosen.transform * p;
    if (std::abs(p.z()) < 1e-9) p.z() = 0;  // the rim exactly on the bed
  }
  return pose;
}

}  // namespace orthocast::geometry
