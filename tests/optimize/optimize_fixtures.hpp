// The tiny optimization problem the optimize tests share: a clipped cylinder, a coarse mesh, two loaded
// holes.
#pragma once

#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "test_meshes.hpp"

namespace orthocast::test {

using optimize::DesignConfig;
using optimize::parse_design_config;

inline geometry::ImportedScan cylinder_scan() {
  geometry::ImportedScan s;
  s.mesh = open_cylinder(20, 80, 60, 40, 1e-3);
  return s;
}

inline DesignConfig tiny_config(double min_sf) {
  DesignConfig c = parse_design_config(R"({
    "clip": [{"point": [0, 0, 5], "normal": [0, 0, 1]}, {"point": [0, 0, 75], "normal": [0, 0, -1]}],
    "marker": [20, 0, 40], "margin_mm": [12, 12],
    "ventilation": {"hole_diameter_mm": 4, "holes_per_row": 6, "row_spacing_mm": 10},
    "remesh": {"target_edge_mm": 2.5, "iterations": 2},
    "load": {"holes": 2}, "fea": {"max_edge_mm": 2.5},
    "optimize": {"variables": {"hole_diameter_mm": [3, 6], "holes_per_row": [4, 8], "thickness_mm": [1.5, 3]},
                 "max_evaluations": 4, "coarse_max_edge_mm": 2.5, "max_displacement_mm": 4.9}})");
  c.optimize.min_safety_factor = min_sf;
  return c;
}

}  // namespace orthocast::test
