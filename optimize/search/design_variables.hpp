// The variables `orthocast optimize` tunes, as one table: what each is called (the config key, in
// `optimize.variables` and in its stage's section), its resolution, the stage it changes, the widest range a
// config may ask for and its default range, and how it sets a config. Encoding, the evaluation cache,
// history.csv, optimum.json, the report and the config's range checks all read this table; the
// response-surface strategy asks for its shape (two pattern variables, a count among them, then the wall:
// response_surface.hpp), which a fourth row does not have.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

namespace orthocast::optimize {

struct DesignConfig;

/// The first stage of the design pipeline a variable changes: what a new value must re-run. `prepared`: the
/// stages before the pattern (clip ... remesh; the evaluator re-runs them per prepared_stage_key); `pattern`: the
/// surface pattern and everything after it; `wall`: the solid's offset (the pattern's cut surface stays).
enum class DesignStage { prepared, pattern, wall };

struct DesignVariable {
  const char* name;    ///< key, e.g. "hole_diameter_mm"
  const char* label;   ///< report row, e.g. "hole diameter (mm)"
  const char* symbol;  ///< in progress lines, e.g. "d" (the paper's m for holes per row)
  const char* unit;    ///< "mm", or "" for a count
  double per_unit;     ///< resolution: values are rounded to multiples of 1 / per_unit (20: 0.05 mm)
  bool integer;        ///< a count: relaxed to a real variable in the search and rounded
  DesignStage stage;   ///< the first stage it changes
  std::array<double, 2> limits;    ///< the widest range a config may give
  std::array<double, 2> defaults;  ///< the range when the config gives none
  double (*get)(const DesignConfig&);
  void (*set)(DesignConfig&, double);
};

/// The table, in the order of every design vector.
const std::vector<DesignVariable>& design_variables();

/// A point of the search space: one value per row of design_variables(), in its units.
using DesignPoint = std::vector<double>;

/// Search ranges by variable name, each variable's default range.
std::map<std::string, std::array<double, 2>> default_variable_ranges();

/// The design point a config states (its start design).
DesignPoint design_point_of(const DesignConfig& config);
/// The config with a design point's values set.
DesignConfig with_design_point(DesignConfig config, const DesignPoint& point);
/// Each value rounded to its variable's resolution (the search's grid).
DesignPoint rounded(const DesignPoint& point);
/// "d 3.1 mm, m 15, t 3.75 mm" (`precision` significant digits).
std::string describe(const DesignPoint& point, int precision = 3);

}  // namespace orthocast::optimize
