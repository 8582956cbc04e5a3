#include "geometry/level_set_cut.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <unordered_map>

namespace orthocast::geometry {
namespace {

// The triangle (a, b, c) with the points on its split edges (-1: not split), as triangles of the same
// orientation: one split edge gives two, two give three, three give four (red-green refinement).
void subdivide(const Triangle& t, const std::array<int, 3>& split, std::vector<Triangle>& out) {
  int count = 0;
  for (int m : split) count += m >= 0;
  if (count == 0) {
    out.push_back(t);
    return;
  }
  // Rotate so that edge 0 (t[0] -> t[1]) is split and, with two splits, edge 1 (t[1] -> t[2]) is the other.
  int r = 0;
  if (count == 1)
    while (split[r] < 0) ++r;
  else if (count == 2)
    while (!(split[r] >= 0 && split[(r + 1) % 3] >= 0)) ++r;
  const int a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3];
  const int ab = split[r], bc = split[(r + 1) % 3], ca = split[(r + 2) % 3];
  if (count == 1) {
    out.push_back({a, ab, c});
    out.push_back({ab, b, c});
  } else if (count == 2) {
    out.push_back({ab, b, bc});
    out.push_back({a, ab, bc});
    out.push_back({a, bc, c});
  } else {
    out.push_back({a, ab, ca});
    out.push_back({ab, b, bc});
    out.push_back({ca, bc, c});
    out.push_back({ab, bc, ca});
  }
}

// A zero of f between p (f(p) = fp < 0) and q (f(q) = fq > 0): Illinois regula falsi, which keeps the
// bracket and converges superlinearly; |f| <= tolerance or the bracket below 1e-12 of its length ends it.
Vec3 zero_between(Vec3 p, double fp, Vec3 q, double fq, const std::function<double(const Vec3&)>& f,
                  double tolerance) {
  const double length = (q - p).norm();
  int kept_end = 0;  // which end the last step kept: -1 p, +1 q (Illinois halves a twice-kept end's value)
  Vec3 x = p;
  for (int iteration = 0; iteration < 100 && (q - p).norm() > 1e-12 * length; ++iteration) {
    x = p + fp / (fp - fq) * (q - p);
    const double fx = f(x);
    if (std::abs(fx) <= tolerance) break;
    if (fx < 0) {
      p = x, fp = fx;
      if (kept_end == 1) fq *= 0.5;
      kept_end = 1;
    } else {
      q = x, fq = fx;
      if (kept_end == -1) fp *= 0.5;
      kept_end = -1;
    }
  }
  return x;
}

}  // namespace

SurfaceMesh split_hidden_crossings(const SurfaceMesh& mesh, const std::function<double(const Vec3&)>& f,
                                   int max_rounds) {
  SurfaceMesh out = mesh;
  for (int round = 0; round < max_rounds; ++round) {
    std::vector<double> value(out.vertices.size());
    for (std::size_t v = 0; v < out.vertices.size(); ++v) value[v] = f(out.vertices[v]);
    std::unordered_map<std::uint64_t, int> split_point;
    const std::size_t old_vertices = out.vertices.size();
    auto hidden_crossing = [&](int a, int b) -> int {
      const auto it = split_point.find(edge_key(a, b));
      if (it != split_point.end()) return it->second;
      int point = -1;
      const bool a_kept = value[a] >= 0;
      const double length = (out.vertices[b] - out.vertices[a]).norm();
      // A crossing shallower than a tenth of the edge (a chord grazing a hole's circle) is left: the cut's
      // polygon already follows the feature to that depth, and a split there would only add a sliver.
      const double threshold = 0.1 * length;
      // f is 1-Lipschitz, so on the edge |f| >= (|f(a)| + |f(b)| - length) / 2: ends this far from the zero
      // set leave nothing deeper than the threshold to find. Most edges are far from every feature.
      const bool may_cross = std::abs(value[a]) + std::abs(value[b]) < length - 2 * threshold;
      if (a_kept == (value[b] >= 0) && may_cross) {
        // The deepest point on the other side becomes the new vertex. A feature that enters and leaves
        // within the edge can be narrow against it (a 1 mm gap across a 2.5 mm edge, from one side to the
        // other): fixed samples can straddle it and see it shallower than the threshold, leaving the edge
        // across the gap (a bridge). So the edge is searched: on a piece of length l with end depths d0, d1
        // nothing is deeper than (d0 + d1 + l) / 2 (f is 1-Lipschitz), and pieces that cannot beat the
        // deepest point found are not split further.
        const Vec3 pa = out.vertices[a], direction = out.vertices[b] - pa;
        const auto depth_at = [&](double s) { return a_kept ? -f(pa + s * direction) : f(pa + s * direction); };
        struct Piece {
          double s0, d0, s1, d1;
        };
        std::vector<Piece> pieces = {{0.0, a_kept ? -value[a] : value[a], 1.0, a_kept ? -value[b] : value[b]}};
        double deepest = threshold, deepest_at = -1;
        const double resolution = 1.0 / 64;  // of the edge: the search's depth error is below L / 128
        while (!pieces.empty()) {
          const Piece piece = pieces.back();
          pieces.pop_back();
          const double l = piece.s1 - piece.s0;
          if (l < resolution || 0.5 * (piece.d0 + piece.d1 + l * length) <= deepest) continue;
          const double s = 0.5 * (piece.s0 + piece.s1), d = depth_at(s);
          if (d > deepest) deepest = d, deepest_at = s;
          pieces.push_back({piece.s0, piece.d0, s, d});
          pieces.push_back({s, d, piece.s1, piece.d1});
        }
        if (deepest_at >= 0) {
          point = static_cast<int>(out.vertices.size());
          out.vertices.push_back(pa + deepest_at * direction);
        }
      }
      split_point.emplace(edge_key(a, b), point);
      return point;
    };
    std::vector<Triangle> triangles;
    triangles.reserve(out.triangles.size());
    for (const Triangle& t : out.triangles)
      subdivide(t, {hidden_crossing(t[0], t[1]), hidden_crossing(t[1], t[2]), hidden_crossing(t[2], t[0])},
                triangles);
    out.triangles = std::move(triangles);
    if (out.vertices.size() == old_vertices) break;
  }
  return out;
}

