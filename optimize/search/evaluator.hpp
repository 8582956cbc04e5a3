// One design of the search, evaluated: the pattern, the solids, TetGen and the FEM under the paper's load
// case, at the search (coarse) or the check (full) mesh size; the pre-pattern stages once per mesh size,
// and every evaluation cached by its rounded design point. The search's evaluation builds only what its
// objective and constraints need: the pattern, the cast's volume (no printable solid) and the FE model of
// a patch round the loaded holes (optimize.search_patch_radius_mm; search_patch.hpp).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fem/analysis.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/search/design_variables.hpp"

namespace orthocast::optimize {

/// One load case's figures in an evaluation, and the model that computed them.
struct CaseEvaluation {
  std::string name, kind;
  /// "patch" (the case on the holes, on search_patch.hpp's ball), "shell" (the rim cases on
  /// shell_model.hpp's mid-surface) or "whole cast" (the solid fea model).
  std::string model;
  double min_safety_factor = 0;
  double max_displacement_mm = 0;
  double displacement_limit_mm = 0;  ///< the case's own max_displacement_mm, else optimize's
  geometry::Vec3 hot_spot = geometry::Vec3::Zero();  ///< where the stress the safety factor divides is
  /// The factors the search multiplied this case's safety factor and displacement by (whole cast / search
  /// model at the latest calibration); 1 for a whole-cast analysis.
  double correction = 1, displacement_correction = 1;
  /// A verified case's error bar: |its safety factor - the check mesh's| from its own hot-spot check (the
  /// mesh halved round this case's peak); none before a check.
  std::optional<double> error;
};

/// What one analysis of a design says (a row of history.csv, a block of optimum.json).
struct DesignEvaluation {
  DesignPoint variables;        ///< one value per variable of the search's DesignSpace
  bool valid_geometry = false;  ///< the design pipeline produced valid solids with the ligaments kept
  std::string invalid_reason;   ///< why not, one line
  double mass_g = 0;
  double min_safety_factor = 0;
  double max_displacement_mm = 0;  ///< the largest over the load cases
  std::string governing_case;      ///< the load case with the lowest safety factor
  /// The load case whose displacement is nearest its limit (its own max_displacement_mm, else optimize's),
  /// and the factor that makes the constraint's u / optimize.max_displacement_mm that case's u / its limit
  /// (1 without per-case limits).
  std::string displacement_case;
  double displacement_scale = 1;
  double max_von_mises_mpa = 0;           ///< at the Gauss points
  double max_von_mises_averaged_mpa = 0;  ///< averaged over the fea.stress_average_radius_mm ball
  /// max(1 - SF / SF_min, max over the cases of u / u_max - 1): <= 0 when the limits hold (NLopt's
  /// inequality constraint).
  double constraint = 0;
  bool feasible = false;  ///< valid, SF >= min, displacement <= max
  std::string binding;    ///< the constraint that fails (or is closest to failing)
  double violation = 0;   ///< largest relative constraint violation (0 when feasible)
  double seconds = 0;
  std::size_t dofs = 0;
  /// Where the evaluation's time went, in order: the design stages, then the FE phases (mesh, assemble,
  /// factorize, the governing case's solve, recover, the rest of the analysis; the shell's assemble, solve,
  /// recover).
  std::vector<std::pair<std::string, double>> stage_seconds;
  /// The FE model: "patch" (the search's ball round the loaded holes, search_patch.hpp) or "whole cast".
  std::string model;
  /// The factor the search multiplied the governing case's safety factor by (cases[].correction); 1 for a
  /// whole-cast analysis.
  double model_correction = 1;
  /// Per load case, in the config's order: what the envelope above is the worst of.
  std::vector<CaseEvaluation> cases;
};

/// Sets e's envelope (safety factor, governing case, displacement and its case) from e.cases, then the
/// limits (apply_limits). `displacement_margin`: how much `limits` tightened optimize's displacement limit
/// (the search's kSearchSafetyMargin): each case's own limit is tightened by as much.
void summarize_cases(DesignEvaluation& e, const OptimizeSettings& limits, double displacement_margin = 0);

/// The pressure parameters of a design whose only load case is one case on the holes (the paper's):
/// the search patch (round the loaded holes) holds that case; none when other cases need the whole cast.
std::optional<LoadParams> single_hole_case(const DesignConfig& config);

/// Whether the search's evaluations use the search models (optimize.search_model "auto": the patch for the
/// one case on a few holes, the shell for the rim cases) rather than the whole cast: true when
/// every case of the config is held by one of them.
bool search_models_hold(const DesignConfig& config);

/// The config a design point is analysed with: the search's (surface and FE at
/// optimize.coarse_max_edge_mm) or the check's (surface and FE at optimize.check_edge_mm,
/// optimize.check_hole_edge_mm at the loaded holes when set) - also the one best/loads.json carries.
DesignConfig evaluation_config(const DesignConfig& base, const DesignPoint& point, bool check);

/// Sets e's constraint, violation, feasible and binding from its safety factor and displacement.
void apply_limits(DesignEvaluation& e, const OptimizeSettings& limits);

/// The objective and constraint value of a design whose geometry is invalid: worse than any real design
/// (relative masses and constraints are O(1)), and finite, as COBYLA needs.
constexpr double kInvalidDesignPenalty = 10.0;

/// Evaluates designs of one scan; reuses the stages before the pattern (clip ... remesh) for every
/// evaluation whose config gives those stages the same values (prepared_stage_key), and caches evaluations by
/// their rounded design points.
class DesignEvaluator {
 public:
  DesignEvaluator(const geometry::ImportedScan& scan, const DesignConfig& config);

