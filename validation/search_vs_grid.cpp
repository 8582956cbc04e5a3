// The search strategy against an exhaustive grid, on the same search model (units: mm, g). Usage:
//   search_vs_grid SCAN CONFIG.json [--d-step MM]      a scan and an optimize config
//   search_vs_grid --tiny [--d-step MM]                the tests' clipped cylinder and tiny config
// --verbose prints the search's progress lines; --search-only stops after the search; --points "d,m,t;..."
// prints the search model's answers at those points instead.
// Runs `optimize_design`, then, with the search model scaled by the whole-cast / patch safety-factor ratio
// measured at each design the optimizer verified (the start first; the optimizer itself blends them), sweeps
// every hole diameter (step --d-step, default 0.25 mm) and every holes-per-row count, bisecting the thickness
// (at the search's 0.05 mm resolution) for the thinnest wall that meets the search's limit: the grid's
// lightest design. Prints, per calibration, the grid's and the search's lightest feasible design on that
// model.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "optimize/optimize_fixtures.hpp"
#include "optimize/search/evaluator.hpp"
#include "optimize/search/optimizer.hpp"

int main(int argc, char** argv) {
  using namespace orthocast;
  const bool tiny = argc >= 2 && std::string(argv[1]) == "--tiny";
  if (!tiny && argc < 3) {
    std::fprintf(stderr, "usage: %s SCAN CONFIG.json [--d-step MM] | --tiny [--d-step MM]\n", argv[0]);
    return 1;
  }
  double d_step = 0.25;
  bool verbose = false, search_only = false;
  std::string points;  // "d,m,t;d,m,t": print the search model at these points and stop
  for (int i = tiny ? 2 : 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--d-step" && i + 1 < argc) d_step = std::stod(argv[++i]);
    if (a == "--verbose") verbose = true;
    if (a == "--search-only") search_only = true;
    if (a == "--points" && i + 1 < argc) points = argv[++i];
  }
  try {
    optimize::DesignConfig config;
    geometry::ImportedScan scan;
    if (tiny) {
      scan = test::cylinder_scan();
      config = test::tiny_config(1.0);
      config.optimize.max_evaluations = 30;
    } else {
      config = optimize::load_design_config(argv[2]);
      scan = geometry::import_scan(argv[1], optimize::scan_import_params(config));
    }
    const optimize::OptimizeSettings& o = config.optimize;
    const optimize::DesignSpace space(o);
    if (!points.empty()) {
      optimize::DesignEvaluator evaluator(scan, config);
      std::size_t at = 0;
      while (at < points.size()) {
        const std::size_t end = std::min(points.find(';', at), points.size());
        optimize::DesignPoint p;
        std::size_t q = at;
        while (q < end) {
          const std::size_t comma = std::min(points.find(',', q), end);
          p.push_back(std::stod(points.substr(q, comma - q)));
          q = comma + 1;
        }
        const optimize::DesignEvaluation e = evaluator.evaluate(space.rounded(p), false);
        fmt::print("{}: {:.3f} g, SF {:.4f} (patch, uncorrected), u {:.4f} mm{}\n",
                   space.describe(e.variables), e.mass_g, e.min_safety_factor, e.max_displacement_mm,
                   e.valid_geometry ? "" : " INVALID");
        at = end + 1;
      }
      return 0;
    }
    const optimize::OptimizationResult r =
        optimize::optimize_design(scan, config,
                                  verbose ? [](const std::string& line) { fmt::print("  {}\n", line); }
                                          : std::function<void(const std::string&)>{});
    if (r.best_hot_spot)
      fmt::print(
          "hot-spot check of the optimum: SF {:.4f} at the check mesh -> {:.4f} halved at its hot spot "
          "({})\n",
          r.best_fea.min_safety_factor, r.best_hot_spot->min_safety_factor,
          r.best_hot_spot->method.empty() ? "on the whole cast" : "on the search patch");
    if (search_only) return 0;
    const double target = o.min_safety_factor * (1 + optimize::kSearchSafetyMargin);
    fmt::print("search: {} evaluations, {}; verified optimum {} -> {:.2f} g, SF {:.3f} (whole cast){}\n",
               r.evaluations, r.stop_reason, space.describe(r.optimum_full.variables), r.optimum_full.mass_g,
               r.optimum_full.min_safety_factor, r.found_feasible ? "" : " (NOT feasible)");

    optimize::DesignEvaluator evaluator(scan, config);
    const auto& [d_lo, d_hi] = o.ranges.at("hole_diameter_mm");
    const auto& [m_lo, m_hi] = o.ranges.at("holes_per_row");
    const auto& [t_lo, t_hi] = o.ranges.at("thickness_mm");
    const int t_steps = static_cast<int>(std::lround((t_hi - t_lo) * 20));
    int evaluations = 0;
    // The grid's lightest design and the search's, both on the search model scaled by k (a calibration the
    // search used): the history keeps each answer's raw patch value as SF / model_correction.
    auto compare = [&](double k, const char* which) {
      double best_mass = INFINITY;
      optimize::DesignPoint best;
      auto feasible = [&](const optimize::DesignPoint& p, double* mass) {
        const std::size_t hits = evaluator.cache_hits();
        const optimize::DesignEvaluation e = evaluator.evaluate(space.rounded(p), false);
        evaluations += evaluator.cache_hits() == hits ? 1 : 0;
        *mass = e.mass_g;
        return e.valid_geometry && k * e.min_safety_factor >= target;
      };
      for (double d = d_lo; d <= d_hi + 1e-9; d += d_step)
        for (long m = std::lround(m_lo); m <= std::lround(m_hi); ++m) {
          double mass = 0;
          if (!feasible({d, double(m), t_hi}, &mass)) continue;  // not even the thickest wall holds
          int lo = -1, hi = t_steps;  // index hi feasible; lo infeasible (or below the range)
          double hi_mass = mass;
          while (hi - lo > 1) {
            const int mid = (lo + hi) / 2;
            if (feasible({d, double(m), t_lo + mid * 0.05}, &mass))
              hi = mid, hi_mass = mass;
            else
              lo = mid;
          }
          if (hi_mass < best_mass) best_mass = hi_mass, best = {d, double(m), t_lo + hi * 0.05};
        }
      double search_mass = INFINITY;
      optimize::DesignPoint search_at;
      for (const optimize::DesignEvaluation& e : r.history)
        if (e.valid_geometry && e.model_correction > 0 &&
            k * e.min_safety_factor / e.model_correction >= target && e.mass_g < search_mass)
          search_mass = e.mass_g, search_at = e.variables;
      if (best.empty()) {
        fmt::print("{} calibration x {:.4f}: no grid design meets SF >= {:.3f}\n", which, k, target);
        return;
      }
      fmt::print(
          "{} calibration x {:.4f} (SF >= {:.3f}, d step {:g} mm): grid {} -> {:.2f} g after {} evaluations "
          "so far; "
          "search {} -> {:.2f} g; search / grid {:.4f}\n",
          which, k, target, d_step, space.describe(best), best_mass, evaluations,
          search_at.empty() ? std::string("none") : space.describe(search_at), search_mass,
          search_mass / best_mass);
    };
    // Each verification's calibration: whole cast / the patch's own answer there (the search's answer divided
    // by the correction it carried).
    for (std::size_t i = 0; i < r.verifications.size(); ++i) {
      const optimize::Verification& v = r.verifications[i];
      if (!(v.search.min_safety_factor > 0) || !(v.search.model_correction > 0)) continue;
      const double k =
          v.whole_cast.min_safety_factor * v.search.model_correction / v.search.min_safety_factor;
      compare(k, fmt::format("verification {}'s", i + 1).c_str());
    }
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "search_vs_grid: error: %s\n", ex.what());
    return 1;
  }
}
