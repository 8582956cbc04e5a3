// The FE problem's size before meshing (estimate_fe_size) and the solver it takes (choose_solver):
// fem/analysis.hpp.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fem/analysis.hpp"
#include "fem/analysis_internal.hpp"
#include "fem/linear_solver.hpp"
#include "fem/parallel.hpp"

namespace orthocast::fem {

namespace {

// Tets per cell of the estimate: a regular tet of edge h fills h³ / 8.5, TetGen's volume bound makes them
// smaller than that; fitted on the bundled cast's fea models (validation/README.md, "size estimate").
constexpr double kTetsPerCell = 16.5;

}  // namespace

// The estimate with every target edge scaled by `scale`.
FeSizeEstimate estimate_scaled(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                               const AnalysisSpec& spec, const std::vector<double>& targets, double scale) {
  double area = 0, volume = 0;
  for (const Triangle& t : triangles) {
    const Vec3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    area += 0.5 * (b - a).cross(c - a).norm();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  const double wall = std::max(1e-6, area > 0 ? 2.0 * std::abs(volume) / area : 0);
  // Each triangle stands for the half wall behind it (volume a t/2) in cells of h³ (h² min(h, t) where the
  // wall is thinner than the tets: it is one flat layer thick). Where a local size h is finer than the mesh
  // elsewhere (H), TetGen's quality bound grows the tets back to H within a few layers, so only a layer
  // kFineLayers h deep is at h and the rest of the half wall at H.
  constexpr double kFineLayers = 1.3;
  const double elsewhere = spec.mesh.max_edge_mm * scale;
  const auto cell = [wall](double h) { return h * h * std::min(h, wall); };
  double cells = 0;
  for (const Triangle& t : triangles) {
    const Vec3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double own = std::max(1e-6, ((b - a).norm() + (c - b).norm() + (a - c).norm()) / 3.0);
    double target = std::min({targets[t[0]], targets[t[1]], targets[t[2]], spec.mesh.max_edge_mm}) * scale;
    if (spec.mesh.keep_surface) target = std::max(target, own);  // a kept surface is not split
    const double h = std::max(1e-6, target), coarse = std::max(h, elsewhere);
    const double fine_depth = coarse > h ? std::min(0.5 * wall, kFineLayers * h) : 0.5 * wall;
    cells += area * (fine_depth / cell(h) + (0.5 * wall - fine_depth) / cell(coarse));
    if (own < h) cells += 0.15 * area / (own * own);  // one layer of the kept surface's own finer size
  }
  FeSizeEstimate e;
  e.tets = kTetsPerCell * cells * std::pow(8.0, spec.mesh.refine_levels);
  e.dofs = 3.0 * e.tets * (spec.element_nodes == 10 ? 1.85 : 0.19);
  e.peak_memory_gib = predicted_cost(LinearSolverKind::direct, e.dofs).peak_memory_gib;
  e.iterative_peak_memory_gib = predicted_cost(LinearSolverKind::iterative, e.dofs).peak_memory_gib;
  return e;
}

// The solver for the problem, or a refusal before meshing (with the estimate and the global mesh size that
// would fit, the local sizes scaled alike) when the chosen one cannot hold it. The estimate is good to about
// a factor of two either way (fem/analysis.hpp): auto takes the direct solver when its estimate fits the
// limit; beyond twice the limit a solver is refused; between, the one asked for is tried (CHOLMOD still
// reports a factor that does not fit).
LinearSolverKind choose_solver(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                               const AnalysisSpec& spec, const std::vector<double>& targets,
                               const FeSizeEstimate& e) {
  const double limit_gib = spec.max_memory_gib > 0 ? spec.max_memory_gib : available_memory_gib();
  // Whether a solver's own predicted cost fits the limit times `margin`.
  const auto fits_with = [&](LinearSolverKind kind, const FeSizeEstimate& x, double margin) {
    const SolverCost cost = predicted_cost(kind, x.dofs);
    return (limit_gib <= 0 || cost.peak_memory_gib <= margin * limit_gib) && cost.index_range_used < margin;
  };
  const LinearSolverKind direct = LinearSolverKind::direct, iterative_kind = LinearSolverKind::iterative;
  const bool iterative_there = linear_solver_available(iterative_kind);
  LinearSolverKind kind = spec.solver.value_or(direct);
  if (!spec.solver && iterative_there && !fits_with(direct, e, 1) && fits_with(iterative_kind, e, 2))
    kind = iterative_kind;
  const bool iterative = kind == iterative_kind;
  // Beyond twice the limit a solver is refused; between, the one asked for is tried (CHOLMOD still reports a
  // factor that does not fit).
  const auto fits = [&](const FeSizeEstimate& x) { return fits_with(kind, x, 2); };
  if (fits(e)) return kind;
  double scale = 1;
  while (scale < 64 && !fits(estimate_scaled(points, triangles, spec, targets, scale))) scale *= 1.1;
  std::ostringstream why;
  why.precision(3);
  why << "the FE mesh would have about " << e.dofs / 1e6 << " M dofs and need about "
      << (iterative ? e.iterative_peak_memory_gib : e.peak_memory_gib) << " GiB with the "
      << linear_solver_name(kind) << " solver";
  if (!iterative && predicted_cost(direct, e.dofs).index_range_used >= 2)
    why << ", beyond its 2^31-entry factor";
  else
    why << ", more than the " << limit_gib << " GiB available";
  why << "; use mesh.max_edge_mm >= " << spec.mesh.max_edge_mm * scale << " (local sizes x" << scale << ")";
  if (!iterative && iterative_there && fits_with(iterative_kind, e, 2))
    why << ", or \"solver\": \"iterative\" (about " << e.iterative_peak_memory_gib << " GiB)";
  why << ", or set mesh.max_memory_gib if more memory will be free";
  throw ProblemTooLarge(why.str());
}

double available_memory_gib() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib / (1024.0 * 1024.0);
  return 0;
}

FeSizeEstimate estimate_fe_size(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                                const AnalysisSpec& spec) {
  return estimate_scaled(points, triangles, spec, point_targets(points, triangles, spec), 1.0);
}

}  // namespace orthocast::fem
