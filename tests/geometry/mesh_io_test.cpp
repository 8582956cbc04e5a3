// Mesh files: what the writers write reads back; writes are atomic (no partial file on failure).
#include "geometry/mesh_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

namespace fs = std::filesystem;

class MeshIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("orthocast_mesh_io_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(MeshIo, BinaryStlRoundTripsInSinglePrecisionWithMergedCorners) {
  const SurfaceMesh box = test::box(2.5, 3, 4);
  write_stl(dir_ / "box.stl", box);
  EXPECT_EQ(fs::file_size(dir_ / "box.stl"), 84u + 50u * box.triangles.size());
  const PolygonSoup soup = read_polygon_soup(dir_ / "box.stl");
  EXPECT_EQ(soup.format, "stl-binary");
  EXPECT_EQ(soup.points.size(), box.vertices.size());  // corners merged
  ASSERT_EQ(soup.polygons.size(), box.triangles.size());
  SurfaceMesh back{soup.points, {}};
  for (const auto& p : soup.polygons) back.triangles.push_back({p[0], p[1], p[2]});
  EXPECT_NEAR(signed_volume(back), 30.0, 1e-5);
}

TEST_F(MeshIo, OffAndObjPolygonsAreRead) {
  std::ofstream(dir_ / "quad.off") << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  const PolygonSoup off = read_polygon_soup(dir_ / "quad.off");
  EXPECT_EQ(off.format, "off");
  ASSERT_EQ(off.polygons.size(), 1u);
  EXPECT_EQ(off.polygons[0].size(), 4u);
  std::ofstream(dir_ / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const PolygonSoup obj = read_polygon_soup(dir_ / "tri.obj");
  EXPECT_EQ(obj.format, "obj");
  EXPECT_EQ(obj.polygons.at(0), (std::vector<int>{0, 1, 2}));
}

// Headers that CGAL 5.5's readers take on trust (undefined behaviour or gigabyte allocations, found by
// fuzzing: tests/fuzz/corpus/scan_reader) are refused first, each with a one-line reason.
TEST_F(MeshIo, RefusesHeadersCgalWouldMisread) {
  const auto refused = [&](const char* name, const std::string& text, const std::string& fragment) {
    std::ofstream(dir_ / name) << text;
    try {
      read_polygon_soup(dir_ / name);
      ADD_FAILURE() << name << " was read";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  refused("huge.off", "OFF\n900000000 1 0\n0 0 0\n3 0 0 0\n", "declares 9e+08 vertices and facets");
  refused("glued.off", "OFF~2 4 0\n0 0 0\n10 0 5\n3 0 1 1\n", "does not start with the keyword OFF");
  refused("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "negative vertex index");
  refused("orphan.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n",
          "property before any element");
  refused("int.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nend_header\n0\n",
          "vertex coordinate x as int");
  // CGAL reads "-1" as 2^64 - 1 items and, without end_header, reads them for ever from the file's end.
  refused("spin.ply", "ply\nformat ascii 1.0\nelement vertex -1\nproperty float x\nend_header\n",
          "declares -1 of element 'vertex'");
  refused("open.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n0\n", "without end_header");
  refused("listed.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float z\nend_header\n0\n",
          "vertex coordinate z as list");
  refused("wide.ply",
          "ply\nformat ascii 1.0\nelement face 1\nproperty list uint int vertex_indices\nend_header\n3 0 1 2\n",
          "counts a list with uint");
  refused("huge.ply", "ply\nformat ascii 1.0\nelement vertex 123456789\nproperty float x\nend_header\n0\n",
          "declares 1.23457e+08 elements");
}

TEST_F(MeshIo, VtkFilesHoldTheirPoints) {
  write_polyline_vtk(dir_ / "line.vtk", {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0)}, "radius_mm",
                     {1, 2, 3});
  std::ifstream in(dir_ / "line.vtk");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("POINTS 3"), std::string::npos);
  EXPECT_NE(text.find("radius_mm"), std::string::npos);
  write_points_vtk(dir_ / "points.vtk", {Vec3(1, 2, 3)});
  EXPECT_TRUE(fs::exists(dir_ / "points.vtk"));
}

TEST_F(MeshIo, AFailedWriteLeavesNoFile) {
  EXPECT_THROW(
      write_file_atomic(dir_ / "out.json", [](std::ostream&) { throw std::runtime_error("disk full"); }),
      std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "out.json"));
  std::size_t left = 0;
  for (const auto& e : fs::directory_iterator(dir_)) left += e.is_regular_file();
  EXPECT_EQ(left, 0u);  // no temporary file either
  EXPECT_THROW(write_stl(dir_ / "no/such/folder/cast.stl", test::box(1, 1, 1)), std::runtime_error);
}

}  // namespace
}  // namespace orthocast::geometry
