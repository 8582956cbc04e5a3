// The search models against the whole cast, case by case (units: mm, N, MPa, s). Usage:
//   search_model_agreement SCAN CONFIG.json --points "d,m,t;d,m,t;..." [--reference search|check|none]
// For each design point: the search's evaluation (the patch for the hole_pressure case, the thin-shell model
// for the rim cases) and the whole solid cast at the search's mesh (`search`, the default) or at the check
// mesh `optimize` verifies at (`check`; `none`: the search models alone). Prints one row per design and case:
// both safety factors and displacements and their ratios, then per case the spread of the ratio over the
// designs - what is left of the search model's error once it is calibrated at one design (the optimizer's
// one-point correction) - and the evaluations' times.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "optimize/load_case/paper_load_case.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/search/evaluator.hpp"

int main(int argc, char** argv) {
  using namespace orthocast;
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s SCAN CONFIG.json --points \"d,m,t;...\" [--reference search|check]\n",
                 argv[0]);
    return 1;
  }
  std::vector<optimize::DesignPoint> points;
  bool check = false, none = false;  // none: the search models alone (their figures and times)
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--reference")
      check = std::string(argv[i + 1]) == "check", none = std::string(argv[i + 1]) == "none";
    if (flag == "--points") {
      std::stringstream list(argv[i + 1]);
      for (std::string item; std::getline(list, item, ';');) {
        std::stringstream values(item);
        optimize::DesignPoint p;
        for (std::string v; std::getline(values, v, ',');) p.push_back(std::stod(v));
        points.push_back(p);
      }
    }
  }
  try {
    const optimize::DesignConfig config = optimize::load_design_config(argv[2]);
    const optimize::DesignSpace space(config.optimize);
    optimize::DesignConfig whole_config = config;
    whole_config.optimize.search_models = false;
    const geometry::ImportedScan scan = geometry::import_scan(argv[1], optimize::scan_import_params(config));
    optimize::DesignEvaluator search(scan, config), whole(scan, whole_config);
    struct Ratios {
      std::vector<double> sf, u;
    };
    std::map<std::string, Ratios> by_case;
    std::vector<std::string> order;
    std::vector<double> search_s, whole_s;
    fmt::print("reference: the whole cast at the {} mesh\n\n", check ? "check" : "search");
    // The fixed rim's end plane, for where the hot spots are.
    const optimize::DesignResult prepared =
        optimize::prepare_design(scan, search.config_for(points.front(), false));
    const geometry::Plane proximal =
        optimize::cast_frame(prepared.fine_clip.centerline, prepared.fine_clip.ends, config).proximal;
    fmt::print(
        "| design | case | model | SF search | SF whole | ratio | u search (mm) | u whole (mm) | ratio | hot "
        "spots apart (mm) "
        "| search / whole hot spot from the fixed rim (mm) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const optimize::DesignPoint& p : points) {
      const optimize::DesignEvaluation s = search.evaluate(space.rounded(p), false);
      if (none) {
        for (const optimize::CaseEvaluation& c : s.cases)
          fmt::print("| {} | {} | {} | {:.3f} | - | - | {:.3f} | - | - | - | {:.1f} / - |\n",
                     space.describe(p), c.name, c.model, c.min_safety_factor, c.max_displacement_mm,
                     std::abs(proximal.signed_distance(c.hot_spot)));
        search_s.push_back(s.seconds);
        continue;
      }
      const optimize::DesignEvaluation w = whole.evaluate(space.rounded(p), check);
      if (!s.valid_geometry || !w.valid_geometry) {
        fmt::print("| {} | invalid: {} |\n", space.describe(p),
                   s.valid_geometry ? w.invalid_reason : s.invalid_reason);
        continue;
      }
      search_s.push_back(s.seconds);
      whole_s.push_back(w.seconds);
      for (const optimize::CaseEvaluation& c : s.cases) {
        const auto r =
            std::find_if(w.cases.begin(), w.cases.end(), [&](auto& x) { return x.name == c.name; });
        if (r == w.cases.end()) continue;
        if (!by_case.count(c.name)) order.push_back(c.name);
        const double sf = r->min_safety_factor / c.min_safety_factor,
                     u = r->max_displacement_mm / c.max_displacement_mm;
        by_case[c.name].sf.push_back(sf);
        by_case[c.name].u.push_back(u);
        fmt::print(
            "| {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.1f} | {:.1f} / {:.1f} "
            "|\n",
            space.describe(p), c.name, c.model, c.min_safety_factor, r->min_safety_factor, sf,
            c.max_displacement_mm, r->max_displacement_mm, u, (c.hot_spot - r->hot_spot).norm(),
            std::abs(proximal.signed_distance(c.hot_spot)), std::abs(proximal.signed_distance(r->hot_spot)));
      }
      std::fflush(stdout);
    }
    // Calibrated at the first design, the error at every other: ratio_i / ratio_0 - 1.
    fmt::print(
        "\n| case | SF ratio whole / search: min .. max | calibrated at the first design: largest error | "
        "u ratio: min .. max | largest u error |\n|---|---|---|---|---|\n");
    for (const std::string& name : order) {
      const Ratios& r = by_case[name];
      double sf_err = 0, u_err = 0;
      for (std::size_t i = 1; i < r.sf.size(); ++i) {
        sf_err = std::max(sf_err, std::abs(r.sf[i] / r.sf[0] - 1));
        u_err = std::max(u_err, std::abs(r.u[i] / r.u[0] - 1));
      }
      fmt::print("| {} | {:.3f} .. {:.3f} | {:.1f} % | {:.3f} .. {:.3f} | {:.1f} % |\n", name,
                 *std::min_element(r.sf.begin(), r.sf.end()), *std::max_element(r.sf.begin(), r.sf.end()),
                 100 * sf_err, *std::min_element(r.u.begin(), r.u.end()),
                 *std::max_element(r.u.begin(), r.u.end()), 100 * u_err);
    }
    double ss = 0, ws = 0;
    for (double v : search_s) ss += v;
    for (double v : whole_s) ws += v;
    if (!search_s.empty() && !whole_s.empty())
      fmt::print("\nmean evaluation: search models {:.1f} s, whole cast {:.1f} s (ratio {:.3f})\n",
                 ss / search_s.size(), ws / whole_s.size(), ss / ws);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "search_model_agreement: error: %s\n", ex.what());
    return 1;
  }
}
