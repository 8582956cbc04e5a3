// What an engineer reads off a solution: peak stresses on several bases, the safety factor's basis, and
// values at probe points.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "fem/elasticity.hpp"

namespace orthocast::fem {

/// Which stress the safety factor divides the yield stress by.
enum class SafetyBasis {
  nodal_peak,    ///< max of the nodal von Mises stress (each element's stress at the node, averaged over the
                 ///< elements sharing it): the surface value, where a hole edge's peak is. Converges at a
                 ///< round hole (validation/README.md: order 1.2-2.2); the default
  gauss_peak,    ///< max von Mises at the Gauss points: the paper's measure. A Gauss point lies a fraction of
                 ///< its element inside the surface, so at a surface peak it reads low by ~ gradient x h and
                 ///< approaches the nodal value slowly; grows without bound at a sharp re-entrant edge
  ball_average,  ///< max of the von Mises stress averaged over a ball of stress_average_radius_mm: converges,
                 ///< smooths a peak narrower than the ball
};
/// "nodal_peak" / "gauss_peak" / "ball_average", and a sentence for reports.
const char* safety_basis_name(SafetyBasis basis);
std::string safety_basis_description(SafetyBasis basis, double radius_mm,
                                     double exclude_near_supports_mm = 0);

/// Per Gauss point: the volume-weighted mean von Mises stress of the Gauss points within `radius` of it
/// (a uniform hash grid of cell `radius`).
std::vector<double> averaged_von_mises(const ElasticSolution& solution, double radius_mm);
/// The same for several solutions on one mesh (one grid, one walk over the neighbours).
std::vector<std::vector<double>> averaged_von_mises(const std::vector<const ElasticSolution*>& solutions,
                                                    double radius_mm);
/// The same for any field given per Gauss point of `solution` (the layer criterion's equivalent stress).
std::vector<double> ball_averaged(const ElasticSolution& solution, const std::vector<double>& values,
                                  double radius_mm);

/// The largest of those means; returns the index of the Gauss point where it is (the first, on ties).
std::size_t max_averaged_von_mises(const ElasticSolution& solution, double radius_mm, double* value_mpa);

/// Per point: 1 if it lies within `distance_mm` of one of `sources` (a hash grid of cell distance_mm).
std::vector<char> within_distance(const std::vector<Vec3>& points, const std::vector<Vec3>& sources,
                                  double distance_mm);

struct ProbeResult {
  Vec3 point;
  bool inside = false;
  Vec3 displacement_mm = Vec3::Zero();
  double von_mises_mpa = 0;
};

/// Finds the element that holds a point, for sampling a solution at many points (a submodel's cut nodes):
/// the elements in a uniform grid of their bounding boxes (cell: the mean box size), only those that reach
/// into `region` when one is given. Straight-edged elements (natural coordinates from the corners).
class ElementLocator {
 public:
  explicit ElementLocator(const TetMesh& mesh, const Eigen::AlignedBox3d& region = {});
  struct Hit {
    std::size_t element = 0;
    Vec3 natural = Vec3::Zero();
    bool inside = false;  ///< false: the point is outside every element; `element` is the nearest one
  };
  /// The element that holds x, else among those in x's cell or the nearest occupied cells the one x is
  /// least outside of (its natural coordinates then extrapolate a little: a point a rounded hole's wall moved
  /// off the faceted mesh).
  /// @throws std::invalid_argument when the grid holds no element (x far outside `region`).
  Hit locate(const Vec3& x) const;
  /// The displacement (3 x #N, mm) interpolated at x with the element's shape functions.
  Vec3 displacement_at(const Eigen::VectorXd& displacement, const Vec3& x) const;

 private:
  const TetMesh& mesh_;
  Eigen::AlignedBox3d box_;
  double cell_ = 1;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::vector<int>> cells_;
  Eigen::Vector3i cell_of(const Vec3& x) const;
  bool test(std::size_t e, const Vec3& x, Hit& best, double& best_worst) const;
};

/// Displacement and von Mises stress interpolated at a point, in the element that contains it (or the
/// nearest one, `inside` false).
ProbeResult probe(const TetMesh& mesh, const Material& material, const ElasticSolution& solution,
                  const Vec3& point);

}  // namespace orthocast::fem
