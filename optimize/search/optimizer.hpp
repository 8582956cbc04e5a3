// `orthocast optimize`: the lightest cast that stays safe. A trust-region response-surface search
// (response_surface.hpp: fitted power laws in the wall, NLopt's COBYLA on the fitted models) tunes the design
// variables (design_variables(): hole diameter, holes per row, wall thickness) on the search model (a patch
// of the cast round the loaded holes and a shell for the rim cases, calibrated against the whole cast at the
// designs it verifies); the start and each design the search converges on are analysed on the whole cast at
// the check mesh, and only a design that passes there is called the optimum.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fem/analysis.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/search/evaluator.hpp"

namespace orthocast::optimize {

/// How much more than the limits the search asks of its (corrected) search model: the correction is
/// measured at one design and drifts by a few per cent across the range (validation/README.md), and a
/// candidate that fails its whole-cast verification costs ten search evaluations.
constexpr double kSearchSafetyMargin = 0.03;

/// One design analysed on the whole cast at the check mesh: the search models' answer there (corrected by the
/// calibration in force when the search chose it) and the whole cast's, each case halved at its hot spot.
struct Verification {
  DesignEvaluation search, whole_cast;
};

struct OptimizationResult {
  /// The full (whole-cast) results carry the safety factor with the check mesh halved at the hot spot
  /// (best_fea: the check mesh's own analysis).
  DesignEvaluation start_coarse, start_full, optimum_coarse, optimum_full;
  bool found_feasible = false;            ///< a design feasible at the full mesh was found
  std::vector<DesignEvaluation> history;  ///< every coarse evaluation in order (cache hits included once)
  /// Every whole-cast analysis in order: each design the search converged on (or chose when its budget ran
  /// out); the search models are recalibrated at each.
  std::vector<Verification> verifications;
  int evaluations = 0;
  double wall_s = 0;
  std::string algorithm = "trust-region response surface (NLopt LN_COBYLA on the fitted models)";
  std::string stop_reason;
  DesignResult best_design;  ///< of optimum_full (or, when none is feasible, of the closest design), as checked
  fem::AnalysisResult best_fea;
  /// best_design built again at the config's own sizes when the check's differ (optimize.check_max_edge_mm):
  /// best/cast.stl, cast_print.stl and design.json; best_design stays the analysed model (fea_model.stl).
  std::optional<DesignResult> printed_design;
  std::string printed_design_error;  ///< why the config's own sizes gave no valid cast (best_design's is printed)
  /// best_fea re-solved with the mesh halved at its hot spot (on the search patch when its `method` says so):
  /// optimum_full's safety factor, and its change from best_fea's the error bar.
  std::optional<fem::HotSpotCheck> best_hot_spot;
  /// With several load cases each case's own check (on a submodel round its peak), in best_fea's case order;
  /// best_hot_spot is the governing one's.
  std::vector<fem::HotSpotCheck> best_case_hot_spots;
};

/// Runs the search. `progress` receives one line per evaluation (n / max, current best, ETA). Each verified
/// design's full-mesh analysis is checked at a mesh halved at its hot spot (best_hot_spot for the chosen).
/// @throws std::invalid_argument for bad settings (no marker, empty ranges) or an unusable start design.
/// `interrupt` (set from a SIGINT handler, say) stops the search at the next evaluation; the result is then
/// the best design verified so far (the start's whole-cast analysis at least).
OptimizationResult optimize_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                                   const std::function<void(const std::string&)>& progress = {},
                                   const std::atomic<bool>* interrupt = nullptr);

}  // namespace orthocast::optimize
