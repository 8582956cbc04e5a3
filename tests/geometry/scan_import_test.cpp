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
  ImportParams as_read;
  as_read.smoothing.steps = 0;  // the readers alone: the smoother would refine these 6-15 mm triangles
  for (const fs::path& f : files) {
    const ImportedScan s = import_scan(f, as_read);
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
  EXPECT_TRUE(s.stats.repairs.orientation_flipped_outward);
  SurfaceMesh capped = s.mesh;
  cap_boundary_loops(capped);
  EXPECT_GT(signed_volume(capped), 0);
}

TEST_F(ScanImport, InconsistentOrientationIsRepaired) {
  SurfaceMesh m = tube();
  std::size_t swapped = 0;
  for (std::size_t f = 0; f < m.triangles.size(); f += 7)
    std::swap(m.triangles[f][1], m.triangles[f][2]), ++swapped;
  const ImportedScan s = import_scan(PolygonSoup{"obj", m.vertices,
                                                 [&] {
                                                   std::vector<std::vector<int>> p;
                                                   for (auto t : m.triangles) p.push_back({t[0], t[1], t[2]});
                                                   return p;
                                                 }()},
                                     {});
  // The repair turns the minority (or, seeded there, the majority) to agree with the rest.
  const std::size_t flipped = s.stats.repairs.triangles_flipped;
  EXPECT_TRUE(flipped == swapped || flipped == m.triangles.size() - swapped) << flipped;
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

TEST_F(ScanImport, NonManifoldEdgeIsSplit) {
  SurfaceMesh m = tube();
  const Triangle t = m.triangles[m.triangles.size() / 2];  // an interior edge: now in three triangles
  m.vertices.push_back(Vec3(0, 0, 75));
  m.triangles.push_back({t[0], t[1], static_cast<int>(m.vertices.size() - 1)});
  write_stl(dir_ / "nm.stl", m);
  ImportParams params;
  params.smoothing.steps = 0;
  const ImportedScan s = import_scan(dir_ / "nm.stl", params);
  EXPECT_GT(s.stats.repairs.vertices_split_non_manifold, 0u);
  EXPECT_EQ(edge_topology(s.mesh).non_manifold_edges, 0u);
  // The flap is an island once split off; the tube is what is left.
  EXPECT_EQ(s.stats.repairs.islands_removed, 1);
  EXPECT_EQ(s.mesh.triangles.size(), tube().triangles.size());
}

TEST_F(ScanImport, IslandsAreDropped) {
  write_stl(dir_ / "two.stl", test::with_island(tube(), Vec3(50, 0, 75)));
  ImportParams params;
  params.smoothing.steps = 0;
  const ImportedScan s = import_scan(dir_ / "two.stl", params);
  EXPECT_EQ(s.stats.components_found, 2);
  EXPECT_EQ(s.stats.repairs.islands_removed, 1);
  EXPECT_EQ(s.stats.repairs.island_triangles_removed, 12u);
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

namespace orthocast::geometry {
namespace {

// The defect classes of phone and depth-camera scans on a limb-sized tube (30 mm radius, 150 mm long, 2 mm
// triangles), imported with the region z in [40, 110] (10 mm margin): defects in the region are repaired and
// counted, defects beyond it never looked at.
class ScanRepair : public ::testing::Test {
 protected:
  static SurfaceMesh tube() { return test::open_cylinder(30, 150, 96, 75, 1e-3); }
  static ImportParams in_region() {
    ImportParams p;
    p.region = ScanRegion{{Vec3(0, 0, 40), Vec3(0, 0, 1)}, {Vec3(0, 0, 110), Vec3(0, 0, -1)}, 10.0};
    return p;
  }
  static ImportedScan load(const SurfaceMesh& m, ImportParams p = in_region()) {
    PolygonSoup soup{"obj", m.vertices, {}};
    for (const Triangle& t : m.triangles) soup.polygons.push_back({t[0], t[1], t[2]});
    return import_scan(soup, p);
  }
  static void expect_clean(const ImportedScan& s) {
    const EdgeTopology topo = edge_topology(s.mesh);
    EXPECT_EQ(topo.non_manifold_edges, 0u);
    EXPECT_EQ(topo.misoriented_edges, 0u);
    EXPECT_NO_THROW(boundary_loops(s.mesh));  // no pinched boundary vertex
    int components = 0;
    triangle_components(s.mesh, &components);
    EXPECT_EQ(components, 1);
    EXPECT_EQ(s.stats.boundary_loops, 2);  // the region's two borders
  }
};

TEST_F(ScanRepair, ACleanScanNeedsNoRepairAndTheSmootherMovesItLessThanATenthOfAMillimetre) {
  const ImportedScan s = load(tube());
  expect_clean(s);
  EXPECT_EQ(s.stats.repairs.total(), 0u);
  EXPECT_EQ(s.stats.smoothing.steps, 10);
  EXPECT_EQ(s.stats.smoothing.refined_to_edge_mm, 0.0);
  EXPECT_LT(s.stats.smoothing.moved_max_mm, 0.1);
  EXPECT_LT(s.stats.region_triangles, tube().triangles.size());  // cropped to z in [30, 120] (and a row)
}

TEST_F(ScanRepair, APinchBeyondTheRegionIsNeverSeenOneInsideIsSplit) {
  const ImportedScan outside = load(test::with_pinch(tube(), Vec3(30, 0, 150)));
  expect_clean(outside);
  EXPECT_EQ(outside.stats.repairs.total(), 0u);
  const ImportedScan inside = load(test::with_pinch(tube(), Vec3(30, 0, 75)));
  expect_clean(inside);
  EXPECT_EQ(inside.stats.repairs.vertices_split_non_manifold, 1u);
  EXPECT_EQ(inside.stats.repairs.islands_removed, 1);  // the flap, once split off
}

TEST_F(ScanRepair, AHoleInsideIsFilledAndFairedOneBeyondIsLeft) {
  SurfaceMesh m = test::with_hole(tube(), Vec3(30, 0, 75), 5.0);
  m = test::with_hole(m, Vec3(30, 0, 140), 5.0);
  const ImportedScan s = load(m);
  expect_clean(s);
  EXPECT_EQ(s.stats.repairs.holes_filled, 1);
  EXPECT_GT(s.stats.repairs.largest_hole_filled_mm, 8.0);
  EXPECT_LT(s.stats.repairs.largest_hole_filled_mm, 16.0);
  // The faired patch follows the cylinder (Liepa's fairing: a smooth continuation of the skin).
  for (const Vec3& p : s.mesh.vertices)
    if ((p - Vec3(30, 0, 75)).norm() < 4.0) EXPECT_NEAR(std::hypot(p.x(), p.y()), 30.0, 0.3);
}

TEST_F(ScanRepair, AHoleLargerThanTheLimitIsLeftOpenAndCounted) {
  const ImportedScan s = load(test::with_hole(tube(), Vec3(30, 0, 75), 15.0));
  EXPECT_EQ(s.stats.repairs.holes_filled, 0);
  EXPECT_EQ(s.stats.repairs.holes_left_open, 1);
  EXPECT_EQ(s.stats.boundary_loops, 3);
}

TEST_F(ScanRepair, AFlippedPatchIsTurnedBack) {
  std::size_t flipped = 0;
  const ImportedScan s = load(test::with_flipped_patch(tube(), Vec3(30, 0, 75), 8.0, &flipped));
  expect_clean(s);
  EXPECT_GT(flipped, 20u);
  EXPECT_EQ(s.stats.repairs.triangles_flipped, flipped);
}

TEST_F(ScanRepair, DegenerateTrianglesAndNeedlesAreRemoved) {
  const ImportedScan merged = load(test::with_degenerate_triangles(tube(), Vec3(30, 0, 75), 0.0));
  expect_clean(merged);
  EXPECT_EQ(merged.stats.repairs.points_merged, 1u);
  EXPECT_EQ(merged.stats.repairs.triangles_dropped_degenerate, 2u);
  const ImportedScan needles = load(test::with_degenerate_triangles(tube(), Vec3(30, 0, 75), 1e-3));
  expect_clean(needles);
  EXPECT_GE(needles.stats.repairs.needles_and_caps_removed, 2u);
  for (const Triangle& t : needles.mesh.triangles) EXPECT_GT(triangle_area(needles.mesh, t), 1e-3);
}

// CGAL 5.5's needle repair can crash next to a border (geometry/scan_import.cpp): the repair runs with the
// borders closed and constrained, so needles on the crop's border stay, the ones a row inside go, and the
// region keeps its two borders.
TEST_F(ScanRepair, NeedlesOnTheCropBorderStayTheBorderIsKept) {
  SurfaceMesh m = tube();
  for (double z : {30.0, 32.0, 118.0, 120.0}) m = test::with_degenerate_triangles(m, Vec3(30, 0, z), 1e-3);
  ImportParams unrepaired = in_region();
  unrepaired.repair_geometry = false;
  const ImportedScan plain = load(m, unrepaired);
  const ImportedScan needles = load(m);
  expect_clean(needles);
  EXPECT_GE(needles.stats.repairs.needles_and_caps_removed, 2u);
  // The borders as the crop left them: as many border vertices, each where it was (up to the skin smoothing).
  const auto border_vertices = [](const SurfaceMesh& mesh) {
    std::vector<Vec3> out;
    for (const auto& loop : boundary_loops(mesh))
      for (int v : loop) out.push_back(mesh.vertices[v]);
    return out;
  };
  const std::vector<Vec3> before = border_vertices(plain.mesh), after = border_vertices(needles.mesh);
  EXPECT_EQ(after.size(), before.size());
  for (const Vec3& p : after) {
    double nearest = 1e30;
    for (const Vec3& q : before) nearest = std::min(nearest, (p - q).norm());
    EXPECT_LT(nearest, 0.1) << "a border vertex moved: " << p.transpose();
  }
}

// Largest angle between the normals of two triangles sharing an edge, over the triangles with centroid
// in z in [lo, hi]: the creases a cast would copy.
double largest_crease_deg(const SurfaceMesh& m, double lo, double hi) {
  std::unordered_map<std::uint64_t, Vec3> first_normal;
  double worst = 0;
  for (const Triangle& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const double z = (a.z() + b.z() + c.z()) / 3;
    if (z < lo || z > hi) continue;
    const Vec3 n = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) {
      const auto [it, fresh] = first_normal.emplace(edge_key(t[k], t[(k + 1) % 3]), n);
      if (!fresh) worst = std::max(worst, std::acos(std::clamp(n.dot(it->second), -1.0, 1.0)) * 180 / M_PI);
    }
  }
  return worst;
}

TEST_F(ScanRepair, ACoarseNoisyScanIsRefinedAndSmoothedWithoutShrinking) {
  // 10 mm facets (19 around a 30 mm radius, 15 along), 0.5 mm noise: a depth camera's scan.
  const SurfaceMesh coarse = test::open_cylinder(30, 150, 19, 15, 0.5);
  const ImportedScan s = load(coarse);
  expect_clean(s);
  RecordProperty("moved_max_mm", std::to_string(s.stats.smoothing.moved_max_mm));
  EXPECT_EQ(s.stats.smoothing.refined_to_edge_mm, 3.0);
  EXPECT_NEAR(mean_edge_length(s.mesh), 3.0, 0.6);
  const double raw = largest_crease_deg(coarse, 45, 105), smooth = largest_crease_deg(s.mesh, 45, 105);
  EXPECT_GT(raw, 18.0);
  EXPECT_LT(smooth, 10.0) << "raw " << raw;
  double radius = 0;
  int count = 0;
  for (const Vec3& p : s.mesh.vertices)
    if (p.z() > 45 && p.z() < 105) radius += std::hypot(p.x(), p.y()), ++count;
  // The 19-gon's facets lie between 29.6 (mid-facet) and 30 mm (corners) from the axis.
  EXPECT_NEAR(radius / count, 29.8, 0.3);
  EXPECT_GT(s.stats.smoothing.moved_max_mm, 0.1);
  EXPECT_LT(s.stats.smoothing.moved_max_mm, 2.0);
}

}  // namespace
}  // namespace orthocast::geometry
