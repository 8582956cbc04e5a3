#include "optimize/optimizer.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace orthocast::optimize {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// The search runs on x in [0, 1]^3 (each variable scaled to its range): COBYLA's trust region is isotropic.
DesignVariables decode(const std::vector<double>& x, const OptimizeSettings& o) {
  DesignVariables v;
  v.hole_diameter_mm = std::round((o.hole_diameter_mm[0] + x[0] * (o.hole_diameter_mm[1] - o.hole_diameter_mm[0])) * 20) / 20;
  v.holes_per_row = static_cast<int>(std::lround(o.holes_per_row[0] + x[1] * (o.holes_per_row[1] - o.holes_per_row[0])));
  v.thickness_mm = std::round((o.thickness_mm[0] + x[2] * (o.thickness_mm[1] - o.thickness_mm[0])) * 20) / 20;
  return v;
}

std::vector<double> encode(const DesignVariables& v, const OptimizeSettings& o) {
  auto unit = [](double x, double lo, double hi) { return std::clamp((x - lo) / (hi - lo), 0.0, 1.0); };
  return {unit(v.hole_diameter_mm, o.hole_diameter_mm[0], o.hole_diameter_mm[1]),
          unit(v.holes_per_row, o.holes_per_row[0], o.holes_per_row[1]),
          unit(v.thickness_mm, o.thickness_mm[0], o.thickness_mm[1])};
}

std::string stop_reason(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached (the design stopped changing)";
    case nlopt::MAXEVAL_REACHED: return "max_evaluations reached";
    case nlopt::MAXTIME_REACHED: return "time_limit_s reached";
    default: return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

// Evaluations worse than any real design, for invalid geometry: COBYLA needs finite numbers.
constexpr double kInvalidPenalty = 10.0;

}  // namespace

DesignEvaluator::DesignEvaluator(const geometry::ImportedScan& scan, const DesignConfig& config)
    : scan_(scan), base_(config) {}

DesignConfig DesignEvaluator::config_for(const DesignVariables& v, bool full_mesh) const {
  DesignConfig c = base_;
  c.ventilation.hole_diameter_mm = v.hole_diameter_mm;
  c.ventilation.holes_per_row = v.holes_per_row;
  c.solid.thickness_mm = v.thickness_mm;
  if (!full_mesh) {
    c.remesh.target_edge_mm = base_.optimize.coarse_max_edge_mm;
    c.fea.max_edge_mm = base_.optimize.coarse_max_edge_mm;
  }
  return c;
}

namespace {
std::tuple<bool, long, int, long> cache_key(const DesignVariables& v, bool full_mesh) {
  return std::make_tuple(full_mesh, std::lround(v.hole_diameter_mm * 1000), v.holes_per_row, std::lround(v.thickness_mm * 1000));
}
}  // namespace

const DesignEvaluation* DesignEvaluator::cached(const DesignVariables& v, bool full_mesh) const {
  auto it = cache_.find(cache_key(v, full_mesh));
  return it == cache_.end() ? nullptr : &it->second;
}

