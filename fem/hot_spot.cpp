// The safety factor's error bar: the hot spot, and the analysis again with the mesh halved there - on the
// whole model (check_hot_spot) or on a submodel round it driven by the coarse displacement
// (check_hot_spot_on_submodel).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "fem/analysis.hpp"
#include "fem/analysis_internal.hpp"

namespace orthocast::fem {

BasisPeak safety_basis_peak(const StressSummary& r, SafetyBasis basis) {
  const BasisPeak von_mises = von_mises_basis_peak(r, basis);
  if (r.max_layer_stress_away_mpa > von_mises.mpa)
    return {r.max_layer_stress_away_mpa, r.max_layer_stress_away_at};
  return von_mises;
}

BasisPeak von_mises_basis_peak(const StressSummary& r, SafetyBasis basis) {
  switch (basis) {
    case SafetyBasis::nodal_peak:
      return {r.max_von_mises_nodal_away_mpa, r.max_von_mises_nodal_away_at};
    case SafetyBasis::gauss_peak:
      return {r.max_von_mises_gauss_away_mpa, r.max_von_mises_gauss_away_at};
    case SafetyBasis::ball_average:
      return {r.max_von_mises_averaged_away_mpa, r.max_von_mises_averaged_away_at};
  }
  return {};
}

BasisPeak safety_basis_peak_with_band(const StressSummary& r, SafetyBasis basis) {
  switch (basis) {
    case SafetyBasis::nodal_peak:
      return {r.max_von_mises_nodal_mpa, r.max_von_mises_nodal_at};
    case SafetyBasis::gauss_peak:
      return {r.max_von_mises_gauss_mpa, r.max_von_mises_gauss_at};
    case SafetyBasis::ball_average:
      return {r.max_von_mises_averaged_mpa, r.max_von_mises_averaged_at};
  }
  return {};
}

HotSpot find_hot_spot(const AnalysisResult& first, SafetyBasis basis, int case_index) {
  const CaseResult& c = first.cases.at(static_cast<std::size_t>(case_index));
  return hot_spot_at(first, case_index, safety_basis_peak(c, basis).at);
}

HotSpot hot_spot_at(const AnalysisResult& first, int case_index, const Vec3& at) {
  const CaseResult& c = first.cases.at(static_cast<std::size_t>(case_index));
  HotSpot h;
  h.at = at;
  // The element whose Gauss point is nearest the hot spot: its mean corner edge.
  const ElasticSolution& s = c.solution;
  std::size_t hot = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < s.gauss_points.size(); ++q) {
    const double d = (s.gauss_points[q] - h.at).squaredNorm();
    if (d < nearest) nearest = d, hot = q;
  }
  const int* e = first.mesh.element(hot / std::max(1, s.gauss_points_per_element));
  static constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  for (const auto& [a, b] : kEdges) h.edge_mm += (first.mesh.nodes[e[a]] - first.mesh.nodes[e[b]]).norm() / 6;
  h.radius_mm = std::max(4.0 * h.edge_mm, 1.0);
  return h;
}

namespace {

Selector ball_selector(const HotSpot& h) {
  Selector ball;
  ball.kind = Selector::Kind::sphere;
  ball.point = h.at;
  ball.radius_mm = h.radius_mm;
  ball.label = "hot spot";
  return ball;
}

// A selector of the solid's surface as the part's triangles that lie in the triangles it selects there.
class CarriedSelection {
 public:
  CarriedSelection(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                   const Submodel& part)
      : points_(points), triangles_(triangles), part_(part) {}
  Selector operator()(const Selector& on_solid) const {
    std::vector<char> picked(triangles_.size(), 0);
    for (int t : select_triangles(points_, triangles_, on_solid)) picked[t] = 1;
    Selector out;
    out.kind = Selector::Kind::triangles;
    out.label = on_solid.label;
    for (std::size_t i = 0; i < part_.source.size(); ++i)
      if (part_.source[i] >= 0 && picked[part_.source[i]]) out.triangles.push_back(static_cast<int>(i));
    return out;
  }

