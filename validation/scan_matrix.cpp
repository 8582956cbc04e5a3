// Every limb of ../shared/data at the wall thicknesses a cast is printed with, holes and gap included:
// is each solid closed, manifold, outward and free of self-intersections, and how thick is its wall?
//
//   scan_matrix DATA_DIR BASE_CONFIG.json [--bundled SCAN]
//
// DATA_DIR holds the shared limb meshes (README.md there gives the landmarks the clip planes come from);
// BASE_CONFIG gives every other parameter (tools/examples/forearm.json). --bundled adds the bundled
// forearm scan (tools/examples/forearm_hand_scan.stl) with the base config's own clip planes and marker.
// Prints one row per scan and thickness; exit 0 when every solid is valid, 3 otherwise.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "optimize/pipeline/design.hpp"

namespace {

using orthocast::geometry::Plane;
using orthocast::geometry::Vec3;
using orthocast::optimize::DesignConfig;

struct Case {
  std::string name;
  std::filesystem::path scan;
  std::array<Plane, 2> clip;
  Vec3 marker;
  std::vector<double> thickness_mm;
};

// A cast along the landmark axis a -> b from fraction f0 to f1 of it; the marker is set on the skin later
// (skin_point), seen from the axis' middle towards `side`.
Case along_axis(std::string name, std::filesystem::path scan, const Vec3& a, const Vec3& b, double f0,
                double f1, const Vec3& side, std::vector<double> thickness) {
  const Vec3 axis = (b - a).normalized();
  Vec3 off = side - side.dot(axis) * axis;
  off.normalize();
  return {std::move(name),
          std::move(scan),
          {Plane{a + f0 * (b - a), axis}, Plane{a + f1 * (b - a), -axis}},
          a + 0.5 * (f0 + f1) * (b - a) + off,
          std::move(thickness)};
}

// The outermost scan vertex within 5 mm of the ray from the clip planes' midpoint through `toward`: a point
// on the skin where the gap can run.
Vec3 skin_point(const orthocast::geometry::SurfaceMesh& scan, const std::array<Plane, 2>& clip,
                const Vec3& toward) {
  const Vec3 origin = 0.5 * (clip[0].point + clip[1].point);
  const Vec3 ray = (toward - origin).normalized();
  Vec3 best = toward;
  double reach = -1;
  for (const Vec3& v : scan.vertices) {
    const Vec3 w = v - origin;
    const double along = w.dot(ray);
    if (along > reach && (w - along * ray).norm() < 5.0) reach = along, best = v;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s DATA_DIR BASE_CONFIG.json [--bundled SCAN]\n", argv[0]);
    return 1;
  }
  try {
    const std::filesystem::path data = argv[1];
    const DesignConfig base = orthocast::optimize::load_design_config(argv[2]);
    std::vector<Case> cases;
    // AmpScan residual limbs: long axis close to z, a fair tube between z = -170 and 20 (data README).
    for (const char* limb : {"ampscan_limb_a.stl", "ampscan_limb_b.stl"})
      cases.push_back(along_axis(limb, data / limb, Vec3(0, 0, -170), Vec3(0, 0, 20), 0.0, 1.0, Vec3::UnitX(),
                                 {1.5, 2.0, 3.0, 4.0}));
    // MakeHuman lower leg: knee -> ankle (data README), 12 % to 85 % of it; marker in front of the shin.
    cases.push_back(along_axis("lowerleg_foot_coarse.stl", data / "lowerleg_foot_coarse.stl",
                               Vec3(158.1, -369.5, 32.0), Vec3(219.6, -744.8, -0.9), 0.12, 0.85,
                               Vec3::UnitZ(), {2.0, 3.0}));
    for (int i = 3; i + 1 < argc; ++i)
      if (std::string(argv[i]) == "--bundled")
        cases.push_back({"bundled forearm_hand_scan.stl",
                         argv[++i],
                         base.clip,
                         *base.marker,
                         {1.5, 2.0, 2.5, 3.0, 3.5, 4.0}});

    std::printf("%-30s %5s %9s %6s %8s %7s %6s %8s %22s %7s %6s\n", "scan", "t mm", "triangles", "closed",
                "manifold", "outward", "self-x", "resolved", "wall min/mean/max mm", "holes", "s");
    int invalid = 0;
    for (const Case& c : cases) {
      DesignConfig region = base;
      region.clip = c.clip;
      const auto scan =
          orthocast::geometry::import_scan(c.scan, orthocast::optimize::scan_import_params(region));
      const Vec3 marker =
          c.name.rfind("bundled", 0) == 0 ? c.marker : skin_point(scan.mesh, c.clip, c.marker);
      std::printf(
          "%s: clip {(%.2f, %.2f, %.2f), n (%.4f, %.4f, %.4f)}, {(%.2f, %.2f, %.2f), n (%.4f, %.4f, %.4f)}, "
          "marker (%.2f, %.2f, %.2f) mm\n",
          c.name.c_str(), c.clip[0].point.x(), c.clip[0].point.y(), c.clip[0].point.z(), c.clip[0].normal.x(),
          c.clip[0].normal.y(), c.clip[0].normal.z(), c.clip[1].point.x(), c.clip[1].point.y(),
          c.clip[1].point.z(), c.clip[1].normal.x(), c.clip[1].normal.y(), c.clip[1].normal.z(), marker.x(),
          marker.y(), marker.z());
      for (double t : c.thickness_mm) {
        DesignConfig config = base;
        config.clip = c.clip;
        config.marker = marker;
        config.solid.thickness_mm = t;
        const auto t0 = std::chrono::steady_clock::now();
        std::string row;
        try {
          const auto r = orthocast::optimize::run_design(scan, config);
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          bool ok = true;
          for (const auto* solid : {&r.solid, &r.fea_model}) ok = ok && solid->report.valid();
          invalid += ok ? 0 : 1;
          const auto& q = r.solid.report;
          row = fmt::format("{:<30} {:5.1f} {:9} {:>6} {:>8} {:>7} {:6} {:8} {:>22} {:7} {:6.1f}{}", c.name,
                            t, q.triangles, q.closed ? "yes" : "NO", q.manifold ? "yes" : "NO",
                            q.outward ? "yes" : "NO",
                            q.self_intersections + r.fea_model.report.self_intersections,
                            r.solid.overlapping_pairs_resolved + r.fea_model.overlapping_pairs_resolved,
                            fmt::format("{:.2f}/{:.2f}/{:.2f}", r.solid.thickness_min_mm,
                                        r.solid.thickness_mean_mm, r.solid.thickness_max_mm),
                            r.pattern ? r.pattern->holes.size() : 0, s, ok ? "" : "  INVALID");
        } catch (const std::exception& e) {
          ++invalid;
          row = fmt::format("{:<30} {:5.1f}  FAILED: {}", c.name, t, e.what());
        }
        std::printf("%s\n", row.c_str());
        std::fflush(stdout);
      }
    }
    std::printf(
        "\n%d invalid of the cases above (self-x: intersecting triangle pairs left in the cast and the FEA "
        "model; resolved: pairs joined into the union of the wall)\n",
        invalid);
    return invalid == 0 ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scan_matrix: %s\n", e.what());
    return 2;
  }
}
