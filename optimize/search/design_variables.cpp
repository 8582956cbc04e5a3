#include "optimize/search/design_variables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimize/config/config.hpp"

namespace orthocast::optimize {

const std::vector<DesignVariable>& design_variables() {
  static const std::vector<DesignVariable> table = {
      {"clearance_mm",
       "clearance (mm)",
       "c",
       "mm",
       20,
       false,
       DesignStage::prepared,
       {0, 20},
       {0, 2},
       false,
       0,
       false,
       [](const DesignConfig& c) { return c.clearance_mm; },
       [](DesignConfig& c, double v) { c.clearance_mm = v; }},
      {"hole_diameter_mm",
       "hole diameter (mm)",
       "d",
       "mm",
       20,
       false,
       DesignStage::pattern,
       {0.1, 50},
       {1.5, 6.0},
       true,
       2,
       true,
       [](const DesignConfig& c) { return c.ventilation.hole_diameter_mm; },
       [](DesignConfig& c, double v) { c.ventilation.hole_diameter_mm = v; }},
      {"holes_per_row",
       "holes per row",
       "m",
       "",
       1,
       true,
       DesignStage::pattern,
       {2, 200},
       {4, 20},
       true,
       1,
       true,
       [](const DesignConfig& c) { return static_cast<double>(c.ventilation.holes_per_row); },
       [](DesignConfig& c, double v) { c.ventilation.holes_per_row = static_cast<int>(std::lround(v)); }},
      {"thickness_mm",
       "wall thickness (mm)",
       "t",
       "mm",
       20,
       false,
       DesignStage::wall,
       {0.1, 30},
       {1.5, 4.0},
       true,
       0,
       false,
       [](const DesignConfig& c) { return c.solid.thickness_mm; },
       [](DesignConfig& c, double v) { c.solid.thickness_mm = v; }},
  };
  return table;
}

const DesignVariable* find_design_variable(const std::string& name) {
  for (const DesignVariable& v : design_variables())
    if (name == v.name) return &v;
  return nullptr;
}

std::map<std::string, std::array<double, 2>> default_variable_ranges() {
  std::map<std::string, std::array<double, 2>> ranges;
  for (const DesignVariable& v : design_variables())
    if (v.searched_by_default) ranges[v.name] = v.defaults;
  return ranges;
}

DesignSpace::DesignSpace(const OptimizeSettings& settings) {
  for (const auto& [name, range] : settings.ranges)
    if (!find_design_variable(name))
      throw std::invalid_argument("'optimize.variables' names '" + name + "', which is no design variable");
  int walls = 0;
  for (const DesignVariable& v : design_variables()) {
    const auto it = settings.ranges.find(v.name);
    if (it == settings.ranges.end()) continue;
    if (v.stage == DesignStage::wall) wall_ = variables_.size(), ++walls;
    variables_.push_back(&v);
    ranges_.push_back(it->second);
  }
  if (walls != 1)
    throw std::invalid_argument(
        "'optimize.variables' must search the wall ('thickness_mm'): the search's models "
        "are power laws in it");
}

DesignPoint DesignSpace::point_of(const DesignConfig& config) const {
  DesignPoint p;
  for (const DesignVariable* v : variables_) p.push_back(v->get(config));
  return p;
}

DesignConfig DesignSpace::with_point(DesignConfig config, const DesignPoint& point) const {
  for (std::size_t i = 0; i < point.size(); ++i) variables_[i]->set(config, point[i]);
  return config;
}

DesignPoint DesignSpace::rounded(const DesignPoint& point) const {
  DesignPoint out = point;
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = std::round(out[i] * variables_[i]->per_unit) / variables_[i]->per_unit;
  return out;
}

double DesignSpace::scaled(std::size_t i, double value) const {
  const auto [lo, hi] = ranges_[i];
  return hi > lo ? (value - lo) / (hi - lo) : 0.0;
}

std::vector<double> DesignSpace::encode(const DesignPoint& point) const {
  std::vector<double> x;
  for (std::size_t i = 0; i < point.size(); ++i) x.push_back(std::clamp(scaled(i, point[i]), 0.0, 1.0));
  return x;
}

DesignPoint DesignSpace::decode(const std::vector<double>& x) const {
  DesignPoint p;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto [lo, hi] = ranges_[i];
    p.push_back(lo + std::clamp(x[i], 0.0, 1.0) * (hi - lo));
  }
  return rounded(p);
}

std::string DesignSpace::describe(const DesignPoint& point, int precision) const {
  std::string out;
  for (std::size_t i = 0; i < point.size(); ++i) {
    const DesignVariable& v = *variables_[i];
    out += fmt::format("{}{} {:.{}g}{}{}", i ? ", " : "", v.symbol, point[i], precision, *v.unit ? " " : "",
                       v.unit);
  }
  return out;
}

}  // namespace orthocast::optimize