DesignEvaluation DesignEvaluator::evaluate(const DesignVariables& v, bool full_mesh, DesignResult* keep_design,
                                           fem::AnalysisResult* keep_fea) {
  const auto key = cache_key(v, full_mesh);
  if (!keep_design && !keep_fea) {
    auto it = cache_.find(key);
    if (it != cache_.end()) {
      ++hits_;
      return it->second;
    }
  }
  const double t0 = now_s();
  DesignEvaluation e;
  e.variables = v;
  const DesignConfig config = config_for(v, full_mesh);
  const OptimizeSettings& o = base_.optimize;
  try {
    auto prepared = prepared_.find(full_mesh);
    if (prepared == prepared_.end()) prepared = prepared_.emplace(full_mesh, prepare_design(scan_, config)).first;
    DesignResult design = complete_design(prepared->second, config);
    // The full-mesh check demands a printable cast; the coarse search only needs a clean FEA model
    // (TetGen's input) - a coarse cast's few folded triangles at the gap change its mass by far less than
    // the search's resolution.
    if (full_mesh) {
      require_valid_solid(design);
    } else if (!design.fea_model.report.valid()) {
      throw std::runtime_error("the coarse FEA model is not a clean solid (" +
                               std::to_string(design.fea_model.report.self_intersections) + " self-intersections)");
    }
    if (!design.pattern || design.pattern->holes.empty())
      throw std::invalid_argument("the design has no ventilation holes, so the paper's load case is empty");
    e.valid_geometry = true;
    e.mass_g = design.mass_g;
    const fem::AnalysisSpec spec = paper_analysis_spec(config, design);
    std::vector<std::array<int, 3>> triangles(design.fea_model.mesh.triangles.begin(), design.fea_model.mesh.triangles.end());
    fem::AnalysisResult fea = fem::analyze_surface(design.fea_model.mesh.vertices, triangles, spec);
    e.min_safety_factor = fea.min_safety_factor;
    e.max_displacement_mm = fea.max_displacement_mm;
    e.max_von_mises_mpa = fea.max_von_mises_gauss_mpa;
    e.max_von_mises_averaged_mpa = fea.max_von_mises_averaged_mpa;
    e.dofs = fea.solution.dofs;
    const double g_sf = 1.0 - e.min_safety_factor / o.min_safety_factor;      // <= 0 when safe
    const double g_u = e.max_displacement_mm / o.max_displacement_mm - 1.0;   // <= 0 when stiff enough
    e.violation = std::max({0.0, g_sf, g_u});
    e.feasible = e.violation == 0;
    e.binding = g_sf >= g_u ? "min_safety_factor" : "max_displacement_mm";
    if (keep_design) *keep_design = std::move(design);
    if (keep_fea) *keep_fea = std::move(fea);
  } catch (const std::exception& ex) {  // invalid geometry: infeasible, never a crash
    e.valid_geometry = false;
    e.feasible = false;
    e.invalid_reason = ex.what();
    e.binding = "valid geometry";
    e.violation = kInvalidPenalty;
  }
  e.seconds = now_s() - t0;
  cache_[key] = e;
  return e;
}

