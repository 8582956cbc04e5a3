#include "optimize/search/optimizer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <optional>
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

// The search's state: the evaluator, the model correction, the history, the budget, the progress lines.
//
// Strategy (ARCHITECTURE.md, "Search"): COBYLA on the cheap search model (a patch of the cast round the
// loaded holes, search_patch.hpp), its safety factor and displacement scaled by their whole-cast / patch
// ratios at the latest whole-cast analysis (first the start's: a one-point multi-fidelity correction, as
// the patch's clamped cut is a little stiffer than the cast it stands for). The lightest design the search
// calls feasible is verified on the whole cast at the check mesh; if it fails, the ratios are
// recalibrated at it and the search goes on from there, until one verifies or the budget is spent.
class Search {
 public:
  Search(const geometry::ImportedScan& scan, const DesignConfig& config,
         const std::function<void(const std::string&)>& progress, const std::atomic<bool>* interrupt)
      : config_(config),
        o_(config.optimize),
        evaluator_(scan, config),
        progress_(progress),
        interrupt_(interrupt),
        t_start_(now_s()) {}

  OptimizationResult run() {
    const DesignPoint start =
        decode(encode(design_point_of(config_), o_), o_);  // clamped and rounded as every evaluation
    result_.start_coarse = evaluate_search(start);
    if (!result_.start_coarse.valid_geometry)
      throw std::invalid_argument("the start design is not valid: " + result_.start_coarse.invalid_reason);
    say("analysing the start design on the whole cast at the check mesh (calibrates the search model)");
    verify(start, result_.start_coarse, result_.start_full);
    calibrate(result_.start_coarse, result_.start_full);  // also corrects the history, the start's included
    result_.start_coarse = result_.history.front();

    DesignPoint from = start;
    std::vector<DesignPoint> rejected;
    for (int verification = 1; !interrupted(); ++verification) {
      search_from(from);
      const DesignEvaluation* candidate = lightest_unverified(rejected);
      if (!candidate || interrupted()) break;
      const DesignEvaluation coarse = *candidate;
      say(fmt::format("verifying {} ({:.4g} g, search SF {:.3g}) on the whole cast",
                      describe(coarse.variables), coarse.mass_g, coarse.min_safety_factor));
      DesignEvaluation full;
      verify(coarse.variables, coarse, full);
      if (full.feasible || verification == kMaxVerifications) break;
      rejected.push_back(coarse.variables);
      if (full.valid_geometry) calibrate(evaluator_.cached_raw(coarse.variables), full);
      from = coarse.variables;
      say(fmt::format("not verified (SF {:.3g}); the search goes on with the model recalibrated there",
                      full.min_safety_factor));
    }
    result_.evaluations = n_;
    if (n_ >= o_.max_evaluations) result_.stop_reason = "max_evaluations reached";
    // (else the last COBYLA run's reason: its own convergence, or the budget it was given)
    if (now_s() - t_start_ > o_.time_limit_s) result_.stop_reason = "time_limit_s reached";
    if (interrupted()) result_.stop_reason = "interrupted (SIGINT): the best verified design so far";
    choose_optimum();
    if (!interrupted()) check_best_hot_spot();
    result_.wall_s = now_s() - t_start_;
    return std::move(result_);
  }

 private:
  void say(const std::string& line) const {
    if (progress_) progress_(line);
  }
  bool interrupted() const { return interrupt_ && interrupt_->load(); }
  // COBYLA's share of the budget: the rest is kept for polish_thickness.
  int kept_for_polish() const { return polished_ ? 0 : std::min(6, o_.max_evaluations / 5); }
  bool search_budget_spent() const {
    return n_ >= o_.max_evaluations - kept_for_polish() || now_s() - t_start_ > o_.time_limit_s;
  }

  // The patch's answer scaled to the whole cast's (model_correction); whole-cast answers pass unchanged.
  DesignEvaluation corrected(DesignEvaluation e) const {
    if (e.model != "patch" || !e.valid_geometry) return e;
    e.model_correction = sf_scale_;
    e.min_safety_factor *= sf_scale_;
    e.max_von_mises_mpa /= sf_scale_;
    e.max_von_mises_averaged_mpa /= sf_scale_;
    e.max_displacement_mm *= u_scale_;
    // The search asks a little more than the limits (kSearchSafetyMargin).
    OptimizeSettings search_limits = o_;
    search_limits.min_safety_factor *= 1 + kSearchSafetyMargin;
    search_limits.max_displacement_mm /= 1 + kSearchSafetyMargin;
    apply_limits(e, search_limits);
    return e;
  }

