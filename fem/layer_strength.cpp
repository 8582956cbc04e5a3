#include "fem/layer_strength.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orthocast::fem {

double layer_index(const Vec6& s, const Vec3& build_direction, double across_mpa, double shear_mpa) {
  Eigen::Matrix3d sigma;
  sigma << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];  // Voigt xx, yy, zz, xy, yz, zx
  const Vec3 n = build_direction.normalized();
  const Vec3 traction = sigma * n;
  const double normal = n.dot(traction);
  const double shear = (traction - normal * n).norm();
  const double opening = std::max(normal, 0.0) / across_mpa, sliding = shear / shear_mpa;
  return std::sqrt(opening * opening + sliding * sliding);
}

void add_layer_stress(const TetMesh& mesh, const Material& material, const Vec3& build_direction,
                      ElasticSolution& solution) {
  if (!material.has_layer_strength()) throw std::invalid_argument("the material has no cross-layer strength");
  if (!(build_direction.norm() > 0)) throw std::invalid_argument("the build direction must be non-zero");
  const double across = material.cross_layer_allowable(), shear = material.interlayer_shear_allowable();
  const double allowable = material.allowable();
  const int n = mesh.nodes_per_element;
  const Mat6 D = elasticity_matrix(material);
  const auto& qp = quadrature(n);
  const std::size_t ne = mesh.element_count(), nodes = mesh.nodes.size();
  std::vector<double> gauss(ne * qp.size(), 0.0), nodal_sum(nodes, 0.0);
  std::vector<int> nodal_count(nodes, 0);
#pragma omp parallel
  {
    std::vector<double> local_sum(nodes, 0.0);
    std::vector<int> local_count(nodes, 0);
    Eigen::VectorXd ue(3 * n);
#pragma omp for schedule(static)
    for (std::ptrdiff_t e = 0; e < static_cast<std::ptrdiff_t>(ne); ++e) {
      const int* el = mesh.element(static_cast<std::size_t>(e));
      for (int a = 0; a < n; ++a) ue.segment<3>(3 * a) = solution.displacement.segment<3>(3 * el[a]);
      auto stress_at = [&](const Vec3& natural) {
        double det = 0;
        return Vec6(D * (strain_displacement(shape_gradients(mesh, el, natural, &det)) * ue));
      };
      for (std::size_t q = 0; q < qp.size(); ++q)
        gauss[e * qp.size() + q] =
            allowable * layer_index(stress_at(qp[q].natural), build_direction, across, shear);
      for (int a = 0; a < n; ++a) {
        local_sum[el[a]] +=
            allowable * layer_index(stress_at(node_naturals()[a]), build_direction, across, shear);
        ++local_count[el[a]];
      }
    }
#pragma omp critical
    for (std::size_t v = 0; v < nodes; ++v) nodal_sum[v] += local_sum[v], nodal_count[v] += local_count[v];
  }
  solution.layer_stress_gauss = std::move(gauss);
  solution.layer_stress_nodal.resize(nodes);
  for (std::size_t v = 0; v < nodes; ++v)
    solution.layer_stress_nodal[v] = nodal_count[v] ? nodal_sum[v] / nodal_count[v] : 0.0;
}

}  // namespace orthocast::fem
