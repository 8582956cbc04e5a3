#include "fem/analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "fem/analysis_internal.hpp"
#include "fem/layer_strength.hpp"
#include "fem/parallel.hpp"

namespace orthocast::fem {
namespace {

void check_spec(const AnalysisSpec& spec) {
  validate(spec.material);
  if (spec.element_nodes != 4 && spec.element_nodes != 10)
    throw std::invalid_argument("element order must be quadratic (10 nodes) or linear (4 nodes)");
  if (spec.cases.empty()) throw std::invalid_argument("the analysis has no load case");
  for (const LoadCaseSpec& c : spec.cases) {
    if (c.fixed.empty() && c.roller.empty() && c.prescribed.empty())
      throw std::invalid_argument("too few constraints: load case '" + c.name +
                                  "' has no \"fixed\" or \"roller\" selector");
    for (const PrescribedDisplacement& p : c.prescribed)
      if (!p.displacement_mm)
        throw std::invalid_argument("load case '" + c.name + "': a prescribed displacement has no field");
    if (c.pressure.empty() && c.resultants.empty() && c.tractions.empty() && c.prescribed.empty())
      throw std::invalid_argument("load case '" + c.name +
                                  "' has no load: give it a pressure, force or torque");
    for (const ResultantLoad& r : c.resultants)
      if (!std::isfinite(r.force_n.norm()) || !std::isfinite(r.torque_nmm) ||
          (r.torque_nmm != 0 && !(r.axis.norm() > 0)))
        throw std::invalid_argument("load case '" + c.name +
                                    "': a force or torque is not finite or has no axis");
  }
  if (!(spec.stress_average_radius_mm > 0))
    throw std::invalid_argument("the stress averaging radius must be > 0 mm");
  if (!(spec.exclude_near_supports_mm >= 0) || !std::isfinite(spec.exclude_near_supports_mm))
    throw std::invalid_argument("stress.exclude_near_supports_mm must be >= 0 (0: no band is excluded)");
  if (!spec.round_holes.empty() && spec.mesh.keep_surface && spec.local_size.empty())
    throw std::invalid_argument(
        "round holes need the surface split to the FE size: set mesh.surface to \"refine\"");
  for (const LocalSize& local : spec.local_size)
    if (!(local.max_edge_mm > 0)) throw std::invalid_argument("a local mesh size must be > 0 mm");
}

// The input triangles each case's supports and loads select. Selected before meshing: a selector that
// misses fails before the expensive part.
struct SurfaceSelections {
  std::vector<std::vector<int>> fixed, roller, prescribed, pressure, resultant, traction;
};

std::vector<SurfaceSelections> select_on_surface(const std::vector<Vec3>& points,
                                                 const std::vector<Triangle>& triangles,
                                                 const AnalysisSpec& spec) {
  std::vector<SurfaceSelections> all;
  for (const LoadCaseSpec& c : spec.cases) {
    const std::string in = spec.cases.size() > 1 ? " (load case '" + c.name + "')" : "";
    SurfaceSelections& s = all.emplace_back();
    for (const Selector& sel : c.fixed)
      s.fixed.push_back(select_required(points, triangles, sel, ("fixed" + in).c_str()));
    for (const Selector& sel : c.roller)
      s.roller.push_back(select_required(points, triangles, sel, ("roller" + in).c_str()));
    for (const PressureLoad& p : c.pressure)
      s.pressure.push_back(select_required(points, triangles, p.faces, ("pressure" + in).c_str()));
    for (const ResultantLoad& r : c.resultants)
      s.resultant.push_back(select_required(points, triangles, r.faces, ("force/torque" + in).c_str()));
    for (const PrescribedDisplacement& p : c.prescribed)
      s.prescribed.push_back(select_required(points, triangles, p.faces, ("prescribed" + in).c_str()));
    for (const TractionField& t : c.tractions)
      s.traction.push_back(select_required(points, triangles, t.faces, ("traction" + in).c_str()));
  }
  return all;
}

// TetGen on the surface as it is (-Y), or on the surface split in its planes to a sizing field:
// max_edge_mm everywhere, the local sizes on their faces' vertices (met by TetGen on average; a bare
// volume bound -a gives edges of about half its regular-tet edge). The split comes first because TetGen
// does not split its input segments. Boundary faces are traced back to the input triangle they lie in.
TetgenResult tetrahedralize_to_spec(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                                    const AnalysisSpec& spec, const std::vector<double>& targets,
                                    AnalysisResult& r) {
  if (spec.mesh.keep_surface && spec.local_size.empty()) return tetrahedralize(points, triangles, spec.mesh);
  // A kept surface with local sizes (the hot-spot check of a kept-surface analysis) is split only there.
  SplitSurface split = split_surface_to_size(points, triangles, targets);
  if (!spec.round_holes.empty()) {
    HoleRounding rounding(points, triangles, spec.round_holes);
    rounding.apply(split.points, split.triangles, split.source);
    r.round_holes = rounding.rounded();
    r.round_holes_skipped = rounding.skipped();
    r.round_hole_max_gap_mm = rounding.max_gap_mm();
  }
  TetgenParams params = spec.mesh;
  params.point_edge_mm = split.point_edge_mm;
  for (double& e : params.point_edge_mm) e = std::min(e, spec.mesh.max_edge_mm);
  TetgenResult meshing = tetrahedralize(split.points, split.triangles, params);
  for (int& s : meshing.surface_source)
    if (s >= 0 && static_cast<std::size_t>(s) < split.source.size()) s = split.source[s];
  return meshing;
}

// For each input triangle, the boundary triangles of the tet mesh that cover it (itself with -Y, its
// in-plane subdivision without). Consumes meshing.surface.
std::vector<std::vector<Triangle>> pieces_by_source(TetgenResult& meshing, std::size_t triangle_count) {
  std::vector<std::vector<Triangle>> pieces(triangle_count);
  for (std::size_t f = 0; f < meshing.surface.size(); ++f) {
    const int t = meshing.surface_source[f];
    if (t < 0 || static_cast<std::size_t>(t) >= triangle_count)
      throw std::runtime_error(
          "TetGen returned a boundary face without its source triangle; check the surface");
    pieces[t].push_back(meshing.surface[f]);
  }
  for (std::size_t t = 0; t < triangle_count; ++t)
    if (pieces[t].empty())
      throw std::runtime_error("TetGen lost surface triangle " + std::to_string(t) + "; remesh the surface");
  meshing.surface = {};
  meshing.surface_source = {};
  return pieces;
}

// Uniform refinement of the linear mesh; each covering triangle splits into four with it.
void refine_with_pieces(int levels, TetgenResult& meshing, std::vector<std::vector<Triangle>>& pieces) {
  for (int level = 0; level < levels; ++level) {
    RefinedTets refined = refine_uniformly(meshing.nodes, meshing.tets);
    for (auto& list : pieces) {
      std::vector<Triangle> next;
      for (const auto& [a, b, c] : list) {
        const int ab = refined.midpoint(a, b), bc = refined.midpoint(b, c), ca = refined.midpoint(c, a);
        next.insert(next.end(), {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}});
      }
      list.swap(next);
    }
    meshing.nodes = std::move(refined.nodes);
    meshing.tets = std::move(refined.tets);
  }
}

// The boundary faces of the tet mesh that cover each input triangle.
class SourceFaces {
 public:
  SourceFaces(const std::vector<BoundaryFace>& surface, std::vector<std::vector<Triangle>> pieces)
      : surface_(surface), pieces_(std::move(pieces)) {
    for (std::size_t f = 0; f < surface.size(); ++f)
      face_of_corners_.emplace(sorted(surface[f].nodes), static_cast<int>(f));
  }
  std::vector<const BoundaryFace*> of(int t) const {
    std::vector<const BoundaryFace*> out;
    for (const Triangle& piece : pieces_[t]) {
      auto it = face_of_corners_.find(sorted(piece));
      if (it == face_of_corners_.end())
        throw std::runtime_error("a boundary triangle of TetGen's output on surface triangle " +
                                 std::to_string(t) + " is not a face of the tet mesh; remesh the surface");
      out.push_back(&surface_[it->second]);
    }
    return out;
  }

