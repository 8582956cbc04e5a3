#include "optimize/search/optimizer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "optimize/load_case/search_patch.hpp"
#include "optimize/pipeline/design_outputs.hpp"
#include "optimize/pipeline/solid_analysis.hpp"
#include "optimize/search/response_surface.hpp"

namespace orthocast::optimize {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The search's state: the evaluator, the model correction, the history, the budget, the progress lines.
//
// Strategy (ARCHITECTURE.md, "Search"): a trust-region response-surface search (response_surface.hpp) on the
// cheap search models (a patch of the cast round the loaded holes, search_patch.hpp; a shell of the whole
// cast for the rim cases, shell_model.hpp), each case's safety factor and displacement scaled by their
// whole-cast / search-model ratios measured at the verified designs (a multi-fidelity correction: the patch's
// clamped cut is a little stiffer than the cast it stands for, the shell's facets cut the holes' rims as
// polygons, and both by amounts that move with the design; ratio_at blends them). The start is analysed on
// the whole cast first. Each design the search converges on is verified on the whole cast at the check mesh;
// the ratios are measured there too and, with budget left, the search goes on (lighter if it passed with
// room, thicker if it failed), until the budget is spent or max_verifications() designs past the start are
// verified. The answer is the lightest design that passed its verification (the start included).
class Search {
 public:
  Search(const geometry::ImportedScan& scan, const DesignConfig& config,
         const std::function<void(const std::string&)>& progress, const std::atomic<bool>* interrupt)
      : config_(config),
        o_(config.optimize),
        space_(o_),
        evaluator_(scan, config),
        progress_(progress),
        interrupt_(interrupt),
        t_start_(now_s()),
        strategy_(o_,
                  {o_.min_safety_factor * (1 + kSearchSafetyMargin),
                   o_.max_displacement_mm / (1 + kSearchSafetyMargin)},
                  [this](const DesignPoint& p) { return evaluate_search(p); }) {}

  OptimizationResult run() {
    const DesignPoint start =
        space_.decode(space_.encode(space_.point_of(config_)));  // clamped and rounded as every evaluation
    result_.start_coarse = evaluate_search(start);
    if (!result_.start_coarse.valid_geometry)
      throw std::invalid_argument("the start design is not valid: " + result_.start_coarse.invalid_reason);
    say("analysing the start design on the whole cast at the check mesh (calibrates the search models)");
    DesignEvaluation start_full;
    verify(start, result_.start_coarse, start_full);
    calibrate(result_.start_coarse, start_full);

    using Stop = ResponseSurfaceSearch::Stop;
    std::vector<DesignPoint> rejected;
    const auto more = [this] { return !search_budget_spent() && !interrupted(); };
    Stop stop = Stop::budget;
    for (int verification = 0; verification < max_verifications() && !interrupted();) {
      stop = strategy_.run(start, more);
      const DesignEvaluation* candidate = lightest_unverified(rejected);
      if (interrupted()) break;
      if (!candidate) {
        if (stop == Stop::converged) continue;  // nothing lighter than the verified: explore the budget left
        break;
      }
      ++verification;
      const DesignEvaluation coarse = *candidate;
      say(fmt::format("verifying {} ({:.4g} g, search SF {:.3g}) on the whole cast",
                      space_.describe(coarse.variables), coarse.mass_g, coarse.min_safety_factor));
      DesignEvaluation full;
      verify(coarse.variables, coarse, full);
      if (!full.feasible) rejected.push_back(coarse.variables);
      if (full.valid_geometry) calibrate(evaluator_.cached_raw(coarse.variables), full);
      // Budget spent: a failed candidate gives way to the next lightest in the recalibrated model; a passed
      // one is the answer.
      if ((stop != Stop::converged && full.feasible) || verification == max_verifications()) break;
      strategy_.reopen();
      say(fmt::format("{} (SF {:.3g}); the search goes on with the model recalibrated there",
                      full.feasible ? "verified" : "not verified", full.min_safety_factor));
    }
    result_.evaluations = n_;
    result_.stop_reason =
        stop == Stop::budget ? "max_evaluations reached"
        : stop == Stop::exhausted
            ? "converged, nothing left to explore"
            : fmt::format("converged; {} designs verified, the most it verifies", max_verifications());
    if (stop == Stop::budget && now_s() - t_start_ > o_.time_limit_s)
      result_.stop_reason = "time_limit_s reached";
    if (strategy_.converged_after() > 0 && stop == Stop::budget)
      result_.stop_reason += fmt::format(" (first converged after {} designs)", strategy_.converged_after());
    if (interrupted()) result_.stop_reason = "interrupted (SIGINT): the best verified design so far";
    choose_optimum();
    report_start();
    check_best_hot_spot();
    build_printed_design();
    result_.wall_s = now_s() - t_start_;
    return std::move(result_);
  }

