// `orthocast optimize`: the lightest cast that stays safe. NLopt (COBYLA, derivative-free, constrained) tunes
// hole diameter, holes per row and wall thickness; each evaluation runs the surface pattern, the solids,
// TetGen and the FEM under the paper's load case on a coarse mesh; the optimum and the start are re-analysed
// at the full mesh size so that the coarse search cannot pass off an unsafe design.
#pragma once

#include "fem/analysis.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/config.hpp"
#include "optimize/design.hpp"

#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace orthocast::optimize {

struct DesignVariables {
  double hole_diameter_mm = 3;
  int holes_per_row = 10;
  double thickness_mm = 2;
};

/// What one analysis of a design says (R of optimum.json).
struct DesignEvaluation {
  DesignVariables variables;
  bool valid_geometry = false;     ///< the design pipeline produced valid solids with the ligaments kept
  std::string invalid_reason;      ///< why not, one line
  double mass_g = 0;
  double min_safety_factor = 0;
  double max_displacement_mm = 0;
  double max_von_mises_mpa = 0;           ///< at the Gauss points
  double max_von_mises_averaged_mpa = 0;  ///< averaged over the fea.stress_average_radius_mm ball
  bool feasible = false;           ///< valid, SF >= min, displacement <= max
  std::string binding;             ///< the constraint that fails (or is closest to failing)
  double violation = 0;            ///< largest relative constraint violation (0 when feasible)
  double seconds = 0;
  std::size_t dofs = 0;
};

/// Evaluates designs of one scan; reuses the stages before the pattern (clip ... remesh) for every
/// evaluation at the same mesh size, and caches evaluations by their rounded variables.
class DesignEvaluator {
 public:
  DesignEvaluator(const geometry::ImportedScan& scan, const DesignConfig& config);

  /// Coarse (search) or full (check) mesh. `keep` receives the design and analysis when given.
  DesignEvaluation evaluate(const DesignVariables& v, bool full_mesh, DesignResult* keep_design = nullptr,
                            fem::AnalysisResult* keep_fea = nullptr);
  /// The config with the variables applied (mesh size as for the coarse or full evaluation).
  DesignConfig config_for(const DesignVariables& v, bool full_mesh) const;
  std::size_t cache_hits() const { return hits_; }
  /// The cached evaluation of v, if there is one.
  const DesignEvaluation* cached(const DesignVariables& v, bool full_mesh) const;

 private:
  const geometry::ImportedScan& scan_;
  DesignConfig base_;
  std::map<bool, DesignResult> prepared_;  // per mesh size
  std::map<std::tuple<bool, long, int, long>, DesignEvaluation> cache_;
  std::size_t hits_ = 0;
};

struct OptimizationResult {
  DesignEvaluation start_coarse, start_full, optimum_coarse, optimum_full;
  bool found_feasible = false;        ///< a design feasible at the full mesh was found
  std::vector<DesignEvaluation> history;  ///< every coarse evaluation in order (cache hits included once)
  int evaluations = 0;
  double wall_s = 0;
  std::string algorithm = "NLopt LN_COBYLA";
  std::string stop_reason;
  DesignResult best_design;           ///< of optimum_full (or, when none is feasible, of the closest design)
  fem::AnalysisResult best_fea;
};

/// Runs the search. `progress` receives one line per evaluation (n / max, current best, ETA).
/// @throws std::invalid_argument for bad settings (no marker, empty ranges) or an unusable start design.
OptimizationResult optimize_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                                   const std::function<void(const std::string&)>& progress = {});


}  // namespace orthocast::optimize
