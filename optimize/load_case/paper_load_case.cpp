#include "optimize/load_case/paper_load_case.hpp"

#include "optimize/load_case/load_case_kind.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace orthocast::optimize {

std::vector<int> loaded_hole_indices(const std::vector<geometry::Hole>& holes, const geometry::Centerline& cl,
                                     const DesignConfig& config) {
  return loaded_hole_indices(holes, cl, config, config.load);
}

std::vector<int> loaded_hole_indices(const std::vector<geometry::Hole>& holes, const geometry::Centerline& cl,
                                     const DesignConfig& config, const LoadParams& load) {
  std::vector<int> order(holes.size());
  for (std::size_t i = 0; i < holes.size(); ++i) order[i] = static_cast<int>(i);
  if (load.holes > 0) {
    const geometry::Vec3 centre = load.center ? geometry::Vec3(*load.center * config.unit_scale_to_mm())
                                      : cl.points[cl.points.size() / 2];
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return (holes[a].centre - centre).norm() < (holes[b].centre - centre).norm();
    });
    order.resize(std::min<std::size_t>(order.size(), load.holes));
  }
  return order;
}

namespace {

// Per hole, its wall's triangles: the walls of the boundary loop that is the hole's rim (geometry::hole_of_loops
// on the loop's points on the inner shell, the skin the holes were cut from).
std::vector<std::vector<int>> hole_walls(const geometry::CastSolid& fea, const std::vector<geometry::Hole>& holes) {
  std::vector<bool> on_skin(fea.mesh.vertices.size(), false);
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f)
    if (fea.face_kind[f] == geometry::SolidFace::inner)
      for (int v : fea.mesh.triangles[f]) on_skin[v] = true;
  std::vector<std::vector<geometry::Vec3>> loop_points(fea.loop_is_rim.size());
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f) {
    const int loop = fea.wall_loop[f];
    if (fea.face_kind[f] != geometry::SolidFace::wall || loop < 0 || fea.loop_is_rim[loop]) continue;
    for (int v : fea.mesh.triangles[f])
      if (on_skin[v]) loop_points[loop].push_back(fea.mesh.vertices[v]);
  }
  const std::vector<int> hole_of = geometry::hole_of_loops(loop_points, holes);
  std::vector<std::vector<int>> walls(holes.size());
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f) {
    const int loop = fea.wall_loop[f];
    if (fea.face_kind[f] == geometry::SolidFace::wall && loop >= 0 && hole_of[loop] >= 0)
      walls[hole_of[loop]].push_back(static_cast<int>(f));
  }
  return walls;
}

}  // namespace

PaperLoadCase paper_load_case(const geometry::CastSolid& fea, const std::vector<geometry::Hole>& holes,
                              const geometry::Centerline& cl, const DesignConfig& config) {
  return paper_load_case(fea, holes, cl, config, config.load);
}