  // `search`: the patch's own (uncorrected) answer at the design `whole` analysed.
  void calibrate(const DesignEvaluation& search, const DesignEvaluation& whole) {
    if (search.model != "patch" || !search.valid_geometry || !whole.valid_geometry) return;
    if (search.min_safety_factor > 0) sf_scale_ = whole.min_safety_factor / search.min_safety_factor;
    if (search.max_displacement_mm > 0) u_scale_ = whole.max_displacement_mm / search.max_displacement_mm;
    say(
        fmt::format("search model calibrated at {}: safety factor x {:.3f}, displacement x {:.3f} "
                    "(whole cast / patch)",
                    describe(search.variables), sf_scale_, u_scale_));
    best_mass_ = std::numeric_limits<double>::infinity();  // the search's best, in the recalibrated model
    for (DesignEvaluation& e : result_.history) {
      if (e.model != "patch") continue;
      e = corrected(evaluator_.cached_raw(e.variables));
      if (e.feasible) best_mass_ = std::min(best_mass_, e.mass_g);
    }
  }

  // A search evaluation (cached), corrected and, when new, recorded with a progress line.
  DesignEvaluation evaluate_search(const DesignPoint& p) {
    const std::size_t hits = evaluator_.cache_hits();
    DesignEvaluation e = corrected(evaluator_.evaluate(p, false));
    if (evaluator_.cache_hits() == hits) record(e);
    return e;
  }

  void record(const DesignEvaluation& e) {
    result_.history.push_back(e);
    ++n_;
    search_s_ += e.seconds;
    if (e.feasible) best_mass_ = std::min(best_mass_, e.mass_g);
    std::string line = fmt::format("evaluation {}/{}: {} -> ", n_, o_.max_evaluations, describe(e.variables));
    if (!e.valid_geometry)
      line += "invalid (" + e.invalid_reason.substr(0, 80) + ")";
    else
      line += fmt::format("{:.4g} g, SF {:.3g}, u {:.3g} mm {}", e.mass_g, e.min_safety_factor,
                          e.max_displacement_mm, e.feasible ? "feasible" : "infeasible");
    line += "; best " +
            (std::isfinite(best_mass_) ? fmt::format("{:.4g} g", best_mass_) : std::string("none feasible")) +
            fmt::format("; ETA {:.0f} s", eta_s());
    say(line);
  }

  // The remaining search evaluations at their mean cost, one verification and the hot-spot check (about
  // twice a whole-cast analysis) - before the first whole-cast analysis, ten search evaluations each.
  double eta_s() const {
    const double per = n_ ? search_s_ / n_ : 0;
    const double whole = whole_s_ > 0 ? whole_s_ : 10 * per;
    const double search_left = std::min(per * std::max(0, o_.max_evaluations - n_),
                                        std::max(0.0, o_.time_limit_s - (now_s() - t_start_)));
    return search_left + (whole_s_ > 0 ? 1 : 2) * whole + 1.2 * whole;
  }

  // Each NLopt call of objective or constraint evaluates (cached) at the rounded variables; the budget
  // counts distinct designs analysed, and the search is stopped from inside once it is spent.
  DesignEvaluation evaluate_at(const std::vector<double>& x) {
    const DesignPoint p = decode(x, o_);
    if (interrupted()) throw nlopt::forced_stop();
    if (search_budget_spent() && !evaluator_.cached(p, false)) throw nlopt::forced_stop();
    return evaluate_search(p);
  }

  // COBYLA from `from`, then from the restart seeds while the budget lasts: COBYLA is local and stops
  // when its trust region shrinks below the variables' resolution, typically in 15-25 evaluations.
  void search_from(const DesignPoint& from) {
    run_cobyla(from);
    if (seeds_.empty()) seeds_ = restart_seeds();
    run_seeds();
    polish_thickness();
    // What the thinning did not need goes to the seeds left.
    polished_ = true;
    run_seeds();
  }

