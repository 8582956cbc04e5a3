#include "optimize/search/evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "optimize/load_case/search_patch.hpp"
#include "optimize/load_case/shell_model.hpp"
#include "optimize/pipeline/design_outputs.hpp"

namespace orthocast::optimize {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void apply_limits(DesignEvaluation& e, const OptimizeSettings& o) {
  const double g_sf = 1.0 - e.min_safety_factor / o.min_safety_factor;  // <= 0 when safe
  const double g_u = e.displacement_scale * e.max_displacement_mm / o.max_displacement_mm - 1.0;  // <= 0: stiff
  e.constraint = std::max(g_sf, g_u);
  if (std::isnan(e.constraint)) e.constraint = kInvalidDesignPenalty;  // never feasible by accident
  e.violation = std::max(0.0, e.constraint);
  e.feasible = e.violation == 0;
  e.binding = g_sf >= g_u ? "min_safety_factor" : "max_displacement_mm";
}

void summarize_cases(DesignEvaluation& e, const OptimizeSettings& limits, double displacement_margin) {
  if (e.cases.empty()) return apply_limits(e, limits);
  const CaseEvaluation* governing = &e.cases.front();
  const CaseEvaluation* nearest = &e.cases.front();
  e.max_displacement_mm = 0;
  for (const CaseEvaluation& c : e.cases) {
    if (c.min_safety_factor < governing->min_safety_factor) governing = &c;
    if (c.max_displacement_mm / c.displacement_limit_mm >= nearest->max_displacement_mm / nearest->displacement_limit_mm)
      nearest = &c;
    e.max_displacement_mm = std::max(e.max_displacement_mm, c.max_displacement_mm);
  }
  e.min_safety_factor = governing->min_safety_factor;
  e.governing_case = governing->name;
  e.model_correction = governing->correction;
  e.displacement_case = nearest->name;
  // u / its case's limit, against optimize's untightened limit: apply_limits then compares with the tightened one.
  const double ratio = nearest->max_displacement_mm / nearest->displacement_limit_mm;
  const double untightened_mm = limits.max_displacement_mm * (1 + displacement_margin);
  e.displacement_scale = e.max_displacement_mm > 0 ? ratio * untightened_mm / e.max_displacement_mm : 1;
  apply_limits(e, limits);
}

DesignEvaluator::DesignEvaluator(const geometry::ImportedScan& scan, const DesignConfig& config)
    : scan_(scan), base_(config) {}

DesignConfig evaluation_config(const DesignConfig& base, const DesignPoint& point, bool check) {
  DesignConfig c = DesignSpace(base.optimize).with_point(base, point);
  if (!check) {
    c.remesh.target_edge_mm = base.optimize.coarse_max_edge_mm;
    c.fea.max_edge_mm = base.optimize.coarse_max_edge_mm;
  } else {
    if (const double h = base.optimize.check_edge_mm(c.solid.thickness_mm, c.remesh.target_edge_mm, c.fea.max_edge_mm);
        h > 0) {
      c.remesh.target_edge_mm = h;
      c.fea.max_edge_mm = h;
    }
    if (base.optimize.check_hole_edge_mm > 0) c.fea.hole_edge_mm = base.optimize.check_hole_edge_mm;
  }
  return c;
}

DesignConfig DesignEvaluator::config_for(const DesignPoint& point, bool full_mesh) const {
  return evaluation_config(base_, point, full_mesh);
}

DesignEvaluator::CacheKey DesignEvaluator::cache_key(const DesignPoint& point, bool full_mesh) {
  std::vector<long> key;
  for (double v : point) key.push_back(std::lround(v * 1000));
  return {full_mesh, key};
}

const DesignEvaluation* DesignEvaluator::cached(const DesignPoint& point, bool full_mesh) const {
  auto it = cache_.find(cache_key(point, full_mesh));
  return it == cache_.end() ? nullptr : &it->second;
}

const DesignResult& DesignEvaluator::prepared(const DesignConfig& config) {
  const std::string key = prepared_stage_key(config);
  auto it = prepared_.find(key);
  if (it == prepared_.end()) it = prepared_.emplace(key, prepare_design(scan_, config)).first;
  return it->second;
}

std::optional<LoadParams> single_hole_case(const DesignConfig& config) {
  const std::vector<LoadCaseParams> cases = design_load_cases(config);
  if (cases.size() != 1 || !cases.front().loads_hole_rings()) return std::nullopt;
  return cases.front().pressure;
}

namespace {

// The config's cases on the holes.
std::vector<LoadCaseParams> hole_cases(const DesignConfig& config) {
  std::vector<LoadCaseParams> holes;
  for (const LoadCaseParams& c : design_load_cases(config))
    if (c.loads_hole_rings()) holes.push_back(c);
  return holes;
}

}  // namespace

bool search_models_hold(const DesignConfig& config) {
  if (!config.optimize.search_models) return false;
  const std::vector<LoadCaseParams> holes = hole_cases(config);
  if (holes.empty()) return true;  // the shell holds every rim case
  // The patch holds one case on a few holes (a local load).
  return holes.size() == 1 && holes.front().pressure.holes > 0 && config.optimize.search_patch_radius_mm > 0;
}

CaseEvaluation DesignEvaluator::case_evaluation(const std::string& name, const std::string& kind,
                                                const std::string& model, double min_safety_factor,
                                                double max_displacement_mm, const geometry::Vec3& hot_spot) const {
  CaseEvaluation c;
  c.name = name;
  c.kind = kind;
  c.model = model;
  c.min_safety_factor = min_safety_factor;
  c.max_displacement_mm = max_displacement_mm;
  c.displacement_limit_mm = displacement_limit(name);
  c.hot_spot = hot_spot;
  return c;
}

double DesignEvaluator::displacement_limit(const std::string& case_name) const {
  for (const LoadCaseParams& p : design_load_cases(base_))
    if (p.name == case_name && p.max_displacement_mm) return *p.max_displacement_mm;
  return base_.optimize.max_displacement_mm;
}

void DesignEvaluator::set_constraints(DesignEvaluation& e, const fem::AnalysisResult& fea) const {
  e.max_von_mises_mpa = fea.max_von_mises_gauss_mpa;
  e.max_von_mises_averaged_mpa = fea.max_von_mises_averaged_mpa;
  e.dofs = fea.solution().dofs;
  for (const fem::CaseResult& c : fea.cases)
    e.cases.push_back(case_evaluation(c.name, c.kind, "whole cast", c.min_safety_factor, c.max_displacement_mm,
                                      fem::safety_basis_peak(c, base_.fea.safety_factor_basis).at));
  summarize_cases(e, base_.optimize);
  const fem::ElasticSolution& s = fea.solution();
  const double listed = fea.mesh_s + s.assemble_s + s.factorize_s + s.solve_s + s.recover_s;
  // "fe rest": the selections, the surface split and hole rounding, the load mapping, the other cases'
  // solves and the stress measures (ball averages, the band).
  e.stage_seconds.insert(e.stage_seconds.end(), {{"fe mesh", fea.mesh_s},
                                                 {"fe assemble", s.assemble_s},
                                                 {"fe factorize", s.factorize_s},
                                                 {"fe solve", s.solve_s},
                                                 {"fe recover", s.recover_s},
                                                 {"fe rest", std::max(0.0, fea.total_s - listed)}});
}

namespace {

template <class Body>
auto timed(DesignEvaluation& e, const char* stage, Body&& body) {
  const double t0 = now_s();
  auto value = body();
  e.stage_seconds.emplace_back(stage, now_s() - t0);
  return value;
}

}  // namespace

void DesignEvaluator::analyze_search_models(const DesignConfig& config, DesignEvaluation& e) {
  const DesignResult& design = prepared(config);
  const geometry::SurfacePattern pattern = timed(e, "surface pattern", [&] { return design_pattern(design, config); });
  // The printed cast's mass from the offset volume of its surface (holes and gap cut): what build_solid
  // encloses, without building and checking the printable solid.
  const std::vector<geometry::Plane> rims = {design.fine_clip.ends.first, design.fine_clip.ends.second};
  e.mass_g = timed(e, "cast volume",
                   [&] { return geometry::solid_volume(pattern.with_holes_and_gap, config.solid, rims); }) *
             config.material.density_g_cm3 / 1000.0;
  // The patch (the case on the holes), then the shell (the rim cases). One after the other: each
  // factorization already keeps both cores busy (run at once, 5.9 s an evaluation against 4.8 s on the
  // bundled cast).
  const std::vector<LoadCaseParams> cases = design_load_cases(config), holes = hole_cases(config);
  const bool shell = std::any_of(cases.begin(), cases.end(), [](const LoadCaseParams& c) { return shell_holds(c); });
  if (!holes.empty()) analyze_patch(config, design, pattern, holes.front(), e);
  if (shell) analyze_shell_cases(config, design, pattern, e);
  e.valid_geometry = true;
  // The cases in the config's order, as the whole cast lists them.
  std::vector<CaseEvaluation> ordered;
  for (const LoadCaseParams& p : cases)
    for (const CaseEvaluation& c : e.cases)
      if (c.name == p.name) ordered.push_back(c);
  e.cases = std::move(ordered);
  summarize_cases(e, base_.optimize);
  e.model = !holes.empty() && shell ? "patch + shell" : shell ? "shell" : "patch";
}

void DesignEvaluator::analyze_patch(const DesignConfig& case_config, const DesignResult& design,
                                    const geometry::SurfacePattern& pattern, const LoadCaseParams& hole_case,
                                    DesignEvaluation& e) const {
  DesignConfig config = case_config;  // the patch loads the one case on the holes (config.load)
  config.load = hole_case.pressure;
  const std::array<geometry::Plane, 2> rims = {design.fine_clip.ends.first, design.fine_clip.ends.second};
  if (pattern.holes.empty())
    throw std::invalid_argument("the design has no ventilation holes, so the paper's load case is empty");
  // TetGen can still refuse a cut (a near-degenerate triangle where the sphere grazes a vertex): a sphere
  // a little larger cuts elsewhere.
  const double radius_mm = config.optimize.search_patch_radius_mm;
  const std::size_t stages_before = e.stage_seconds.size();
  for (int attempt = 0;; ++attempt) {
    try {
      const SearchPatch patch = timed(e, "patch solid", [&] {
        return search_patch(pattern, design.fine_clip.centerline, rims, config, radius_mm + 1.7 * attempt);
      });
      fem::AnalysisSpec spec = paper_analysis_spec(config, patch.load, pattern.holes);
      spec.hot_spot_check = false;
      DesignEvaluation patch_figures;
      set_constraints(patch_figures, fem::analyze_surface(patch.solid.mesh.vertices, patch.solid.mesh.triangles, spec));
      CaseEvaluation c = patch_figures.cases.front();
      c.name = hole_case.name;
      c.model = "patch";
      c.displacement_limit_mm = displacement_limit(hole_case.name);
      e.cases.push_back(c);
      e.max_von_mises_mpa = std::max(e.max_von_mises_mpa, patch_figures.max_von_mises_mpa);
      e.max_von_mises_averaged_mpa = std::max(e.max_von_mises_averaged_mpa, patch_figures.max_von_mises_averaged_mpa);
      e.dofs += patch_figures.dofs;
      e.stage_seconds.insert(e.stage_seconds.end(), patch_figures.stage_seconds.begin(),
                             patch_figures.stage_seconds.end());
      break;
    } catch (const std::runtime_error&) {
      if (attempt == 2) throw;
      e.stage_seconds.resize(stages_before);  // the failed attempt's time stays in the total only
    }
  }
}

void DesignEvaluator::analyze_shell_cases(const DesignConfig& config, const DesignResult& design,
                                          const geometry::SurfacePattern& pattern, DesignEvaluation& e) const {
  const ShellSearchModel model = timed(e, "shell model", [&] {
    return shell_search_model(pattern.with_holes, design.fine_clip.centerline, design.fine_clip.ends, config);
  });
  const fem::ShellAnalysisResult shell = fem::analyze_shell(model.mesh, model.cases, model.options);
  for (const fem::ShellCaseResult& r : shell.cases) {
    e.cases.push_back(
        case_evaluation(r.name, r.kind, "shell", r.min_safety_factor, r.max_displacement_mm, r.max_von_mises_at));
    e.max_von_mises_mpa = std::max(e.max_von_mises_mpa, r.max_von_mises_mpa);
  }
  e.dofs += shell.free_dofs;
  e.stage_seconds.insert(e.stage_seconds.end(), {{"shell assemble", shell.assemble_s},
                                                 {"shell solve", shell.solve_s},
                                                 {"shell recover", shell.recover_s}});
}

void DesignEvaluator::analyze(const DesignConfig& config, bool full_mesh, DesignEvaluation& e,
                              DesignResult* keep_design, fem::AnalysisResult* keep_fea) {
  if (!full_mesh && !keep_design && !keep_fea && search_models_hold(config)) return analyze_search_models(config, e);
  const double t0 = now_s();
  DesignResult design = complete_design(prepared(config), config);
  e.stage_seconds.emplace_back("design", now_s() - t0);
  // The full-mesh check demands a printable cast; the coarse search only needs a clean FEA model
  // (TetGen's input) - a coarse cast's few folded triangles at the gap change its mass by far less than
  // the search's resolution.
  if (full_mesh) {
    require_valid_solid(design);
  } else if (!design.fea_model.report.valid()) {
    throw std::runtime_error("the coarse FEA model is not a clean solid (" +
                             std::to_string(design.fea_model.report.self_intersections) +
                             " self-intersections)");
  }
  if (!design.pattern || design.pattern->holes.empty())
    throw std::invalid_argument("the design has no ventilation holes (the optimizer varies them)");
  e.valid_geometry = true;
  e.mass_g = design.mass_g;
  const fem::AnalysisSpec spec = design_analysis_spec(config, design);
  fem::AnalysisResult fea =
      fem::analyze_surface(design.fea_model.mesh.vertices, design.fea_model.mesh.triangles, spec);
  set_constraints(e, fea);
  e.model = "whole cast";
  if (keep_design) *keep_design = std::move(design);
  if (keep_fea) *keep_fea = std::move(fea);
}

DesignEvaluation DesignEvaluator::evaluate(const DesignPoint& point, bool full_mesh,
                                           DesignResult* keep_design, fem::AnalysisResult* keep_fea) {
  const CacheKey key = cache_key(point, full_mesh);
  if (!keep_design && !keep_fea) {
    auto it = cache_.find(key);
    if (it != cache_.end()) {
      ++hits_;
      return it->second;
    }
  }
  const double t0 = now_s();
  DesignEvaluation e;
  e.variables = point;
  try {
    analyze(config_for(point, full_mesh), full_mesh, e, keep_design, keep_fea);
  } catch (const std::exception& ex) {  // invalid geometry: infeasible, never a crash
    e.valid_geometry = false;
    e.feasible = false;
    e.invalid_reason = ex.what();
    e.binding = "valid geometry";
    e.violation = e.constraint = kInvalidDesignPenalty;
  }
  e.seconds = now_s() - t0;
  cache_[key] = e;
  return e;
}

}  // namespace orthocast::optimize