 private:
  const std::vector<Vec3>& points_;
  const std::vector<Triangle>& triangles_;
  const Submodel& part_;
};

// The solid's load case on the part: each selector carried over (those that miss the part dropped), each
// resultant's traction as the coarse analysis spread it over its whole faces (`coarse_load`: build_load_case
// puts the resultants' tractions first, then the given fields').
LoadCaseSpec carried_load_case(const LoadCaseSpec& on_solid, const LoadCase& coarse_load,
                               const CarriedSelection& carried) {
  auto reaches = [](const Selector& s) { return !s.triangles.empty(); };
  LoadCaseSpec c;
  c.name = on_solid.name;
  c.kind = on_solid.kind;
  for (const Selector& f : on_solid.fixed)
    if (Selector s = carried(f); reaches(s)) c.fixed.push_back(std::move(s));
  for (const Selector& f : on_solid.roller)
    if (Selector s = carried(f); reaches(s)) c.roller.push_back(std::move(s));
  for (const PrescribedDisplacement& p : on_solid.prescribed)
    if (Selector s = carried(p.faces); reaches(s)) c.prescribed.push_back({std::move(s), p.displacement_mm});
  for (const PressureLoad& p : on_solid.pressure)
    if (Selector s = carried(p.faces); reaches(s)) c.pressure.push_back({p.mpa, std::move(s), p.rings});
  for (std::size_t i = 0; i < on_solid.resultants.size() + on_solid.tractions.size(); ++i) {
    const bool resultant = i < on_solid.resultants.size();
    Selector s = carried(resultant ? on_solid.resultants[i].faces
                                   : on_solid.tractions[i - on_solid.resultants.size()].faces);
    if (!reaches(s)) continue;
    const TractionLoad& spread = coarse_load.tractions.at(i);
    c.tractions.push_back({std::move(s), spread.uniform_mpa, spread.gradient, spread.origin});
  }
  return c;
}

// The part's triangles on its box's cut (no source triangle): where the coarse field drives it.
Selector submodel_cut(const Submodel& part) {
  Selector cut;
  cut.kind = Selector::Kind::triangles;
  cut.label = "submodel cut";
  for (std::size_t i = 0; i < part.source.size(); ++i)
    if (part.source[i] < 0) cut.triangles.push_back(static_cast<int>(i));
  if (cut.triangles.empty())
    throw std::invalid_argument("the submodel has no cut: nothing carries the coarse field");
  return cut;
}

}  // namespace

