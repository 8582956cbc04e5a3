#include "optimize/search/design_variables.hpp"

#include <fmt/format.h>

#include <cmath>

#include "optimize/config/config.hpp"

namespace orthocast::optimize {

const std::vector<DesignVariable>& design_variables() {
  static const std::vector<DesignVariable> table = {
      {"hole_diameter_mm",
       "hole diameter (mm)",
       "d",
       "mm",
       20,
       false,
       DesignStage::pattern,
       {0.1, 50},
       {1.5, 6.0},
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
       [](const DesignConfig& c) { return c.solid.thickness_mm; },
       [](DesignConfig& c, double v) { c.solid.thickness_mm = v; }},
  };
  return table;
}

std::map<std::string, std::array<double, 2>> default_variable_ranges() {
  std::map<std::string, std::array<double, 2>> ranges;
  for (const DesignVariable& v : design_variables()) ranges[v.name] = v.defaults;
  return ranges;
}

DesignPoint design_point_of(const DesignConfig& config) {
  DesignPoint p;
  for (const DesignVariable& v : design_variables()) p.push_back(v.get(config));
  return p;
}

DesignConfig with_design_point(DesignConfig config, const DesignPoint& point) {
  for (std::size_t i = 0; i < point.size(); ++i) design_variables()[i].set(config, point[i]);
  return config;
}

DesignPoint rounded(const DesignPoint& point) {
  DesignPoint out = point;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const DesignVariable& v = design_variables()[i];
    out[i] = std::round(out[i] * v.per_unit) / v.per_unit;
  }
  return out;
}

std::string describe(const DesignPoint& point, int precision) {
  std::string out;
  for (std::size_t i = 0; i < point.size(); ++i) {
    const DesignVariable& v = design_variables()[i];
    out += fmt::format("{}{} {:.{}g}{}{}", i ? ", " : "", v.symbol, point[i], precision, *v.unit ? " " : "",
                       v.unit);
  }
  return out;
}

}  // namespace orthocast::optimize