 private:
  void say(const std::string& line) const {
    if (progress_) progress_(line);
  }
  bool interrupted() const { return interrupt_ && interrupt_->load(); }
  // Whole-cast verifications past the start: one costs about fifteen search evaluations, so one for every
  // twenty of the budget (two to five) keeps the search the larger share.
  int max_verifications() const { return std::clamp(o_.max_evaluations / 20, 2, 5); }
  bool search_budget_spent() const {
    return n_ >= o_.max_evaluations || now_s() - t_start_ > o_.time_limit_s;
  }

  // The search models' answers scaled to the whole cast's, case by case, by the ratios measured at the
  // verified designs (ratio_at); whole-cast answers pass unchanged.
  DesignEvaluation corrected(DesignEvaluation e) const {
    if (!e.valid_geometry || e.model == "whole cast") return e;
    const double sf_before = e.min_safety_factor;
    for (CaseEvaluation& c : e.cases) {
      if (c.model == "whole cast") continue;
      const std::optional<Ratio> r = ratio_at(e.variables, c.name);
      if (!r) continue;
      c.correction = r->safety_factor;
      c.displacement_correction = r->displacement;
      c.min_safety_factor *= c.correction;
      c.max_displacement_mm *= c.displacement_correction;
    }
    // The search asks a little more than the limits (kSearchSafetyMargin).
    OptimizeSettings search_limits = o_;
    search_limits.min_safety_factor *= 1 + kSearchSafetyMargin;
    search_limits.max_displacement_mm /= 1 + kSearchSafetyMargin;
    summarize_cases(e, search_limits, kSearchSafetyMargin);
    if (e.min_safety_factor > 0) {
      e.max_von_mises_mpa *= sf_before / e.min_safety_factor;
      e.max_von_mises_averaged_mpa *= sf_before / e.min_safety_factor;
    }
    return e;
  }

  // Whole cast / search model, safety factor and displacement, for one case.
  struct Ratio {
    double safety_factor = 1, displacement = 1;
  };
  // The ratios measured at one verified design.
  struct Calibration {
    std::vector<double> at;  // the design, encoded in [0, 1]^n
    std::map<std::string, Ratio> cases;
  };

  // A case's ratios at design p: the measured ones at a verified design, elsewhere their
  // inverse-square-distance blend in log space (Shepard's interpolation over the designs in [0, 1]^n). Why a
  // blend and not the latest: the ratio moves with the design (the shell under-resolves big holes near the
  // loaded rim, the patch's clamped cut stiffens a thin wall more), by up to ~30 % across the ranges
  // (validation/README.md); each verified design corrects the search near itself and leaves the rest of the
  // space to the others. None before any calibration.
  std::optional<Ratio> ratio_at(const DesignPoint& p, const std::string& name) const {
    const std::vector<double> x = space_.encode(p);
    double weights = 0, log_sf = 0, log_u = 0;
    for (const Calibration& cal : calibrations_) {
      const auto it = cal.cases.find(name);
      if (it == cal.cases.end()) continue;
      double d2 = 0;
      for (std::size_t i = 0; i < x.size(); ++i) d2 += (x[i] - cal.at[i]) * (x[i] - cal.at[i]);
      if (d2 < 1e-18) return it->second;
      const double w = 1 / d2;
      weights += w;
      log_sf += w * std::log(it->second.safety_factor);
      log_u += w * std::log(it->second.displacement);
    }
    if (weights == 0) return std::nullopt;
    return Ratio{std::exp(log_sf / weights), std::exp(log_u / weights)};
  }

