// `orthocast analyze`'s work on a solid file: the checks before meshing, and fea.json's shape.
#include "optimize/pipeline/solid_analysis.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <nlohmann/json.hpp>

#include "geometry/mesh_io.hpp"
#include "optimize/load_case/analysis_spec.hpp"
#include "test_files.hpp"
#include "test_meshes.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

const char* kClampedBlock = R"({"mesh": {"max_edge_mm": 1.0, "element": "linear"},
  "fixed": [{"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}}],
  "pressure": [{"mpa": 1.0, "faces": {"plane": {"point": [10, 0, 0], "normal": [1, 0, 0]}}}]})";

class SolidAnalysisFile : public ::testing::Test {
 protected:
  // One folder a test: ctest runs this suite's tests at once, and one's TearDown must not empty another's.
  void SetUp() override { dir_ = test::own_test_folder("orthocast_solid_analysis_"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SolidAnalysisFile, AnalyzesAClosedSolidAndReportsInMillimetres) {
  geometry::write_stl(dir_ / "block.stl", test::box(10, 4, 2));
  const fem::AnalysisSpec spec = parse_analysis_spec(kClampedBlock);
  const SolidAnalysis a = analyze_solid_file(dir_ / "block.stl", spec);
  EXPECT_EQ(a.surface_triangles, 12u);
  EXPECT_NEAR(a.solid_volume_mm3, 80.0, 1e-4);
  EXPECT_NEAR(a.fea.governing().loaded_area_mm2, 8.0, 1e-4);
  const nlohmann::json j = nlohmann::json::parse(fea_report_json(dir_ / "block.stl", spec, a));
  EXPECT_EQ(j["units"]["length"], "mm");
  EXPECT_EQ(j["units"]["stress"], "MPa");
  EXPECT_EQ(j["orthocast"]["output"], "analyze");
  for (const char* key :
       {"max_von_mises_gauss_mpa", "min_safety_factor", "max_displacement_mm", "equilibrium_error"})
    EXPECT_TRUE(j["results"].contains(key)) << key;
  EXPECT_EQ(j["mesh"]["dofs"], a.fea.solution().dofs);
  EXPECT_EQ(nlohmann::json(j["load_case"]).dump(), nlohmann::json::parse(analysis_spec_json(spec)).dump());
  write_analysis_outputs(dir_ / "out", dir_ / "block.stl", spec, a, true);
  for (const char* f : {"fea.json", "fea.vtu", "model.inp"}) EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
}

TEST_F(SolidAnalysisFile, RefusesOpenAndSelfIntersectingSolidsBeforeMeshing) {
  geometry::SurfaceMesh open = test::box(10, 4, 2);
  open.triangles.pop_back();
  geometry::write_stl(dir_ / "open.stl", open);
  const fem::AnalysisSpec spec = parse_analysis_spec(kClampedBlock);
  try {
    analyze_solid_file(dir_ / "open.stl", spec);
    FAIL() << "an open solid must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is not a closed solid"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orthocast::optimize

#include "geometry/remesh.hpp"
#include "geometry/solid.hpp"

namespace orthocast::optimize {
namespace {

// A 2 mm tube wall (r 15 mm, 40 long) clamped at z = 0 under a 30 N side force on its far rim: each case's
// hot-spot check on a submodel gives the whole tube's check (the same ball on the whole model) within 3 %, at a
// fraction of its unknowns; the reach follows the wall (t = 2 V / A).
TEST(CaseSubmodels, GiveTheWholeModelsHotSpotCheck) {
  const geometry::SurfaceMesh tube =
      geometry::remesh_isotropic(test::open_cylinder(15, 40, 96, 32, 1e-3), {1.5, 3});
  const geometry::CastSolid wall = geometry::build_solid(tube, {2.0, 1.0, 3});
  ASSERT_TRUE(wall.report.closed);
  const SubmodelReach reach = submodel_reach(wall.mesh);
  EXPECT_NEAR(reach.reach_mm, 8.0, 0.4);
  EXPECT_NEAR(reach.band_mm, 3.0, 0.15);

  fem::AnalysisSpec spec;
  spec.mesh.max_edge_mm = 2.0;
  spec.mesh.keep_surface = false;
  spec.exclude_near_supports_mm = 6;
  fem::Selector clamp, tip;
  clamp.kind = tip.kind = fem::Selector::Kind::plane;
  clamp.direction = tip.direction = fem::Vec3::UnitZ();
  tip.point = fem::Vec3(0, 0, 40);
  spec.cases.push_back({"bent", "rim_force", {clamp}, {}, {}, {{tip, fem::Vec3(30, 0, 0), 0, fem::Vec3::UnitZ()}}});
  spec.cases.push_back({"twisted", "rim_torque", {clamp}, {}, {}, {{tip, fem::Vec3::Zero(), 2000, fem::Vec3::UnitZ()}}});
  // The first case negated: the same von Mises field, so the first case's check, not a submodel of its own.
  spec.cases.push_back({"bent back", "rim_force", {clamp}, {}, {}, {{tip, fem::Vec3(-30, 0, 0), 0, fem::Vec3::UnitZ()}}});
  const fem::AnalysisResult fea = fem::analyze_surface(wall.mesh.vertices, wall.mesh.triangles, spec);
  const std::vector<fem::HotSpotCheck> checks = check_cases_on_submodels(wall.mesh, spec, fea, reach);
  ASSERT_EQ(checks.size(), 3u);
  EXPECT_EQ(checks[2].min_safety_factor, checks[0].min_safety_factor);
  EXPECT_EQ(checks[2].method, "on a submodel round the hot spot; case 'bent' negated (the same supports): its check");
  for (std::size_t c = 0; c < checks.size(); ++c) {
    const fem::HotSpotCheck& sub = checks[c];
    if (c < 2) {
      EXPECT_EQ(sub.method, "on a submodel round the hot spot") << c;
    }
    // The whole tube meshed as the check's balls say (what best/loads.json carries for a re-analysis).
    ASSERT_EQ(sub.refined.size(), 1u) << c;
    EXPECT_EQ(sub.refined.front().centre, sub.at);
    EXPECT_EQ(sub.refined.front().edge_mm, sub.refined_edge_mm);
    const fem::AnalysisSpec finer = with_refined_balls(spec, {sub});
    ASSERT_EQ(finer.local_size.size(), 1u);
    EXPECT_EQ(finer.local_size.front().faces.kind, fem::Selector::Kind::sphere);
    EXPECT_EQ(finer.local_size.front().faces.radius_mm, sub.radius_mm);
    const fem::AnalysisResult whole = fem::analyze_surface(wall.mesh.vertices, wall.mesh.triangles, finer);
    EXPECT_NEAR(sub.min_safety_factor, whole.cases[c].min_safety_factor, 0.03 * whole.cases[c].min_safety_factor)
        << fea.cases[c].name;
    EXPECT_LT(sub.dofs, whole.solution().dofs / 2) << fea.cases[c].name;
  }
}

}  // namespace
}  // namespace orthocast::optimize