  /// Coarse (search) or full (check) mesh. `keep_design` / `keep_fea` receive the design and analysis
  /// when given (the evaluation is then computed even if cached).
  DesignEvaluation evaluate(const DesignPoint& point, bool full_mesh, DesignResult* keep_design = nullptr,
                            fem::AnalysisResult* keep_fea = nullptr);
  /// The config with the point applied (mesh size as for the coarse or full evaluation).
  DesignConfig config_for(const DesignPoint& point, bool full_mesh) const;
  std::size_t cache_hits() const { return hits_; }
  /// The design pipeline alone (no analysis) on `config`: the stages before the pattern reused per
  /// prepared_stage_key.
  DesignResult design_at(const DesignConfig& config) { return complete_design(prepared(config), config); }
  /// The cached evaluation of the point, if there is one.
  const DesignEvaluation* cached(const DesignPoint& point, bool full_mesh) const;
  /// The cached search evaluation of a point evaluated before.
  /// @throws std::out_of_range when it was not.
  const DesignEvaluation& cached_raw(const DesignPoint& point) const {
    return cache_.at(cache_key(point, false));
  }

 private:
  using CacheKey = std::pair<bool, std::vector<long>>;
  static CacheKey cache_key(const DesignPoint& point, bool full_mesh);
  // The constraints and the mass of a design that the pipeline built (throws for invalid geometry).
  void analyze(const DesignConfig& config, bool full_mesh, DesignEvaluation& e, DesignResult* keep_design,
               fem::AnalysisResult* keep_fea);
  // The search's evaluation on its models: the pattern, the mass from the cast's offset volume, the patch's
  // FE for the case on the holes and the shell's for the rim cases.
  void analyze_search_models(const DesignConfig& config, DesignEvaluation& e);
  void analyze_patch(const DesignConfig& config, const DesignResult& design, const geometry::SurfacePattern& pattern,
                     const LoadCaseParams& hole_case, DesignEvaluation& e) const;
  void analyze_shell_cases(const DesignConfig& config, const DesignResult& design,
                           const geometry::SurfacePattern& pattern, DesignEvaluation& e) const;
  double displacement_limit(const std::string& case_name) const;
  CaseEvaluation case_evaluation(const std::string& name, const std::string& kind, const std::string& model,
                                 double min_safety_factor, double max_displacement_mm,
                                 const geometry::Vec3& hot_spot) const;
  // The stages before the pattern for the config, made once per prepared_stage_key (every value those
  // stages read).
  const DesignResult& prepared(const DesignConfig& config);
  // Safety factor, displacement and the constraint value from an analysis.
  void set_constraints(DesignEvaluation& e, const fem::AnalysisResult& fea) const;

  const geometry::ImportedScan& scan_;
  DesignConfig base_;
  std::map<std::string, DesignResult> prepared_;  // by prepared_stage_key
  std::map<CacheKey, DesignEvaluation> cache_;
  std::size_t hits_ = 0;
};

}  // namespace orthocast::optimize
