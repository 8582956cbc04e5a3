#include "optimize/report/stress_pictures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "optimize/pipeline/subprocess.hpp"

namespace orthocast::optimize {
namespace {

std::string triple(const fem::Vec3& v) { return fmt::format("{:g},{:g},{:g}", v.x(), v.y(), v.z()); }

// Viridis (matplotlib's perceptually uniform map) at five stops, as f3d's value,r,g,b list.
constexpr const char* kViridis =
    "0,0.267,0.005,0.329,0.25,0.229,0.322,0.546,0.5,0.128,0.567,0.551,0.75,0.369,0.789,0.383,1,0.993,0.906,0."
    "144";

// One f3d picture of dir/fea.vtu from `eye` towards `focus`, `up` up.
bool render(const std::filesystem::path& dir, const std::string& name, const StressView& view,
            const fem::Vec3& eye, const fem::Vec3& focus, const fem::Vec3& up, bool edges) {
  std::vector<std::string> args = {"xvfb-run",
                                   "-a",
                                   "f3d",
                                   "--output=" + (dir / name).string(),
                                   "--resolution=900,560",
                                   "--scalars=" + view.field,
                                   "--bar",
                                   "--bg-color=0.96,0.96,0.96",
                                   std::string("--colormap=") + kViridis,
                                   fmt::format("--range=0,{:g}", std::max(view.scale_top_mpa, 1e-6)),
                                   "--camera-position=" + triple(eye),
                                   "--camera-focal-point=" + triple(focus),
                                   "--camera-view-up=" + triple(up)};
  if (edges) args.push_back("--edges");
  args.push_back((dir / "fea.vtu").string());
  return run_program(args) == 0 && std::filesystem::exists(dir / name);
}

// The two whole views (along +side and -side at `distance`) and the close-up of the hot spot, seen from
// `outward` (away from the part's axis) 60 mm off.
std::vector<StressPicture> render_views(const std::filesystem::path& dir, const StressView& view,
                                        const fem::Vec3& focus, const fem::Vec3& up, const fem::Vec3& side,
                                        double distance, const fem::Vec3& outward) {
  const std::string scale = fmt::format("{} on a scale of 0 to {:.3g} MPa (yellow: at or past the top)",
                                        view.field, view.scale_top_mpa);
  std::vector<StressPicture> made;
  const std::pair<const char*, double> sides[] = {{"stress_side_a.png", 1.0}, {"stress_side_b.png", -1.0}};
  for (const auto& [name, sign] : sides) {
    if (!render(dir, name, view, focus + sign * distance * side, focus, up, false))
      return made;  // not installed
    made.push_back(
        {name, fmt::format("the whole part seen from {} side, {}", sign > 0 ? "one" : "the other", scale)});
  }
  const fem::Vec3 eye = view.hot_spot + 60.0 * outward;
  if (render(dir, "stress_close_up.png", view, eye, view.hot_spot, up, true))
    made.push_back(
        {"stress_close_up.png",
         fmt::format("close-up of the hot spot at ({:.1f}, {:.1f}, {:.1f}) with the mesh's edges, {}",
                     view.hot_spot.x(), view.hot_spot.y(), view.hot_spot.z(), scale)});
  return made;
}

// The unit direction from the line through `centre` along `axis` to `x` (any normal to the axis if x is on
// it).
fem::Vec3 away_from_axis(const fem::Vec3& x, const fem::Vec3& centre, const fem::Vec3& axis) {
  fem::Vec3 r = x - centre;
  r -= r.dot(axis) * axis;
  return r.norm() > 1e-9 ? r.normalized() : axis.unitOrthogonal();
}

}  // namespace

std::vector<StressPicture> render_design_stress(const std::filesystem::path& dir, const DesignResult& design,
                                                const StressView& view) {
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
  // The close-up looks at the hot spot from outside the wall: away from the nearest centerline point.
  const auto nearest =
      std::min_element(cl.points.begin(), cl.points.end(), [&](const auto& a, const auto& b) {
        return (a - view.hot_spot).squaredNorm() < (b - view.hot_spot).squaredNorm();
      });
  return render_views(dir, view, focus, axis, side, 2.2 * (cl.points.back() - cl.points.front()).norm(),
                      away_from_axis(view.hot_spot, *nearest, axis));
}

std::vector<StressPicture> render_solid_stress(const std::filesystem::path& dir, const fem::TetMesh& mesh,
                                               const StressView& view) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : mesh.nodes) c += x;
  c /= static_cast<double>(mesh.nodes.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : mesh.nodes) cov += (x - c) * (x - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const double extent = 4.0 * std::sqrt(eig.eigenvalues()(2) / static_cast<double>(mesh.nodes.size()));
  const fem::Vec3 up = eig.eigenvectors().col(2);
  fem::Vec3 side = view.hot_spot - c;
  side -= side.dot(up) * up;
  if (side.norm() < 1e-9) side = eig.eigenvectors().col(1);
  return render_views(dir, view, c, up, side.normalized(), 2.2 * std::max(extent, 1.0),
                      away_from_axis(view.hot_spot, c, up));
}

}  // namespace orthocast::optimize
