// Reading PrusaSlicer's figures: its G-code (a recorded sample: PrusaSlicer 2.5.0 slicing a 20 mm cube, 0.2
// mm layers, 100 % rectilinear, 0.9 g/cm3; header, statistics and a few settings lines kept), its time
// format, and, where prusa-slicer is installed, a slice made now.
#include "optimize/pipeline/slicer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "geometry/mesh_io.hpp"
#include "test_meshes.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

const fs::path kSample =
    fs::path(ORTHOCAST_SOURCE_DIR) / "tests/optimize/pipeline/data/cube_prusaslicer_2.5.0.gcode";

TEST(Slicer, ReadsTheFiguresOfARecordedPrusaSlicerGcode) {
  std::ifstream in(kSample);
  ASSERT_TRUE(in) << kSample;
  const SliceReport r = read_prusa_gcode(in);
  EXPECT_EQ(r.program, "PrusaSlicer 2.5.0");
  EXPECT_DOUBLE_EQ(r.filament_volume_mm3, 8060.0);  // "filament used [cm3] = 8.06"
  EXPECT_DOUBLE_EQ(r.filament_mass_g, 7.25);
  EXPECT_EQ(r.print_time_text, "33m 51s");
  EXPECT_DOUBLE_EQ(r.print_time_s, 33 * 60 + 51);
  // The cube is 8 cm3; the skirt and the extrusion widths add a little.
  EXPECT_NEAR(r.filament_volume_mm3, 8000, 200);
}

TEST(Slicer, NamesTheLineAGcodeLacks) {
  std::ifstream in(kSample);
  std::string text, line;
  while (std::getline(in, line))
    if (line.rfind("; filament used [g]", 0) != 0) text += line + "\n";
  std::istringstream without_mass(text);
  try {
    read_prusa_gcode(without_mass);
    ADD_FAILURE() << "read a G-code without its filament mass";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("filament used [g]"), std::string::npos) << e.what();
  }
  std::istringstream not_a_number("; filament used [cm3] = n/a\n; filament used [g] = 1\n");
  try {
    read_prusa_gcode(not_a_number);
    ADD_FAILURE() << "read 'n/a' as a volume";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a number"), std::string::npos) << e.what();
  }
}

TEST(Slicer, ParsesPrusaSlicersTimeFormat) {
  EXPECT_DOUBLE_EQ(parse_print_time("7h 54m 47s"), 7 * 3600 + 54 * 60 + 47);
  EXPECT_DOUBLE_EQ(parse_print_time("1d 2h 3m 4s"), 86400 + 7200 + 180 + 4);
  EXPECT_DOUBLE_EQ(parse_print_time("12m 5s"), 725);
  EXPECT_DOUBLE_EQ(parse_print_time("45s"), 45);
  EXPECT_EQ(parse_print_time("soon"), -1);
}

TEST(Slicer, SlicesACubeWhenPrusaSlicerIsInstalled) {
  const std::optional<fs::path> slicer = find_prusa_slicer();
  if (!slicer) GTEST_SKIP() << "prusa-slicer is not on the PATH";
  const fs::path stl = fs::path(::testing::TempDir()) / "slicer_test_cube.stl";
  geometry::write_stl(stl, test::box(20, 20, 20));
  const SliceReport r = slice_with_prusa_slicer(*slicer, stl, SliceSettings{});
  fs::remove(stl);
  EXPECT_EQ(r.layer_height_mm, 0.2);
  EXPECT_EQ(r.infill_percent, 100.0);
  EXPECT_NEAR(r.filament_volume_mm3, 8000, 400);  // a solid 8 cm3 cube and its skirt
  EXPECT_NEAR(r.filament_mass_g, 0.9 * r.filament_volume_mm3 / 1000, 0.02);
  EXPECT_GT(r.print_time_s, 0);
}

}  // namespace
}  // namespace orthocast::optimize
