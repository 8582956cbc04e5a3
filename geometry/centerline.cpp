#include "geometry/centerline.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/cgal_types.hpp"
#include "geometry/polyline.hpp"
#include "geometry/shortest_path.hpp"

namespace orthocast::geometry {
namespace {

using CellBase = CGAL::Triangulation_cell_base_with_info_3<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<Kernel>, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using AabbPrimitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, AabbPrimitive>>;

// Surface samples for the Delaunay triangulation: (a uniform subset of) the wall's vertices. The caps are
// not sampled: a capped end has a medial cone, not an axis, near it, and the minimal path would detour
// over that cone to reach the cap centre. Voronoi vertices beyond the open ends fall outside the capped
// surface and are dropped by the inside test instead.
std::vector<Point3> sample_points(const SurfaceMesh& tube, int max_points) {
  std::vector<Point3> pts;
  const std::size_t nv = tube.vertices.size();
  const std::size_t stride = std::max<std::size_t>(1, (nv + max_points - 1) / std::max(1, max_points));
  pts.reserve(nv / stride + 1);
  for (std::size_t i = 0; i < nv; i += stride) pts.push_back(to_point(tube.vertices[i]));
  return pts;
}

std::vector<Vec3> smooth_polyline(std::vector<Vec3> pts, int iterations, double factor) {
  if (pts.size() < 3) return pts;
  std::vector<Vec3> next = pts;
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 1; i + 1 < pts.size(); ++i)
      next[i] = pts[i] + factor * (0.5 * (pts[i - 1] + pts[i + 1]) - pts[i]);
    std::swap(pts, next);
  }
  return pts;
}

}  // namespace

std::array<std::vector<int>, 2> end_rims(const SurfaceMesh& tube, const Centerline& centerline,
                                         const char* what) {
  std::vector<std::vector<int>> loops = boundary_loops(tube);
  if (loops.size() < 2) throw std::invalid_argument(std::string(what) + " needs a tube with two open ends");
  auto centroid = [&](const std::vector<int>& loop) {
    Vec3 c = Vec3::Zero();
    for (int v : loop) c += tube.vertices[v];
    return Vec3(c / static_cast<double>(loop.size()));
  };
  const Vec3& start = centerline.points.front();
  if ((centroid(loops[0]) - start).norm() > (centroid(loops[1]) - start).norm())
    std::swap(loops[0], loops[1]);
  return {std::move(loops[0]), std::move(loops[1])};
}

std::vector<Vec3> Centerline::tangents() const {
  std::vector<Vec3> t(points.size(), Vec3::UnitZ());
  const std::size_t n = points.size();
  if (n < 2) return t;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = points[std::min(i + 1, n - 1)] - points[i > 0 ? i - 1 : 0];
    if (d.norm() > 0) t[i] = d.normalized();
  }
  return t;
}

Vec3 Centerline::closest_point(const Vec3& p, double* arc_length_mm) const {
  if (points.empty()) {
    if (arc_length_mm) *arc_length_mm = 0;
    return Vec3::Zero();
  }
  const PolylineFoot foot = closest_on_polyline(points, p);
  if (arc_length_mm) *arc_length_mm = foot.arc_mm;
  return foot.point;
}

namespace {

// The interior Voronoi vertices (circumcentres of the Delaunay cells of the surface samples that lie inside
// the capped tube) with their maximal-inscribed-sphere radius, the circumradius: the empty Delaunay
// sphere touches its four surface samples and contains none. Graph nodes are numbered 0..nodes-1; a cell's
// info() is its node or -1.
struct VoronoiGraph {
  Delaunay dt;
  std::vector<Delaunay::Cell_handle> cells;
  std::vector<Vec3> centre;
  std::vector<double> radius;
  std::vector<int> cell_of_node;
  int nodes = 0;
};

void build_interior_voronoi(const std::vector<Point3>& samples, const CgalMesh& capped, VoronoiGraph& g) {
  g.dt.insert(samples.begin(), samples.end());
  g.cells.reserve(g.dt.number_of_finite_cells());
  for (auto c = g.dt.all_cells_begin(); c != g.dt.all_cells_end(); ++c) c->info() = -1;
  for (auto c = g.dt.finite_cells_begin(); c != g.dt.finite_cells_end(); ++c) g.cells.push_back(c);
  const CGAL::Side_of_triangle_mesh<CgalMesh, Kernel> inside(capped);
  g.centre.resize(g.cells.size());
  g.radius.assign(g.cells.size(), 0.0);
  std::vector<char> interior(g.cells.size(), 0);
  inside(Point3(0, 0, 0));  // builds the AABB tree once, before the parallel queries
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(g.cells.size()); ++i) {
    const auto& c = g.cells[i];
    const Point3 cc = CGAL::circumcenter(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                                         c->vertex(3)->point());
    g.centre[i] = to_vec(cc);
    if (!g.centre[i].allFinite() || inside(cc) != CGAL::ON_BOUNDED_SIDE) continue;
    g.radius[i] = std::sqrt(CGAL::squared_distance(cc, c->vertex(0)->point()));
    interior[i] = g.radius[i] > 0;
  }
  for (std::size_t i = 0; i < g.cells.size(); ++i)
    if (interior[i]) g.cells[i]->info() = g.nodes++;
  g.cell_of_node.resize(g.nodes);
  for (std::size_t i = 0; i < g.cells.size(); ++i)
    if (interior[i]) g.cell_of_node[g.cells[i]->info()] = static_cast<int>(i);
}