 private:
  template <class Nodes>
  static Triangle sorted(const Nodes& n) {
    Triangle key{n[0], n[1], n[2]};
    std::sort(key.begin(), key.end());
    return key;
  }
  const std::vector<BoundaryFace>& surface_;
  std::vector<std::vector<Triangle>> pieces_;
  std::map<Triangle, int> face_of_corners_;
};

// Roller normals per node, clustered: a node on an edge where two roller planes meet gets one
// constraint per plane, not one along their mean.
std::vector<RollerNode> roller_nodes(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                                     const std::vector<std::vector<int>>& selections,
                                     const SourceFaces& faces, int face_nodes,
                                     const std::vector<char>& fixed_node) {
  std::map<int, std::vector<Vec3>> normals;
  for (const auto& sel : selections)
    for (int t : sel) {
      const Vec3 n = (points[triangles[t][1]] - points[triangles[t][0]])
                         .cross(points[triangles[t][2]] - points[triangles[t][0]])
                         .normalized();
      for (const BoundaryFace* f : faces.of(t))
        for (int k = 0; k < face_nodes; ++k) {
          std::vector<Vec3>& clusters = normals[f->nodes[k]];
          auto same = std::find_if(clusters.begin(), clusters.end(), [&](const Vec3& c) {
            return std::abs(c.normalized().dot(n)) > 0.985;
          });  // < 10 deg
          if (same == clusters.end())
            clusters.push_back(n);
          else
            *same += (same->dot(n) < 0 ? -n : n);
        }
    }
  std::vector<RollerNode> out;
  for (const auto& [v, clusters] : normals)
    if (!fixed_node[v])
      for (const Vec3& n : clusters) out.push_back({v, n.normalized()});
  return out;
}

// One case's selections carried onto the tet mesh: fixed nodes, roller nodes, pressure faces, tractions;
// the areas and the pressure force summed over the input triangles.
LoadCase build_load_case(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                         const AnalysisSpec& spec, const LoadCaseSpec& spec_case,
                         const SurfaceSelections& selected, const SourceFaces& faces, const TetMesh& mesh,
                         CaseResult& r) {
  LoadCase lc;
  const int face_nodes = spec.element_nodes == 10 ? 6 : 3;  // corners and mid-sides
  auto area = [&](int t) {  // of the faces that cover triangle t (moved where holes are rounded)
    double a = 0;
    for (const BoundaryFace* f : faces.of(t))
      a += triangle_area(mesh.nodes[f->nodes[0]], mesh.nodes[f->nodes[1]], mesh.nodes[f->nodes[2]]);
    return a;
  };
  std::vector<char> fixed_node(mesh.nodes.size(), 0);
  Vec3 fixed_centroid = Vec3::Zero();
  for (const auto& sel : selected.fixed)
    for (int t : sel) {
      for (const BoundaryFace* f : faces.of(t)) {
        for (int k = 0; k < face_nodes; ++k) fixed_node[f->nodes[k]] = 1;
        const Vec3 &a = mesh.nodes[f->nodes[0]], &b = mesh.nodes[f->nodes[1]], &c = mesh.nodes[f->nodes[2]];
        fixed_centroid += triangle_area(a, b, c) * (a + b + c) / 3.0;
      }
      r.fixed_area_mm2 += area(t);
    }
  // Moments about the supports' centroid: the reaction moment there is the case's bending/twisting moment.
  if (r.fixed_area_mm2 > 0) lc.moment_point = fixed_centroid / r.fixed_area_mm2;
  for (std::size_t v = 0; v < fixed_node.size(); ++v)
    if (fixed_node[v]) lc.fixed_nodes.push_back(static_cast<int>(v));
  lc.roller_nodes = roller_nodes(points, triangles, selected.roller, faces, face_nodes, fixed_node);
  for (std::size_t i = 0; i < selected.prescribed.size(); ++i) {
    std::vector<char> done(mesh.nodes.size(), 0);
    for (int t : selected.prescribed[i])
      for (const BoundaryFace* f : faces.of(t))
        for (int k = 0; k < face_nodes; ++k) {
          const int v = f->nodes[k];
          if (fixed_node[v] || done[v]) continue;  // a fixed node stays fixed
          done[v] = 1;
          lc.prescribed_nodes.push_back({v, spec_case.prescribed[i].displacement_mm(mesh.nodes[v])});
        }
  }
  for (std::size_t i = 0; i < selected.pressure.size(); ++i) {
    const PressureLoad& load = spec_case.pressure[i];
    int region = -1;
    if (!load.rings.empty()) {
      region = static_cast<int>(lc.pressure_regions.size());
      lc.pressure_regions.push_back(load.rings);
    }
    for (int t : selected.pressure[i])
      for (const BoundaryFace* f : faces.of(t)) {
        const double a = region < 0 ? triangle_area(mesh.nodes[f->nodes[0]], mesh.nodes[f->nodes[1]],
                                                    mesh.nodes[f->nodes[2]])
                                    : area_inside_rings(mesh.nodes[f->nodes[0]], mesh.nodes[f->nodes[1]],
                                                        mesh.nodes[f->nodes[2]], load.rings);
        if (a == 0) continue;  // a candidate face outside every ring
        lc.pressure.push_back({*f, load.mpa, region});
        r.loaded_area_mm2 += a;
        r.pressure_force_n += std::abs(load.mpa) * a;
      }
  }
  if (!spec_case.pressure.empty() && lc.pressure.empty())
    throw std::invalid_argument("the pressure's rings hold no part of its faces: check the rings' centres");
  for (std::size_t i = 0; i < selected.resultant.size(); ++i) {
    const ResultantLoad& load = spec_case.resultants[i];
    std::vector<BoundaryFace> on;
    for (int t : selected.resultant[i]) {
      for (const BoundaryFace* f : faces.of(t)) on.push_back(*f);
      r.loaded_area_mm2 += area(t);
    }
    lc.tractions.push_back(resultant_traction(mesh, std::move(on), load.force_n, load.axis, load.torque_nmm));
  }
  for (std::size_t i = 0; i < selected.traction.size(); ++i) {
    const TractionField& field = spec_case.tractions[i];
    TractionLoad& t = lc.tractions.emplace_back();
    t.uniform_mpa = field.uniform_mpa;
    t.gradient = field.gradient;
    t.origin = field.origin;
    for (int s : selected.traction[i]) {
      for (const BoundaryFace* f : faces.of(s)) t.faces.push_back(*f);
      r.loaded_area_mm2 += area(s);
    }
  }
  return lc;
}

// The largest of a field on the spec's basis - `nodal` per node, `gauss` per Gauss point (ball-averaged on
// that basis) - beyond the band round `supports`, over the points `where` accepts.
BasisPeak field_peak_where(const AnalysisSpec& spec, const TetMesh& mesh, const ElasticSolution& s,
                           const std::vector<double>& nodal, const std::vector<double>& gauss,
                           const std::function<bool(const Vec3&)>& where, const std::vector<Vec3>& supports) {
  BasisPeak peak;
  if (spec.safety_factor_basis == SafetyBasis::nodal_peak) {
    const std::vector<char> near = within_distance(mesh.nodes, supports, spec.exclude_near_supports_mm);
    for (std::size_t v = 0; v < mesh.nodes.size(); ++v)
      if (!near[v] && where(mesh.nodes[v]) && nodal[v] > peak.mpa) peak = {nodal[v], mesh.nodes[v]};
    return peak;
  }
  const std::vector<double> values = spec.safety_factor_basis == SafetyBasis::gauss_peak
                                         ? gauss
                                         : ball_averaged(s, gauss, spec.stress_average_radius_mm);
  const std::vector<char> near = within_distance(s.gauss_points, supports, spec.exclude_near_supports_mm);
  for (std::size_t q = 0; q < values.size(); ++q)
    if (!near[q] && where(s.gauss_points[q]) && values[q] > peak.mpa) peak = {values[q], s.gauss_points[q]};
  return peak;
}

// The layer criterion's equivalent stress on the basis beyond the band (none without one).
BasisPeak layer_peak_where(const AnalysisSpec& spec, const TetMesh& mesh, const ElasticSolution& s,
                           const std::function<bool(const Vec3&)>& where, const std::vector<Vec3>& supports) {
  if (s.layer_stress_nodal.empty()) return {};
  return field_peak_where(spec, mesh, s, s.layer_stress_nodal, s.layer_stress_gauss, where, supports);
}

// One case's maxima of displacement and von Mises stress (Gauss points, nodes, ball average), the safety
// factor on the spec's basis, and the probes.
void summarize(const AnalysisSpec& spec, const TetMesh& mesh, const std::vector<double>& averaged,
               CaseResult& r) {
  const ElasticSolution& s = r.solution;
  for (std::size_t v = 0; v < mesh.nodes.size(); ++v) {
    const double d = s.displacement.segment<3>(3 * v).norm();
    if (d > r.max_displacement_mm) r.max_displacement_mm = d, r.max_displacement_at = mesh.nodes[v];
    if (s.von_mises_nodal[v] > r.max_von_mises_nodal_mpa)
      r.max_von_mises_nodal_mpa = s.von_mises_nodal[v], r.max_von_mises_nodal_at = mesh.nodes[v];
  }
  const std::vector<Vec3> supports = band_sources(mesh, r.load);
  const std::vector<char> node_near = within_distance(mesh.nodes, supports, spec.exclude_near_supports_mm);
  for (std::size_t v = 0; v < mesh.nodes.size(); ++v)
    if (!node_near[v] && s.von_mises_nodal[v] > r.max_von_mises_nodal_away_mpa)
      r.max_von_mises_nodal_away_mpa = s.von_mises_nodal[v], r.max_von_mises_nodal_away_at = mesh.nodes[v];
  const std::vector<char> near = within_distance(s.gauss_points, supports, spec.exclude_near_supports_mm);
  for (std::size_t q = 0; q < s.von_mises_gauss.size(); ++q) {
    const double vm = s.von_mises_gauss[q], ball = averaged[q];
    const Vec3& at = s.gauss_points[q];
    if (vm > r.max_von_mises_gauss_mpa) r.max_von_mises_gauss_mpa = vm, r.max_von_mises_gauss_at = at;
    if (ball > r.max_von_mises_averaged_mpa)
      r.max_von_mises_averaged_mpa = ball, r.max_von_mises_averaged_at = at;
    if (near[q]) {
      if (vm > r.max_von_mises_near_supports_mpa)
        r.max_von_mises_near_supports_mpa = vm, r.max_von_mises_near_supports_at = at;
      continue;
    }
    if (vm > r.max_von_mises_gauss_away_mpa)
      r.max_von_mises_gauss_away_mpa = vm, r.max_von_mises_gauss_away_at = at;
    if (ball > r.max_von_mises_averaged_away_mpa)
      r.max_von_mises_averaged_away_mpa = ball, r.max_von_mises_averaged_away_at = at;
  }
  const BasisPeak layers = layer_peak_where(
      spec, mesh, s, [](const Vec3&) { return true; }, supports);
  r.max_layer_stress_away_mpa = layers.mpa, r.max_layer_stress_away_at = layers.at;
  const auto safety_factor = [&](double mpa) {
    return mpa > 0 ? spec.material.allowable() / mpa : std::numeric_limits<double>::infinity();
  };
  const double von_mises_mpa = von_mises_basis_peak(r, spec.safety_factor_basis).mpa;
  r.min_safety_factor_von_mises = safety_factor(von_mises_mpa);
  r.min_safety_factor = safety_factor(safety_basis_peak(r, spec.safety_factor_basis).mpa);
  r.safety_factor_criterion = layers.mpa > von_mises_mpa ? "layers" : "von_mises";
  for (const Vec3& p : spec.probes) r.probes.push_back(probe(mesh, spec.material, s, p));
}

// The envelope: each measure's worst over the cases, where that case has it.
void take_worst(const StressSummary& c, StressSummary& e) {
  auto worse = [](double value, const Vec3& at, double& worst, Vec3& worst_at) {
    if (value > worst) worst = value, worst_at = at;
  };
  worse(c.max_displacement_mm, c.max_displacement_at, e.max_displacement_mm, e.max_displacement_at);
  worse(c.max_von_mises_gauss_mpa, c.max_von_mises_gauss_at, e.max_von_mises_gauss_mpa,
        e.max_von_mises_gauss_at);
  worse(c.max_von_mises_nodal_mpa, c.max_von_mises_nodal_at, e.max_von_mises_nodal_mpa,
        e.max_von_mises_nodal_at);
  worse(c.max_von_mises_averaged_mpa, c.max_von_mises_averaged_at, e.max_von_mises_averaged_mpa,
        e.max_von_mises_averaged_at);
  worse(c.max_von_mises_gauss_away_mpa, c.max_von_mises_gauss_away_at, e.max_von_mises_gauss_away_mpa,
        e.max_von_mises_gauss_away_at);
  worse(c.max_von_mises_averaged_away_mpa, c.max_von_mises_averaged_away_at,
        e.max_von_mises_averaged_away_mpa, e.max_von_mises_averaged_away_at);
  worse(c.max_von_mises_nodal_away_mpa, c.max_von_mises_nodal_away_at, e.max_von_mises_nodal_away_mpa,
        e.max_von_mises_nodal_away_at);
  worse(c.max_von_mises_near_supports_mpa, c.max_von_mises_near_supports_at,
        e.max_von_mises_near_supports_mpa, e.max_von_mises_near_supports_at);
  worse(c.max_layer_stress_away_mpa, c.max_layer_stress_away_at, e.max_layer_stress_away_mpa,
        e.max_layer_stress_away_at);
}

}  // namespace

