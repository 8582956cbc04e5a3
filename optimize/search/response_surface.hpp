// The search strategy of `orthocast optimize`: a trust-region response-surface method built on the problem's
// structure (ARCHITECTURE.md, "Search"), on any DesignSpace: its wall variable t and the pattern variables x
// (every other one, continuous or a count; today's default d and m).
//
// A cast's safety factor and displacement follow powers of its wall (a shell in bending: SF ~ t^p with p near
// 2, u ~ t^-q), with prefactors and exponents that vary smoothly with the other variables; its mass is the
// wall times an area the holes reduce (~ m d^2: each variable's removed_area_power). So the search fits, by
// weighted least squares over every design evaluated,
//   ln SF = c(x) + e(x) ln t,   ln u likewise   (c quadratic, e linear in the scaled x, once the points
//   allow), mass / t = a0 + a1 A + a2 t + a3 P + sum_k b_k x_k   (A the removed area, P its perimeter),
// weighted towards the trust region's centre (the lightest feasible design so far), and solves the cheap
// problem "least predicted mass with the predicted limits met" inside the trust region - for each combination
// of the counts there, NLopt's COBYLA over the continuous variables and t. Its answer is evaluated on the
// real model; the region grows after a lighter feasible design and shrinks otherwise. The thickness comes out
// of the fitted power law, so after the first few evaluations every design sits near the limit, where the
// optimum is.
#pragma once

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optimize/config/config.hpp"
#include "optimize/search/design_variables.hpp"
#include "optimize/search/evaluator.hpp"

namespace orthocast::optimize {

/// The limits the search's designs must meet (the corrected search model's: the optimizer's margin included).
struct SearchLimits {
  double min_safety_factor = 3;
  double max_displacement_mm = 4.9;
};

/// The fitted models at one setting of the pattern variables: ln SF = sf_at + sf_slope ln t, ln u = u_at +
/// u_slope ln t, and the mass.
struct SurfacePrediction {
  double sf_at = 0, sf_slope = 0, u_at = 0, u_slope = 0;
  double mass_per_mm = 0, mass_per_mm2 = 0;  ///< mass = t (mass_per_mm + mass_per_mm2 t), g
  double safety_factor(double t) const;
  double displacement_mm(double t) const;
  double mass_g(double t) const { return t * (mass_per_mm + mass_per_mm2 * t); }
};

class ResponseSurfaceSearch {
 public:
  /// The search model's answer at a rounded design point (cached by the caller: repeats are free; the answer
  /// may change between calls when the caller recalibrates its model, and every fit asks afresh).
  using Evaluate = std::function<DesignEvaluation(const DesignPoint&)>;

  ResponseSurfaceSearch(const OptimizeSettings& o, SearchLimits limits, Evaluate evaluate);

  /// Why run() returned.
  enum class Stop {
    budget,     ///< more() said stop
    converged,  ///< the trust region at its smallest, no lighter feasible design proposed in three tries, and
                ///< none a step thinner in wall for the three lightest feasible pattern variables
    exhausted,  ///< converged before, and no design left to explore (or nothing valid to model)
  };
  /// Evaluates `start` and the initial design (the start's pattern variables and, at the thickness the
  /// start's safety factor asks for, the corners of the box a quarter in from the ranges: four for d and m),
  /// then one proposal after another while `more()` is true, until it converges. Called again, it goes on
  /// from its state: after reopen() (the caller's model recalibrated) it searches afresh round the lightest
  /// feasible design; else a converged search spends the budget on the pattern variables farthest from every
  /// design evaluated, and stops as converged again once one of them is lighter and the search round it
  /// converges.
  Stop run(const DesignPoint& start, const std::function<bool()>& more);
  /// After the caller's model changed (a recalibration): the search goes on although it had converged.
  void reopen() {
    failures_ = 0;
    converged_ = false;
    radius_ = std::max(radius_, 0.125);
  }

  /// The lightest design evaluated that the current model calls feasible.
  std::optional<DesignEvaluation> best() const;
  /// The number of designs evaluated when the search first converged (0: not yet); the budget after it
  /// explores (run()).
  int converged_after() const { return converged_after_; }

 private:
  std::vector<DesignEvaluation> answers() const;
  void fit(const std::vector<DesignEvaluation>& answers, const DesignPoint& centre);
  // The fitted models at p's pattern variables (zero before the first fit; p's wall is not read).
  SurfacePrediction predict(const DesignPoint& p) const;
  // p's pattern variables, scaled to their ranges.
  std::vector<double> pattern_scaled(const DesignPoint& p) const;
  // The features of mass / t at p (its wall included), `level` as mass_level_.
  std::vector<double> mass_features(const DesignPoint& p, int level) const;
  // The fit's levels of c and e for n valid designs: each level once the points outnumber its unknowns.
  std::pair<int, int> levels_for(std::size_t n) const;
  // The trust region's smallest half-width: two steps of each continuous pattern variable's resolution.
  double smallest_radius() const;
  // The safety factor proposals aim at: the limit, raised by the fit's residual up to kMaxTargetBias.
  double safety_target() const;
  // The thinnest wall, rounded up to the resolution, at which the fitted power laws meet both limits (none:
  // not within the range, or an unphysical fit).
  std::optional<double> thinnest_wall(const SurfacePrediction& p) const;
  bool dominated_by_invalid(const DesignPoint& p, const std::vector<DesignEvaluation>& answers) const;
  // The pattern variables farthest from every evaluated design, at the model's wall (none: nothing left to
  // explore).
  std::optional<DesignPoint> explore(const std::vector<DesignEvaluation>& answers) const;
  // One step thinner wall for the lightest feasible designs of distinct pattern variables, if not evaluated
  // yet.
  std::optional<DesignPoint> thinner(const std::vector<DesignEvaluation>& answers) const;
  // The trust region round `centre`: each continuous variable's [lo, hi] (by index in the space) within
  // radius x its range, each count's values within radius x its range (at least its neighbours).
  struct TrustRegion {
    std::vector<double> lo, hi;
    std::vector<std::vector<double>> count_values;  // per counts_ entry
  };
  TrustRegion trust_region(const DesignPoint& centre) const;
  std::optional<DesignPoint> propose(const std::vector<DesignEvaluation>& answers,
                                     const DesignPoint& centre) const;
  // The start and the designs round it that the first fits need; false when more() said stop.
  bool evaluate_initial_design(const DesignPoint& start, const std::function<bool()>& more);
  DesignEvaluation evaluate(const DesignPoint& p);

  DesignSpace space_;
  std::size_t wall_;                              // space_.wall()
  std::vector<std::size_t> pattern_;              // every other variable, in the space's order
  std::vector<std::size_t> continuous_, counts_;  // pattern_'s continuous variables and its counts
  SearchLimits limits_;
  Evaluate evaluate_;
  std::vector<DesignPoint> points_;  // every design asked for, in order
  bool started_ = false;
  double radius_ = 0.5;  // trust region half-width in [0, 1] units of the pattern variables
  int failures_ = 0;     // proposals in a row that found no lighter feasible design
  int converged_after_ = 0;
  bool converged_ = false;  // since the last reopen() or lighter design found by exploring
  bool fitted_ = false;
  int c_level_ = 0, e_level_ = 0, mass_level_ = 0;  // the fit's feature sets (poly, mass_features)
  // Fitted coefficients (feature vectors in response_surface.cpp) and the fit's residual (ln SF).
  std::vector<double> sf_c_, sf_e_, u_c_, u_e_, mass_;
  double sf_residual_ = 0;
};

}  // namespace orthocast::optimize