// The minimal path on the interior Voronoi graph between the nodes nearest `from` and `to`, cost = ∫ 1/R ds
// along the edges (VMTK's), from `from` to `to`; empty when no interior path joins them.
std::vector<Vec3> minimal_voronoi_path(const VoronoiGraph& g, const Vec3& from, const Vec3& to) {
  auto nearest_node = [&](const Vec3& p) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int n = 0; n < g.nodes; ++n) {
      const double d = (g.centre[g.cell_of_node[n]] - p).squaredNorm();
      if (d < best_d) best_d = d, best = n;
    }
    return best;
  };
  const std::vector<int> nodes_on_path =
      shortest_path(g.nodes, nearest_node(from), nearest_node(to), [&](int n, const auto& visit) {
        const int ci = g.cell_of_node[n];
        for (int k = 0; k < 4; ++k) {
          const int m = g.cells[ci]->neighbor(k)->info();
          if (m < 0) continue;
          const int cm = g.cell_of_node[m];
          visit(m, (g.centre[ci] - g.centre[cm]).norm() * 0.5 *
                       (1.0 / g.radius[ci] + 1.0 / g.radius[cm]));  // ∫ 1/R ds
        }
      });
  if (nodes_on_path.empty()) return {};
  std::vector<Vec3> path{from};
  for (int n : nodes_on_path) path.push_back(g.centre[g.cell_of_node[n]]);
  path.push_back(to);
  return path;
}

}  // namespace

Centerline compute_centerline(const SurfaceMesh& tube, const CenterlineParams& params,
                              const std::function<void(double)>& progress) {
  auto report = [&](double f) {
    if (progress) progress(f);
  };
  if (params.spacing_mm <= 0 || params.max_surface_points < 100 || params.smoothing_factor <= 0 ||
      params.smoothing_factor > 1 || params.smoothing_iterations < 0)
    throw std::invalid_argument(
        "centerline parameters out of range (spacing_mm > 0, max_surface_points >= 100, "
        "0 < smoothing_factor <= 1, smoothing_iterations >= 0)");
  const std::vector<std::vector<int>> loops = boundary_loops(tube);
  if (loops.size() < 2)
    throw std::invalid_argument("the clipped scan has " + std::to_string(loops.size()) +
                                " open end(s), a tube needs two; place the clip planes across the limb");

  // 1. Close every loop for the inside test; the two longest loops are the tube's ends (VMTK's seeds).
  SurfaceMesh capped = tube;
  const std::vector<Vec3> cap_centres = cap_boundary_loops(capped);  // same order as `loops`
  const CgalMesh capped_cgal = to_cgal(capped);
  report(0.05);

  // 2-3. Delaunay tetrahedralization of the surface samples; its interior cells' circumcentres are the
  // Voronoi vertices, their circumradii the inscribed spheres.
  VoronoiGraph graph;
  build_interior_voronoi(sample_points(tube, params.max_surface_points), capped_cgal, graph);
  report(0.7);
  if (graph.nodes < 2)
    throw std::invalid_argument("the clipped scan encloses no volume; check the clip planes");

  // 4. Minimal path on the interior Voronoi graph between the end caps.
  const std::vector<Vec3> path = minimal_voronoi_path(graph, cap_centres[0], cap_centres[1]);
  if (path.empty())
    throw std::invalid_argument(
        "no interior path joins the two open ends of the clipped scan; the clip planes may "
        "cut two different limbs");
  report(0.85);

  // 5. Smooth the zigzag Voronoi path and resample it at uniform spacing.
  Centerline result;
  result.voronoi_vertices = static_cast<std::size_t>(graph.nodes);
  const std::vector<Vec3> uniform = resample_polyline(path, params.spacing_mm);
  result.points = resample_polyline(
      smooth_polyline(uniform, params.smoothing_iterations, params.smoothing_factor), params.spacing_mm);
  result.length_mm = polyline_length(result.points);

  // 6. Radius along it: distance to the wall, the maximal inscribed sphere there.
  const CgalMesh tube_cgal = to_cgal(tube);
  AabbTree wall(faces(tube_cgal).first, faces(tube_cgal).second, tube_cgal);
  wall.accelerate_distance_queries();
  result.radius_mm.reserve(result.points.size());
  for (const Vec3& p : result.points)
    result.radius_mm.push_back(std::sqrt(wall.squared_distance(to_point(p))));
  report(1.0);
  return result;
}

}  // namespace orthocast::geometry
