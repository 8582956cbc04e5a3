#include "optimize/search/evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "optimize/pipeline/design_outputs.hpp"

namespace orthocast::optimize {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

DesignEvaluator::DesignEvaluator(const geometry::ImportedScan& scan, const DesignConfig& config)
    : scan_(scan), base_(config) {}

DesignConfig DesignEvaluator::config_for(const DesignPoint& point, bool full_mesh) const {
  DesignConfig c = with_design_point(base_, point);
  if (!full_mesh) {
    c.remesh.target_edge_mm = base_.optimize.coarse_max_edge_mm;
    c.fea.max_edge_mm = base_.optimize.coarse_max_edge_mm;
  }
  return c;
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

void DesignEvaluator::analyze(const DesignConfig& config, bool full_mesh, DesignEvaluation& e,
                              DesignResult* keep_design, fem::AnalysisResult* keep_fea) {
  auto prepared = prepared_.find(full_mesh);
  if (prepared == prepared_.end())
    prepared = prepared_.emplace(full_mesh, prepare_design(scan_, config)).first;
  DesignResult design = complete_design(prepared->second, config);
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
    throw std::invalid_argument("the design has no ventilation holes, so the paper's load case is empty");
  e.valid_geometry = true;
  e.mass_g = design.mass_g;
  const fem::AnalysisSpec spec = design_analysis_spec(config, design);
  std::vector<std::array<int, 3>> triangles(design.fea_model.mesh.triangles.begin(),
                                            design.fea_model.mesh.triangles.end());
  fem::AnalysisResult fea = fem::analyze_surface(design.fea_model.mesh.vertices, triangles, spec);
  e.min_safety_factor = fea.min_safety_factor;
  e.max_displacement_mm = fea.max_displacement_mm;
  e.max_von_mises_mpa = fea.max_von_mises_gauss_mpa;
  e.max_von_mises_averaged_mpa = fea.max_von_mises_averaged_mpa;
  e.dofs = fea.solution.dofs;
  const OptimizeSettings& o = base_.optimize;
  const double g_sf = 1.0 - e.min_safety_factor / o.min_safety_factor;     // <= 0 when safe
  const double g_u = e.max_displacement_mm / o.max_displacement_mm - 1.0;  // <= 0 when stiff enough
  e.constraint = std::max(g_sf, g_u);
  e.violation = std::max(0.0, e.constraint);
  e.feasible = e.violation == 0;
  e.binding = g_sf >= g_u ? "min_safety_factor" : "max_displacement_mm";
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