SurfaceMesh cut_where_negative(const SurfaceMesh& mesh_in, const std::function<double(const Vec3&)>& f,
                               double snap_mm) {
  // An edge longer than the feature is wide can have both ends outside it (a 2 mm gap under 2.5 mm edges):
  // the cut would leave a bridge across the gap. Such edges are split first.
  const SurfaceMesh mesh = split_hidden_crossings(mesh_in, f, 4);
  SurfaceMesh out;
  out.vertices = mesh.vertices;
  std::vector<double> value(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) value[v] = f(mesh.vertices[v]);

  // Snap: a vertex just beside the zero set is treated as lying on it (f = 0). The cut then runs through
  // the vertex instead of creating an edge point a hair away from it, which would leave a sliver.
  for (double& fv : value)
    if (std::abs(fv) < snap_mm) fv = 0.0;

  // One new vertex per crossed edge, shared by the two triangles of that edge: on the zero set of f. The
  // end values interpolated to zero are the first guess. Each feature's distance is convex along a line (a
  // ball's, a tube segment's), so there that guess lies inside the removed region, by up to the feature's
  // radius when the edge is long against it (an edge from just inside a 1 mm gap to 2 mm beyond its far
  // side: the gap's edge would come out half as far from its centre line as it should). Where an edge spans
  // the ligament between two features, f (their min) is not convex along it and the guess can land in the
  // ligament's material: the cut would notch the ligament. Wherever the guess is off the zero set, the
  // crossing is searched on f itself, between the guess and the end on the other side of the zero set.
  std::unordered_map<std::uint64_t, int> edge_point;
  auto crossing = [&](int a, int b) {
    auto [it, inserted] = edge_point.emplace(edge_key(a, b), static_cast<int>(out.vertices.size()));
    if (inserted) {
      const Vec3 &pa = mesh.vertices[a], &pb = mesh.vertices[b];
      const double t = value[a] / (value[a] - value[b]);
      Vec3 x = pa + t * (pb - pa);
      if (const double fx = f(x); std::abs(fx) > snap_mm) {
        const bool a_removed = value[a] < 0;
        const Vec3 &removed = a_removed ? pa : pb, &kept = a_removed ? pb : pa;
        const double f_removed = a_removed ? value[a] : value[b], f_kept = a_removed ? value[b] : value[a];
        x = fx > 0 ? zero_between(removed, f_removed, x, fx, f, snap_mm)
                   : zero_between(x, fx, kept, f_kept, f, snap_mm);
      }
      out.vertices.push_back(x);
    }
    return it->second;
  };

  for (const Triangle& t : mesh.triangles) {
    int positive = 0, negative = 0;
    for (int v : t) positive += value[v] > 0, negative += value[v] < 0;
    if (negative == 0) {
      if (positive > 0) out.triangles.push_back(t);  // kept whole (a triangle with only zeros is dropped)
      continue;
    }
    if (positive == 0) continue;  // removed whole
    // Walk the triangle's corners in order, emitting kept corners and edge crossings: the kept polygon
    // (triangle or quad) in the triangle's own orientation.
    std::vector<int> polygon;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (value[a] >= 0) polygon.push_back(a);
      if ((value[a] > 0 && value[b] < 0) || (value[a] < 0 && value[b] > 0)) polygon.push_back(crossing(a, b));
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      out.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  return extract_triangles(out, std::vector<bool>(out.triangles.size(), true));
}

}  // namespace orthocast::geometry
