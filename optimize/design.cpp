#include "optimize/design.hpp"

#include "geometry/flare.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/remesh.hpp"
#include "optimize/analysis.hpp"
#include "optimize/config_json.hpp"

#include <chrono>
#include <sstream>
#include <stdexcept>

namespace orthocast::optimize {
namespace {

// import, raw clip, centerline, fine clip, flare, remesh, [surface pattern], solid, [fea model, reference solid]
int stage_count(const DesignConfig& c) { return c.marker && (c.ventilation.enabled || c.gap.enabled) ? 10 : 7; }

class StageClock {
 public:
  StageClock(DesignResult& result, const DesignObserver& observer, int count)
      : result_(result), observer_(observer), count_(count) {}
  template <class F>
  auto run(const char* name, F&& body) {
    if (observer_.on_stage) observer_.on_stage(name, ++index_, count_);
    const auto start = std::chrono::steady_clock::now();
    auto value = body();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result_.timings.push_back({name, s});
    result_.total_seconds += s;
    return value;
  }
  void skip_to(int index) { index_ = index; }

 private:
  DesignResult& result_;
  const DesignObserver& observer_;
  int count_;
  int index_ = 0;
};

geometry::Plane scaled(const geometry::Plane& p, double scale) { return {p.point * scale, p.normal}; }

// Rings of outer-shell triangles around the loaded holes: centroid within r + ring_mm of the hole axis and
// within a thickness of the hole centre along it; the end-rim walls are fixed.
PaperLoadCase paper_load_case(const DesignResult& r, const DesignConfig& config) {
  PaperLoadCase lc;
  const geometry::CastSolid& fea = r.fea_model;
  const auto& holes = r.pattern->holes;
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f)
    if (fea.face_kind[f] == geometry::SolidFace::wall && fea.loop_is_rim[fea.wall_loop[f]])
      lc.fixed_triangles.push_back(static_cast<int>(f));
  std::vector<int> order(holes.size());
  for (std::size_t i = 0; i < holes.size(); ++i) order[i] = static_cast<int>(i);
  if (config.load.holes > 0) {
    const auto& cl = r.fine_clip.centerline;
    const geometry::Vec3 centre = config.load.center ? geometry::Vec3(*config.load.center * config.unit_scale_to_mm())
                                                     : cl.points[cl.points.size() / 2];
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return (holes[a].centre - centre).norm() < (holes[b].centre - centre).norm();
    });
    order.resize(std::min<std::size_t>(order.size(), config.load.holes));
  }
  lc.loaded_holes = order;
  const double reach = 0.5 * config.ventilation.hole_diameter_mm + config.load.ring_mm;
  const double depth = config.solid.thickness_mm + 1.0;
  for (std::size_t f = 0; f < fea.mesh.triangles.size(); ++f) {
    if (fea.face_kind[f] != geometry::SolidFace::outer) continue;
    const auto& t = fea.mesh.triangles[f];
    const geometry::Vec3 c = (fea.mesh.vertices[t[0]] + fea.mesh.vertices[t[1]] + fea.mesh.vertices[t[2]]) / 3.0;
    for (int h : order) {
      const geometry::Vec3 d = c - holes[h].centre;
      const double along = d.dot(holes[h].normal);
      if (along < -0.5 || along > depth) continue;
      if ((d - along * holes[h].normal).norm() <= reach) {
        lc.pressure_triangles.push_back(static_cast<int>(f));
        lc.loaded_area_mm2 += 0.5 * (fea.mesh.vertices[t[1]] - fea.mesh.vertices[t[0]])
                                        .cross(fea.mesh.vertices[t[2]] - fea.mesh.vertices[t[0]])
                                        .norm();
        break;
      }
    }
  }
  lc.total_force_n = config.load.pressure_mpa * lc.loaded_area_mm2;
  return lc;
}

