#include "optimize/load_case/shell_model.hpp"

#include "optimize/load_case/load_case_kind.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimize/load_case/paper_load_case.hpp"

namespace orthocast::optimize {
namespace {

// The loop whose points lie nearest the plane (mean distance), and that distance.
std::pair<int, double> loop_on(const std::vector<std::vector<int>>& loops, const geometry::SurfaceMesh& mesh,
                               const geometry::Plane& plane) {
  int best = -1;
  double best_mm = 1e300;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    double sum = 0;
    for (int v : loops[l]) sum += std::abs(plane.signed_distance(mesh.vertices[v]));
    const double mean = sum / static_cast<double>(loops[l].size());
    if (mean < best_mm) best_mm = mean, best = static_cast<int>(l);
  }
  return {best, best_mm};
}

// The surface moved `offset` along its vertex normals, the rims' normals kept in their planes; the largest
// offset up to `wanted` (halved at most four times) that flips no triangle (a crease sharper than the offset
// would fold it).
double offset_to_mid_surface(geometry::SurfaceMesh& surface, const std::vector<int>& rim_points,
                             const std::array<geometry::Plane, 2>& rim_planes, double wanted) {
  std::vector<geometry::Vec3> normals = geometry::vertex_normals(surface);
  for (int v : rim_points) {
    const geometry::Plane& p = std::abs(rim_planes[0].signed_distance(surface.vertices[v])) <
                                       std::abs(rim_planes[1].signed_distance(surface.vertices[v]))
                                   ? rim_planes[0]
                                   : rim_planes[1];
    geometry::Vec3 n = normals[v] - normals[v].dot(p.normal) * p.normal;
    if (n.norm() > 1e-9) normals[v] = n.normalized();
  }
  const std::vector<geometry::Vec3> original = surface.vertices;
  auto face_normal = [](const std::vector<geometry::Vec3>& x, const geometry::Triangle& t) {
    return geometry::Vec3((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]));
  };
  double offset = wanted;
  for (int attempt = 0; attempt < 5; ++attempt, offset *= 0.5) {
    for (std::size_t v = 0; v < original.size(); ++v) surface.vertices[v] = original[v] + offset * normals[v];
    bool flipped = false;
    for (const geometry::Triangle& t : surface.triangles)
      if (const geometry::Vec3 before = face_normal(original, t);
          before.squaredNorm() > 0 && face_normal(surface.vertices, t).dot(before) <= 0) {
        flipped = true;
        break;
      }
    if (!flipped) return offset;
  }
  surface.vertices = original;
  return 0;
}

}  // namespace

bool shell_holds(const LoadCaseParams& c) { return c.kind->loads() == LoadedPart::rims; }

ShellSearchModel shell_search_model(const geometry::SurfaceMesh& fea_surface, const geometry::Centerline& centerline,
                                    const geometry::EndPlanes& ends, const DesignConfig& config) {
  std::vector<LoadCaseParams> rim_cases;
  for (const LoadCaseParams& c : design_load_cases(config))
    if (shell_holds(c)) rim_cases.push_back(c);
  if (rim_cases.empty())
    throw std::invalid_argument("the config has no case on the rims (" + load_case_kind_list(LoadedPart::rims) +
                                ") for the shell model");

  const CastFrame frame = cast_frame(centerline, ends, config);
  geometry::SurfaceMesh surface = fea_surface;
  const std::vector<std::vector<int>> loops = geometry::boundary_loops(surface);
  const auto [proximal, proximal_mm] = loop_on(loops, surface, frame.proximal);
  const auto [distal, distal_mm] = loop_on(loops, surface, frame.distal);
  // A rim lies on its end plane (the fine clip's cut); 0.1 mm allows for the remesh's rounding.
  if (proximal < 0 || distal < 0 || proximal == distal || proximal_mm > 0.1 || distal_mm > 0.1)
    throw std::runtime_error("the fea surface has no boundary loop on each end plane for the shell model");

  ShellSearchModel model;
  std::vector<int> rim_points = loops[proximal];
  rim_points.insert(rim_points.end(), loops[distal].begin(), loops[distal].end());
  model.offset_mm = offset_to_mid_surface(surface, rim_points, {frame.proximal, frame.distal},
                                          0.5 * config.solid.thickness_mm);
  model.mesh.points = std::move(surface.vertices);
  model.mesh.triangles = std::move(surface.triangles);
  model.mesh.thickness_mm = config.solid.thickness_mm;
  model.proximal_loop = loops[proximal];
  const std::vector<int>& d = loops[distal];
  for (std::size_t i = 0; i < d.size(); ++i) model.distal_edges.push_back({d[i], d[(i + 1) % d.size()]});
  model.options.material = config.material;
  model.options.exclude_near_supports_mm = config.fea.support_band_mm(config.solid.thickness_mm);

  for (const LoadCaseParams& c : rim_cases) {
    fem::ShellLoadCase& out = model.cases.emplace_back();
    out.name = c.name;
    out.kind = c.kind_name();
    out.clamped_points = model.proximal_loop;
    fem::ShellEdgeLoad load;
    load.edges = model.distal_edges;
    load.axis = frame.axis;
    const DistalLoad applied = c.kind->distal_load(c, frame).value();
    load.force_n = applied.force_n;
    load.torque_nmm = applied.torque_nmm;
    out.edge_loads = {load};
  }
  return model;
}

}  // namespace orthocast::optimize
