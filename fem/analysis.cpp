#include "fem/analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace orthocast::fem {
namespace {

bool picks(const Selector& s, const Vec3& a, const Vec3& b, const Vec3& c) {
  switch (s.kind) {
    case Selector::Kind::plane: {
      const Vec3 n = s.direction.normalized();
      for (const Vec3* p : {&a, &b, &c})
        if (std::abs(n.dot(*p - s.point)) > s.tolerance_mm) return false;
      return true;
    }
    case Selector::Kind::cylinder: {
      const Vec3 axis = s.direction.normalized();
      for (const Vec3* p : {&a, &b, &c}) {
        const Vec3 d = *p - s.point;
        if (std::abs((d - d.dot(axis) * axis).norm() - s.radius_mm) > s.tolerance_mm) return false;
      }
      return true;
    }
    case Selector::Kind::sphere:
      return ((a + b + c) / 3.0 - s.point).norm() <= s.radius_mm;
    case Selector::Kind::box: {
      const Vec3 m = (a + b + c) / 3.0;
      return (m.array() >= s.box_min.array()).all() && (m.array() <= s.box_max.array()).all();
    }
    default:
      return false;
  }
}

double triangle_area(const std::vector<Vec3>& x, const std::array<int, 3>& t) {
  return 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
}

std::vector<int> select_nonempty(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                                 const Selector& s, const char* role) {
  std::vector<int> picked = select_triangles(points, triangles, s);
  if (picked.empty())
    throw std::invalid_argument(std::string("the ") + role + " selector " + (s.label.empty() ? "" : "'" + s.label + "' ") +
                                "selects no triangle of the solid; check its position, size and tolerance_mm");
  return picked;
}

// Interpolates displacement and von Mises stress at a point (probe), searching the containing element.
ProbeResult probe(const TetMesh& m, const Material& mat, const ElasticSolution& s, const Vec3& x) {
  ProbeResult r;
  r.point = x;
  double best = -1e300;
  std::size_t best_e = 0;
  Vec3 best_xi = Vec3::Zero();
  for (std::size_t e = 0; e < m.element_count(); ++e) {
    const int* el = m.element(e);
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) J.col(k) = m.nodes[el[k + 1]] - m.nodes[el[0]];
    const Vec3 xi = J.inverse() * (x - m.nodes[el[0]]);
    const double worst = std::min({xi.x(), xi.y(), xi.z(), 1 - xi.sum()});  // >= 0 inside
    if (worst > best) best = worst, best_e = e, best_xi = xi;
  }
  r.inside = best > -1e-6;
  const int* el = m.element(best_e);
  const double L[4] = {1 - best_xi.sum(), best_xi.x(), best_xi.y(), best_xi.z()};
  if (m.nodes_per_element == 4) {
    for (int a = 0; a < 4; ++a) r.displacement_mm += L[a] * s.displacement.segment<3>(3 * el[a]);
  } else {
    static constexpr int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    for (int a = 0; a < 4; ++a) r.displacement_mm += L[a] * (2 * L[a] - 1) * s.displacement.segment<3>(3 * el[a]);
    for (int k = 0; k < 6; ++k)
      r.displacement_mm += 4 * L[kEdge[k][0]] * L[kEdge[k][1]] * s.displacement.segment<3>(3 * el[4 + k]);
  }
  r.von_mises_mpa = von_mises(element_stress(m, best_e, mat, s.displacement, best_xi));
  return r;
}

}  // namespace