void design_after_import(const geometry::SurfaceMesh& scan, const DesignConfig& config, const DesignObserver& observer,
                         DesignResult& r, StageClock& clock) {
  const double scale = config.unit_scale_to_mm();
  r.raw_clip = clock.run("raw clip", [&] {
    return geometry::clip_tube(scan, scaled(config.clip[0], scale), scaled(config.clip[1], scale));
  });
  r.centerline = clock.run("centerline", [&] {
    return geometry::compute_centerline(r.raw_clip.mesh, config.centerline, observer.on_progress);
  });
  r.fine_clip = clock.run("fine clip", [&] {
    return geometry::fine_clip(scan, r.raw_clip, r.centerline, config.fine_clip);
  });
  r.flared = clock.run("flare", [&] {
    return geometry::flare_ends(r.fine_clip.tube.mesh, r.fine_clip.centerline, r.fine_clip.ends, config.flare);
  });
  r.remeshed = clock.run("remesh", [&] { return geometry::remesh_isotropic(r.flared, config.remesh, observer.on_progress); });
}

// The stages that depend on the pattern, thickness and load parameters: all the optimizer varies.
void design_pattern_and_solids(const DesignConfig& config, DesignResult& r, StageClock& clock) {
  const std::vector<geometry::Plane> rims = {r.fine_clip.ends.first, r.fine_clip.ends.second};
  if (config.marker && (config.ventilation.enabled || config.gap.enabled)) {
    r.pattern = clock.run("surface pattern", [&] {
      geometry::PatternParams p;
      p.marker = *config.marker * config.unit_scale_to_mm();
      p.margin_mm = config.margin_mm;
      p.ventilation = config.ventilation;
      p.gap = config.gap;
      geometry::SurfacePattern pattern =
          geometry::make_surface_pattern(r.remeshed, r.fine_clip.centerline, {rims[0], rims[1]}, p);
      // The booleans leave small triangles where the cut passes close to vertices; a short remesh evens
      // them out (hole and gap edges stay on their cut curves), so the offset does not fold there.
      geometry::RemeshParams clean = config.remesh;
      clean.iterations = 2;
      pattern.with_holes = geometry::remesh_isotropic(pattern.with_holes, clean);
      pattern.with_holes_and_gap = geometry::remesh_isotropic(pattern.with_holes_and_gap, clean);
      return pattern;
    });
  }
  r.solid = clock.run("solid", [&] {
    return geometry::build_solid(r.pattern ? r.pattern->with_holes_and_gap : r.remeshed, config.solid, rims);
  });
  r.fea_model = r.pattern ? clock.run("fea model", [&] { return geometry::build_solid(r.pattern->with_holes, config.solid, rims); })
                          : r.solid;
  r.mass_g = r.solid.report.volume_mm3 * config.material.density_g_cm3 / 1000.0;  // mm³ · g/cm³ · (1 cm³ / 1000 mm³)
  if (r.pattern) {
    // The same cast without holes or gap: the reference for the volume the pattern removes.
    r.unpatterned_volume_mm3 =
        clock.run("reference solid", [&] { return geometry::solid_volume(r.remeshed, config.solid, rims); });
    r.load = paper_load_case(r, config);
  } else {
    r.unpatterned_volume_mm3 = r.solid.report.volume_mm3;
  }
  r.solid_mass_g = r.unpatterned_volume_mm3 * config.material.density_g_cm3 / 1000.0;
}

nlohmann::json to_json(const geometry::SolidReport& s) {
  return {{"closed", s.closed},
          {"manifold", s.manifold},
          {"outward_oriented", s.outward},
          {"self_intersections", s.self_intersections},
          {"components", s.components},
          {"genus", s.genus},
          {"vertices", s.vertices},
          {"triangles", s.triangles},
          {"volume_mm3", s.volume_mm3},
          {"surface_area_mm2", s.surface_area_mm2}};
}

}  // namespace