PaperLoadCase paper_load_case(const geometry::CastSolid& fea, const std::vector<geometry::Hole>& holes,
                              const geometry::Centerline& cl, const DesignConfig& config,
                              const LoadParams& load) {
  PaperLoadCase lc;
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f)
    if (fea.face_kind[f] == geometry::SolidFace::wall && fea.loop_is_rim[fea.wall_loop[f]])
      lc.fixed_triangles.push_back(static_cast<int>(f));
  const std::vector<int> order = loaded_hole_indices(holes, cl, config, load);
  lc.loaded_holes = order;
  // The loaded area: on the outer shell, within ring_mm of each loaded hole's edge (fem::PressureRing;
  // exact whatever the mesh). Candidates: outer faces that reach into a ring.
  const double depth = config.solid.thickness_mm + 1.0;
  for (int h : order) {
    fem::PressureRing ring;
    ring.centre = holes[h].centre;
    ring.axis = holes[h].normal.normalized();
    ring.inner_radius_mm = holes[h].radius_mm;  // from the designed edge, where the fea model's facets fall short of it
    ring.outer_radius_mm = holes[h].radius_mm + load.ring_mm;
    ring.along_min_mm = -0.5, ring.along_max_mm = depth;
    if (holes[h].feature >= 0) ring.label = "hole feature " + std::to_string(holes[h].feature);
    lc.rings.push_back(ring);
  }
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f) {
    if (fea.face_kind[f] != geometry::SolidFace::outer) continue;
    const auto& t = fea.mesh.triangles[f];
    const geometry::Vec3 &a = fea.mesh.vertices[t[0]], &b = fea.mesh.vertices[t[1]],
                         &c = fea.mesh.vertices[t[2]];
    const geometry::Vec3 centroid = (a + b + c) / 3.0;
    const double size = std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
    for (const fem::PressureRing& ring : lc.rings) {
      const geometry::Vec3 d = centroid - ring.centre;
      const double along = d.dot(ring.axis);
      if (along < ring.along_min_mm - size || along > ring.along_max_mm + size) continue;
      if ((d - along * ring.axis).norm() <= ring.outer_radius_mm + size) {
        lc.pressure_triangles.push_back(static_cast<int>(f));
        lc.loaded_area_mm2 += fem::area_inside_rings(a, b, c, lc.rings);
        break;
      }
    }
  }
  lc.total_force_n = load.pressure_mpa * lc.loaded_area_mm2;
  lc.hole_walls = hole_walls(fea, holes);
  return lc;
}

void require_rim_walls(const RimLoads& rims, const std::string& case_name) {
  if (rims.proximal_triangles.empty() || rims.distal_triangles.empty())
    throw std::invalid_argument("load case '" + case_name + "': the fea model has no " +
                                (rims.proximal_triangles.empty() ? "proximal" : "distal") +
                                " rim wall to load; check the clip planes");
}

CastFrame cast_frame(const geometry::Centerline& cl, const geometry::EndPlanes& ends, const DesignConfig& config) {
  CastFrame frame;
  // The end plane at the proximal clip plane (the fine clip orders its ends by the centerline's direction,
  // not by the clip planes').
  geometry::Plane clip = config.clip[config.proximal_rim];
  clip.point *= config.unit_scale_to_mm();
  const bool first_is_proximal =
      std::abs(clip.signed_distance(ends.first.point)) <= std::abs(clip.signed_distance(ends.second.point));
  frame.proximal = first_is_proximal ? ends.first : ends.second;
  frame.distal = first_is_proximal ? ends.second : ends.first;
  frame.axis = -frame.distal.normal.normalized();  // the end planes' normals point into the tube
  if (config.marker && !cl.points.empty()) {
    const geometry::Vec3 marker = *config.marker * config.unit_scale_to_mm();
    geometry::Vec3 foot = cl.points.front();
    for (const geometry::Vec3& p : cl.points)
      if ((p - marker).squaredNorm() < (foot - marker).squaredNorm()) foot = p;
    const geometry::Vec3 d = marker - foot;
    const geometry::Vec3 across = d - d.dot(frame.axis) * frame.axis;
    if (across.norm() > 1e-9) frame.toward_marker = across.normalized();
  }
  return frame;
}

RimLoads rim_loads(const geometry::CastSolid& fea, const geometry::Centerline& cl, const geometry::EndPlanes& ends,
                   const DesignConfig& config) {
  RimLoads rims;
  static_cast<CastFrame&>(rims) = cast_frame(cl, ends, config);
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f) {
    if (fea.face_kind[f] != geometry::SolidFace::wall || !fea.loop_is_rim[fea.wall_loop[f]]) continue;
    const auto& t = fea.mesh.triangles[f];
    const geometry::Vec3 c = (fea.mesh.vertices[t[0]] + fea.mesh.vertices[t[1]] + fea.mesh.vertices[t[2]]) / 3.0;
    (std::abs(rims.proximal.signed_distance(c)) < std::abs(rims.distal.signed_distance(c))
         ? rims.proximal_triangles
         : rims.distal_triangles)
        .push_back(static_cast<int>(f));
  }
  return rims;
}