std::vector<int> select_triangles(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                                  const Selector& s) {
  std::vector<int> out;
  if (s.kind == Selector::Kind::triangles) {
    for (int t : s.triangles) {
      if (t < 0 || static_cast<std::size_t>(t) >= triangles.size())
        throw std::invalid_argument("selector " + s.label + " names triangle " + std::to_string(t) + " but the solid has " +
                                    std::to_string(triangles.size()));
      out.push_back(t);
    }
  } else if (s.kind == Selector::Kind::any) {
    for (const Selector& sub : s.any) {
      const auto part = select_triangles(points, triangles, sub);
      out.insert(out.end(), part.begin(), part.end());
    }
  } else {
    for (std::size_t t = 0; t < triangles.size(); ++t)
      if (picks(s, points[triangles[t][0]], points[triangles[t][1]], points[triangles[t][2]]))
        out.push_back(static_cast<int>(t));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const char* safety_basis_name(SafetyBasis basis) {
  return basis == SafetyBasis::gauss_peak ? "gauss_peak" : "ball_average";
}

std::string safety_basis_description(SafetyBasis basis, double radius_mm) {
  if (basis == SafetyBasis::gauss_peak) return "yield / max von Mises at the Gauss points";
  std::ostringstream s;
  s << "yield / max von Mises averaged over a " << radius_mm << " mm ball";
  return s.str();
}

std::size_t max_averaged_von_mises(const ElasticSolution& s, double radius, double* value_mpa) {
  const std::size_t n = s.gauss_points.size();
  // Gauss points sorted by the cell of a uniform grid of size `radius`: every point within `radius` of a
  // point lies in one of the 27 cells around its own.
  auto cell_of = [&](const Vec3& x) {
    return Eigen::Vector3i(static_cast<int>(std::floor(x.x() / radius)), static_cast<int>(std::floor(x.y() / radius)),
                           static_cast<int>(std::floor(x.z() / radius)));
  };
  auto key_of = [](const Eigen::Vector3i& c) {
    constexpr std::uint64_t bias = 1u << 20;  // cells within +-2^20 x radius of the origin
    return ((static_cast<std::uint64_t>(c.x() + bias) & 0x1fffff) << 42) |
           ((static_cast<std::uint64_t>(c.y() + bias) & 0x1fffff) << 21) | (static_cast<std::uint64_t>(c.z() + bias) & 0x1fffff);
  };
  std::vector<std::pair<std::uint64_t, int>> sorted(n);
  for (std::size_t q = 0; q < n; ++q) sorted[q] = {key_of(cell_of(s.gauss_points[q])), static_cast<int>(q)};
  std::sort(sorted.begin(), sorted.end());
  std::unordered_map<std::uint64_t, std::pair<int, int>> range;  // cell -> [begin, end) in sorted
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && sorted[j].first == sorted[i].first) ++j;
    range.emplace(sorted[i].first, std::pair<int, int>(static_cast<int>(i), static_cast<int>(j)));
    i = j;
  }
  double best = -1;
  std::size_t best_q = 0;
  const double r2 = radius * radius;
#pragma omp parallel
  {
    double local_best = -1;
    std::size_t local_q = 0;
#pragma omp for schedule(dynamic, 4096)
    for (std::ptrdiff_t q = 0; q < static_cast<std::ptrdiff_t>(n); ++q) {
      const Vec3& x = s.gauss_points[q];
      const Eigen::Vector3i c = cell_of(x);
      double sum = 0, volume = 0;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = range.find(key_of(c + Eigen::Vector3i(dx, dy, dz)));
            if (it == range.end()) continue;
            for (int i = it->second.first; i < it->second.second; ++i) {
              const int p = sorted[i].second;
              if ((s.gauss_points[p] - x).squaredNorm() > r2) continue;
              sum += s.von_mises_gauss[p] * s.gauss_volumes[p];
              volume += s.gauss_volumes[p];
            }
          }
      const double mean = volume > 0 ? sum / volume : s.von_mises_gauss[q];
      if (mean > local_best) local_best = mean, local_q = static_cast<std::size_t>(q);
    }
#pragma omp critical
    if (local_best > best || (local_best == best && local_q < best_q)) best = local_best, best_q = local_q;
  }
  if (value_mpa) *value_mpa = best;
  return best_q;
}

