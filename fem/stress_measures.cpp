#include "fem/stress_measures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace orthocast::fem {

const char* safety_basis_name(SafetyBasis basis) {
  switch (basis) {
    case SafetyBasis::nodal_peak:
      return "nodal_peak";
    case SafetyBasis::gauss_peak:
      return "gauss_peak";
    case SafetyBasis::ball_average:
      return "ball_average";
  }
  return "?";
}

std::string safety_basis_description(SafetyBasis basis, double radius_mm, double exclude_near_supports_mm) {
  std::ostringstream s;
  if (basis == SafetyBasis::nodal_peak)
    s << "allowable / max von Mises at the nodes (element stresses at the node, averaged)";
  else if (basis == SafetyBasis::gauss_peak)
    s << "allowable / max von Mises at the Gauss points";
  else
    s << "allowable / max von Mises averaged over a " << radius_mm << " mm ball";
  if (exclude_near_supports_mm > 0) s << ", beyond " << exclude_near_supports_mm << " mm of the supports";
  return s.str();
}

namespace {

// Points sorted by the cell of a uniform grid of size `cell`: every point within `cell` of x lies in one
// of the 27 cells around x's own.
class PointGrid {
 public:
  PointGrid(const std::vector<Vec3>& points, double cell) : points_(points), cell_(cell) {
    const std::size_t n = points.size();
    sorted_.resize(n);
    for (std::size_t q = 0; q < n; ++q) sorted_[q] = {key_of(cell_of(points[q])), static_cast<int>(q)};
    std::sort(sorted_.begin(), sorted_.end());
    for (std::size_t i = 0; i < n;) {
      std::size_t j = i;
      while (j < n && sorted_[j].first == sorted_[i].first) ++j;
      range_.emplace(sorted_[i].first, std::pair<int, int>(static_cast<int>(i), static_cast<int>(j)));
      i = j;
    }
  }
  /// Calls visit(p) for every point p within `radius` (<= cell) of x.
  template <class Visit>
  void for_each_within(const Vec3& x, double radius, Visit&& visit) const {
    const Eigen::Vector3i c = cell_of(x);
    const double r2 = radius * radius;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = range_.find(key_of(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == range_.end()) continue;
          for (int i = it->second.first; i < it->second.second; ++i) {
            const int p = sorted_[i].second;
            if ((points_[p] - x).squaredNorm() <= r2) visit(p);
          }
        }
  }

 private:
  Eigen::Vector3i cell_of(const Vec3& x) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(x.x() / cell_)),
                           static_cast<int>(std::floor(x.y() / cell_)),
                           static_cast<int>(std::floor(x.z() / cell_)));
  }
  static std::uint64_t key_of(const Eigen::Vector3i& c) {
    constexpr std::uint64_t bias = 1u << 20;  // cells within +-2^20 x cell of the origin
    return ((static_cast<std::uint64_t>(c.x() + bias) & 0x1fffff) << 42) |
           ((static_cast<std::uint64_t>(c.y() + bias) & 0x1fffff) << 21) |
           (static_cast<std::uint64_t>(c.z() + bias) & 0x1fffff);
  }
  const std::vector<Vec3>& points_;
  double cell_;
  std::vector<std::pair<std::uint64_t, int>> sorted_;
  std::unordered_map<std::uint64_t, std::pair<int, int>> range_;  // cell -> [begin, end) in sorted_
};

}  // namespace

namespace {

// Per Gauss point, each field's volume-weighted mean over the Gauss points within `radius` (one grid, one
// walk over the neighbours for every field).
std::vector<std::vector<double>> ball_averaged_fields(const ElasticSolution& geometry,
                                                      const std::vector<const std::vector<double>*>& fields,
                                                      double radius) {
  std::vector<std::vector<double>> averaged(fields.size());
  const std::size_t n = geometry.gauss_points.size();
  for (auto& a : averaged) a.resize(n);
  if (fields.empty()) return averaged;
  const PointGrid grid(geometry.gauss_points, radius);
#pragma omp parallel
  {
    std::vector<double> sum(fields.size());
#pragma omp for schedule(dynamic, 4096)
    for (std::ptrdiff_t q = 0; q < static_cast<std::ptrdiff_t>(n); ++q) {
      std::fill(sum.begin(), sum.end(), 0.0);
      double volume = 0;
      grid.for_each_within(geometry.gauss_points[q], radius, [&](int p) {
        for (std::size_t c = 0; c < fields.size(); ++c) sum[c] += (*fields[c])[p] * geometry.gauss_volumes[p];
        volume += geometry.gauss_volumes[p];
      });
      for (std::size_t c = 0; c < fields.size(); ++c)
        averaged[c][q] = volume > 0 ? sum[c] / volume : (*fields[c])[q];
    }
  }
  return averaged;
}

}  // namespace

std::vector<std::vector<double>> averaged_von_mises(const std::vector<const ElasticSolution*>& cases,
                                                    double radius) {
  if (cases.empty()) return {};
  std::vector<const std::vector<double>*> fields;
  for (const ElasticSolution* c : cases) fields.push_back(&c->von_mises_gauss);
  return ball_averaged_fields(*cases.front(), fields, radius);  // every case has the same Gauss points
}

std::vector<double> ball_averaged(const ElasticSolution& solution, const std::vector<double>& values,
                                  double radius) {
  return std::move(ball_averaged_fields(solution, {&values}, radius).front());
}

