// The optimizer's evaluation, measured (units: s, g, MPa, mm). Usage:
//   search_benchmark SCAN CONFIG.json [--evaluations N] [--radii R1,R2,...] [--points "d,m,t;..."]
//                    [--check 1] [--dump DIR]
// Evaluates N designs of the search (the config's start and its neighbours in hole diameter) as
// `orthocast optimize` does, and prints evaluations per minute and each stage's share of an evaluation.
// With --radii, the start design (or each of --points) is also analysed on search patches of those radii
// and on the whole cast (radius 0) at the same FE settings, and with --check 1 on the whole cast at the
// check mesh: how faithful the patch's safety factor is, how much its whole-cast ratio drifts across
// designs, and what it saves.
// --dump writes each evaluated design's patch solid (STL) and prints its facts.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/mesh_io.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "optimize/load_case/search_patch.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/search/evaluator.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace orthocast;
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: %s SCAN CONFIG.json [--evaluations N] [--radii R1,R2,...] [--points \"d,m,t;...\"] "
                 "[--check 1] [--dump DIR]\n",
                 argv[0]);
    return 1;
  }
  int evaluations = 5;
  std::vector<double> radii;
  std::string dump;
  bool check = false;
  std::vector<orthocast::optimize::DesignPoint> points;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--evaluations") evaluations = std::max(1, std::atoi(argv[i + 1]));
    if (flag == "--dump") dump = argv[i + 1];
    if (flag == "--check") check = std::string(argv[i + 1]) == "1";
    if (flag == "--points") {
      std::stringstream list(argv[i + 1]);
      for (std::string item; std::getline(list, item, ';');) {
        std::stringstream values(item);
        orthocast::optimize::DesignPoint p;
        for (std::string v; std::getline(values, v, ',');) p.push_back(std::stod(v));
        points.push_back(p);
      }
    }
    if (flag == "--radii") {
      std::stringstream list(argv[i + 1]);
      for (std::string item; std::getline(list, item, ',');) radii.push_back(std::stod(item));
    }
  }
  try {
    const optimize::DesignConfig config = optimize::load_design_config(argv[2]);
    const optimize::DesignSpace space(config.optimize);
    const geometry::ImportedScan scan = geometry::import_scan(argv[1], optimize::scan_import_params(config));
    const optimize::DesignPoint start = space.point_of(config);

    optimize::DesignEvaluator evaluator(scan, config);
    const auto t0 = std::chrono::steady_clock::now();
    evaluator.evaluate(start, false);  // the stages before the pattern, once, and the first design
    const double prepare_and_first =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<optimize::DesignEvaluation> runs;
    for (int k = 0; k < evaluations; ++k) {
      optimize::DesignPoint p = start;
      p[0] += 0.05 * (k + 1) * (k % 2 ? -1 : 1);  // distinct designs: hole diameter +-0.05 mm steps
      runs.push_back(evaluator.evaluate(space.rounded(p), false));
    }
    std::map<std::string, std::vector<double>> stage;
    std::vector<std::string> order;
    std::vector<double> totals;
    for (const auto& e : runs) {
      if (!e.valid_geometry)
        fmt::print("{}: invalid: {}\n", space.describe(e.variables), e.invalid_reason);
      else
        fmt::print("{}: {:.2f} g, SF {:.3f}, Gauss peak {:.2f} MPa, u {:.4f} mm, {} dofs, {:.1f} s\n",
                   space.describe(e.variables), e.mass_g, e.min_safety_factor, e.max_von_mises_mpa,
                   e.max_displacement_mm, e.dofs, e.seconds);
      for (const auto& [name, s] : e.stage_seconds) {
        if (!stage.count(name)) order.push_back(name);
        stage[name].push_back(s);
      }
      totals.push_back(e.seconds);
    }
    const double per = median(totals);
    fmt::print(
        "search evaluation on {} ({} model, {} evaluations after a first of {:.1f} s with the "
        "pre-pattern stages)\n",
        argv[1], runs.front().model, runs.size(), prepare_and_first);
    fmt::print("{:<16} {:>9} {:>7}\n", "stage", "median s", "share");
    for (const auto& name : order)
      fmt::print("{:<16} {:>9.3f} {:>6.1f}%\n", name, median(stage[name]), 100 * median(stage[name]) / per);
    fmt::print("{:<16} {:>9.3f} {:>6.1f}%\n", "evaluation", per, 100.0);
    fmt::print("evaluations per minute: {:.1f}; dofs {}; SF {:.3f} .. {:.3f}\n", 60.0 / per,
               runs.front().dofs,
               std::min_element(runs.begin(), runs.end(),
                                [](auto& a, auto& b) { return a.min_safety_factor < b.min_safety_factor; })
                   ->min_safety_factor,
               std::max_element(runs.begin(), runs.end(), [](auto& a, auto& b) {
                 return a.min_safety_factor < b.min_safety_factor;
               })->min_safety_factor);
    if (!dump.empty()) {
      // The patches of the evaluated designs, for a look (f3d) and their facts.
      std::filesystem::create_directories(dump);
      const optimize::DesignConfig base = evaluator.config_for(start, false);
      const optimize::DesignResult prepared = optimize::prepare_design(scan, base);
      for (const auto& e : runs) {
        const optimize::DesignConfig c = space.with_point(base, e.variables);
        const geometry::SurfacePattern pattern = optimize::design_pattern(prepared, c);
        try {
          const optimize::SearchPatch patch =
              optimize::search_patch(pattern, prepared.fine_clip.centerline,
                                     {prepared.fine_clip.ends.first, prepared.fine_clip.ends.second}, c,
                                     c.optimize.search_patch_radius_mm);
          const std::string name = fmt::format("{}/patch_d{:.2f}_m{:.0f}_t{:.2f}.stl", dump, e.variables[0],
                                               e.variables[1], e.variables[2]);
          geometry::write_stl(name, patch.solid.mesh);
          fmt::print(
              "{}: radius {:.2f} mm round {} loaded hole(s), {} triangles, genus {}, cut wall "
              "{} triangles, loaded area {:.3f} mm2 -> {}\n",
              space.describe(e.variables), patch.radius_mm, patch.centres.size(),
              patch.solid.mesh.triangles.size(), patch.solid.report.genus, patch.cut_wall_triangles,
              patch.load.loaded_area_mm2, name);
        } catch (const std::exception& ex) {
          fmt::print("{}: no patch: {}\n", space.describe(e.variables), ex.what());
        }
      }
    }
    if (!radii.empty()) {
      // Per design: the patch at each radius (0: the whole cast) at the search's FE settings, and, with
      // --check, the whole cast at the check mesh the optimizer calibrates against (ratio = check / patch).
      if (points.empty()) points.push_back(start);
      std::vector<std::unique_ptr<optimize::DesignEvaluator>> by_radius;
      for (double r : radii) {
        optimize::DesignConfig c = config;
        c.optimize.search_patch_radius_mm = r;
        by_radius.push_back(std::make_unique<optimize::DesignEvaluator>(scan, c));
      }
      fmt::print(
          "\n| design | model | dofs | min safety factor | Gauss peak (MPa) | max displacement (mm) | "
          "mass (g) | seconds | SF ratio check / this |\n|---|---|---|---|---|---|---|---|---|\n");
      for (const optimize::DesignPoint& p : points) {
        std::vector<optimize::DesignEvaluation> rows;
        std::vector<std::string> names;
        for (std::size_t k = 0; k < radii.size(); ++k) {
          rows.push_back(by_radius[k]->evaluate(space.rounded(p), false));
          names.push_back(radii[k] > 0 ? fmt::format("patch {:g} mm", radii[k]) : "whole cast, search mesh");
        }
        if (check) {
          rows.push_back(by_radius[0]->evaluate(space.rounded(p), true));
          names.push_back("whole cast, check mesh");
        }
        for (std::size_t k = 0; k < rows.size(); ++k) {
          const optimize::DesignEvaluation& e = rows[k];
          if (!e.valid_geometry) {
            fmt::print("| {} | {} | invalid: {} |\n", space.describe(p), names[k], e.invalid_reason);
            continue;
          }
          fmt::print("| {} | {} | {} | {:.4f} | {:.3f} | {:.4f} | {:.2f} | {:.1f} | {} |\n",
                     space.describe(p), names[k], e.dofs, e.min_safety_factor, e.max_von_mises_mpa,
                     e.max_displacement_mm, e.mass_g, e.seconds,
                     check && rows.back().valid_geometry
                         ? fmt::format("{:.3f}", rows.back().min_safety_factor / e.min_safety_factor)
                         : std::string());
          std::fflush(stdout);
        }
      }
    }
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "search_benchmark: error: %s\n", ex.what());
    return 1;
  }
}
