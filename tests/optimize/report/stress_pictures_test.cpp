// Stress pictures: with no f3d (or xvfb-run) on the PATH the report gets none, and nothing fails.
#include "optimize/report/stress_pictures.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace orthocast::optimize {
namespace {

TEST(StressPictures, WithoutTheRendererThereAreNoneAndNoError) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  const std::filesystem::path empty = std::filesystem::path(::testing::TempDir()) / "orthocast_empty_path";
  std::filesystem::create_directories(empty);
  setenv("PATH", empty.c_str(), 1);
  fem::TetMesh mesh;
  mesh.nodes = {fem::Vec3(0, 0, 0), fem::Vec3(1, 0, 0), fem::Vec3(0, 1, 0), fem::Vec3(0, 0, 1)};
  StressView view;
  view.hot_spot = fem::Vec3(1, 0, 0);
  view.scale_top_mpa = 35;
  const std::vector<StressPicture> made = render_solid_stress(empty, mesh, view);
  setenv("PATH", saved.c_str(), 1);
  EXPECT_TRUE(made.empty());
  EXPECT_FALSE(std::filesystem::exists(empty / "stress_side_a.png"));
  std::filesystem::remove_all(empty);
}

}  // namespace
}  // namespace orthocast::optimize
