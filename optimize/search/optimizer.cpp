#include "optimize/search/optimizer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "optimize/pipeline/design_outputs.hpp"

namespace orthocast::optimize {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The search runs on x in [0, 1]^n (each variable scaled to its range): COBYLA's trust region is isotropic.
DesignPoint decode(const std::vector<double>& x, const OptimizeSettings& o) {
  DesignPoint p;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto& [lo, hi] = o.ranges.at(design_variables()[i].name);
    p.push_back(lo + x[i] * (hi - lo));
  }
  return rounded(p);
}

std::vector<double> encode(const DesignPoint& p, const OptimizeSettings& o) {
  std::vector<double> x;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& [lo, hi] = o.ranges.at(design_variables()[i].name);
    x.push_back(std::clamp((p[i] - lo) / (hi - lo), 0.0, 1.0));
  }
  return x;
}

std::string stop_reason(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached (the design stopped changing)";
    case nlopt::MAXEVAL_REACHED:
      return "max_evaluations reached";
    case nlopt::MAXTIME_REACHED:
      return "time_limit_s reached";
    default:
      return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

// The search's state: the evaluator, the history, the budget, and the progress lines.
class Search {
 public:
  Search(const geometry::ImportedScan& scan, const DesignConfig& config,
         const std::function<void(const std::string&)>& progress)
      : config_(config),
        o_(config.optimize),
        evaluator_(scan, config),
        progress_(progress),
        t_start_(now_s()) {}

  OptimizationResult run() {
    const DesignPoint start =
        decode(encode(design_point_of(config_), o_), o_);  // clamped and rounded as every evaluation
    result_.start_coarse = evaluator_.evaluate(start, false);
    record(result_.start_coarse);
    if (!result_.start_coarse.valid_geometry)
      throw std::invalid_argument("the start design is not valid: " + result_.start_coarse.invalid_reason);
    run_cobyla(start);
    result_.evaluations = n_;
    verify_at_full_mesh(start);
    check_best_hot_spot();
    result_.wall_s = now_s() - t_start_;
    return std::move(result_);
  }

 private:
  void say(const std::string& line) const {
    if (progress_) progress_(line);
  }

  void record(const DesignEvaluation& e) {
    result_.history.push_back(e);
    ++n_;
    if (e.feasible) best_mass_ = std::min(best_mass_, e.mass_g);
    const double elapsed = now_s() - t_start_;
    const double eta = elapsed / n_ * std::max(0, o_.max_evaluations - n_);
    std::string line = fmt::format("evaluation {}/{}: {} -> ", n_, o_.max_evaluations, describe(e.variables));
    if (!e.valid_geometry)
      line += "invalid (" + e.invalid_reason.substr(0, 80) + ")";
    else
      line += fmt::format("{:.4g} g, SF {:.3g}, u {:.3g} mm {}", e.mass_g, e.min_safety_factor,
                          e.max_displacement_mm, e.feasible ? "feasible" : "infeasible");
    line += "; best " +
            (std::isfinite(best_mass_) ? fmt::format("{:.4g} g", best_mass_) : std::string("none feasible")) +
            fmt::format("; ETA {:.3g} s", eta);
    say(line);
  }

  // Each NLopt call of objective or constraint evaluates (cached) at the rounded variables; the budget
  // counts distinct designs analysed, and the search is stopped from inside once it is spent.
  DesignEvaluation evaluate_at(const std::vector<double>& x) {
    const DesignPoint p = decode(x, o_);
    const std::size_t hits = evaluator_.cache_hits();
    const bool spent = n_ >= o_.max_evaluations || now_s() - t_start_ > o_.time_limit_s;
    DesignEvaluation e = evaluator_.evaluate(p, false);
    if (evaluator_.cache_hits() == hits) {
      if (spent) throw nlopt::forced_stop();
      record(e);
    }
    return e;
  }

  void run_cobyla(const DesignPoint& start) {
    const unsigned n = static_cast<unsigned>(start.size());
    nlopt::opt opt(nlopt::LN_COBYLA, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    // Masses are O(10-100 g): scale by the start's mass so the objective is O(1) like the constraints.
    mass_scale_ = std::max(1.0, result_.start_coarse.mass_g);
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* self) {
          auto* s = static_cast<Search*>(self);
          const DesignEvaluation e = s->evaluate_at(x);
          return e.valid_geometry ? e.mass_g / s->mass_scale_ : kInvalidDesignPenalty;
        },
        this);
    opt.add_inequality_constraint(
        [](const std::vector<double>& x, std::vector<double>&, void* self) {
          return static_cast<Search*>(self)->evaluate_at(x).constraint;
        },
        this, 1e-4);
    opt.set_maxeval(
        std::max(1, o_.max_evaluations * 5));  // a safety net: repeats of rounded designs are free
    opt.set_maxtime(o_.time_limit_s);
    opt.set_xtol_abs(1.0 / 200);
    opt.set_initial_step(std::vector<double>(n, 0.2));
    std::vector<double> x = encode(start, o_);
    double f = 0;
    nlopt::result status = nlopt::FAILURE;
    try {
      status = opt.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
      status = nlopt::FORCED_STOP;
    } catch (const std::exception& ex) {
      result_.stop_reason = std::string("nlopt stopped: ") + ex.what();
    }
    if (result_.stop_reason.empty()) result_.stop_reason = stop_reason(status);
    if (status == nlopt::FORCED_STOP)
      result_.stop_reason = n_ >= o_.max_evaluations ? "max_evaluations reached" : "time_limit_s reached";
  }

  // Re-check at the full mesh: the start, then feasible coarse designs from the lightest, until one holds;
  // with none, the design closest to feasibility (never labelled optimal).
  void verify_at_full_mesh(const DesignPoint& start) {
    say("re-analysing the start design at the full mesh size");
    result_.start_full = evaluator_.evaluate(start, true);
    std::vector<DesignEvaluation> candidates;
    for (const DesignEvaluation& e : result_.history)
      if (e.feasible) candidates.push_back(e);
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& a, const auto& b) { return a.mass_g < b.mass_g; });
    for (std::size_t i = 0; i < candidates.size() && i < 3; ++i) {
      if (const DesignEvaluation* known = evaluator_.cached(candidates[i].variables, true);
          known && !known->feasible)
        continue;  // already found unsafe at the full mesh (the start, typically)
      say(fmt::format("re-analysing candidate {} ({:.4g} g coarse) at the full mesh size", i + 1,
                      candidates[i].mass_g));
      DesignResult design;
      fem::AnalysisResult fea;
      const DesignEvaluation full = evaluator_.evaluate(candidates[i].variables, true, &design, &fea);
      if (full.feasible) {
        result_.optimum_coarse = candidates[i];
        result_.optimum_full = full;
        result_.found_feasible = true;
        result_.best_design = std::move(design);
        result_.best_fea = std::move(fea);
        break;
      }
    }
    if (!result_.found_feasible) {
      const DesignEvaluation* closest = &result_.history.front();
      for (const DesignEvaluation& e : result_.history)
        if (e.violation < closest->violation) closest = &e;
      result_.optimum_coarse = *closest;
      say("no feasible design found; re-analysing the closest one at the full mesh size");
      result_.optimum_full =
          evaluator_.evaluate(closest->variables, true, &result_.best_design, &result_.best_fea);
    } else if (result_.start_full.feasible && result_.start_full.mass_g <= result_.optimum_full.mass_g) {
      // The start itself is the lightest safe design found.
      result_.optimum_coarse = result_.start_coarse;
      result_.optimum_full = evaluator_.evaluate(start, true, &result_.best_design, &result_.best_fea);
    }
  }

  // The error bar of the chosen design's safety factor (fem::check_hot_spot).
  void check_best_hot_spot() {
    if (!result_.optimum_full.valid_geometry) return;
    say("checking the chosen design's safety factor at a mesh halved at its hot spot");
    const DesignConfig config = evaluator_.config_for(result_.optimum_full.variables, true);
    const std::vector<std::array<int, 3>> triangles(result_.best_design.fea_model.mesh.triangles.begin(),
                                                    result_.best_design.fea_model.mesh.triangles.end());
    try {
      result_.best_hot_spot =
          fem::check_hot_spot(result_.best_design.fea_model.mesh.vertices, triangles,
                              design_analysis_spec(config, result_.best_design), result_.best_fea);
    } catch (const std::exception& ex) {  // reported as missing, never a crash
      say(std::string("the hot-spot check failed: ") + ex.what());
    }
  }

  const DesignConfig& config_;
  const OptimizeSettings& o_;
  DesignEvaluator evaluator_;
  const std::function<void(const std::string&)>& progress_;
  const double t_start_;
  OptimizationResult result_;
  int n_ = 0;
  double best_mass_ = std::numeric_limits<double>::infinity();
  double mass_scale_ = 1;
};

}  // namespace

OptimizationResult optimize_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                                   const std::function<void(const std::string&)>& progress) {
  if (!config.marker)
    throw std::invalid_argument("optimize needs a \"marker\" in the config: without it there are no holes");
  if (!config.ventilation.enabled) throw std::invalid_argument("optimize needs ventilation.enabled = true");
  return Search(scan, config, progress).run();
}

}  // namespace orthocast::optimize
