// The variables `orthocast optimize` can tune, as one table: what each is called (the config key, in
// `optimize.variables` and in its stage's section), its resolution, the stage it changes, the widest range a
// config may ask for and its default range, what it does to the cast's mass and ligaments (the search model's
// terms), and how it sets a config. A search varies a DesignSpace: the rows searched by default (hole
// diameter, holes per row, wall thickness) and any other row `optimize.variables` gives a range. Encoding,
// the evaluation cache, history.csv, optimum.json, the report and the config's range checks all read the
// space; a new variable is one more row.
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace orthocast::optimize {

struct DesignConfig;
struct OptimizeSettings;

/// The first stage of the design pipeline a variable changes: what a new value must re-run. `prepared`: the
/// stages before the pattern (clip ... remesh, the clearance; the evaluator re-runs them per
/// prepared_stage_key); `pattern`: the surface pattern and everything after it; `wall`: the solid's offset
/// (the pattern's cut surface stays). The search's models are power laws in the one `wall` variable.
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
  bool searched_by_default;        ///< in every search; else only when optimize.variables gives its range
  /// Its power in the skin area the pattern removes (the holes' m d^2: d 2, m 1; 0 for a variable that
  /// removes none): the search's mass model, mass / t, leads with that area and the cut's perimeter.
  int removed_area_power;
  /// A larger value leaves less room for the ligaments (more or larger holes): a design at least as large
  /// as one whose geometry was invalid is invalid too, and the search does not propose it.
  bool crowds_ligaments;
  double (*get)(const DesignConfig&);
  void (*set)(DesignConfig&, double);
};

/// The table, in the order of every design vector.
const std::vector<DesignVariable>& design_variables();
/// The row named `name`, or nullptr.
const DesignVariable* find_design_variable(const std::string& name);

/// A point of a search space: one value per variable of its DesignSpace, in the variables' units.
using DesignPoint = std::vector<double>;

/// Search ranges by variable name: each row searched by default, at its default range.
std::map<std::string, std::array<double, 2>> default_variable_ranges();

/// The variables one search varies - the table's rows that OptimizeSettings::ranges holds, in the table's
/// order - with their ranges, and the conversions between a design point and a config.
class DesignSpace {
 public:
  /// @throws std::invalid_argument if a range names no row of the table, or the space has no wall variable.
  explicit DesignSpace(const OptimizeSettings& settings);

  std::size_t size() const { return variables_.size(); }
  const DesignVariable& operator[](std::size_t i) const { return *variables_[i]; }
  const std::array<double, 2>& range(std::size_t i) const { return ranges_[i]; }
  /// The index of the wall variable (DesignStage::wall; exactly one).
  std::size_t wall() const { return wall_; }

  /// The design point a config states (its start design).
  DesignPoint point_of(const DesignConfig& config) const;
  /// The config with a design point's values set.
  DesignConfig with_point(DesignConfig config, const DesignPoint& point) const;
  /// Each value rounded to its variable's resolution (the search's grid).
  DesignPoint rounded(const DesignPoint& point) const;
  /// Variable i's value scaled to its range: 0 at its min, 1 at its max (not clamped).
  double scaled(std::size_t i, double value) const;
  /// The point as [0, 1]^n, each value scaled to its range and clamped.
  std::vector<double> encode(const DesignPoint& point) const;
  /// The design point at x, clamped to the ranges and rounded to the variables' resolution.
  DesignPoint decode(const std::vector<double>& x) const;
  /// "d 3.1 mm, m 15, t 3.75 mm" (`precision` significant digits).
  std::string describe(const DesignPoint& point, int precision = 3) const;

 private:
  std::vector<const DesignVariable*> variables_;
  std::vector<std::array<double, 2>> ranges_;
  std::size_t wall_ = 0;
};

}  // namespace orthocast::optimize
