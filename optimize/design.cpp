#include "optimize/design.hpp"

#include "geometry/flare.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/remesh.hpp"
#include "optimize/config_json.hpp"

#include <chrono>
#include <sstream>
#include <stdexcept>

namespace orthocast::optimize {
namespace {

constexpr int kStageCount = 7;  // import, raw clip, centerline, fine clip, flare, remesh, solid

class StageClock {
 public:
  StageClock(DesignResult& result, const DesignObserver& observer) : result_(result), observer_(observer) {}
  template <class F>
  auto run(const char* name, F&& body) {
    if (observer_.on_stage) observer_.on_stage(name, ++index_, kStageCount);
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
  int index_ = 0;
};

geometry::Plane scaled(const geometry::Plane& p, double scale) { return {p.point * scale, p.normal}; }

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
  r.solid = clock.run("solid", [&] { return geometry::build_solid(r.remeshed, config.solid); });
  r.mass_g = r.solid.report.volume_mm3 * config.material.density_g_cm3 / 1000.0;  // mm³ · g/cm³ · (1 cm³ / 1000 mm³)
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
  const geometry::SolidReport& s = r.solid.report;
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

DesignResult run_design(const geometry::ImportedScan& scan, const DesignConfig& config, const DesignObserver& observer) {
  DesignResult r;
  r.input = scan.stats;
  StageClock clock(r, observer);
  clock.skip_to(1);
  design_after_import(scan.mesh, config, observer, r, clock);
  return r;
}

DesignResult run_design(const std::filesystem::path& scan_path, const DesignConfig& config,
                        const DesignOptions& options, const DesignObserver& observer) {
  DesignResult r;
  StageClock clock(r, observer);
  geometry::ImportParams import;
  import.unit_scale_to_mm = config.unit_scale_to_mm();
  import.keep_largest_component = options.keep_largest_component;
  const geometry::ImportedScan scan = clock.run("import", [&] { return geometry::import_scan(scan_path, import); });
  r.input = scan.stats;
  design_after_import(scan.mesh, config, observer, r, clock);
  return r;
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
  solid["material"] = config.material.name;
  j["solid"] = solid;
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
  geometry::write_stl(outdir / "cast.stl", r.solid.mesh);
  const std::string report = design_report_json(scan, config, r);
  geometry::write_file_atomic(outdir / "design.json", [&](std::ostream& out) { out << report << '\n'; });
}

}  // namespace orthocast::optimize