AnalysisResult analyze_surface(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                               const AnalysisSpec& spec) {
  const auto t_start = std::chrono::steady_clock::now();
  validate(spec.material);
  if (spec.element_nodes != 4 && spec.element_nodes != 10)
    throw std::invalid_argument("element order must be quadratic (10 nodes) or linear (4 nodes)");
  if (spec.fixed.empty() && spec.roller.empty())
    throw std::invalid_argument("too few constraints: the load case has no \"fixed\" or \"roller\" selector");
  if (!(spec.stress_average_radius_mm > 0)) throw std::invalid_argument("the stress averaging radius must be > 0 mm");
  if (!spec.local_size.empty() && spec.mesh.keep_surface)
    throw std::invalid_argument("local mesh sizes need the surface refined by TetGen: set mesh.surface to \"refine\"");

  // Select on the input surface first: a selector that misses fails before the expensive meshing.
  std::vector<std::vector<int>> fixed_sel, roller_sel, pressure_sel;
  for (const Selector& s : spec.fixed) fixed_sel.push_back(select_nonempty(points, triangles, s, "fixed"));
  for (const Selector& s : spec.roller) roller_sel.push_back(select_nonempty(points, triangles, s, "roller"));
  for (const PressureLoad& p : spec.pressure)
    pressure_sel.push_back(select_nonempty(points, triangles, p.faces, "pressure"));

  AnalysisResult r;
  if (spec.mesh.keep_surface) {
    r.meshing = tetrahedralize(points, triangles, spec.mesh);
  } else {
    // A sizing field, met by TetGen on average (a bare volume bound -a gives edges of about half its
    // regular-tet edge): max_edge_mm everywhere, the local sizes on their faces' vertices.
    std::vector<double> point_edge_mm(points.size(), spec.mesh.max_edge_mm);
    for (const LocalSize& local : spec.local_size) {
      if (!(local.max_edge_mm > 0)) throw std::invalid_argument("a local mesh size must be > 0 mm");
      for (int t : select_nonempty(points, triangles, local.faces, "local mesh size"))
        for (int v : triangles[t]) point_edge_mm[v] = std::min(point_edge_mm[v], local.max_edge_mm);
    }
    // The surface is split to that field first (TetGen would not split its segments); each boundary face
    // TetGen returns is traced back through the split to the input triangle it lies in.
    const SplitSurface split = split_surface_to_size(points, triangles, point_edge_mm);
    TetgenParams mesh_params = spec.mesh;
    mesh_params.point_edge_mm = split.point_edge_mm;
    r.meshing = tetrahedralize(split.points, split.triangles, mesh_params);
    for (int& s : r.meshing.surface_source)
      if (s >= 0 && static_cast<std::size_t>(s) < split.source.size()) s = split.source[s];
  }
  if (r.meshing.status != TetgenStatus::ok) throw std::runtime_error(r.meshing.message);
  r.mesh_s = r.meshing.seconds;
  // Each input triangle is covered by the boundary triangles TetGen marked with it: itself with -Y, its
  // in-plane subdivision without; uniform refinement then splits each of those into four.
  std::vector<std::vector<std::array<int, 3>>> pieces(triangles.size());
  for (std::size_t f = 0; f < r.meshing.surface.size(); ++f) {
    const int t = r.meshing.surface_source[f];
    if (t < 0 || static_cast<std::size_t>(t) >= triangles.size())
      throw std::runtime_error("TetGen returned a boundary face without its source triangle; check the surface");
    pieces[t].push_back(r.meshing.surface[f]);
  }
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (pieces[t].empty())
      throw std::runtime_error("TetGen lost surface triangle " + std::to_string(t) + "; remesh the surface");
  r.meshing.surface = {};
  r.meshing.surface_source = {};
  for (int level = 0; level < spec.mesh.refine_levels; ++level) {
    RefinedTets refined = refine_uniformly(r.meshing.nodes, r.meshing.tets);
    for (auto& list : pieces) {
      std::vector<std::array<int, 3>> next;
      for (const auto& [a, b, c] : list) {
        const int ab = refined.midpoint(a, b), bc = refined.midpoint(b, c), ca = refined.midpoint(c, a);
        next.insert(next.end(), {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}});
      }
      list.swap(next);
    }
    r.meshing.nodes = std::move(refined.nodes);
    r.meshing.tets = std::move(refined.tets);
  }
  r.mesh = spec.element_nodes == 10 ? make_quadratic(r.meshing.nodes, r.meshing.tets)
                                    : make_linear(r.meshing.nodes, r.meshing.tets);
  r.meshing.nodes = {};
  r.meshing.tets = {};
  r.surface = boundary_faces(r.mesh);

  // Map the pieces of each input triangle to the boundary faces of the tet mesh.
  std::map<std::array<int, 3>, int> face_of_corners;
  for (std::size_t f = 0; f < r.surface.size(); ++f) {
    std::array<int, 3> key{r.surface[f].nodes[0], r.surface[f].nodes[1], r.surface[f].nodes[2]};
    std::sort(key.begin(), key.end());
    face_of_corners.emplace(key, static_cast<int>(f));
  }
  auto faces_of = [&](int t) {
    std::vector<const BoundaryFace*> out;
    for (std::array<int, 3> key : pieces[t]) {
      std::sort(key.begin(), key.end());
      auto it = face_of_corners.find(key);
      if (it == face_of_corners.end())
        throw std::runtime_error("a boundary triangle of TetGen's output on surface triangle " + std::to_string(t) +
                                 " is not a face of the tet mesh; remesh the surface");
      out.push_back(&r.surface[it->second]);
    }
    return out;
  };

  LoadCase lc;
  const int corner_and_mid = spec.element_nodes == 10 ? 6 : 3;
  std::vector<char> fixed_node(r.mesh.nodes.size(), 0);
  for (const auto& sel : fixed_sel)
    for (int t : sel) {
      for (const BoundaryFace* f : faces_of(t))
        for (int k = 0; k < corner_and_mid; ++k) fixed_node[f->nodes[k]] = 1;
      r.fixed_area_mm2 += triangle_area(points, triangles[t]);
    }
  for (std::size_t v = 0; v < fixed_node.size(); ++v)
    if (fixed_node[v]) lc.fixed_nodes.push_back(static_cast<int>(v));
  // Roller normals per node, clustered: a node on an edge where two roller planes meet gets one
  // constraint per plane, not one along their mean.
  std::map<int, std::vector<Vec3>> roller_normals;
  for (const auto& sel : roller_sel)
    for (int t : sel) {
      const Vec3 n = (points[triangles[t][1]] - points[triangles[t][0]])
                         .cross(points[triangles[t][2]] - points[triangles[t][0]])
                         .normalized();
      for (const BoundaryFace* f : faces_of(t))
      for (int k = 0; k < corner_and_mid; ++k) {
        std::vector<Vec3>& clusters = roller_normals[f->nodes[k]];
        auto same = std::find_if(clusters.begin(), clusters.end(),
                                 [&](const Vec3& c) { return std::abs(c.normalized().dot(n)) > 0.985; });  // < 10 deg
        if (same == clusters.end())
          clusters.push_back(n);
        else
          *same += (same->dot(n) < 0 ? -n : n);
      }
    }
  for (const auto& [v, clusters] : roller_normals)
    if (!fixed_node[v])
      for (const Vec3& n : clusters) lc.roller_nodes.push_back({v, n.normalized()});
  for (std::size_t i = 0; i < pressure_sel.size(); ++i)
    for (int t : pressure_sel[i]) {
      for (const BoundaryFace* f : faces_of(t)) lc.pressure.push_back({*f, spec.pressure[i].mpa});
      r.loaded_area_mm2 += triangle_area(points, triangles[t]);
    }

  r.solution = solve_elasticity(r.mesh, spec.material, lc);
  r.load = std::move(lc);
  const ElasticSolution& s = r.solution;
  for (std::size_t v = 0; v < r.mesh.nodes.size(); ++v) {
    const double d = s.displacement.segment<3>(3 * v).norm();
    if (d > r.max_displacement_mm) r.max_displacement_mm = d, r.max_displacement_at = r.mesh.nodes[v];
    if (s.von_mises_nodal[v] > r.max_von_mises_nodal_mpa)
      r.max_von_mises_nodal_mpa = s.von_mises_nodal[v], r.max_von_mises_nodal_at = r.mesh.nodes[v];
  }
  for (std::size_t q = 0; q < s.von_mises_gauss.size(); ++q)
    if (s.von_mises_gauss[q] > r.max_von_mises_gauss_mpa)
      r.max_von_mises_gauss_mpa = s.von_mises_gauss[q], r.max_von_mises_gauss_at = s.gauss_points[q];
  if (!s.gauss_points.empty()) {
    const std::size_t q = max_averaged_von_mises(s, spec.stress_average_radius_mm, &r.max_von_mises_averaged_mpa);
    r.max_von_mises_averaged_at = s.gauss_points[q];
  }
  const double basis_mpa = spec.safety_factor_basis == SafetyBasis::gauss_peak ? r.max_von_mises_gauss_mpa
                                                                               : r.max_von_mises_averaged_mpa;
  r.min_safety_factor = basis_mpa > 0 ? spec.material.yield_mpa / basis_mpa : std::numeric_limits<double>::infinity();
  for (const Vec3& p : spec.probes) r.probes.push_back(probe(r.mesh, spec.material, s, p));
  r.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

}  // namespace orthocast::fem
