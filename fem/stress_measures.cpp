#include "fem/stress_measures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

namespace orthocast::fem {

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
    return Eigen::Vector3i(static_cast<int>(std::floor(x.x() / radius)),
                           static_cast<int>(std::floor(x.y() / radius)),
                           static_cast<int>(std::floor(x.z() / radius)));
  };
  auto key_of = [](const Eigen::Vector3i& c) {
    constexpr std::uint64_t bias = 1u << 20;  // cells within +-2^20 x radius of the origin
    return ((static_cast<std::uint64_t>(c.x() + bias) & 0x1fffff) << 42) |
           ((static_cast<std::uint64_t>(c.y() + bias) & 0x1fffff) << 21) |
           (static_cast<std::uint64_t>(c.z() + bias) & 0x1fffff);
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

}  // namespace orthocast::fem
