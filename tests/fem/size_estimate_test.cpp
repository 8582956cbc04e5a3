// The FE problem's size estimated before meshing, and what cannot fit refused with the mesh size that would.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>

#include "fem/analysis.hpp"
#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

using test::box_surface;
using test::tetgen_params;

// The size estimate made before meshing: on a thin plate (a cast's wall, 24 x 24 x 2 mm) within a factor of
// three of the mesh TetGen makes (it is fitted on casts: about 0.45x here), at tets coarser and finer than
// the wall; and a problem beyond the memory limit is refused before any meshing, naming the estimate and the
// size that would fit.
TEST(Analysis, EstimatesItsSizeBeforeMeshingAndRefusesWhatCannotFit) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  box_surface(24, 24, 2, pts, tris);
  AnalysisSpec spec;
  Selector x0, xa;
  x0.kind = xa.kind = Selector::Kind::plane;
  x0.direction = xa.direction = Vec3::UnitX();
  xa.point = Vec3(24, 0, 0);
  spec.cases.emplace_back().fixed = {x0};
  spec.cases[0].pressure.push_back({1.0, xa, {}});
  spec.hot_spot_check = false;
  for (double h : {3.0, 1.5}) {
    spec.mesh = tetgen_params(h, false);
    const FeSizeEstimate e = estimate_fe_size(pts, tris, spec);
    const AnalysisResult r = analyze_surface(pts, tris, spec);
    EXPECT_EQ(r.estimate.dofs, e.dofs);
    const double ratio = e.dofs / double(r.solution().dofs);
    EXPECT_GT(ratio, 1.0 / 3) << "h " << h;
    EXPECT_LT(ratio, 3.0) << "h " << h;
    RecordProperty("estimate_over_actual_h" + std::to_string(h), std::to_string(ratio));
  }
  spec.mesh = tetgen_params(0.05, false);
  spec.max_memory_gib = 8;  // the estimate, ~2e9 dofs, is far beyond twice that
  const auto start = std::chrono::steady_clock::now();
  try {
    analyze_surface(pts, tris, spec);
    ADD_FAILURE() << "a 0.05 mm mesh of the plate cannot fit in 8 GiB";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the FE mesh would have about"), std::string::npos) << what;
    EXPECT_NE(what.find("use mesh.max_edge_mm >= "), std::string::npos) << what;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

}  // namespace
}  // namespace orthocast::fem
