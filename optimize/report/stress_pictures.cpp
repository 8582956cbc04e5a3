#include "optimize/report/stress_pictures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "optimize/pipeline/subprocess.hpp"

namespace orthocast::optimize {
namespace {

std::string triple(const fem::Vec3& v) { return fmt::format("{:g},{:g},{:g}", v.x(), v.y(), v.z()); }

// dir/fea.vtu coloured by its point field `field` (von Mises) from two sides (along +side and -side, `up` up).
std::vector<std::string> render_stress(const std::filesystem::path& dir, const fem::Vec3& focus,
                                       const fem::Vec3& up, const fem::Vec3& side, double distance,
                                       const std::string& field = "von_mises_mpa") {
  std::vector<std::string> made;
  const std::pair<const char*, double> views[] = {{"stress_side_a.png", 1.0}, {"stress_side_b.png", -1.0}};
  for (const auto& [name, sign] : views) {
    const fem::Vec3 eye = focus + sign * distance * side;
    const bool ok =
        run_program({"xvfb-run", "-a", "f3d", "--output=" + (dir / name).string(), "--resolution=900,560",
                     "--scalars=" + field, "--bar", "--camera-position=" + triple(eye),
                     "--camera-focal-point=" + triple(focus), "--camera-view-up=" + triple(up),
                     (dir / "fea.vtu").string()}) == 0;
    if (!ok) break;  // not installed, or no display: the report says so
    if (std::filesystem::exists(dir / name)) made.push_back(name);
  }
  return made;
}

}  // namespace

std::vector<std::string> render_design_stress(const std::filesystem::path& dir, const DesignResult& design) {
  const auto& cl = design.fine_clip.centerline;
  const fem::Vec3 focus = cl.points[cl.points.size() / 2];
  const fem::Vec3 axis = (cl.points.back() - cl.points.front()).normalized();
  fem::Vec3 side = axis.unitOrthogonal();
  if (design.pattern && !design.pattern->gap.path.empty()) {
    fem::Vec3 r =
        design.pattern->gap.path[design.pattern->gap.path.size() / 2] - design.pattern->layout.marker_foot;
    r -= r.dot(axis) * axis;
    if (r.norm() > 0) side = r.normalized();
  }
  return render_stress(dir, focus, axis, side, 2.2 * (cl.points.back() - cl.points.front()).norm());
}

std::vector<std::string> render_solid_stress(const std::filesystem::path& dir, const fem::TetMesh& mesh,
                                             const fem::Vec3& peak, const std::string& field) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : mesh.nodes) c += x;
  c /= static_cast<double>(mesh.nodes.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : mesh.nodes) cov += (x - c) * (x - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const double extent = 4.0 * std::sqrt(eig.eigenvalues()(2) / static_cast<double>(mesh.nodes.size()));
  const fem::Vec3 up = eig.eigenvectors().col(2);
  fem::Vec3 side = peak - c;
  side -= side.dot(up) * up;
  if (side.norm() < 1e-9) side = eig.eigenvectors().col(1);
  return render_stress(dir, c, up, side.normalized(), 2.2 * std::max(extent, 1.0), field);
}

}  // namespace orthocast::optimize
