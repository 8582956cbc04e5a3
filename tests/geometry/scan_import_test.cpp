// Stage 0: reading scans in every supported format, and every kind of bad input refused with a clear error.
#include "geometry/scan_import.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "geometry/mesh_io.hpp"
#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

namespace fs = std::filesystem;

class ScanImport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("scan_import_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name, const std::string& content) const {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return dir_ / name;
  }
  // A limb-sized tube: 30 mm radius, 150 mm long.
  static SurfaceMesh tube() { return test::open_cylinder(30, 150, 32, 10); }
  static void expect_error(const std::function<void()>& f, const std::string& fragment) {
    try {
      f();
      FAIL() << "expected an error containing '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos)
          << "error must be one line: " << e.what();
    }
  }
  fs::path dir_;
};

std::string ascii_stl(const SurfaceMesh& m) {
  std::ostringstream s;
  s << "solid t\n";
  for (const Triangle& t : m.triangles) {
    s << "facet normal 0 0 0\nouter loop\n";
    for (int v : t)
      s << "vertex " << m.vertices[v].x() << ' ' << m.vertices[v].y() << ' ' << m.vertices[v].z() << '\n';
    s << "endloop\nendfacet\n";
  }
  s << "endsolid t\n";
  return s.str();
}

std::string obj(const SurfaceMesh& m) {
  std::ostringstream s;
  s.precision(17);
  for (const Vec3& v : m.vertices) s << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const Triangle& t : m.triangles) s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return s.str();
}

std::string ply(const SurfaceMesh& m) {
  std::ostringstream s;
  s.precision(17);
  s << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << m.triangles.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& v : m.vertices) s << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const Triangle& t : m.triangles) s << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return s.str();
}

TEST_F(ScanImport, ReadsBinaryAsciiStlObjAndPlyAlike) {
  const SurfaceMesh m = tube();
  write_stl(dir_ / "t.stl", m);
  const std::vector<fs::path> files = {dir_ / "t.stl", file("a.stl", ascii_stl(m)), file("t.obj", obj(m)),
                                       file("t.ply", ply(m))};
  for (const fs::path& f : files) {
    const ImportedScan s = import_scan(f, {});
    EXPECT_EQ(s.mesh.triangles.size(), m.triangles.size()) << f;
    EXPECT_EQ(s.mesh.vertices.size(), m.vertices.size()) << f;  // STL corners merged
    EXPECT_EQ(s.stats.boundary_loops, 2) << f;
    EXPECT_NEAR(surface_area(s.mesh), surface_area(m), 1e-4 * surface_area(m)) << f;
  }
  EXPECT_EQ(import_scan(files[0], {}).stats.format, "stl-binary");
  EXPECT_EQ(import_scan(files[1], {}).stats.format, "stl-ascii");
}

TEST_F(ScanImport, InwardScanIsFlippedOutward) {
  SurfaceMesh m = tube();
  reverse_orientation(m);
  write_stl(dir_ / "in.stl", m);
  const ImportedScan s = import_scan(dir_ / "in.stl", {});
  EXPECT_TRUE(s.stats.orientation_flipped_outward);
  SurfaceMesh capped = s.mesh;
  cap_boundary_loops(capped);
  EXPECT_GT(signed_volume(capped), 0);
}

TEST_F(ScanImport, InconsistentOrientationIsRepaired) {
  SurfaceMesh m = tube();
  for (std::size_t f = 0; f < m.triangles.size(); f += 7) std::swap(m.triangles[f][1], m.triangles[f][2]);
  const ImportedScan s = import_scan(PolygonSoup{"obj", m.vertices,
                                                 [&] {
                                                   std::vector<std::vector<int>> p;
                                                   for (auto t : m.triangles) p.push_back({t[0], t[1], t[2]});
                                                   return p;
                                                 }()},
                                     {});
  EXPECT_TRUE(s.stats.orientation_repaired);
  EXPECT_EQ(edge_topology(s.mesh).misoriented_edges, 0u);
}