  // COBYLA from each seed left while the search's budget lasts.
  void run_seeds() {
    while (!seeds_.empty() && !search_budget_spent() && !interrupted()) {
      const DesignPoint seed = seeds_.back();
      seeds_.pop_back();
      say("restarting the search from " + describe(seed));
      run_cobyla(seed);
    }
  }

  // COBYLA's answers keep some slack in the safety factor (it stops when its steps shrink, not on the
  // constraint): for the lightest search-feasible designs of distinct (d, m), thin the wall to where the
  // safety factor meets the search's limit - first as if it scaled as t^2, then by the secant through the
  // feasible and the infeasible wall - within the evaluations kept back for it.
  void polish_thickness() {
    const std::size_t t_index = design_variables().size() - 1;
    const double per_unit = design_variables()[t_index].per_unit;
    const double target = o_.min_safety_factor * (1 + kSearchSafetyMargin);
    std::vector<DesignEvaluation> candidates;
    for (const DesignEvaluation& e : result_.history)
      if (e.feasible) candidates.push_back(e);
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& a, const auto& b) { return a.mass_g < b.mass_g; });
    std::vector<DesignPoint> polished;  // (d, m) pairs done
    for (const DesignEvaluation& start : candidates) {
      if (polished.size() == 2 || n_ >= o_.max_evaluations || interrupted()) break;
      DesignPoint dm = start.variables;
      dm[t_index] = 0;
      if (std::find(polished.begin(), polished.end(), dm) != polished.end()) continue;
      polished.push_back(dm);
      DesignEvaluation feasible = start;
      std::optional<DesignEvaluation> infeasible;
      for (int step = 0; step < 3 && n_ < o_.max_evaluations && !interrupted(); ++step) {
        const double t1 = feasible.variables[t_index], sf1 = feasible.min_safety_factor;
        if (sf1 <= target * 1.005) break;  // on the limit already
        double p = 2;                      // SF ~ t^p: plate bending first, then the secant's exponent
        if (infeasible && infeasible->valid_geometry && infeasible->min_safety_factor > 0)
          p = std::log(sf1 / infeasible->min_safety_factor) / std::log(t1 / infeasible->variables[t_index]);
        if (!(p > 0.5) || !std::isfinite(p)) break;
        DesignPoint next = feasible.variables;
        next[t_index] = std::ceil(t1 * std::pow(target / sf1, 1 / p) * per_unit - 1e-9) / per_unit;
        next = decode(encode(next, o_), o_);
        if (next[t_index] >= t1 || evaluator_.cached(next, false)) break;
        say("thinning the wall of " + describe(feasible.variables) + " to the limit");
        const DesignEvaluation e = evaluate_search(next);
        if (e.feasible)
          feasible = e;
        else
          infeasible = e;
      }
    }
  }

  // The corners of the hole-diameter x holes-per-row range (a fifth in from each bound) and its centre,
  // each with the thickness at which the best design found so far would just meet the safety factor if
  // it scaled as t^2 (a plate in bending): the structure of the problem - mass falls with d and m and
  // rises with t, the safety factor the reverse - puts the optimum on the constraint, anywhere in (d, m).
  std::vector<DesignPoint> restart_seeds() const {
    const DesignEvaluation* ref = &result_.start_coarse;
    for (const DesignEvaluation& e : result_.history)
      if (e.feasible && e.mass_g < ref->mass_g) ref = &e;
    const std::size_t t_index = design_variables().size() - 1;  // thickness: the table's last row
    double t = ref->variables[t_index];
    if (ref->valid_geometry && ref->min_safety_factor > 0)
      t *= std::sqrt(o_.min_safety_factor / ref->min_safety_factor);
    std::vector<DesignPoint> seeds;
    for (const auto& [fd, fm] :
         std::vector<std::pair<double, double>>{{0.5, 0.5}, {0.2, 0.8}, {0.8, 0.2}, {0.2, 0.2}, {0.8, 0.8}}) {
      std::vector<double> x = encode(ref->variables, o_);
      x[0] = fd, x[1] = fm;
      DesignPoint p = decode(x, o_);
      p[t_index] = t;
      seeds.push_back(decode(encode(p, o_), o_));
    }
    return seeds;  // used from the back: the (0.8, 0.8) corner, the lightest, first
  }

  void run_cobyla(const DesignPoint& from) {
    const unsigned n = static_cast<unsigned>(from.size());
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
    opt.set_xtol_abs(1.0 / 200);
    opt.set_initial_step(std::vector<double>(n, from == design_point_of(config_) ? 0.2 : 0.1));
    std::vector<double> x = encode(from, o_);
    double f = 0;
    nlopt::result status = nlopt::FAILURE;
    try {
      status = opt.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
      status = nlopt::FORCED_STOP;
    } catch (const std::exception& ex) {
      result_.stop_reason = std::string("nlopt stopped: ") + ex.what();
      return;
    }
    result_.stop_reason = stop_reason(status);
    if (status == nlopt::FORCED_STOP)
      result_.stop_reason =
          now_s() - t_start_ > o_.time_limit_s ? "time_limit_s reached" : "max_evaluations reached";
  }

  // The lightest design the (current) corrected search model calls feasible, not yet rejected.
  const DesignEvaluation* lightest_unverified(const std::vector<DesignPoint>& rejected) {
    const DesignEvaluation* best = nullptr;
    for (DesignEvaluation& e : result_.history) {
      e = corrected(evaluator_.cached_raw(e.variables));
      if (!e.feasible || std::find(rejected.begin(), rejected.end(), e.variables) != rejected.end()) continue;
      if (evaluator_.cached(e.variables, true)) continue;  // verified already (the start)
      if (!best || e.mass_g < best->mass_g) best = &e;
    }
    return best;
  }

  // The whole-cast analysis at the check mesh; the lightest verified design's outputs are kept.
  void verify(const DesignPoint& p, const DesignEvaluation& search, DesignEvaluation& full) {
    DesignResult design;
    fem::AnalysisResult fea;
    full = evaluator_.evaluate(p, true, &design, &fea);
    whole_s_ = full.seconds;
    verified_.push_back({search, full});
    if (full.feasible && (!best_verified_ || full.mass_g < best_verified_->second.mass_g)) {
      best_verified_ = verified_.back();
      result_.best_design = std::move(design);
      result_.best_fea = std::move(fea);
    } else if (!best_verified_ && (!closest_ || full.violation < closest_->second.violation)) {
      closest_ = verified_.back();
      closest_design_ = std::move(design);
      closest_fea_ = std::move(fea);
    }
  }

  // The lightest verified design; with none, the whole-cast-analysed design closest to feasibility (never
  // labelled optimal).
  void choose_optimum() {
    if (best_verified_) {
      result_.found_feasible = true;
      result_.optimum_coarse = best_verified_->first;
      result_.optimum_full = best_verified_->second;
      return;
    }
    result_.optimum_coarse = closest_->first;
    result_.optimum_full = closest_->second;
    result_.best_design = std::move(closest_design_);
    result_.best_fea = std::move(closest_fea_);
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
  const std::atomic<bool>* interrupt_;
  const double t_start_;
  OptimizationResult result_;
  int n_ = 0;
  double search_s_ = 0, whole_s_ = 0;
  double best_mass_ = std::numeric_limits<double>::infinity();
  double mass_scale_ = 1;
  double sf_scale_ = 1, u_scale_ = 1;
  using Verified = std::pair<DesignEvaluation, DesignEvaluation>;  // search, whole cast
  std::vector<Verified> verified_;
  std::vector<DesignPoint> seeds_;
  bool polished_ = false;  // the walls have been thinned: the evaluations kept for it are free
  static constexpr int kMaxVerifications = 3;
  std::optional<Verified> best_verified_, closest_;
  DesignResult closest_design_;
  fem::AnalysisResult closest_fea_;
};

}  // namespace

OptimizationResult optimize_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                                   const std::function<void(const std::string&)>& progress,
                                   const std::atomic<bool>* interrupt) {
  if (!config.marker)
    throw std::invalid_argument("optimize needs a \"marker\" in the config: without it there are no holes");
  if (!config.ventilation.enabled) throw std::invalid_argument("optimize needs ventilation.enabled = true");
  return Search(scan, config, progress, interrupt).run();
}

}  // namespace orthocast::optimize
