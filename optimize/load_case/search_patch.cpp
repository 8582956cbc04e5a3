#include "optimize/load_case/search_patch.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "geometry/level_set_cut.hpp"

namespace orthocast::optimize {

namespace {

SearchPatch patch_of_radius(const geometry::SurfacePattern& pattern, const geometry::Centerline& centerline,
                            const std::array<geometry::Plane, 2>& rims, const DesignConfig& config,
                            double radius_mm) {
  const std::vector<int> loaded = loaded_hole_indices(pattern.holes, centerline, config);
  if (loaded.empty()) throw std::invalid_argument("the design has no holes to load");
  SearchPatch patch;
  patch.radius_mm = radius_mm;
  double loaded_radius_mm = 0;  // the largest loaded hole's
  for (int h : loaded) {
    patch.centres.push_back(pattern.holes[h].centre);
    loaded_radius_mm = std::max(loaded_radius_mm, pattern.holes[h].radius_mm);
  }
  const auto distance = [&](const geometry::Vec3& x) {  // to the nearest loaded hole
    double d = std::numeric_limits<double>::infinity();
    for (const geometry::Vec3& c : patch.centres) d = std::min(d, (x - c).norm());
    return d;
  };

  // Vertices within a tenth of an edge of the sphere are cut through: no near-duplicate points on the cut
  // for TetGen. (Where that pinches the boundary at a hole's edge, search_patch tries a larger sphere.)
  const double snap = 0.1 * geometry::mean_edge_length(pattern.with_holes);
  geometry::SurfaceMesh ball = geometry::cut_where_negative(
      pattern.with_holes, [&](const geometry::Vec3& x) { return radius_mm - distance(x); }, snap);
  // Only the pieces round the loaded holes: a ball on a curved cast can also catch a far fold of it.
  int count = 0;
  const std::vector<int> component = geometry::triangle_components(ball, &count);
  if (count == 0) throw std::runtime_error("the search patch is empty");
  if (count > 1) {
    const double near_mm = loaded_radius_mm + config.load.ring_mm + 1.0;
    std::vector<bool> loaded_component(count, false);
    for (std::size_t f = 0; f < ball.triangles.size(); ++f)
      if (distance(ball.vertices[ball.triangles[f][0]]) < near_mm) loaded_component[component[f]] = true;
    std::vector<bool> keep(ball.triangles.size());
    for (std::size_t f = 0; f < keep.size(); ++f) keep[f] = loaded_component[component[f]];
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
      loop_reach[s.wall_loop[f]] = std::max(loop_reach[s.wall_loop[f]], distance(s.mesh.vertices[v]));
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
  if (config.load.holes <= 0)
    throw std::invalid_argument(
        "a search patch needs a local load (load.holes > 0); with all holes loaded "
        "analyse the whole cast");
  // A sphere through a hole's edge can still leave a boundary that touches itself; a sphere a little larger
  // misses that edge.
  double largest_radius_mm = 0;
  for (const geometry::Hole& h : pattern.holes) largest_radius_mm = std::max(largest_radius_mm, h.radius_mm);
  const double step_mm = 0.74 * largest_radius_mm + 0.5;
  for (int attempt = 0;; ++attempt) {
    try {
      return patch_of_radius(pattern, centerline, rims, config, radius_mm + attempt * step_mm);
    } catch (const std::exception&) {
      if (attempt == 3) throw;
    }
  }
}

}  // namespace orthocast::optimize