HotSpotCheck check_hot_spot_on_submodel(const std::vector<Vec3>& points,
                                        const std::vector<Triangle>& triangles, const Submodel& part,
                                        const AnalysisSpec& spec, const AnalysisResult& first, int case_index,
                                        double cut_band_mm, double refined_edge_mm, const HotSpot* given,
                                        const std::vector<Eigen::AlignedBox3d>& covered) {
  const auto t_start = std::chrono::steady_clock::now();
  const CaseResult& coarse = first.cases.at(static_cast<std::size_t>(case_index));
  const LoadCaseSpec& on_solid = spec.cases.at(static_cast<std::size_t>(case_index));
  if (part.source.size() != part.triangles.size())
    throw std::invalid_argument("the submodel needs the source triangle of each of its triangles");
  if (!(cut_band_mm >= 0)) throw std::invalid_argument("the submodel's cut band must be >= 0 mm");
  if (!(refined_edge_mm >= 0)) throw std::invalid_argument("the submodel's refined edge must be >= 0 mm");
  const HotSpot hot = given ? *given : find_hot_spot(first, spec.safety_factor_basis, case_index);
  const Eigen::AlignedBox3d inner(part.box.min() + Vec3::Constant(cut_band_mm),
                                  part.box.max() - Vec3::Constant(cut_band_mm));
  if (inner.isEmpty() || !inner.contains(hot.at))
    throw std::invalid_argument("the hot spot of case '" + coarse.name +
                                "' is not inside the submodel's box less its cut band: cut a larger box");
  const CarriedSelection carried(points, triangles, part);
  auto reaches = [](const Selector& s) { return !s.triangles.empty(); };

  AnalysisSpec sub = spec;
  sub.cases.clear();
  sub.local_size.clear();
  sub.round_holes.clear();
  sub.probes.clear();
  for (const LocalSize& local : spec.local_size)
    if (Selector s = carried(local.faces); reaches(s))
      sub.local_size.push_back({std::move(s), local.max_edge_mm});
  const double refined = refined_edge_mm > 0 ? refined_edge_mm : 0.5 * hot.edge_mm;
  sub.local_size.push_back({ball_selector(hot), refined});
  for (const RoundHole& hole : spec.round_holes) {
    const std::vector<int> wall = select_triangles(points, triangles, hole.wall);
    const bool whole = !wall.empty() && std::all_of(wall.begin(), wall.end(), [&](int t) {
      return std::all_of(triangles[t].begin(), triangles[t].end(),
                         [&](int v) { return inner.contains(points[v]); });
    });
    if (!whole) continue;
    RoundHole moved = hole;
    moved.wall = carried(hole.wall);
    sub.round_holes.push_back(std::move(moved));
  }
  LoadCaseSpec& c = sub.cases.emplace_back(carried_load_case(on_solid, coarse.load, carried));
  const Selector cut = submodel_cut(part);
  Eigen::AlignedBox3d reach = part.box;
  reach.extend(part.box.min() - Vec3::Constant(2 * hot.edge_mm))
      .extend(part.box.max() + Vec3::Constant(2 * hot.edge_mm));
  const auto locator = std::make_shared<ElementLocator>(first.mesh, reach);
  const Eigen::VectorXd& u = coarse.solution.displacement;
  c.prescribed.push_back({cut, [locator, &u](const Vec3& x) { return locator->displacement_at(u, x); }});

  const AnalysisResult second = analyze_surface(part.points, part.triangles, sub);
  auto in_inner = [&](const Vec3& x) { return inner.contains(x); };
  const std::vector<Vec3> band = band_sources(first.mesh, coarse.load);  // the solid's own, not the part's
  const BasisPeak inside = basis_peak_where(sub, second.mesh, second.cases.front(), in_inner, &band);
  const BasisPeak outside = basis_peak_where(
      spec, first.mesh, coarse,
      [&](const Vec3& x) {
        return !inner.contains(x) &&
               std::none_of(covered.begin(), covered.end(),
                            [&](const Eigen::AlignedBox3d& b) { return b.contains(x); });
      },
      &band);
  const BasisPeak& peak = inside.mpa >= outside.mpa ? inside : outside;

  HotSpotCheck check;
  check.at = hot.at;
  check.edge_mm = hot.edge_mm;
  check.refined_edge_mm = refined;
  check.radius_mm = hot.radius_mm;
  check.dofs = second.cases.front().solution.dofs;
  check.basis_mpa = peak.mpa;
  check.basis_at = peak.at;
  check.min_safety_factor =
      peak.mpa > 0 ? spec.material.allowable() / peak.mpa : std::numeric_limits<double>::infinity();
  check.case_safety_factors = {check.min_safety_factor};
  check.safety_factor_change = std::abs(check.min_safety_factor - coarse.min_safety_factor);
  check.method = "on a submodel round the hot spot";
  check.refined_region = inner;
  check.refined = {{hot.at, hot.radius_mm, refined}};
  check.inside = inside;
  check.outside = outside;
  check.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return check;
}

HotSpotCheck check_hot_spot(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                            const AnalysisSpec& spec, const AnalysisResult& first) {
  const auto t_start = std::chrono::steady_clock::now();
  const HotSpot hot = find_hot_spot(first, spec.safety_factor_basis, first.governing_case);
  HotSpotCheck check;
  check.at = hot.at;
  check.edge_mm = hot.edge_mm;
  check.refined_edge_mm = 0.5 * hot.edge_mm;
  check.radius_mm = hot.radius_mm;
  check.refined = {{hot.at, hot.radius_mm, check.refined_edge_mm}};

  AnalysisSpec finer = spec;
  finer.local_size.push_back({ball_selector(hot), check.refined_edge_mm});
  const AnalysisResult second = analyze_surface(points, triangles, finer);
  check.dofs = second.solution().dofs;
  check.min_safety_factor = second.min_safety_factor;
  for (const CaseResult& c : second.cases) check.case_safety_factors.push_back(c.min_safety_factor);
  const BasisPeak second_peak = safety_basis_peak(second, spec.safety_factor_basis);
  check.basis_mpa = second_peak.mpa;
  check.basis_at = second_peak.at;
  check.safety_factor_change = std::abs(second.min_safety_factor - first.min_safety_factor);
  check.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return check;
}

}  // namespace orthocast::fem
