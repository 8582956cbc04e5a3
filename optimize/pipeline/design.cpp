#include "optimize/pipeline/design.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

#include "geometry/concurrent.hpp"
#include "geometry/flare.hpp"
#include "geometry/print_pose.hpp"
#include "geometry/remesh.hpp"
#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/load_case_kind.hpp"

namespace orthocast::optimize {
namespace {

// import, raw clip, centerline, fine clip, flare, remesh, [surface pattern], solid(s)
int stage_count(const DesignConfig& c) {
  return c.marker && (c.ventilation.enabled || c.gap.enabled) ? 8 : 7;
}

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

  /// One stage made of independent parts run at once (geometry::run_concurrently). The stage's wall time
  /// goes into the total; each part's own time is recorded beside it as "stage: part" (not added).
  void run_concurrently(const char* name,
                        const std::vector<std::pair<const char*, std::function<void()>>>& parts) {
    if (observer_.on_stage) observer_.on_stage(name, ++index_, count_);
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::function<void()>> tasks;
    for (const auto& part : parts) tasks.push_back(part.second);
    std::vector<double> part_seconds;
    geometry::run_concurrently(tasks, &part_seconds);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result_.timings.push_back({name, s, false});
    for (std::size_t i = 0; i < parts.size(); ++i)
      result_.timings.push_back({fmt::format("{}: {}", name, parts[i].first), part_seconds[i], true});
    result_.total_seconds += s;
  }