void require_valid_solid(const DesignResult& r) {
  for (const geometry::CastSolid* solid : {&r.solid, &r.fea_model}) {
    const geometry::SolidReport& s = solid->report;
    if (!s.closed || !s.manifold)
      throw std::runtime_error("the cast solid is not a closed 2-manifold (internal error); please report it with the scan");
    if (s.self_intersections > 0) {
      std::ostringstream msg;
      msg << "the cast solid self-intersects (" << s.self_intersections
          << " triangle pairs): the offset folds in a concave region; try a smaller solid.step_mm, more "
             "solid.smoothing_iterations or a larger remesh.target_edge_mm";
      throw std::runtime_error(msg.str());
    }
  }
}

DesignResult prepare_design(const geometry::ImportedScan& scan, const DesignConfig& config, const DesignObserver& observer) {
  DesignResult r;
  r.input = scan.stats;
  StageClock clock(r, observer, stage_count(config));
  clock.skip_to(1);
  design_after_import(scan.mesh, config, observer, r, clock);
  return r;
}

DesignResult complete_design(DesignResult r, const DesignConfig& config, const DesignObserver& observer) {
  StageClock clock(r, observer, stage_count(config));
  clock.skip_to(6);
  design_pattern_and_solids(config, r, clock);
  return r;
}

DesignResult run_design(const geometry::ImportedScan& scan, const DesignConfig& config, const DesignObserver& observer) {
  return complete_design(prepare_design(scan, config, observer), config, observer);
}

DesignResult run_design(const std::filesystem::path& scan_path, const DesignConfig& config,
                        const DesignOptions& options, const DesignObserver& observer) {
  DesignResult r;
  StageClock clock(r, observer, stage_count(config));
  geometry::ImportParams import;
  import.unit_scale_to_mm = config.unit_scale_to_mm();
  import.keep_largest_component = options.keep_largest_component;
  const geometry::ImportedScan scan = clock.run("import", [&] { return geometry::import_scan(scan_path, import); });
  r.input = scan.stats;
  design_after_import(scan.mesh, config, observer, r, clock);
  design_pattern_and_solids(config, r, clock);
  return r;
}

fem::AnalysisSpec paper_analysis_spec(const DesignConfig& config, const DesignResult& design) {
  fem::AnalysisSpec spec;
  spec.material = config.material;
  spec.mesh.max_edge_mm = config.fea.max_edge_mm;
  spec.mesh.keep_surface = !config.fea.refine_surface;
  spec.safety_factor_basis = config.fea.safety_factor_basis;
  spec.stress_average_radius_mm = config.fea.stress_average_radius_mm;
  fem::Selector fixed;
  fixed.kind = fem::Selector::Kind::triangles;
  fixed.triangles = design.load.fixed_triangles;
  fixed.label = "fixed rims";
  spec.fixed = {fixed};
  fem::Selector loaded;
  loaded.kind = fem::Selector::Kind::triangles;
  loaded.triangles = design.load.pressure_triangles;
  loaded.label = "hole rings";
  spec.pressure = {{config.load.pressure_mpa, loaded}};
  if (config.fea.hole_edge_mm > 0 && design.pattern) {
    // A ball around each loaded hole reaching past its ring: the peak stress sits at the hole's edge.
    fem::Selector near_holes;
    near_holes.kind = fem::Selector::Kind::any;
    near_holes.label = "loaded hole edges";
    for (int h : design.load.loaded_holes) {
      fem::Selector ball;
      ball.kind = fem::Selector::Kind::sphere;
      ball.point = design.pattern->holes[h].centre;
      ball.radius_mm = 0.5 * config.ventilation.hole_diameter_mm + config.load.ring_mm + 1.0;
      near_holes.any.push_back(ball);
    }
    if (!near_holes.any.empty()) spec.local_size = {{near_holes, config.fea.hole_edge_mm}};
  }
  return spec;
}

std::string paper_loads_json(const DesignConfig& config, const DesignResult& r) {
  return analysis_spec_json(paper_analysis_spec(config, r));
}

