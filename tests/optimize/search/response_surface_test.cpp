// The search strategy on cheap analytic stand-ins for the search model, against the exhaustive grid of the
// same stand-in (every d at the 0.05 mm resolution, every m, the thinnest feasible wall at 0.05 mm).
#include "optimize/search/response_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

namespace orthocast::optimize {
namespace {

// A cast-like problem: SF ~ t^1.4, falling as the holes of a row leave less ligament (d m against the
// loop's length); mass = t (A - k m d^2) (holes remove area). Its grid optimum is on d's upper bound with m
// inside its range (d 5, m 13, t 2.05 mm). `scatter` adds a deterministic ripple of that relative size, like
// the search mesh's few per cent between neighbouring designs.
struct StandIn {
  double scatter = 0;
  double safety_factor(const DesignPoint& p) const {
    const double d = p[0], m = p[1], t = p[2];
    const double smooth = 2.2 * std::pow(t, 1.4) * (1 - d * m / 130);
    return smooth * (1 + scatter * std::sin(37 * d + 11 * m + 53 * t));
  }
  double mass_g(const DesignPoint& p) const { return p[2] * (60 - 0.08 * p[1] * p[0] * p[0]); }
};

OptimizeSettings settings() {
  OptimizeSettings o;
  o.ranges = {{"hole_diameter_mm", {2, 5}}, {"holes_per_row", {6, 16}}, {"thickness_mm", {1.5, 6}}};
  o.min_safety_factor = 3;
  o.max_displacement_mm = 1e9;
  return o;
}

// A stand-in's answers, cached by point as the optimizer's evaluator caches them (the wall is the point's
// last value).
template <class Model = StandIn>
struct Counted {
  Model model;
  OptimizeSettings o = settings();
  std::map<DesignPoint, DesignEvaluation> seen;
  DesignEvaluation operator()(const DesignPoint& p) {
    if (auto it = seen.find(p); it != seen.end()) return it->second;
    DesignEvaluation e;
    e.variables = p;
    e.valid_geometry = true;
    e.mass_g = model.mass_g(p);
    e.min_safety_factor = model.safety_factor(p);
    e.max_displacement_mm = 1.0 / std::pow(p.back(), 3);
    apply_limits(e, o);
    return seen[p] = e;
  }
};

double grid_optimum(const StandIn& model, const OptimizeSettings& o, DesignPoint* at) {
  double best = INFINITY;
  for (int i = 0; i <= 60; ++i)
    for (int m = 6; m <= 16; ++m)
      for (int k = 0; k <= 90; ++k) {
        const DesignPoint p = DesignSpace(o).rounded({2 + 0.05 * i, double(m), 1.5 + 0.05 * k});
        if (model.safety_factor(p) < o.min_safety_factor) continue;
        if (model.mass_g(p) < best) best = model.mass_g(p), *at = p;
        break;  // the thinnest feasible wall of this (d, m)
      }
  return best;
}

double search_optimum(Counted<>& problem, int budget, int* used) {
  ResponseSurfaceSearch search(problem.o, {problem.o.min_safety_factor, problem.o.max_displacement_mm},
                               std::ref(problem));
  // Converged, it is called again, as the optimizer does, to spend the budget left exploring.
  const auto more = [&] { return static_cast<int>(problem.seen.size()) < budget; };
  while (search.run({3, 10, 2}, more) == ResponseSurfaceSearch::Stop::converged) {
  }
  *used = static_cast<int>(problem.seen.size());
  const std::optional<DesignEvaluation> best = search.best();
  EXPECT_TRUE(best.has_value());
  return best ? best->mass_g : INFINITY;
}

TEST(ResponseSurfaceSearch, FindsTheGridsLightestFeasibleDesignOnASmoothModel) {
  Counted<> problem;
  DesignPoint grid_at;
  const double grid = grid_optimum(problem.model, problem.o, &grid_at);
  int used = 0;
  const double found = search_optimum(problem, 40, &used);
  EXPECT_LE(used, 40);
  EXPECT_LT(found, 1.01 * grid) << "grid optimum " << DesignSpace(problem.o).describe(grid_at) << " " << grid
                                << " g";
  std::printf("smooth: grid %.3f g at %s, search %.3f g after %d evaluations\n", grid,
              DesignSpace(problem.o).describe(grid_at).c_str(), found, used);
}

TEST(ResponseSurfaceSearch, StaysCloseToTheGridWhenTheModelScatters) {
  Counted<> problem;
  problem.model.scatter = 0.02;
  DesignPoint grid_at;
  const double grid = grid_optimum(problem.model, problem.o, &grid_at);
  int used = 0;
  const double found = search_optimum(problem, 40, &used);
  // The grid picks the luckiest of ~670 ripples; 40 evaluations cannot, and the answer's safety factor is
  // real.
  EXPECT_LT(found, 1.04 * grid) << "grid optimum " << DesignSpace(problem.o).describe(grid_at) << " " << grid
                                << " g";
  std::printf("scatter: grid %.3f g at %s, search %.3f g after %d evaluations\n", grid,
              DesignSpace(problem.o).describe(grid_at).c_str(), found, used);
}

TEST(ResponseSurfaceSearch, NeverProposesMoreOfAnInvalidDesign) {
  Counted<> problem;
  // Designs with d >= 4 and m >= 12 have no room for their ligaments.
  auto invalid = [](const DesignPoint& p) { return p[0] >= 4 && p[1] >= 12; };
  auto evaluate = [&](const DesignPoint& p) {
    DesignEvaluation e = problem(p);
    if (invalid(p)) e.valid_geometry = false, e.feasible = false;
    return e;
  };
  ResponseSurfaceSearch search(problem.o, {3, 1e9}, evaluate);
  while (search.run({3, 10, 2}, [&] { return problem.seen.size() < 30; }) ==
         ResponseSurfaceSearch::Stop::converged) {
  }
  ASSERT_TRUE(search.best());
  EXPECT_TRUE(search.best()->feasible);
  EXPECT_FALSE(invalid(search.best()->variables));
  // An invalid design excludes every (d, m) beyond it; the search may still ask a few others in the region
  // (smaller d or m than the invalid ones it has seen).
  int asked_there = 0;
  for (const auto& [p, e] : problem.seen) asked_there += invalid(p) ? 1 : 0;
  EXPECT_LE(asked_there, 4);
}

// The search stops when it converges (the caller verifies there); called again it explores the budget left.
TEST(ResponseSurfaceSearch, StopsWhenItConvergesAndExploresWhenCalledAgain) {
  Counted<> problem;
  ResponseSurfaceSearch search(problem.o, {problem.o.min_safety_factor, problem.o.max_displacement_mm},
                               std::ref(problem));
  const auto more = [&] { return problem.seen.size() < 80; };
  ASSERT_EQ(search.run({3, 10, 2}, more), ResponseSurfaceSearch::Stop::converged);
  const std::size_t at_convergence = problem.seen.size();
  EXPECT_LT(at_convergence, 80u);
  EXPECT_GT(search.converged_after(), 0);
  const double converged_mass = search.best()->mass_g;
  search.run({3, 10, 2}, more);
  EXPECT_GT(problem.seen.size(), at_convergence);  // it explored
  EXPECT_LE(search.best()->mass_g, converged_mass);
}

// The strategy on any space: a third pattern variable (the clearance, before the pattern) whose optimum is
// inside its range - it stiffens the cast up to 1 mm (a larger radius) and costs mass all the way.
struct WithClearance {
  double safety_factor(const DesignPoint& p) const {
    const double c = p[0], d = p[1], m = p[2], t = p[3];
    return 2.2 * std::pow(t, 1.4) * (1 - d * m / 130) * (1 + 0.5 * c - 0.25 * c * c);
  }
  double mass_g(const DesignPoint& p) const { return p[3] * (60 + 6 * p[0] - 0.08 * p[2] * p[1] * p[1]); }
};

TEST(ResponseSurfaceSearch, SearchesAPrePatternVariableBesideThePatternAndTheWall) {
  OptimizeSettings o = settings();
  o.ranges["clearance_mm"] = {0, 2};
  const DesignSpace space(o);
  ASSERT_EQ(space.size(), 4u);
  const WithClearance model;
  double grid = INFINITY;
  DesignPoint grid_at;
  for (int c = 0; c <= 40; ++c)
    for (int i = 0; i <= 60; ++i)
      for (int m = 6; m <= 16; ++m)
        for (int k = 0; k <= 90; ++k) {
          const DesignPoint p = space.rounded({0.05 * c, 2 + 0.05 * i, double(m), 1.5 + 0.05 * k});
          if (model.safety_factor(p) < o.min_safety_factor) continue;
          if (model.mass_g(p) < grid) grid = model.mass_g(p), grid_at = p;
          break;
        }
  ASSERT_GT(grid_at[0], 0.1);  // the grid's optimum is inside the clearance's range
  ASSERT_LT(grid_at[0], 1.9);
  Counted<WithClearance> problem;
  problem.o = o;
  const std::map<DesignPoint, DesignEvaluation>& seen = problem.seen;
  ResponseSurfaceSearch search(o, {o.min_safety_factor, o.max_displacement_mm}, std::ref(problem));
  const auto more = [&] { return seen.size() < 60; };
  while (search.run({0.0, 3, 10, 2}, more) == ResponseSurfaceSearch::Stop::converged) {
  }
  ASSERT_TRUE(search.best());
  const double found = search.best()->mass_g;
  EXPECT_LT(found, 1.02 * grid) << "grid optimum " << space.describe(grid_at) << " " << grid << " g, search "
                                << space.describe(search.best()->variables);
  EXPECT_GT(search.best()->variables[0], 0.0);  // it moved the clearance off the start
  std::printf("with clearance: grid %.3f g at %s, search %.3f g at %s after %zu evaluations\n", grid,
              space.describe(grid_at).c_str(), found, space.describe(search.best()->variables).c_str(),
              seen.size());
}

}  // namespace
}  // namespace orthocast::optimize