  // `search`: the search models' own (uncorrected) answer at the design `whole` analysed; each case's
  // ratios are the whole cast's figure over its search model's there.
  void calibrate(const DesignEvaluation& search, const DesignEvaluation& whole) {
    if (search.model == "whole cast" || !search.valid_geometry || !whole.valid_geometry) return;
    Calibration cal{space_.encode(search.variables), {}};
    std::string line;
    auto finite_positive = [](double v) { return std::isfinite(v) && v > 0; };
    for (const CaseEvaluation& s : search.cases) {
      const auto w = std::find_if(whole.cases.begin(), whole.cases.end(),
                                  [&](const CaseEvaluation& c) { return c.name == s.name; });
      if (s.model == "whole cast" || w == whole.cases.end()) continue;
      Ratio r = ratio_at(search.variables, s.name).value_or(Ratio{});
      if (finite_positive(s.min_safety_factor) && finite_positive(w->min_safety_factor))
        r.safety_factor = w->min_safety_factor / s.min_safety_factor;
      if (finite_positive(s.max_displacement_mm) && finite_positive(w->max_displacement_mm))
        r.displacement = w->max_displacement_mm / s.max_displacement_mm;
      cal.cases[s.name] = r;
      line += fmt::format("{}{} ({}) SF x {:.3f}, u x {:.3f}", line.empty() ? "" : "; ", s.name, s.model,
                          r.safety_factor, r.displacement);
    }
    calibrations_.push_back(std::move(cal));
    say(fmt::format("search models calibrated at {} (whole cast / search model): {}",
                    space_.describe(search.variables), line));
    best_mass_ = std::numeric_limits<double>::infinity();  // the search's best, in the recalibrated model
    for (DesignEvaluation& e : result_.history) {
      if (e.model == "whole cast") continue;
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
    std::string line =
        fmt::format("evaluation {}/{}: {} -> ", n_, o_.max_evaluations, space_.describe(e.variables));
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

  // The remaining search evaluations at their mean cost and one verification (the last whole-cast analysis
  // with its hot-spot check, a little longer for the lighter design's finer holes) - before the first,
  // fifteen search evaluations each for the start's and the answer's.
  double eta_s() const {
    const double per = n_ ? search_s_ / n_ : 0;
    const double whole = whole_s_ > 0 ? 1.3 * whole_s_ : 15 * per;
    const double search_left = std::min(per * std::max(0, o_.max_evaluations - n_),
                                        std::max(0.0, o_.time_limit_s - (now_s() - t_start_)));
    return search_left + (whole_s_ > 0 ? 1 : 2) * whole;
  }

  // The lightest design the corrected search model calls feasible, not yet verified, and lighter than the
  // lightest verified one (the history holds the current correction: calibrate() re-corrects it).
  const DesignEvaluation* lightest_unverified(const std::vector<DesignPoint>& rejected) const {
    const DesignEvaluation* best = nullptr;
    const double verified_mass =
        best_verified_ ? best_verified_->whole_cast.mass_g : std::numeric_limits<double>::infinity();
    for (const DesignEvaluation& e : result_.history) {
      if (!e.feasible || std::find(rejected.begin(), rejected.end(), e.variables) != rejected.end()) continue;
      if (evaluator_.cached(e.variables, true) || e.mass_g >= verified_mass) continue;
      if (!best || e.mass_g < best->mass_g) best = &e;
    }
    return best;
  }

  // The start as the report shows it: the search models' answer there under the final calibration (exact at
  // the start, which was verified) and its whole-cast analysis.
  void report_start() {
    result_.start_coarse = result_.history.front();
    result_.start_full = result_.verifications.front().whole_cast;
  }

  // The whole-cast analysis at the check mesh; the lightest verified design's outputs are kept.
  void verify(const DesignPoint& p, const DesignEvaluation& search, DesignEvaluation& full) {
    DesignResult design;
    fem::AnalysisResult fea;
    full = evaluator_.evaluate(p, true, &design, &fea);
    if (full.valid_geometry) at_halved_hot_spot(p, design, fea, full);
    whole_s_ = full.seconds;
    result_.verifications.push_back({search, full});
    if (full.feasible && (!best_verified_ || full.mass_g < best_verified_->whole_cast.mass_g)) {
      best_verified_ = result_.verifications.back();
      result_.best_design = std::move(design);
      result_.best_fea = std::move(fea);
    } else if (!best_verified_ && (!closest_ || full.violation < closest_->whole_cast.violation)) {
      closest_ = result_.verifications.back();
      closest_design_ = std::move(design);
      closest_fea_ = std::move(fea);
    }
  }

  // The verified safety factors are the check mesh's halved at each case's own hot spot (the finer, better
  // answer; the check mesh's own can be 5-15 % off where the holes are small against its edges): on the
  // search patch of the checked cast for the paper's case alone when its hot spot is at a loaded hole
  // (hot_spot_on_patch), else on a submodel round each case's hot spot driven by the check mesh's solution
  // (check_cases_on_submodels: a few % of the cast's unknowns each). Each change is that case's error bar.
  void at_halved_hot_spot(const DesignPoint& p, const DesignResult& design, const fem::AnalysisResult& fea,
                          DesignEvaluation& full) {
    const DesignConfig config = evaluator_.config_for(p, true);
    std::vector<fem::HotSpotCheck> checks;
    try {
      if (std::optional<fem::HotSpotCheck> h = hot_spot_on_patch(config, design, fea)) {
        checks = {*h};
      } else {
        const geometry::SurfaceMesh& solid = design.fea_model.mesh;
        checks =
            check_cases_on_submodels(solid, design_analysis_spec(config, design), fea, submodel_reach(solid));
      }
    } catch (const std::exception& ex) {  // the check mesh's answer stands, without an error bar
      say(std::string("the hot-spot check failed: ") + ex.what());
      return;
    }
    if (checks.size() != full.cases.size()) {
      say("the hot-spot check gave no figure per case: the check mesh's answer stands, without an error bar");
      return;
    }
    double seconds = 0;
    for (std::size_t k = 0; k < checks.size(); ++k) {
      full.cases[k].min_safety_factor = checks[k].min_safety_factor;
      full.cases[k].error = checks[k].safety_factor_change;
      seconds += checks[k].seconds;
    }
    const double before = full.min_safety_factor;
    const double before_mpa = full.max_von_mises_mpa;
    full.seconds += seconds;
    summarize_cases(full, o_);
    const auto governing = std::find_if(full.cases.begin(), full.cases.end(), [&](const CaseEvaluation& c) {
      return c.name == full.governing_case;
    });
    const fem::HotSpotCheck& h =
        checks[governing == full.cases.end() ? 0 : static_cast<std::size_t>(governing - full.cases.begin())];
    if (full.min_safety_factor > 0) full.max_von_mises_mpa = before_mpa * before / full.min_safety_factor;
    say(fmt::format(
        "{}: SF {:.3g} at the check mesh, {:.3g} with it halved at each case's hot spot ({}; {:.0f} s)",
        space_.describe(p), before, full.min_safety_factor, h.method.empty() ? "whole cast" : h.method,
        seconds));
    hot_spots_.push_back({p, h, checks.size() > 1 ? checks : std::vector<fem::HotSpotCheck>{}});
  }

  // The lightest verified design; with none, the whole-cast-analysed design closest to feasibility (never
  // labelled optimal).
  void choose_optimum() {
    if (best_verified_) {
      result_.found_feasible = true;
      result_.optimum_coarse = best_verified_->search;
      result_.optimum_full = best_verified_->whole_cast;
      return;
    }
    result_.optimum_coarse = closest_->search;
    result_.optimum_full = closest_->whole_cast;
    result_.best_design = std::move(closest_design_);
    result_.best_fea = std::move(closest_fea_);
  }

  // The error bar of the chosen design's safety factor: its verification's hot-spot check.
  void check_best_hot_spot() {
    for (const HotSpots& h : hot_spots_)
      if (h.design == result_.optimum_full.variables) {
        result_.best_hot_spot = h.governing;
        result_.best_case_hot_spots = h.cases;
      }
  }

  // The chosen design at the config's own surface size, for the printer, when the check analysed it at
  // another.
  void build_printed_design() {
    if (!result_.optimum_full.valid_geometry) return;
    const DesignPoint& p = result_.optimum_full.variables;
    const DesignConfig printed = space_.with_point(config_, p), checked = evaluator_.config_for(p, true);
    if (printed.remesh.target_edge_mm == checked.remesh.target_edge_mm) return;
    say(fmt::format("building the chosen design at the config's remesh ({:g} mm; checked at {:g} mm)",
                    printed.remesh.target_edge_mm, checked.remesh.target_edge_mm));
    try {
      DesignResult design = evaluator_.design_at(printed);
      require_valid_solid(design);
      result_.printed_design = std::move(design);
    } catch (const std::exception& e) {
      result_.printed_design_error = e.what();
      say(std::string("the chosen design is not a valid cast at the config's remesh (best/ holds the checked "
                      "one): ") +
          e.what());
    }
  }

  // The hot-spot check on the search patch cut from the checked cast (its surface and FE sizes; a tenth of
  // the unknowns), when the cast's hot spot is the patch's: halving the mesh there changes the patch's
  // safety factor by the relative amount it changes the cast's (the change is local to the hot spot, and
  // the patch's own bias, its calibration ratio, cancels in the ratio). None when the hot spot is elsewhere
  // or the patch cannot be made: the whole cast is checked then.
  std::optional<fem::HotSpotCheck> hot_spot_on_patch(const DesignConfig& case_config,
                                                     const DesignResult& design,
                                                     const fem::AnalysisResult& whole) const {
    const double radius = case_config.optimize.search_patch_radius_mm;
    // The patch holds the one case on the holes; with other cases the whole cast is checked.
    const std::optional<LoadParams> hole_case = single_hole_case(case_config);
    if (!(radius > 0) || !hole_case || hole_case->holes <= 0 || !design.pattern) return std::nullopt;
    DesignConfig config = case_config;
    config.load = *hole_case;
    auto hot_spot = [&](const fem::AnalysisResult& a) {
      return fem::safety_basis_peak(a, config.fea.safety_factor_basis).at;
    };
    try {
      const SearchPatch patch =
          search_patch(*design.pattern, design.fine_clip.centerline,
                       {design.fine_clip.ends.first, design.fine_clip.ends.second}, config, radius);
      double nearest = std::numeric_limits<double>::infinity();
      for (const geometry::Vec3& c : patch.centres) nearest = std::min(nearest, (c - hot_spot(whole)).norm());
      if (nearest > 0.5 * radius) return std::nullopt;
      fem::AnalysisSpec spec = paper_analysis_spec(config, patch.load, design.pattern->holes);
      const auto& triangles = patch.solid.mesh.triangles;  // geometry::Triangle is fem's std::array<int, 3>
      const fem::AnalysisResult first = fem::analyze_surface(patch.solid.mesh.vertices, triangles, spec);
      // The same hot spot: on the same hole's edge (the peak node can move round the edge between meshes).
      double widest_hole_mm = 0;
      for (const geometry::Hole& h : design.pattern->holes)
        widest_hole_mm = std::max(widest_hole_mm, 2 * h.radius_mm);
      if ((hot_spot(first) - hot_spot(whole)).norm() > widest_hole_mm + 1.0) return std::nullopt;
      fem::HotSpotCheck check = fem::check_hot_spot(patch.solid.mesh.vertices, triangles, spec, first);
      const double ratio = check.min_safety_factor / first.min_safety_factor;
      check.min_safety_factor = whole.min_safety_factor * ratio;
      check.case_safety_factors = {check.min_safety_factor};  // the one case on the holes
      check.basis_mpa = fem::safety_basis_peak(whole, config.fea.safety_factor_basis).mpa / ratio;
      check.safety_factor_change = std::abs(check.min_safety_factor - whole.min_safety_factor);
      check.method = fmt::format(
          "on the {:g} mm patch round the loaded holes cut from this cast (same surface and FE sizes), its "
          "mesh halved within radius_mm of the hot spot; the patch's relative change of the safety factor "
          "applied to this one's (the change is local to the hot spot)",
          radius);
      return check;
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }

  const DesignConfig& config_;
  const OptimizeSettings& o_;
  const DesignSpace space_;
  DesignEvaluator evaluator_;
  const std::function<void(const std::string&)>& progress_;
  const std::atomic<bool>* interrupt_;
  const double t_start_;
  OptimizationResult result_;
  int n_ = 0;
  double search_s_ = 0, whole_s_ = 0;
  double best_mass_ = std::numeric_limits<double>::infinity();
  std::vector<Calibration> calibrations_;  // one per verified design with valid geometry
  ResponseSurfaceSearch strategy_;
  struct HotSpots {
    DesignPoint design;
    fem::HotSpotCheck governing;
    std::vector<fem::HotSpotCheck> cases;  // every case's, with several
  };
  std::vector<HotSpots> hot_spots_;  // of the verified designs
  std::optional<Verification> best_verified_, closest_;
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