 private:
  DesignResult& result_;
  const DesignObserver& observer_;
  int count_;
  int index_ = 0;
};

geometry::Plane scaled(const geometry::Plane& p, double scale) { return {p.point * scale, p.normal}; }

void design_after_import(const geometry::SurfaceMesh& scan, const DesignConfig& config,
                         const DesignObserver& observer, DesignResult& r, StageClock& clock) {
  const double scale = config.unit_scale_to_mm();
  r.raw_clip = clock.run("raw clip", [&] {
    return geometry::clip_tube(scan, scaled(config.clip[0], scale), scaled(config.clip[1], scale));
  });
  r.centerline = clock.run("centerline", [&] {
    return geometry::compute_centerline(r.raw_clip.mesh, config.centerline, observer.on_progress);
  });
  r.fine_clip = clock.run(
      "fine clip", [&] { return geometry::fine_clip(scan, r.raw_clip, r.centerline, config.fine_clip); });
  r.flared = clock.run("flare", [&] {
    return geometry::flare_ends(r.fine_clip.tube.mesh, r.fine_clip.centerline, r.fine_clip.ends,
                                config.flare);
  });
  // The clearance is part of this stage: the skin the pattern and the solid are built on, moved outward.
  r.remeshed = clock.run("remesh", [&] {
    geometry::SurfaceMesh skin = geometry::remesh_isotropic(r.flared, config.remesh, observer.on_progress);
    if (config.clearance_mm > 0)
      skin = geometry::offset_surface(skin, config.clearance_mm, config.solid,
                                      {r.fine_clip.ends.first, r.fine_clip.ends.second});
    return skin;
  });
}

geometry::PatternParams pattern_params(const DesignConfig& config) {
  if (!config.marker) throw std::invalid_argument("a surface pattern needs a \"marker\" in the config");
  geometry::PatternParams p;
  p.marker = *config.marker * config.unit_scale_to_mm();
  p.margin_mm = config.margin_mm;
  p.rim_band_mm = config.flare.band_mm;
  p.remesh_edge_mm = config.remesh.target_edge_mm;
  p.ventilation = config.ventilation;
  p.gap = config.gap;
  return p;
}

// The load cases on the fea model and the rims' frame. A cast without holes has no case on the holes: the
// paper's default case is dropped there (the rim cases need no holes), one the config names is refused.
void set_load_cases(const DesignConfig& config, const std::vector<geometry::Hole>& holes, DesignResult& r) {
  r.cases = design_load_case_set(r.fea_model, holes, r.fine_clip.centerline, config);
  if (holes.empty()) {
    for (const DesignLoadCase& c : r.cases)
      if (c.params.loads_hole_rings() && !config.load_cases.empty())
        throw std::invalid_argument("load case '" + c.params.name + "' (" + c.params.kind_name() +
                                    ") loads the rings round ventilation holes, and this cast "
                                    "has none: add a \"marker\" with ventilation, or remove the case");
    std::erase_if(r.cases, [](const DesignLoadCase& c) { return c.params.loads_hole_rings(); });
  }
  const auto hole_case = std::find_if(r.cases.begin(), r.cases.end(),
                                      [](const DesignLoadCase& c) { return c.params.loads_hole_rings(); });
  if (hole_case != r.cases.end())
    r.load = hole_case->holes;
  else if (!holes.empty())
    r.load = paper_load_case(r.fea_model, holes, r.fine_clip.centerline, config);
  r.rims = rim_loads(r.fea_model, r.fine_clip.centerline, r.fine_clip.ends, config);
  // A bad direction or a missing rim is bad input: refused here, before any output is written.
  for (const DesignLoadCase& c : r.cases) {
    if (c.params.loads_hole_rings()) continue;
    require_rim_walls(r.rims, c.params.name);
    c.params.kind->distal_load(c.params, r.rims);
  }
}

// The stages that depend on the pattern, thickness and load parameters: all the optimizer varies.
void design_pattern_and_solids(const DesignConfig& config, DesignResult& r, StageClock& clock) {
  const std::vector<geometry::Plane> rims = {r.fine_clip.ends.first, r.fine_clip.ends.second};
  geometry::RoundRims round;  // the printable cast's holes: round rims
  if (!(config.marker && (config.ventilation.enabled || config.gap.enabled))) {
    r.solid =
        clock.run("solid", [&] { return geometry::build_solid(r.remeshed, config.solid, rims, round); });
    r.fea_model = r.solid;
    r.unpatterned_volume_mm3 = r.solid.report.volume_mm3;
    set_load_cases(config, {}, r);
  } else {
    const geometry::PatternParams params = pattern_params(config);
    r.pattern = clock.run("surface pattern", [&] {
      return geometry::plan_surface_pattern(r.remeshed, r.fine_clip.centerline,
                                            {r.fine_clip.ends.first, r.fine_clip.ends.second}, params);
    });
    geometry::SurfacePattern& pattern = *r.pattern;
    for (const geometry::Hole& h : pattern.holes)
      round.centres.push_back(h.centre), round.axes.push_back(h.normal), round.radii_mm.push_back(h.radius_mm);
    round.segments = config.ventilation.cast_rim_segments;
    // Two independent chains from the planned pattern (its cut, then the solid from it) and the reference
    // solid: built at once.
    clock.run_concurrently(
        "cuts and solids",
        {{"cast",
          [&] {
            pattern.with_holes_and_gap = geometry::cut_surface_pattern(r.remeshed, pattern, params,
                                                                       geometry::PatternCut::holes_and_gap);
            round.hole_of_loop = geometry::hole_of_boundary_loops(pattern.with_holes_and_gap, pattern.holes);
            r.solid = geometry::build_solid(pattern.with_holes_and_gap, config.solid, rims, round);
          }},
         {"fea model",
          [&] {
            pattern.with_holes =
                geometry::cut_surface_pattern(r.remeshed, pattern, params, geometry::PatternCut::holes);
            r.fea_model = geometry::build_solid(pattern.with_holes, config.solid, rims);
          }},
         // the same cast without holes or gap: the reference for the volume the pattern removes
         {"reference",
          [&] { r.unpatterned_volume_mm3 = geometry::solid_volume(r.remeshed, config.solid, rims); }}});
    set_load_cases(config, pattern.holes, r);
  }
  r.mass_g =
      r.solid.report.volume_mm3 * config.material.density_g_cm3 / 1000.0;  // mm³ · g/cm³ · (1 cm³ / 1000 mm³)
  r.solid_mass_g = r.unpatterned_volume_mm3 * config.material.density_g_cm3 / 1000.0;
  r.print = geometry::pose_for_printing(r.solid.mesh, r.fine_clip.ends, config.print);  // one pass: ~ms
}

}  // namespace

geometry::SurfacePattern design_pattern(const DesignResult& prepared, const DesignConfig& config) {
  return geometry::make_surface_pattern(prepared.remeshed, prepared.fine_clip.centerline,
                                        {prepared.fine_clip.ends.first, prepared.fine_clip.ends.second},
                                        pattern_params(config));
}

