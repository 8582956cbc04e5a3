// Regression: the bundled sample scan through the whole pipeline and the paper's load case on a fixed
// coarse mesh (surface remeshed at 2 mm, one loaded hole), pinned to the figures this code computes.
// A change of any figure beyond its tolerance is a change of behaviour: explain it, then re-pin with
// the figures this test prints on failure.
#include <gtest/gtest.h>

#include <filesystem>

#include "geometry/scan_import.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/pipeline/design_outputs.hpp"

namespace orthocast::optimize {
namespace {

const std::filesystem::path kScan =
    std::filesystem::path(ORTHOCAST_SOURCE_DIR) / "tools/examples/forearm_hand_scan.stl";

TEST(BundledDesign, KeepsItsVolumeHolesMassAndSafetyFactor) {
  DesignConfig config =
      load_design_config(std::filesystem::path(ORTHOCAST_SOURCE_DIR) / "tools/examples/forearm.json");
  config.remesh.target_edge_mm = 2.0;
  config.load.holes = 1;
  config.fea.max_edge_mm = 2.5;
  const DesignResult design = run_design(kScan, config);
  ASSERT_NO_THROW(require_valid_solid(design));
  ASSERT_TRUE(design.pattern);
  EXPECT_EQ(design.pattern->holes.size(), 190u);
  EXPECT_EQ(design.solid.report.genus, 190);
  EXPECT_EQ(design.fea_model.report.genus, 191);
  EXPECT_NEAR(design.solid.report.volume_mm3, 64722.92, 1e-6 * 64722.92);  // mm³
  EXPECT_NEAR(design.mass_g, 58.2506, 1e-6 * 58.2506);                     // PP, 0.90 g/cm³
  // The rings' area (r to r + ring_mm from each loaded hole's axis) on the fea model's triangles.
  EXPECT_NEAR(design.load.loaded_area_mm2, 21.21757, 1e-5 * 21.21757);

  const fem::AnalysisSpec spec = design_analysis_spec(config, design);
  const std::vector<std::array<int, 3>> triangles(design.fea_model.mesh.triangles.begin(),
                                                  design.fea_model.mesh.triangles.end());
  const fem::AnalysisResult fea = fem::analyze_surface(design.fea_model.mesh.vertices, triangles, spec);
  EXPECT_EQ(fea.solution().dofs, 444495u);
  // On this fixed mesh the figures are deterministic up to the assembly's summation order (~1e-13). (The
  // CLI's `analyze` meshes fea_model.stl as written, in single precision, so its mesh and figures differ by
  // ~1e-4.)
  EXPECT_NEAR(fea.max_displacement_mm, 0.779257, 1e-5 * 0.779257);
  EXPECT_NEAR(fea.max_von_mises_gauss_mpa, 29.0959, 1e-5 * 29.0959);
  EXPECT_NEAR(fea.min_safety_factor, 0.974065,
              1e-5 * 0.974065);  // yield / the nodal peak (the default basis)
  EXPECT_NEAR(fea.min_safety_factor, config.material.yield_mpa / fea.max_von_mises_nodal_away_mpa, 1e-12);
  EXPECT_LT(fea.solution().equilibrium_error, 1e-9);
}

}  // namespace
}  // namespace orthocast::optimize