std::vector<double> averaged_von_mises(const ElasticSolution& s, double radius) {
  return std::move(averaged_von_mises(std::vector<const ElasticSolution*>{&s}, radius).front());
}

std::size_t max_averaged_von_mises(const ElasticSolution& s, double radius, double* value_mpa) {
  const std::vector<double> averaged = averaged_von_mises(s, radius);
  const std::size_t q = std::max_element(averaged.begin(), averaged.end()) - averaged.begin();
  if (value_mpa) *value_mpa = averaged.empty() ? 0 : averaged[q];
  return averaged.empty() ? 0 : q;
}

std::vector<char> within_distance(const std::vector<Vec3>& points, const std::vector<Vec3>& sources,
                                  double distance_mm) {
  std::vector<char> near(points.size(), 0);
  if (sources.empty() || !(distance_mm > 0)) return near;
  const PointGrid grid(sources, distance_mm);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < static_cast<std::ptrdiff_t>(points.size()); ++q)
    grid.for_each_within(points[q], distance_mm, [&](int) { near[q] = 1; });
  return near;
}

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
  const Eigen::VectorXd N = shape_values(m.nodes_per_element, best_xi);
  for (int a = 0; a < m.nodes_per_element; ++a)
    r.displacement_mm += N[a] * s.displacement.segment<3>(3 * el[a]);
  r.von_mises_mpa = von_mises(element_stress(m, best_e, mat, s.displacement, best_xi));
  return r;
}

ElementLocator::ElementLocator(const TetMesh& mesh, const Eigen::AlignedBox3d& region) : mesh_(mesh) {
  std::vector<Eigen::AlignedBox3d> boxes;
  std::vector<int> elements;
  double size = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* el = mesh.element(e);
    Eigen::AlignedBox3d b;
    for (int k = 0; k < 4; ++k) b.extend(mesh.nodes[el[k]]);
    if (!region.isEmpty() && !region.intersects(b)) continue;
    boxes.push_back(b);
    elements.push_back(static_cast<int>(e));
    box_.extend(b);
    size += b.sizes().maxCoeff();
  }
  if (elements.empty()) return;
  cell_ = std::max(size / static_cast<double>(elements.size()), 1e-9);
  const Vec3 extent = box_.sizes() / cell_;
  for (int k = 0; k < 3; ++k) dims_[k] = std::clamp(static_cast<int>(std::ceil(extent[k])), 1, 1 << 10);
  cell_ = std::max(cell_, (box_.sizes().array() / dims_.cast<double>().array()).maxCoeff());
  cells_.resize(static_cast<std::size_t>(dims_.prod()));
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const Eigen::Vector3i lo = cell_of(boxes[i].min()), hi = cell_of(boxes[i].max());
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z)
          cells_[(static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x].push_back(elements[i]);
  }
}

Eigen::Vector3i ElementLocator::cell_of(const Vec3& x) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k)
    c[k] = std::clamp(static_cast<int>(std::floor((x[k] - box_.min()[k]) / cell_)), 0, dims_[k] - 1);
  return c;
}

bool ElementLocator::test(std::size_t e, const Vec3& x, Hit& best, double& best_worst) const {
  const int* el = mesh_.element(e);
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) J.col(k) = mesh_.nodes[el[k + 1]] - mesh_.nodes[el[0]];
  const Vec3 xi = J.inverse() * (x - mesh_.nodes[el[0]]);
  const double worst = std::min({xi.x(), xi.y(), xi.z(), 1 - xi.sum()});  // >= 0 inside
  if (worst > best_worst) best_worst = worst, best = {e, xi, worst > -1e-9};
  return best.inside;
}

ElementLocator::Hit ElementLocator::locate(const Vec3& x) const {
  if (cells_.empty()) throw std::invalid_argument("the element locator holds no element near the point");
  Hit best;
  double best_worst = -std::numeric_limits<double>::infinity();
  const Eigen::Vector3i c = cell_of(x);
  // Rings of cells round x's until one holds an element (a point outside the mesh, or in an empty cell).
  for (int ring = 0; ring <= dims_.maxCoeff(); ++ring) {
    bool any = false;
    for (int i = c.x() - ring; i <= c.x() + ring; ++i)
      for (int j = c.y() - ring; j <= c.y() + ring; ++j)
        for (int k = c.z() - ring; k <= c.z() + ring; ++k) {
          if (std::max({std::abs(i - c.x()), std::abs(j - c.y()), std::abs(k - c.z())}) != ring) continue;
          if (i < 0 || j < 0 || k < 0 || i >= dims_.x() || j >= dims_.y() || k >= dims_.z()) continue;
          for (int e : cells_[(static_cast<std::size_t>(k) * dims_.y() + j) * dims_.x() + i]) {
            any = true;
            if (test(static_cast<std::size_t>(e), x, best, best_worst)) return best;
          }
        }
    if (any) return best;
  }
  return best;
}

Vec3 ElementLocator::displacement_at(const Eigen::VectorXd& displacement, const Vec3& x) const {
  const Hit hit = locate(x);
  const int* el = mesh_.element(hit.element);
  const Eigen::VectorXd N = shape_values(mesh_.nodes_per_element, hit.natural);
  Vec3 u = Vec3::Zero();
  for (int a = 0; a < mesh_.nodes_per_element; ++a) u += N[a] * displacement.segment<3>(3 * el[a]);
  return u;
}

}  // namespace orthocast::fem
