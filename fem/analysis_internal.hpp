// Private to fem/analysis.cpp, fem/size_estimate.cpp and fem/hot_spot.cpp: what the analysis, its size
// estimate and its error bar share.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "fem/analysis.hpp"
#include "fem/linear_solver.hpp"

namespace orthocast::fem {

using Triangle = std::array<int, 3>;  // a surface triangle: three indices into its points

/// Each input point's target edge: mesh.max_edge_mm (none with a kept surface), the finest local size on it.
std::vector<double> point_targets(const std::vector<Vec3>& points,
                                  const std::vector<std::array<int, 3>>& triangles, const AnalysisSpec& spec);

/// The estimate with every target edge (`targets`: point_targets) scaled by `scale`.
FeSizeEstimate estimate_scaled(const std::vector<Vec3>& points,
                               const std::vector<std::array<int, 3>>& triangles, const AnalysisSpec& spec,
                               const std::vector<double>& targets, double scale);

/// The solver for the problem, or a refusal before meshing (ProblemTooLarge, with the global mesh size that
/// would fit) when the chosen one cannot hold it.
LinearSolverKind choose_solver(const std::vector<Vec3>& points,
                               const std::vector<std::array<int, 3>>& triangles, const AnalysisSpec& spec,
                               const std::vector<double>& targets, const FeSizeEstimate& e);

/// What the safety factor's band keeps its distance from: the supports and the faces a resultant loads.
std::vector<Vec3> band_sources(const TetMesh& mesh, const LoadCase& load);

/// The stress the safety factor divides (spec's basis, beyond its band round the supports), over the nodes or
/// Gauss points `where` accepts; `band`: the points the band is measured from when not the case's own
/// supports.
BasisPeak basis_peak_where(const AnalysisSpec& spec, const TetMesh& mesh, const CaseResult& r,
                           const std::function<bool(const Vec3&)>& where,
                           const std::vector<Vec3>* band = nullptr);

}  // namespace orthocast::fem