TEST_F(ScanImport, MissingFile) {
  expect_error([&] { import_scan(dir_ / "nope.stl", {}); }, "does not exist");
}
TEST_F(ScanImport, EmptyFile) {
  expect_error([&] { import_scan(file("e.stl", ""), {}); }, "empty");
}
TEST_F(ScanImport, UnknownFormat) {
  expect_error([&] { import_scan(file("s.xyz", "1 2 3"), {}); }, "unknown mesh format");
}

TEST_F(ScanImport, TruncatedBinaryStl) {
  write_stl(dir_ / "full.stl", tube());
  std::ifstream in(dir_ / "full.stl", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  expect_error([&] { import_scan(file("cut.stl", bytes.substr(0, bytes.size() - 70)), {}); }, "truncated");
  expect_error([&] { import_scan(file("tiny.stl", bytes.substr(0, 40)), {}); }, "truncated");
}

TEST_F(ScanImport, MalformedObj) {
  expect_error([&] { import_scan(file("bad.obj", "v 1 2 3\nf 1 2 9\n"), {}); }, "");
}

TEST_F(ScanImport, NoTriangles) {
  expect_error([&] { import_scan(PolygonSoup{"obj", {Vec3(0, 0, 0)}, {}}, {}); }, "no usable triangles");
  expect_error(
      [&] {
        import_scan(PolygonSoup{"obj", {Vec3(0, 0, 0), Vec3(1, 0, 0)}, {{0, 1, 1}}}, {});
      },
      "no usable triangles");
}

TEST_F(ScanImport, NanCoordinate) {
  SurfaceMesh m = tube();
  m.vertices[5].y() = std::numeric_limits<double>::quiet_NaN();
  write_stl(dir_ / "nan.stl", m);
  expect_error([&] { import_scan(dir_ / "nan.stl", {}); }, "NaN");
  m.vertices[5].y() = std::numeric_limits<double>::infinity();
  write_stl(dir_ / "inf.stl", m);
  expect_error([&] { import_scan(dir_ / "inf.stl", {}); }, "NaN or infinite");
}

TEST_F(ScanImport, NonManifoldEdge) {
  SurfaceMesh m = tube();
  const Triangle t = m.triangles[m.triangles.size() / 2];  // an interior edge: now in three triangles
  m.vertices.push_back(Vec3(0, 0, 75));
  m.triangles.push_back({t[0], t[1], static_cast<int>(m.vertices.size() - 1)});
  write_stl(dir_ / "nm.stl", m);
  expect_error([&] { import_scan(dir_ / "nm.stl", {}); }, "non-manifold: 1 edges");
}

TEST_F(ScanImport, SeveralComponentsAreRefusedUnlessAsked) {
  SurfaceMesh m = tube();
  const SurfaceMesh chip = test::transformed(test::box(3, 3, 3), test::some_rigid_motion());
  const int offset = static_cast<int>(m.vertices.size());
  for (const Vec3& v : chip.vertices) m.vertices.push_back(v);
  for (Triangle t : chip.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  write_stl(dir_ / "two.stl", m);
  expect_error([&] { import_scan(dir_ / "two.stl", {}); }, "2 separate pieces");
  ImportParams keep;
  keep.keep_largest_component = true;
  const ImportedScan s = import_scan(dir_ / "two.stl", keep);
  EXPECT_EQ(s.stats.components_found, 2);
  EXPECT_EQ(s.stats.triangles_dropped_components, 12u);
  EXPECT_EQ(s.mesh.triangles.size(), tube().triangles.size());
}

TEST_F(ScanImport, WrongUnits) {
  write_stl(dir_ / "m.stl", test::transformed(tube(), test::scaling(0.001)));
  expect_error([&] { import_scan(dir_ / "m.stl", {}); }, "not in mm");
  // The same file declared in metres is fine.
  ImportParams metres;
  metres.unit_scale_to_mm = 1000;
  EXPECT_NEAR(import_scan(dir_ / "m.stl", metres).stats.bbox.extent().z(), 150.0, 1e-3);
  write_stl(dir_ / "um.stl", test::transformed(tube(), test::scaling(1000.0)));
  expect_error([&] { import_scan(dir_ / "um.stl", {}); }, "not in mm");
}

}  // namespace
}  // namespace orthocast::geometry