// Each input point's target edge: mesh.max_edge_mm (none with a kept surface), the finest local size on it.
std::vector<double> point_targets(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                                  const AnalysisSpec& spec) {
  const double elsewhere_mm =
      spec.mesh.keep_surface ? std::numeric_limits<double>::infinity() : spec.mesh.max_edge_mm;
  std::vector<double> point_edge_mm(points.size(), elsewhere_mm);
  for (const LocalSize& local : spec.local_size)
    for (int t : select_required(points, triangles, local.faces, "local mesh size"))
      for (int v : triangles[t]) point_edge_mm[v] = std::min(point_edge_mm[v], local.max_edge_mm);
  return point_edge_mm;
}

// What the safety factor's band keeps its distance from: the supports and the faces a resultant loads - both
// idealised (a clamp, a traction spread evenly over a rim), with a stress at their edges that depends on the
// idealisation only. Not a submodel's cut (its prescribed nodes): check_hot_spot_on_submodel leaves its own
// cut band to the coarse answer, and a wider support band there would leave a strip that neither counts.
std::vector<Vec3> band_sources(const TetMesh& mesh, const LoadCase& load) {
  std::vector<Vec3> sources;
  for (int v : load.fixed_nodes) sources.push_back(mesh.nodes[v]);
  for (const RollerNode& v : load.roller_nodes) sources.push_back(mesh.nodes[v.node]);
  for (const TractionLoad& t : load.tractions)
    for (const BoundaryFace& f : t.faces)
      for (int k = 0; k < 3; ++k) sources.push_back(mesh.nodes[f.nodes[k]]);
  return sources;
}