void require_valid_solid(const DesignResult& r) {
  for (const geometry::CastSolid* solid : {&r.solid, &r.fea_model}) {
    const geometry::SolidReport& s = solid->report;
    const char* name = solid == &r.solid ? "cast solid" : "fea model";
    if (!s.closed || !s.manifold)
      throw std::runtime_error(fmt::format(
          "the {} is not a closed 2-manifold (internal error); please report it with the scan", name));
    // The topology the pattern makes: one piece whose handles are its through-holes, plus the tube's own
    // unless the opening gap cuts it open. More handles: something bridges the gap; fewer: holes merged or
    // one did not cut through. Either is a closed, valid-looking solid of the wrong shape.
    const std::size_t holes = r.pattern ? r.pattern->holes.size() : 0;
    const geometry::PatternCut cut = solid == &r.solid ? geometry::PatternCut::holes_and_gap : geometry::PatternCut::holes;
    const bool gap_cut = r.pattern && std::any_of(r.pattern->features.begin(), r.pattern->features.end(),
                                                  [&](const geometry::PatternFeature& f) {
                                                    return f.kind == geometry::PatternFeature::Kind::gap &&
                                                           geometry::cuts(f, cut);
                                                  });
    const int expected_genus = r.pattern ? geometry::pattern_genus(*r.pattern, cut) : 1;
    if (s.components != 1)
      throw std::runtime_error(fmt::format(
          "the {} comes out in {} pieces; raise ventilation.min_ligament_mm or lower remesh.target_edge_mm",
          name, s.components));
    if (s.genus != expected_genus) {
      const std::string cause =
          s.genus > expected_genus
              ? fmt::format("material bridges {}; widen gap.width_mm or lower remesh.target_edge_mm (surface "
                            "edges shorter than the gap is wide)",
                            gap_cut ? "the opening gap" : "an opening")
              : "holes merged or did not cut through; raise ventilation.min_ligament_mm or "
                "ventilation.hole_diameter_mm, or lower remesh.target_edge_mm";
      throw std::runtime_error(fmt::format("the {} has {} handles where its {} holes{} make {}: {}", name, s.genus,
                                           holes, gap_cut ? " and the opening gap" : " and the tube",
                                           expected_genus, cause));
    }
    if (s.self_intersections == 0) continue;
    // Where: the offset cannot fold locally (solid.cpp untangles that), so what is left is a wall that meets
    // itself - a flare whose funnel bends more sharply than the wall is thick, or holes too small for the
    // surface's edges to make round.
    const geometry::Vec3 at =
        s.self_intersection_sites.empty() ? geometry::Vec3::Zero() : s.self_intersection_sites.front();
    const auto& ends = r.fine_clip.ends;
    const double to_rim =
        std::min(std::abs(ends.first.signed_distance(at)), std::abs(ends.second.signed_distance(at)));
    const std::string fix =
        to_rim < 15.0 ? "widen flare.band_mm, lower flare.max_coefficient or thin solid.thickness_mm"
                      : "raise ventilation.hole_diameter_mm or lower remesh.target_edge_mm (a hole needs "
                        "several surface "
                        "edges to be round), or thin solid.thickness_mm";
    throw std::runtime_error(
        fmt::format("the {} self-intersects ({} triangle pairs) near ({:.1f}, {:.1f}, {:.1f}) mm, {:.0f} mm "
                    "from a rim, where the wall meets itself; {}",
                    name, s.self_intersections, at.x(), at.y(),
                    at.z(), to_rim, fix));
  }
}

std::string prepared_stage_key(const DesignConfig& config) {
  // What design_after_import reads (the import's own settings are the scan's, fixed for an evaluator).
  const nlohmann::json all = design_config_to_json(config);
  nlohmann::json key = nlohmann::json::object();
  for (const char* section : {"units", "clip", "centerline", "fine_clip", "flare", "remesh", "clearance_mm"})
    key[section] = all.at(section);
  // The clearance's offset takes the solid's step and smoothing (not its thickness: the pattern's stage).
  key["solid"] = {{"step_mm", config.solid.step_mm}, {"smoothing_iterations", config.solid.smoothing_iterations}};
  return key.dump();
}

DesignResult prepare_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                            const DesignObserver& observer) {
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

DesignResult run_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                        const DesignObserver& observer) {
  return complete_design(prepare_design(scan, config, observer), config, observer);
}

DesignResult run_design(const std::filesystem::path& scan_path, const DesignConfig& config,
                        const DesignObserver& observer) {
  DesignResult r;
  StageClock clock(r, observer, stage_count(config));
  const geometry::ImportedScan scan =
      clock.run("import", [&] { return geometry::import_scan(scan_path, scan_import_params(config)); });
  r.input = scan.stats;
  design_after_import(scan.mesh, config, observer, r, clock);
  design_pattern_and_solids(config, r, clock);
  return r;
}

}  // namespace orthocast::optimize
