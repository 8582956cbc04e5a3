// The printable cast's round holes: each hole's wall split after the offset so that its rim has at least
// RoundRims::segments corners on its circle (solid.hpp).
#include "geometry/round_rims.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace orthocast::geometry {
namespace {

// Faces with their kind and wall loop, as CastSolid keeps them.
struct SolidFaces {
  std::vector<Triangle> triangles;
  std::vector<SolidFace> kind;
  std::vector<int> loop;
};

// The solid's faces less the `replaced` ones, then the `added` ones.
void replace_faces(CastSolid& solid, const std::vector<bool>& replaced, const SolidFaces& added) {
  SolidFaces kept;
  for (std::size_t t = 0; t < solid.mesh.triangles.size(); ++t)
    if (!replaced[t])
      kept.triangles.push_back(solid.mesh.triangles[t]), kept.kind.push_back(solid.face_kind[t]),
          kept.loop.push_back(solid.wall_loop[t]);
  kept.triangles.insert(kept.triangles.end(), added.triangles.begin(), added.triangles.end());
  kept.kind.insert(kept.kind.end(), added.kind.begin(), added.kind.end());
  kept.loop.insert(kept.loop.end(), added.loop.begin(), added.loop.end());
  solid.mesh.triangles = std::move(kept.triangles);
  solid.face_kind = std::move(kept.kind);
  solid.wall_loop = std::move(kept.loop);
}

// Edge -> the inner- or outer-shell triangle on it (wall faces left out).
std::unordered_map<std::uint64_t, int> shell_triangle_on_edge(const CastSolid& solid) {
  std::unordered_map<std::uint64_t, int> shell_triangle;
  for (std::size_t t = 0; t < solid.mesh.triangles.size(); ++t) {
    if (solid.face_kind[t] == SolidFace::wall) continue;
    const Triangle& tri = solid.mesh.triangles[t];
    for (int k = 0; k < 3; ++k) shell_triangle[edge_key(tri[k], tri[(k + 1) % 3])] = static_cast<int>(t);
  }
  return shell_triangle;
}

// The arc from x to y leaves the chord at half the angle it turns; it stays inside the triangle `tri` on the
// edge (x, y) (so a fan through the arc cannot reach a neighbour) when the triangle's angles at x and y are
// wider.
bool arc_fits_in_triangle(const SurfaceMesh& m, const Triangle& tri, int x, int y, double half_turn) {
  const int apex = tri[0] != x && tri[0] != y ? tri[0] : tri[1] != x && tri[1] != y ? tri[1] : tri[2];
  auto angle = [&](int at, int other) {
    const Vec3 u = m.vertices[other] - m.vertices[at], w = m.vertices[apex] - m.vertices[at];
    return std::atan2(u.cross(w).norm(), u.dot(w));
  };
  return std::min(angle(x, y), angle(y, x)) > 1.5 * half_turn;
}

}  // namespace

