// Every defect class of a real scan, inside the clipped region and beyond it, through the whole design:
// a valid cast, or one line naming the defect and where it is. A defect beyond the region never matters.
#include <gtest/gtest.h>

#include <filesystem>

#include "geometry/mesh_io.hpp"
#include "optimize/optimize_fixtures.hpp"
#include "optimize/pipeline/design.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;
using geometry::SurfaceMesh;
using geometry::Vec3;

// The tiny config's cylinder (20 mm radius, clip planes at z = 5 and 75, region to z = 85), twice as long:
// z = 130 is beyond the region.
SurfaceMesh long_cylinder() { return test::open_cylinder(20, 160, 60, 80, 1e-3); }
const Vec3 kInside(-20, 0, 45);  // opposite the marker, between the clip planes
const Vec3 kBeyond(-20, 0, 130);

struct DefectCase {
  const char* name;
  SurfaceMesh (*scan)();
  const char* error;  ///< nullptr: a valid cast
};

const DefectCase kCases[] = {
    {"pinch_beyond", [] { return test::with_pinch(long_cylinder(), Vec3(20, 0, 160)); }, nullptr},
    {"pinch_inside", [] { return test::with_pinch(long_cylinder(), kInside); }, nullptr},
    {"hole_beyond", [] { return test::with_hole(long_cylinder(), kBeyond, 15.0); }, nullptr},
    {"hole_inside", [] { return test::with_hole(long_cylinder(), kInside, 5.0); }, nullptr},
    {"large_hole_inside", [] { return test::with_hole(long_cylinder(), kInside, 15.0); },
     "the scan has an opening"},
    {"islands",
     [] { return test::with_island(test::with_island(long_cylinder(), Vec3(35, 0, 40)), kBeyond); }, nullptr},
    {"flipped_patch", [] { return test::with_flipped_patch(long_cylinder(), kInside, 8.0); }, nullptr},
    {"zero_area_triangles", [] { return test::with_degenerate_triangles(long_cylinder(), kInside, 0.0); },
     nullptr},
    {"needles", [] { return test::with_degenerate_triangles(long_cylinder(), kInside, 1e-3); }, nullptr},
    {"coarse_noisy", [] { return test::open_cylinder(20, 160, 13, 16, 0.5); }, nullptr},
};

class ScanDefects : public ::testing::TestWithParam<DefectCase> {};

TEST_P(ScanDefects, GiveAValidCastOrNameTheDefectAndWhere) {
  const DefectCase& c = GetParam();
  const fs::path scan = fs::path(::testing::TempDir()) / (std::string("defect_") + c.name + ".stl");
  geometry::write_stl(scan, c.scan());
  const DesignConfig config = test::tiny_config(1.0);
  if (c.error) {
    try {
      run_design(scan, config);
      ADD_FAILURE() << "expected an error containing '" << c.error << "'";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.error), std::string::npos) << what;
      EXPECT_NE(what.find(", 45.0) mm"), std::string::npos) << "names where: " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  } else {
    const DesignResult r = run_design(scan, config);
    EXPECT_NO_THROW(require_valid_solid(r));
    ASSERT_TRUE(r.pattern);
    EXPECT_GT(r.pattern->holes.size(), 10u);
    EXPECT_EQ(r.solid.report.genus, static_cast<int>(r.pattern->holes.size()));  // the gap opens it
    EXPECT_EQ(r.fea_model.report.genus, static_cast<int>(r.pattern->holes.size()) + 1);
  }
  fs::remove(scan);
}

INSTANTIATE_TEST_SUITE_P(EachDefectClass, ScanDefects, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<DefectCase>& info) { return info.param.name; });

}  // namespace
}  // namespace orthocast::optimize