std::vector<DesignLoadCase> design_load_case_set(const geometry::CastSolid& fea,
                                                 const std::vector<geometry::Hole>& holes,
                                                 const geometry::Centerline& cl, const DesignConfig& config) {
  std::vector<DesignLoadCase> set;
  for (const LoadCaseParams& c : design_load_cases(config)) {
    DesignLoadCase& d = set.emplace_back();
    d.params = c;
    if (c.loads_hole_rings()) d.holes = paper_load_case(fea, holes, cl, config, c.pressure);
  }
  return set;
}

fem::AnalysisSpec design_cases_spec(const DesignConfig& config, const std::vector<DesignLoadCase>& cases,
                                    const RimLoads& rims, const PaperLoadCase& base,
                                    const std::vector<geometry::Hole>& holes) {
  // Mesh sizes at every hole case's loaded holes: the base case's spec with their union.
  PaperLoadCase loaded = base;
  DesignConfig sizes = config;  // the refinement balls reach past the widest ring
  for (const DesignLoadCase& c : cases) {
    if (!c.params.loads_hole_rings()) continue;
    sizes.load.ring_mm = std::max(sizes.load.ring_mm, c.params.pressure.ring_mm);
    for (int h : c.holes.loaded_holes)
      if (std::find(loaded.loaded_holes.begin(), loaded.loaded_holes.end(), h) == loaded.loaded_holes.end())
        loaded.loaded_holes.push_back(h);
  }
  fem::AnalysisSpec spec = paper_analysis_spec(sizes, loaded, holes);
  spec.cases.clear();
  for (const DesignLoadCase& c : cases) {
    fem::LoadCaseSpec& out = spec.cases.emplace_back();
    out.name = c.params.name;
    out.kind = c.params.kind_name();
    c.params.kind->build(c, rims, out);
  }
  return spec;
}

fem::AnalysisSpec paper_analysis_spec(const DesignConfig& config, const PaperLoadCase& load,
                                      const std::vector<geometry::Hole>& holes) {
  fem::AnalysisSpec spec;
  spec.material = config.material;
  spec.mesh.max_edge_mm = config.fea.max_edge_mm;
  spec.mesh.keep_surface = !config.fea.refine_surface;
  spec.safety_factor_basis = config.fea.safety_factor_basis;
  spec.stress_average_radius_mm = config.fea.stress_average_radius_mm;
  spec.exclude_near_supports_mm = config.fea.support_band_mm(config.solid.thickness_mm);
  const fem::Selector fixed = fem::triangle_selector(load.fixed_triangles, "fixed rims");
  const fem::Selector loaded = fem::triangle_selector(load.pressure_triangles, "hole rings");
  fem::LoadCaseSpec& paper = spec.cases.emplace_back();
  paper.name = "paper";
  paper.kind = default_load_case_kind().name();
  paper.fixed = {fixed};
  paper.pressure = {{config.load.pressure_mpa, loaded, load.rings}};
  if (config.fea.hole_edge_mm > 0) {
    // A ball around each loaded hole reaching past its ring: the peak stress sits at the hole's edge.
    fem::Selector near_holes;
    near_holes.kind = fem::Selector::Kind::any;
    near_holes.label = "loaded hole edges";
    for (int h : load.loaded_holes) {
      fem::Selector ball;
      ball.kind = fem::Selector::Kind::sphere;
      ball.point = holes[h].centre;
      ball.radius_mm = holes[h].radius_mm + config.load.ring_mm + 1.0;
      near_holes.any.push_back(ball);
    }
    if (!near_holes.any.empty()) spec.local_size = {{near_holes, config.fea.hole_edge_mm}};
  }
  if (config.fea.refine_surface && config.fea.round_holes)
    for (std::size_t h = 0; h < holes.size() && h < load.hole_walls.size(); ++h) {
      if (load.hole_walls[h].empty()) continue;
      fem::RoundHole round;
      round.centre = holes[h].centre;
      round.axis = holes[h].normal;
      round.radius_mm = holes[h].radius_mm;
      round.wall.kind = fem::Selector::Kind::triangles;
      round.wall.triangles = load.hole_walls[h];
      round.wall.label = "wall of hole " + std::to_string(h);
      spec.round_holes.push_back(std::move(round));
    }
  return spec;
}

}  // namespace orthocast::optimize
