#include "optimize/pipeline/design_outputs.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include "geometry/mesh_io.hpp"
#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/analysis_spec.hpp"
#include "optimize/load_case/load_case_kind.hpp"

namespace orthocast::optimize {
namespace {

using nlohmann::json;

json solid_report_json(const geometry::SolidReport& s) {
  return {{"closed", s.closed},
          {"manifold", s.manifold},
          {"outward_oriented", s.outward},
          {"self_intersections", s.self_intersections},
          {"caps", s.caps},
          {"flat_caps", s.flat_caps},
          {"components", s.components},
          {"genus", s.genus},
          {"vertices", s.vertices},
          {"triangles", s.triangles},
          {"volume_mm3", s.volume_mm3},
          {"surface_area_mm2", s.surface_area_mm2}};
}

json repairs_json(const geometry::ScanRepairs& r) {
  return {{"points_merged", r.points_merged},
          {"triangles_dropped_degenerate", r.triangles_dropped_degenerate},
          {"vertices_split_non_manifold", r.vertices_split_non_manifold},
          {"triangles_flipped", r.triangles_flipped},
          {"needles_and_caps_removed", r.needles_and_caps_removed},
          {"islands_removed", r.islands_removed},
          {"island_triangles_removed", r.island_triangles_removed},
          {"holes_filled", r.holes_filled},
          {"largest_hole_filled_mm", r.largest_hole_filled_mm},
          {"holes_left_open", r.holes_left_open},
          {"orientation_flipped_outward", r.orientation_flipped_outward}};
}

json smoothing_json(const geometry::SmoothingStats& s) {
  return {{"method", "Taubin lambda|mu (0.5, -0.53)"},
          {"steps", s.steps},
          {"refined_to_edge_mm", s.refined_to_edge_mm},
          {"moved_max_mm", s.moved_max_mm},
          {"moved_mean_mm", s.moved_mean_mm},
          {"moved_measured", "along the vertex normals of the repaired scan"}};
}

json input_json(const std::filesystem::path& scan, const geometry::ImportStats& in) {
  return {{"file", scan.string()},
          {"format", in.format},
          {"file_polygons", in.file_polygons},
          {"triangles", in.triangles},
          {"vertices", in.vertices},
          {"file_triangles", in.file_triangles},
          {"region_triangles", in.region_triangles},
          {"components_found", in.components_found},
          {"repairs", repairs_json(in.repairs)},
          {"smoothing", smoothing_json(in.smoothing)},
          {"boundary_loops", in.boundary_loops},
          {"mean_edge_mm", in.mean_edge_mm},
          {"bbox_min_mm", to_json(in.bbox.min)},
          {"bbox_max_mm", to_json(in.bbox.max)}};
}

json centerline_json(const DesignConfig& config, const DesignResult& r) {
  const geometry::Centerline& cl = r.fine_clip.centerline;
  json points = json::array();
  for (std::size_t i = 0; i < cl.points.size(); ++i)
    points.push_back({cl.points[i].x(), cl.points[i].y(), cl.points[i].z(), cl.radius_mm[i]});
  return {{"length_mm", cl.length_mm},
          {"raw_length_mm", r.centerline.length_mm},
          {"trimmed_mm", {r.fine_clip.trimmed_mm[0], r.fine_clip.trimmed_mm[1]}},
          {"spacing_mm", config.centerline.spacing_mm},
          {"voronoi_vertices", cl.voronoi_vertices},
          {"points_format", "[x, y, z, radius] mm"},
          {"points", points}};
}

json solid_json(const DesignConfig& config, const DesignResult& r) {
  json solid = solid_report_json(r.solid.report);
  solid["thickness_mm"] = config.solid.thickness_mm;
  solid["offset_steps"] = r.solid.steps;
  solid["overlapping_triangle_pairs_resolved"] = r.solid.overlapping_pairs_resolved;
  solid["measured_thickness_mm"] = {{"min", r.solid.thickness_min_mm},
                                    {"mean", r.solid.thickness_mean_mm},
                                    {"max", r.solid.thickness_max_mm},
                                    {"note", "distance from each outer-shell vertex to the inner shell"}};
  solid["mass_g"] = r.mass_g;
  solid["mass_without_pattern_g"] = r.solid_mass_g;
  solid["material"] = config.material.name;
  return solid;
}

// The holes against their nominal size: removed volume vs the holes' πd²/4 x t. "diameter_mm" is the holes'
// diameter (the largest where they differ, none without holes); "diameters_mm" lists them where they differ.
json holes_json(const DesignConfig& config, const DesignResult& r) {
  const geometry::SurfacePattern& p = *r.pattern;
  std::map<double, int> holes_of_diameter;
  json centres = json::array(), features = json::array();
  for (const auto& h : p.holes) {
    centres.push_back(to_json(h.centre));
    features.push_back(h.feature);
    ++holes_of_diameter[2 * h.radius_mm];
  }
  double hole_area = 0;
  json diameters = json::array();
  for (const auto& [d, count] : holes_of_diameter) {
    hole_area += static_cast<double>(count) * M_PI * d * d / 4.0;
    diameters.push_back(d);
  }
  json holes = {{"count", p.holes.size()},
                {"dropped", p.holes_dropped},
                {"dropped_reason", "closer than min_ligament_mm to an end rim, the gap or another hole"},
                {"diameter_mm", diameters.empty() ? json(nullptr) : diameters.back()},
                {"rows", p.layout.rows.size()},
                {"holes_per_row", config.ventilation.holes_per_row},
                {"beta_deg", p.layout.beta_deg},
                {"effective_length_mm", p.layout.effective_length_mm},
                {"open_area_fraction", hole_area / geometry::surface_area(r.remeshed)},
                {"removed_volume_mm3", r.unpatterned_volume_mm3 - r.fea_model.report.volume_mm3},
                {"nominal_removed_volume_mm3", hole_area * config.solid.thickness_mm},
                {"centers", centres},
                {"feature_ids", features}};
  if (diameters.size() > 1) holes["diameters_mm"] = diameters;
  return holes;
}

// The load cases on the fea model: the first case on the holes' figures at the top (the paper's), then
// every case with what it applies.
json load_json(const DesignConfig& config, const DesignResult& r) {
  const PaperLoadCase& load = r.load;
  json cases = json::array();
  for (const DesignLoadCase& c : r.cases) {
    json j{{"name", c.params.name}, {"kind", c.params.kind_name()}};
    j.update(c.params.kind->applied_json(c, r.rims));
    cases.push_back(j);
  }
  json frame{{"axis", to_json(r.rims.axis)},
             {"proximal_rim", config.proximal_rim == 0 ? "first" : "second"},
             {"proximal_rim_triangles", r.rims.proximal_triangles.size()},
             {"distal_rim_triangles", r.rims.distal_triangles.size()}};
  if (r.rims.toward_marker) {
    frame["toward_marker"] = to_json(*r.rims.toward_marker);
    frame["across_positive"] = to_json(r.rims.axis.cross(*r.rims.toward_marker));
  }
  const auto first_hole_case = std::find_if(
      r.cases.begin(), r.cases.end(), [](const DesignLoadCase& c) { return c.params.loads_hole_rings(); });
  const LoadParams& pressure =
      first_hole_case != r.cases.end() ? first_hole_case->params.pressure : config.load;
  return {{"file", "loads.json"},
          {"pressure_mpa", pressure.pressure_mpa},
          {"ring_mm", pressure.ring_mm},
          {"holes_loaded", load.loaded_holes.size()},
          {"loaded_area_mm2", load.loaded_area_mm2},
          {"total_force_n", load.total_force_n},
          {"fixed_triangles", load.fixed_triangles.size()},
          {"cases", cases},
          {"frame", frame}};
}

void write_stage_meshes(const std::filesystem::path& outdir, const DesignResult& r) {
  geometry::write_stl(outdir / "raw_clip.stl", r.raw_clip.mesh);
  geometry::write_stl(outdir / "fine_clip.stl", r.fine_clip.tube.mesh);
  geometry::write_stl(outdir / "flared.stl", r.flared);
  geometry::write_stl(outdir / "remeshed.stl", r.remeshed);
  geometry::write_polyline_vtk(outdir / "centerline.vtk", r.fine_clip.centerline.points, "radius_mm",
                               r.fine_clip.centerline.radius_mm);
  if (!r.pattern) return;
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

}  // namespace

json print_json(const DesignConfig& config, const DesignResult& r) {
  const geometry::PrintPose& p = r.print;
  json transform = json::array();
  for (int row = 0; row < 4; ++row)
    transform.push_back(
        {p.transform[4 * row], p.transform[4 * row + 1], p.transform[4 * row + 2], p.transform[4 * row + 3]});
  json j = {{"file", "cast_print.stl"},
            {"stands_on_rim", p.rim == 0 ? "first" : "second"},
            {"chosen", config.print.rim < 0 ? "auto: the rim that needs less support" : "config print.rim"},
            {"transform", transform},
            {"transform_note", "x_print = T x_scan (row-major 4x4, mm); the rim's plane on z = 0"},
            {"support_area_mm2", {{"first", p.support_area_mm2[0]}, {"second", p.support_area_mm2[1]}}},
            {"overhang_deg", config.print.overhang_deg},
            {"height_mm", p.height_mm},
            {"bed_contact_mm2", p.bed_contact_mm2}};
  if (r.slice) {
    const SliceReport& s = *r.slice;
    j["slicer"] = {{"program", s.program},
                   {"layer_height_mm", s.layer_height_mm},
                   {"infill_percent", s.infill_percent},
                   {"filament_volume_mm3", s.filament_volume_mm3},
                   {"filament_mass_g", s.filament_mass_g},
                   {"volume_vs_cast", s.filament_volume_mm3 / r.solid.report.volume_mm3},
                   {"print_time_s", s.print_time_s},
                   {"print_time", s.print_time_text}};
  }
  return j;
}

std::string design_report_json(const std::filesystem::path& scan, const DesignConfig& config,
                               const DesignResult& r) {
  json j;
  j["orthocast"] = output_header("design");
  j["units"] = {{"length", "mm"}, {"area", "mm2"},      {"volume", "mm3"}, {"mass", "g"},
                {"time", "s"},    {"density", "g/cm3"}, {"stress", "MPa"}};
  j["config"] = design_config_to_json(config);
  j["input"] = input_json(scan, r.input);
  j["raw_clip"] = {{"triangles", r.raw_clip.mesh.triangles.size()},
                   {"components_found", r.raw_clip.components_found},
                   {"boundary_loops", r.raw_clip.boundary_loops}};
  j["centerline"] = centerline_json(config, r);
  j["ends"] = json::array({to_json(r.fine_clip.ends.first), to_json(r.fine_clip.ends.second)});
  j["fine_clip"] = {{"triangles", r.fine_clip.tube.mesh.triangles.size()},
                    {"components_found", r.fine_clip.tube.components_found},
                    {"boundary_loops", r.fine_clip.tube.boundary_loops}};
  j["remesh"] = {{"triangles", r.remeshed.triangles.size()},
                 {"mean_edge_mm", geometry::mean_edge_length(r.remeshed)}};
  j["solid"] = solid_json(config, r);
  j["fea_model"] = solid_report_json(r.fea_model.report);
  if (r.pattern) {
    j["holes"] = holes_json(config, r);
    if (config.gap.enabled) {
      json path = json::array();
      for (const auto& q : r.pattern->gap.path) path.push_back(to_json(q));
      j["gap"] = {{"width_mm", config.gap.width_mm}, {"length_mm", r.pattern->gap.length_mm}, {"path", path}};
    }
  } else {
    j["holes"] = {{"count", 0}, {"note", "no \"marker\" in the config: no ventilation holes or gap"}};
  }
  if (!r.cases.empty()) j["load"] = load_json(config, r);
  j["print"] = print_json(config, r);
  json timings;
  for (const StageTiming& t : r.timings) timings[t.stage] = t.seconds;
  timings["total"] =
      r.total_seconds;  // wall time: a stage's concurrent parts ("cuts and solids: cast", ...) overlap
  j["timings_s"] = timings;
  return j.dump(2);
}

fem::AnalysisSpec design_analysis_spec(const DesignConfig& config, const DesignResult& r) {
  static const std::vector<geometry::Hole> none;
  fem::AnalysisSpec spec =
      design_cases_spec(config, r.cases, r.rims, r.load, r.pattern ? r.pattern->holes : none);
  // The layers are normal to the printer's z axis: the print pose's third row (x_print = R x + t) in the
  // scan's frame. The layer criterion reads it when the material has a cross-layer strength.
  const auto& m = r.print.transform;
  const fem::Vec3 build_direction(m[8], m[9], m[10]);
  if (build_direction.norm() > 0.5) spec.build_direction = build_direction.normalized();
  return spec;
}

std::string paper_loads_json(const DesignConfig& config, const DesignResult& r) {
  return analysis_spec_json(design_analysis_spec(config, r));
}

void slice_design(DesignResult& r, const DesignConfig& config, const std::filesystem::path& slicer) {
  char pattern[] = "/tmp/orthocast-print-XXXXXX";
  const char* made = mkdtemp(pattern);
  if (!made) throw std::runtime_error("cannot create a temporary folder for the slicer");
  const std::filesystem::path dir(made), stl = dir / "cast_print.stl";
  SliceSettings settings;
  settings.filament_density_g_cm3 = config.material.density_g_cm3;
  try {
    geometry::write_stl(stl, r.print.mesh);
    r.slice = slice_with_prusa_slicer(slicer, stl, settings);
  } catch (...) {
    std::filesystem::remove_all(dir);
    throw;
  }
  std::filesystem::remove_all(dir);
}

void write_design_outputs(const std::filesystem::path& outdir, const std::filesystem::path& scan,
                          const DesignConfig& config, const DesignResult& r, bool keep_stages,
                          const AnalysedModel* analysed) {
  require_valid_solid(r);
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + outdir.string() + "': " + ec.message());
  if (keep_stages) write_stage_meshes(outdir, r);
  geometry::write_stl(outdir / "cast.stl", r.solid.mesh);
  geometry::write_stl(outdir / "cast_print.stl", r.print.mesh);
  geometry::write_stl(outdir / "fea_model.stl", analysed ? analysed->mesh : r.fea_model.mesh);
  if (analysed || !r.cases.empty()) {
    const std::string loads = analysed ? analysed->loads_json : paper_loads_json(config, r);
    geometry::write_file_atomic(outdir / "loads.json", [&](std::ostream& out) { out << loads << '\n'; });
  }
  const std::string report = design_report_json(scan, config, r);
  geometry::write_file_atomic(outdir / "design.json", [&](std::ostream& out) { out << report << '\n'; });
}

}  // namespace orthocast::optimize
