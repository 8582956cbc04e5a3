#include "optimize/load_case/search_patch.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "geometry/level_set_cut.hpp"

namespace orthocast::optimize {

namespace {

SearchPatch patch_of_radius(const geometry::SurfacePattern& pattern, const geometry::Centerline& centerline,
                            const std::array<geometry::Plane, 2>& rims, const DesignConfig& config,
                            double radius_mm) {
  if (config.load.holes <= 0)
    throw std::invalid_argument(
        "a search patch needs a local load (load.holes > 0); with all holes loaded "
        "analyse the whole cast");
  const std::vector<int> loaded = loaded_hole_indices(pattern.holes, centerline, config);
  if (loaded.empty()) throw std::invalid_argument("the design has no holes to load");
  SearchPatch patch;
  patch.radius_mm = radius_mm;
  for (int h : loaded) patch.centre += pattern.holes[h].centre;
  patch.centre /= static_cast<double>(loaded.size());
  const geometry::Vec3 c = patch.centre;

  // No snapping beyond round-off (as the pattern's cuts): a vertex snapped onto the sphere where it grazes a
  // hole's edge would pinch the patch's boundary.
  const double snap = 1e-9 * geometry::mean_edge_length(pattern.with_holes);
  geometry::SurfaceMesh ball = geometry::cut_where_negative(
      pattern.with_holes, [&](const geometry::Vec3& x) { return radius_mm - (x - c).norm(); }, snap);
  // Only the piece round the loaded holes: a ball on a curved cast can also catch a far fold of it.
  int count = 0;
  const std::vector<int> component = geometry::triangle_components(ball, &count);
  if (count == 0) throw std::runtime_error("the search patch is empty");
  if (count > 1) {
    int nearest = 0;
    double nearest_mm = 1e300;
    for (std::size_t f = 0; f < ball.triangles.size(); ++f) {
      const double d = (ball.vertices[ball.triangles[f][0]] - c).norm();
      if (d < nearest_mm) nearest_mm = d, nearest = component[f];
    }
    std::vector<bool> keep(ball.triangles.size());
    for (std::size_t f = 0; f < keep.size(); ++f) keep[f] = component[f] == nearest;
    ball = geometry::extract_triangles(ball, keep);
  }
  patch.solid = geometry::build_solid(ball, config.solid, {rims[0], rims[1]});
  if (!patch.solid.report.valid())
    throw std::runtime_error("the search patch is not a clean solid (" +
                             std::to_string(patch.solid.report.self_intersections) + " self-intersections)");
  patch.load = paper_load_case(patch.solid, pattern.holes, centerline, config);

  // The cut's wall loop is the one reaching the sphere (a hole the sphere cuts joins it and is clamped
  // with it, as far from the load as the cut).
  const geometry::CastSolid& s = patch.solid;
  std::vector<double> loop_reach(s.loop_is_rim.size(), 0.0);
  for (std::size_t f = 0; f < s.mesh.triangles.size(); ++f) {
    if (s.face_kind[f] != geometry::SolidFace::wall || s.loop_is_rim[s.wall_loop[f]]) continue;
    for (int v : s.mesh.triangles[f])
      loop_reach[s.wall_loop[f]] = std::max(loop_reach[s.wall_loop[f]], (s.mesh.vertices[v] - c).norm());
  }
  for (std::size_t f = 0; f < s.mesh.triangles.size(); ++f) {
    if (s.face_kind[f] != geometry::SolidFace::wall || s.loop_is_rim[s.wall_loop[f]]) continue;
    if (loop_reach[s.wall_loop[f]] < radius_mm - snap) continue;
    patch.load.fixed_triangles.push_back(static_cast<int>(f));
    ++patch.cut_wall_triangles;
  }
  // A hole the cut runs through is clamped, not a hole any more.
  for (std::vector<int>& wall : patch.load.hole_walls)
    std::erase_if(wall, [&](int f) { return loop_reach[s.wall_loop[f]] >= radius_mm - snap; });
  if (patch.cut_wall_triangles == 0) throw std::runtime_error("the search patch has no cut wall");
  return patch;
}

}  // namespace

SearchPatch search_patch(const geometry::SurfacePattern& pattern, const geometry::Centerline& centerline,
                         const std::array<geometry::Plane, 2>& rims, const DesignConfig& config,
                         double radius_mm) {
  // A sphere through a hole's edge can still leave a boundary that touches itself; a sphere a little larger
  // misses that edge.
  const double step_mm = 0.37 * config.ventilation.hole_diameter_mm + 0.5;
  for (int attempt = 0;; ++attempt) {
    try {
      return patch_of_radius(pattern, centerline, rims, config, radius_mm + attempt * step_mm);
    } catch (const std::exception&) {
      if (attempt == 3) throw;
    }
  }
}

}  // namespace orthocast::optimize