std::string design_report_json(const std::filesystem::path& scan, const DesignConfig& config, const DesignResult& r) {
  nlohmann::json j;
  j["orthocast"] = {{"version", "0.1.0"}, {"output", "design"}};
  j["units"] = {{"length", "mm"}, {"area", "mm2"}, {"volume", "mm3"}, {"mass", "g"}, {"time", "s"},
                {"density", "g/cm3"}, {"stress", "MPa"}};
  j["config"] = to_json(config);
  const geometry::ImportStats& in = r.input;
  j["input"] = {{"file", scan.string()},
                {"format", in.format},
                {"file_polygons", in.file_polygons},
                {"triangles", in.triangles},
                {"vertices", in.vertices},
                {"components_found", in.components_found},
                {"triangles_dropped_degenerate", in.triangles_dropped_degenerate},
                {"triangles_dropped_components", in.triangles_dropped_components},
                {"orientation_repaired", in.orientation_repaired},
                {"orientation_flipped_outward", in.orientation_flipped_outward},
                {"boundary_loops", in.boundary_loops},
                {"mean_edge_mm", in.mean_edge_mm},
                {"bbox_min_mm", to_json(in.bbox.min)},
                {"bbox_max_mm", to_json(in.bbox.max)}};
  j["raw_clip"] = {{"triangles", r.raw_clip.mesh.triangles.size()},
                   {"components_found", r.raw_clip.components_found},
                   {"boundary_loops", r.raw_clip.boundary_loops}};
  const geometry::Centerline& cl = r.fine_clip.centerline;
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < cl.points.size(); ++i)
    points.push_back({cl.points[i].x(), cl.points[i].y(), cl.points[i].z(), cl.radius_mm[i]});
  j["centerline"] = {{"length_mm", cl.length_mm},
                     {"raw_length_mm", r.centerline.length_mm},
                     {"trimmed_mm", {r.fine_clip.trimmed_mm[0], r.fine_clip.trimmed_mm[1]}},
                     {"spacing_mm", config.centerline.spacing_mm},
                     {"voronoi_vertices", cl.voronoi_vertices},
                     {"points_format", "[x, y, z, radius] mm"},
                     {"points", points}};
  j["ends"] = nlohmann::json::array({to_json(r.fine_clip.ends.first), to_json(r.fine_clip.ends.second)});
  j["fine_clip"] = {{"triangles", r.fine_clip.tube.mesh.triangles.size()},
                    {"components_found", r.fine_clip.tube.components_found},
                    {"boundary_loops", r.fine_clip.tube.boundary_loops}};
  j["remesh"] = {{"triangles", r.remeshed.triangles.size()}, {"mean_edge_mm", geometry::mean_edge_length(r.remeshed)}};
  nlohmann::json solid = to_json(r.solid.report);
  solid["thickness_mm"] = config.solid.thickness_mm;
  solid["offset_steps"] = r.solid.steps;
  solid["measured_thickness_mm"] = {{"min", r.solid.thickness_min_mm},
                                    {"mean", r.solid.thickness_mean_mm},
                                    {"max", r.solid.thickness_max_mm},
                                    {"note", "distance from each outer-shell vertex to the inner shell"}};
  solid["mass_g"] = r.mass_g;
  solid["mass_without_pattern_g"] = r.solid_mass_g;
  solid["material"] = config.material.name;
  j["solid"] = solid;
  j["fea_model"] = to_json(r.fea_model.report);
  if (r.pattern) {
    const geometry::SurfacePattern& p = *r.pattern;
    const double d = config.ventilation.hole_diameter_mm;
    nlohmann::json centres = nlohmann::json::array();
    for (const auto& h : p.holes) centres.push_back(to_json(h.centre));
    const double hole_area = static_cast<double>(p.holes.size()) * M_PI * d * d / 4.0;
    const double removed_by_holes = r.unpatterned_volume_mm3 - r.fea_model.report.volume_mm3;
    j["holes"] = {{"count", p.holes.size()},
                  {"dropped", p.holes_dropped},
                  {"dropped_reason", "closer than min_ligament_mm to an end rim, the gap or another hole"},
                  {"diameter_mm", d},
                  {"rows", p.layout.rows.size()},
                  {"holes_per_row", config.ventilation.holes_per_row},
                  {"beta_deg", p.layout.beta_deg},
                  {"effective_length_mm", p.layout.effective_length_mm},
                  {"open_area_fraction", hole_area / geometry::surface_area(r.remeshed)},
                  {"removed_volume_mm3", removed_by_holes},
                  {"nominal_removed_volume_mm3", hole_area * config.solid.thickness_mm},
                  {"centers", centres}};
    nlohmann::json path = nlohmann::json::array();
    for (const auto& q : p.gap.path) path.push_back(to_json(q));
    if (config.gap.enabled)
      j["gap"] = {{"width_mm", config.gap.width_mm}, {"length_mm", p.gap.length_mm}, {"path", path}};
    j["load"] = {{"file", "loads.json"},
                 {"pressure_mpa", config.load.pressure_mpa},
                 {"ring_mm", config.load.ring_mm},
                 {"holes_loaded", r.load.loaded_holes.size()},
                 {"loaded_area_mm2", r.load.loaded_area_mm2},
                 {"total_force_n", r.load.total_force_n},
                 {"fixed_triangles", r.load.fixed_triangles.size()}};
  } else {
    j["holes"] = {{"count", 0}, {"note", "no \"marker\" in the config: no ventilation holes or gap"}};
  }
  nlohmann::json timings;
  for (const StageTiming& t : r.timings) timings[t.stage] = t.seconds;
  timings["total"] = r.total_seconds;
  j["timings_s"] = timings;
  return j.dump(2);
}