OptimizationResult optimize_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                                   const std::function<void(const std::string&)>& progress) {
  if (!config.marker) throw std::invalid_argument("optimize needs a \"marker\" in the config: without it there are no holes");
  if (!config.ventilation.enabled) throw std::invalid_argument("optimize needs ventilation.enabled = true");
  const OptimizeSettings& o = config.optimize;
  const double t_start = now_s();
  OptimizationResult result;
  DesignEvaluator evaluator(scan, config);

  DesignVariables start{config.ventilation.hole_diameter_mm, config.ventilation.holes_per_row, config.solid.thickness_mm};
  start = decode(encode(start, o), o);  // clamp into the ranges, rounded as every evaluation is
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };

  int n = 0;
  double best_mass = std::numeric_limits<double>::infinity();
  auto record = [&](const DesignEvaluation& e) {
    result.history.push_back(e);
    ++n;
    const DesignEvaluation& h = result.history.back();
    if (h.feasible) best_mass = std::min(best_mass, h.mass_g);
    const double elapsed = now_s() - t_start;
    const double eta = elapsed / n * std::max(0, o.max_evaluations - n);
    std::ostringstream line;
    line << "evaluation " << n << "/" << o.max_evaluations << ": d " << fmt(h.variables.hole_diameter_mm) << " mm, m "
         << h.variables.holes_per_row << ", t " << fmt(h.variables.thickness_mm) << " mm -> ";
    if (!h.valid_geometry)
      line << "invalid (" << h.invalid_reason.substr(0, 80) << ")";
    else
      line << fmt(h.mass_g, 4) << " g, SF " << fmt(h.min_safety_factor) << ", u " << fmt(h.max_displacement_mm) << " mm"
           << (h.feasible ? " feasible" : " infeasible");
    line << "; best " << (std::isfinite(best_mass) ? fmt(best_mass, 4) + " g" : std::string("none feasible")) << "; ETA "
         << fmt(eta, 3) << " s";
    say(line.str());
  };

  // Each NLopt call of objective or constraint evaluates (cached) at the rounded variables; the budget
  // counts distinct designs analysed, and the search is stopped from inside once it is spent.
  auto eval_at = [&](const std::vector<double>& x) -> DesignEvaluation {
    const DesignVariables v = decode(x, o);
    const std::size_t hits = evaluator.cache_hits();
    const bool spent = n >= o.max_evaluations || now_s() - t_start > o.time_limit_s;
    DesignEvaluation e = evaluator.evaluate(v, false);
    if (evaluator.cache_hits() == hits) {
      if (spent) throw nlopt::forced_stop();
      record(e);
    }
    return e;
  };
  result.start_coarse = evaluator.evaluate(start, false);
  record(result.start_coarse);
  if (!result.start_coarse.valid_geometry)
    throw std::invalid_argument("the start design is not valid: " + result.start_coarse.invalid_reason);

  nlopt::opt opt(nlopt::LN_COBYLA, 3);
  opt.set_lower_bounds(std::vector<double>(3, 0.0));
  opt.set_upper_bounds(std::vector<double>(3, 1.0));
  // Masses are O(10-100 g): scale by the start's mass so the objective is O(1) like the constraints.
  const double mass_scale = std::max(1.0, result.start_coarse.mass_g);
  struct Context {
    std::function<DesignEvaluation(const std::vector<double>&)> eval;
    double mass_scale;
    const OptimizeSettings* o;
  } ctx{eval_at, mass_scale, &o};
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        auto* c = static_cast<Context*>(data);
        const DesignEvaluation e = c->eval(x);
        return e.valid_geometry ? e.mass_g / c->mass_scale : kInvalidPenalty;
      },
      &ctx);
  opt.add_inequality_constraint(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        auto* c = static_cast<Context*>(data);
        const DesignEvaluation e = c->eval(x);
        if (!e.valid_geometry) return kInvalidPenalty;
        return std::max(1.0 - e.min_safety_factor / c->o->min_safety_factor,
                        e.max_displacement_mm / c->o->max_displacement_mm - 1.0);
      },
      &ctx, 1e-4);
  opt.set_maxeval(std::max(1, o.max_evaluations * 5));  // a safety net: repeats of rounded designs are free
  opt.set_maxtime(o.time_limit_s);
  opt.set_xtol_abs(1.0 / 200);
  opt.set_initial_step(std::vector<double>(3, 0.2));
  std::vector<double> x = encode(start, o);
  double f = 0;
  nlopt::result status = nlopt::FAILURE;
  try {
    status = opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    status = nlopt::FORCED_STOP;
  } catch (const std::exception& ex) {
    result.stop_reason = std::string("nlopt stopped: ") + ex.what();
  }
  if (result.stop_reason.empty()) result.stop_reason = stop_reason(status);
  if (status == nlopt::FORCED_STOP)
    result.stop_reason = n >= o.max_evaluations ? "max_evaluations reached" : "time_limit_s reached";
  result.evaluations = n;

  // Re-check at the full mesh: the start, then feasible coarse designs from the lightest, until one holds.
  say("re-analysing the start design at the full mesh size");
  result.start_full = evaluator.evaluate(start, true);
  std::vector<DesignEvaluation> candidates;
  for (const DesignEvaluation& e : result.history)
    if (e.feasible) candidates.push_back(e);
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.mass_g < b.mass_g; });
  for (std::size_t i = 0; i < candidates.size() && i < 3; ++i) {
    if (const DesignEvaluation* known = evaluator.cached(candidates[i].variables, true); known && !known->feasible)
      continue;  // already found unsafe at the full mesh (the start, typically)
    say("re-analysing candidate " + std::to_string(i + 1) + " (" + fmt(candidates[i].mass_g, 4) + " g coarse) at the full mesh size");
    DesignResult design;
    fem::AnalysisResult fea;
    const DesignEvaluation full = evaluator.evaluate(candidates[i].variables, true, &design, &fea);
    if (full.feasible) {
      result.optimum_coarse = candidates[i];
      result.optimum_full = full;
      result.found_feasible = true;
      result.best_design = std::move(design);
      result.best_fea = std::move(fea);
      break;
    }
  }
  if (!result.found_feasible) {
    // No feasible design: report the one closest to feasibility (never labelled optimal).
    const DesignEvaluation* closest = &result.history.front();
    for (const DesignEvaluation& e : result.history)
      if (e.violation < closest->violation) closest = &e;
    result.optimum_coarse = *closest;
    say("no feasible design found; re-analysing the closest one at the full mesh size");
    result.optimum_full = evaluator.evaluate(closest->variables, true, &result.best_design, &result.best_fea);
  } else if (result.start_full.feasible && result.start_full.mass_g <= result.optimum_full.mass_g) {
    // The start itself is the lightest safe design found.
    result.optimum_coarse = result.start_coarse;
    result.optimum_full = evaluator.evaluate(start, true, &result.best_design, &result.best_fea);
  }
  result.wall_s = now_s() - t_start;
  return result;
}

}  // namespace orthocast::optimize
