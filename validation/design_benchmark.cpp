// Design benchmark: runs `orthocast design` stage by stage on a scan and prints each stage's wall time
// and its share of the total (units: s, %). Usage:
//   design_benchmark SCAN CONFIG.json [--repeat N] [--dump DIR]
// --dump writes every stage mesh (even when the solid is invalid) for inspection.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "geometry/mesh_io.hpp"
#include "optimize/config/config.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/pipeline/design_outputs.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCAN CONFIG.json [--repeat N] [--dump DIR]\n", argv[0]);
    return 1;
  }
  int repeat = 1;
  std::string dump;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--repeat") repeat = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--dump") dump = argv[i + 1];
  }
  using namespace orthocast;
  try {
    const optimize::DesignConfig config = optimize::load_design_config(argv[2]);
    std::map<std::string, std::vector<double>> times;
    std::vector<std::string> order;
    std::set<std::string> concurrent;
    std::vector<double> totals;
    optimize::DesignResult last;
    for (int r = 0; r < repeat; ++r) {
      last = optimize::run_design(argv[1], config, {});
      for (const auto& t : last.timings) {
        if (!times.count(t.stage)) order.push_back(t.stage);
        if (t.concurrent_part) concurrent.insert(t.stage);
        times[t.stage].push_back(t.seconds);
      }
      totals.push_back(last.total_seconds);
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const double total = median(totals);
    std::printf("design benchmark: %s (%zu triangles), %d run(s), median wall time per stage\n", argv[1],
                last.input.triangles, repeat);
    std::printf("%-20s %10s %8s\n", "stage", "seconds", "share");
    for (const auto& name : order) {
      const double s = median(times[name]);
      if (concurrent.count(name))  // a part of the stage above, run at once with its other parts
        std::printf("  %-28s %10.3f (concurrent)\n", name.c_str(), s);
      else
        std::printf("%-20s %10.3f %7.1f%%\n", name.c_str(), s, 100.0 * s / total);
    }
    std::printf("%-20s %10.3f %7.1f%%\n", "total", total, 100.0);
    const auto& s = last.solid.report;
    std::printf(
        "solid: %zu triangles, closed %d, manifold %d, self-intersections %zu (overlaps resolved: %zu cast, "
        "%zu fea model), volume %.1f mm3, mass %.2f g\n",
        s.triangles, s.closed, s.manifold, s.self_intersections, last.solid.overlapping_pairs_resolved,
        last.fea_model.overlapping_pairs_resolved, s.volume_mm3, last.mass_g);
    auto print_pairs = [&](const geometry::CastSolid& solid, const char* name) {
      static const char* kinds[] = {"inner", "outer", "wall"};
      auto face = [&](int f) {
        std::string k = kinds[static_cast<int>(solid.face_kind[f])];
        if (solid.face_kind[f] == geometry::SolidFace::wall)
          k += solid.loop_is_rim[solid.wall_loop[f]] ? " (rim loop)" : " (hole/gap loop)";
        return k;
      };
      const auto& rep = solid.report;
      for (std::size_t i = 0; i < rep.self_intersection_sites.size(); ++i) {
        const auto& p = rep.self_intersection_sites[i];
        const auto& pair = rep.self_intersection_pairs[i];
        std::printf("  %s self-intersection near (%.2f, %.2f, %.2f): %s x %s\n", name, p.x(), p.y(), p.z(),
                    face(pair[0]).c_str(), face(pair[1]).c_str());
      }
    };
    print_pairs(last.solid, "cast");
    print_pairs(last.fea_model, "fea model");
    const auto& fm = last.fea_model.report;
    std::printf("fea model: %zu triangles, closed %d, self-intersections %zu, genus %d\n", fm.triangles,
                fm.closed, fm.self_intersections, fm.genus);
    if (last.pattern)
      std::printf("holes: %zu kept, %d dropped; gap %.1f mm\n", last.pattern->holes.size(),
                  last.pattern->holes_dropped, last.pattern->gap.length_mm);
    if (!dump.empty()) {
      std::filesystem::create_directories(dump);
      geometry::write_stl(dump + "/raw_clip.stl", last.raw_clip.mesh);
      geometry::write_stl(dump + "/fine_clip.stl", last.fine_clip.tube.mesh);
      geometry::write_stl(dump + "/flared.stl", last.flared);
      geometry::write_stl(dump + "/remeshed.stl", last.remeshed);
      geometry::write_stl(dump + "/solid.stl", last.solid.mesh);
      geometry::write_stl(dump + "/fea_model.stl", last.fea_model.mesh);
      if (last.pattern) {
        geometry::write_stl(dump + "/patterned.stl", last.pattern->with_holes_and_gap);
        geometry::write_polylines_vtk(dump + "/gap_path.vtk", {last.pattern->gap.path});
      }
      geometry::write_polyline_vtk(dump + "/centerline.vtk", last.fine_clip.centerline.points, "radius_mm",
                                   last.fine_clip.centerline.radius_mm);
    }
    return s.valid() ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "design_benchmark: %s\n", e.what());
    return 2;
  }
}