void write_design_outputs(const std::filesystem::path& outdir, const std::filesystem::path& scan,
                          const DesignConfig& config, const DesignResult& r, bool keep_stages) {
  require_valid_solid(r);
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + outdir.string() + "': " + ec.message());
  if (keep_stages) {
    geometry::write_stl(outdir / "raw_clip.stl", r.raw_clip.mesh);
    geometry::write_stl(outdir / "fine_clip.stl", r.fine_clip.tube.mesh);
    geometry::write_stl(outdir / "flared.stl", r.flared);
    geometry::write_stl(outdir / "remeshed.stl", r.remeshed);
    geometry::write_polyline_vtk(outdir / "centerline.vtk", r.fine_clip.centerline.points, "radius_mm",
                                 r.fine_clip.centerline.radius_mm);
  }
  if (keep_stages && r.pattern) {
    std::vector<std::vector<geometry::Vec3>> loops;
    std::vector<geometry::Vec3> alphas, centres;
    for (const auto& row : r.pattern->layout.rows) {
      loops.push_back(row.loop);
      if (!loops.back().empty()) loops.back().push_back(row.loop.front());
      alphas.push_back(row.alpha);
    }
    for (const auto& h : r.pattern->holes) centres.push_back(h.centre);
    geometry::write_polylines_vtk(outdir / "slice_loops.vtk", loops);
    geometry::write_points_vtk(outdir / "alpha_points.vtk", alphas);
    geometry::write_points_vtk(outdir / "hole_centres.vtk", centres);
    geometry::write_polylines_vtk(outdir / "gap_path.vtk", {r.pattern->gap.path});
    geometry::write_stl(outdir / "patterned_surface.stl", r.pattern->with_holes_and_gap);
  }
  geometry::write_stl(outdir / "cast.stl", r.solid.mesh);
  geometry::write_stl(outdir / "fea_model.stl", r.fea_model.mesh);
  if (r.pattern) {
    const std::string loads = paper_loads_json(config, r);
    geometry::write_file_atomic(outdir / "loads.json", [&](std::ostream& out) { out << loads << '\n'; });
  }
  const std::string report = design_report_json(scan, config, r);
  geometry::write_file_atomic(outdir / "design.json", [&](std::ostream& out) { out << report << '\n'; });
}

}  // namespace orthocast::optimize