// Each wall quad (a, b, b', a') of a listed hole spanning more than 2π / segments about its axis becomes
// `pieces` quads: the inner corners on the circle at equal angles (heights interpolated), each outer corner
// its inner one plus the offset interpolated between a -> a' and b -> b'; the inner- and outer-shell
// triangles on the split edges become fans to their third corners. The arc bulges from the chord into
// that triangle; an edge whose triangle is too narrow at its ends to hold the arc stays a chord.
void split_hole_walls(CastSolid& solid, const RoundRims& rims, int inner_count) {
  if (rims.segments <= 0 || rims.centres.empty()) return;
  if (rims.axes.size() != rims.centres.size() || rims.radii_mm.size() != rims.centres.size())
    throw std::invalid_argument("round rims need an axis and a radius for each hole centre");
  if (rims.hole_of_loop.size() != solid.loop_is_rim.size())
    throw std::invalid_argument("round rims need the hole of each of the surface's boundary loops");
  SurfaceMesh& m = solid.mesh;
  const int n = inner_count;
  const std::unordered_map<std::uint64_t, int> shell_triangle = shell_triangle_on_edge(solid);
  std::size_t first_wall = m.triangles.size();
  for (std::size_t t = 0; t < m.triangles.size() && first_wall == m.triangles.size(); ++t)
    if (solid.face_kind[t] == SolidFace::wall) first_wall = t;

  std::vector<bool> replaced(m.triangles.size(), false);
  SolidFaces added;
  auto emit = [&](int a, int b, int c, SolidFace kind, int loop) {
    added.triangles.push_back({a, b, c}), added.kind.push_back(kind), added.loop.push_back(loop);
  };
  auto room_for_arc = [&](int x, int y, double half_turn) {
    return arc_fits_in_triangle(m, m.triangles[shell_triangle.at(edge_key(x, y))], x, y, half_turn);
  };
  // The shell triangle on edge (x, y) as a fan through `chain` (x ... y) to its third corner.
  auto fan = [&](const std::vector<int>& chain) {
    const int t = shell_triangle.at(edge_key(chain.front(), chain.back()));
    const Triangle tri = m.triangles[t];
    int k = 0;
    while (!((tri[k] == chain.front() && tri[(k + 1) % 3] == chain.back()) ||
             (tri[k] == chain.back() && tri[(k + 1) % 3] == chain.front())))
      ++k;
    const bool forward = tri[k] == chain.front();
    const int apex = tri[(k + 2) % 3];
    for (std::size_t i = 0; i + 1 < chain.size(); ++i)
      forward ? emit(chain[i], chain[i + 1], apex, solid.face_kind[t], -1)
              : emit(chain[i + 1], chain[i], apex, solid.face_kind[t], -1);
    replaced[t] = true;
  };
  for (std::size_t f = first_wall; f + 1 < m.triangles.size(); f += 2) {
    const int hole = rims.hole_of_loop[solid.wall_loop[f]];
    if (hole < 0 || hole >= static_cast<int>(rims.centres.size())) continue;
    const int a = m.triangles[f][0], b = m.triangles[f][1];  // the quad (a, b, b + n), (a, b + n, a + n)
    const Vec3 c = rims.centres[hole], axis = rims.axes[hole].normalized();
    const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    const Vec3 da = m.vertices[a] - c, db = m.vertices[b] - c;
    const double angle_a = std::atan2(da.dot(e2), da.dot(e1));
    const double turn = std::remainder(std::atan2(db.dot(e2), db.dot(e1)) - angle_a, 2 * M_PI);
    const int pieces = static_cast<int>(std::ceil(std::abs(turn) / (2 * M_PI / rims.segments) - 1e-9));
    // A shell triangle with two rim edges (an ear at the rim) is fanned once: its other edge keeps its chord.
    if (pieces < 2 || replaced[shell_triangle.at(edge_key(a, b))] ||
        replaced[shell_triangle.at(edge_key(a + n, b + n))] || !room_for_arc(a, b, 0.5 * std::abs(turn)) ||
        !room_for_arc(a + n, b + n, 0.5 * std::abs(turn)))
      continue;
    const Vec3 offset_a = m.vertices[a + n] - m.vertices[a], offset_b = m.vertices[b + n] - m.vertices[b];
    std::vector<int> inner{a}, outer{a + n};
    for (int p = 1; p < pieces; ++p) {
      const double s = static_cast<double>(p) / pieces, angle = angle_a + s * turn;
      const Vec3 on_circle = c + ((1 - s) * da.dot(axis) + s * db.dot(axis)) * axis +
                             rims.radii_mm[hole] * (std::cos(angle) * e1 + std::sin(angle) * e2);
      m.vertices.push_back(on_circle);
      inner.push_back(static_cast<int>(m.vertices.size()) - 1);
      m.vertices.push_back(on_circle + (1 - s) * offset_a + s * offset_b);
      outer.push_back(static_cast<int>(m.vertices.size()) - 1);
    }
    inner.push_back(b), outer.push_back(b + n);
    for (std::size_t i = 0; i + 1 < inner.size(); ++i) {
      emit(inner[i], inner[i + 1], outer[i + 1], SolidFace::wall, solid.wall_loop[f]);
      emit(inner[i], outer[i + 1], outer[i], SolidFace::wall, solid.wall_loop[f]);
    }
    replaced[f] = replaced[f + 1] = true;
    fan(inner);
    fan(outer);
  }
  replace_faces(solid, replaced, added);
}

}  // namespace orthocast::geometry