// The stress the safety factor divides (spec's basis, beyond its band round the supports), over the nodes or
// Gauss points `where` accepts: summarize's rule on a region.
// `band`: the points the band is measured from, when not the case's own supports (a submodel's supports are
// only the part of the solid's inside its box: the band must reach in from the solid's whole rims).

BasisPeak basis_peak_where(const AnalysisSpec& spec, const TetMesh& mesh, const CaseResult& r,
                           const std::function<bool(const Vec3&)>& where, const std::vector<Vec3>* band) {
  const ElasticSolution& s = r.solution;
  const std::vector<Vec3> supports = band ? *band : band_sources(mesh, r.load);
  const BasisPeak von_mises =
      field_peak_where(spec, mesh, s, s.von_mises_nodal, s.von_mises_gauss, where, supports);
  const BasisPeak layers = layer_peak_where(spec, mesh, s, where, supports);
  return layers.mpa > von_mises.mpa ? layers : von_mises;
}

AnalysisResult analyze_surface(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                               const AnalysisSpec& spec) {
  const auto t_start = std::chrono::steady_clock::now();
  check_spec(spec);
  const std::vector<SurfaceSelections> selected = select_on_surface(points, triangles, spec);
  const std::vector<double> targets = point_targets(points, triangles, spec);
  const FeSizeEstimate estimate = estimate_scaled(points, triangles, spec, targets, 1.0);
  const LinearSolverKind solver_kind = choose_solver(points, triangles, spec, targets, estimate);

  AnalysisResult r;
  r.estimate = estimate;
  r.meshing = tetrahedralize_to_spec(points, triangles, spec, targets, r);
  if (r.meshing.status != TetgenStatus::ok) throw std::runtime_error(r.meshing.message);
  r.mesh_s = r.meshing.seconds;
  std::vector<std::vector<Triangle>> pieces = pieces_by_source(r.meshing, triangles.size());
  refine_with_pieces(spec.mesh.refine_levels, r.meshing, pieces);
  r.mesh = spec.element_nodes == 10 ? make_quadratic(r.meshing.nodes, r.meshing.tets)
                                    : make_linear(r.meshing.nodes, r.meshing.tets);
  r.meshing.nodes = {};
  r.meshing.tets = {};
  r.shapes = element_shapes(r.mesh);
  r.surface = boundary_faces(r.mesh);

  const SourceFaces faces(r.surface, std::move(pieces));
  std::vector<LoadCase> loads;
  std::vector<std::string> names;
  r.cases.resize(spec.cases.size());
  for (std::size_t c = 0; c < spec.cases.size(); ++c) {
    CaseResult& cr = r.cases[c];
    cr.name = spec.cases[c].name;
    cr.kind = spec.cases[c].kind;
    loads.push_back(build_load_case(points, triangles, spec, spec.cases[c], selected[c], faces, r.mesh, cr));
    names.push_back(cr.name);
  }
  std::vector<ElasticSolution> solutions;
  try {
    const std::unique_ptr<LinearSolver> solver = make_linear_solver(solver_kind, spec.iterative);
    solutions = solve_elasticity_cases(r.mesh, spec.material, loads, names, solver.get());
  } catch (const SystemTooLarge&) {
    // The estimate is good to a factor of two: auto's direct choice can still meet a factor that does not
    // fit. The iterative solver holds what the mesh itself fits.
    if (spec.solver || !linear_solver_available(LinearSolverKind::iterative)) throw;
    const std::unique_ptr<LinearSolver> solver =
        make_linear_solver(LinearSolverKind::iterative, spec.iterative);
    solutions = solve_elasticity_cases(r.mesh, spec.material, loads, names, solver.get());
  }
  if (spec.build_direction && spec.material.has_layer_strength())
    for (ElasticSolution& s : solutions) add_layer_stress(r.mesh, spec.material, *spec.build_direction, s);
  std::vector<const ElasticSolution*> all;
  for (const ElasticSolution& s : solutions) all.push_back(&s);
  const std::vector<std::vector<double>> averaged = averaged_von_mises(all, spec.stress_average_radius_mm);
  r.min_safety_factor = r.min_safety_factor_von_mises = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < spec.cases.size(); ++c) {
    CaseResult& cr = r.cases[c];
    cr.load = std::move(loads[c]);
    cr.solution = std::move(solutions[c]);
    r.factorizations = std::max(r.factorizations, cr.solution.factorization + 1);
    summarize(spec, r.mesh, averaged[c], cr);
    take_worst(cr, r);
    r.min_safety_factor_von_mises = std::min(r.min_safety_factor_von_mises, cr.min_safety_factor_von_mises);
    if (cr.min_safety_factor < r.min_safety_factor) {
      r.min_safety_factor = cr.min_safety_factor;
      r.safety_factor_criterion = cr.safety_factor_criterion;
      r.governing_case = static_cast<int>(c);
    }
  }
  r.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

}  // namespace orthocast::fem
