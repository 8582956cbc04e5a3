// Structured tetrahedral meshes for the FEM tests: a grid of hexahedra, each split into six tetrahedra
// along its main diagonal (conforming across neighbours), mapped through any function of (i, j, k).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "fem/tet_mesh.hpp"
#include "fem/tetgen_mesher.hpp"

namespace orthocast::test {

struct GridMesh {
  std::vector<fem::Vec3> nodes;
  std::vector<std::array<int, 4>> tets;
  int nx, ny, nz;
  int node(int i, int j, int k) const { return (k * (ny + 1) + j) * (nx + 1) + i; }
};

/// Nodes at map(i / nx, j / ny, k / nz) for 0 <= i <= nx, ...
/// TetGen's settings with this edge, the surface kept or split.
inline fem::TetgenParams tetgen_params(double max_edge_mm, bool keep_surface = true) {
  fem::TetgenParams p;
  p.max_edge_mm = max_edge_mm;
  p.keep_surface = keep_surface;
  return p;
}

inline GridMesh grid_mesh(int nx, int ny, int nz,
                          const std::function<fem::Vec3(double, double, double)>& map) {
  GridMesh g{{}, {}, nx, ny, nz};
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) g.nodes.push_back(map(double(i) / nx, double(j) / ny, double(k) / nz));
  static constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                      {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        int c[8];
        for (int b = 0; b < 8; ++b) c[b] = g.node(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1));
        for (const auto& t : kTets) g.tets.push_back({c[t[0]], c[t[1]], c[t[2]], c[t[3]]});
      }
  return g;
}

/// A straight tube about the z axis, inner radius ri, outer ro, from z = 0 to length: `around` x `radial` x
/// `along` hexahedra (each split in six tets), the seam at angle 0 merged. Its cross-section is a regular
/// `around`-gon annulus with corners at angles 2πi/around.
inline GridMesh tube_mesh(double ri, double ro, double length, int around, int radial, int along) {
  GridMesh g = grid_mesh(around, radial, along, [&](double a, double r, double z) {
    const double angle = 2 * 3.14159265358979323846 * a, radius = ri + (ro - ri) * r;
    return fem::Vec3(radius * std::cos(angle), radius * std::sin(angle), length * z);
  });
  // Nodes at angle 2π are those at angle 0: renumber without them.
  std::vector<int> index(g.nodes.size(), -1);
  std::vector<fem::Vec3> kept;
  for (int k = 0; k <= along; ++k)
    for (int j = 0; j <= radial; ++j)
      for (int i = 0; i < around; ++i) {
        index[g.node(i, j, k)] = static_cast<int>(kept.size());
        kept.push_back(g.nodes[g.node(i, j, k)]);
      }
  for (int k = 0; k <= along; ++k)
    for (int j = 0; j <= radial; ++j) index[g.node(around, j, k)] = index[g.node(0, j, k)];
  for (auto& t : g.tets)
    for (int& v : t) v = index[v];
  g.nodes = std::move(kept);
  return g;
}

/// A box [0,a]x[0,b]x[0,c]; interior nodes moved randomly by up to `jitter` of a cell (irregular mesh).
inline GridMesh box_mesh(double a, double b, double c, int nx, int ny, int nz, double jitter = 0.0,
                         unsigned seed = 3) {
  GridMesh g =
      grid_mesh(nx, ny, nz, [&](double x, double y, double z) { return fem::Vec3(a * x, b * y, c * z); });
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int k = 1; k < nz; ++k)
    for (int j = 1; j < ny; ++j)
      for (int i = 1; i < nx; ++i)
        g.nodes[g.node(i, j, k)] += fem::Vec3(u(rng) * a / nx, u(rng) * b / ny, u(rng) * c / nz);
  return g;
}

// A closed, outward box surface [0,a]x[0,b]x[0,c] with each face split into 2 x 2 quads.
inline void box_surface(double a, double b, double c, std::vector<fem::Vec3>& pts,
                        std::vector<std::array<int, 3>>& tris) {
  pts.clear();
  tris.clear();
  const int n = 2;
  auto grid = [&](const fem::Vec3& o, const fem::Vec3& u, const fem::Vec3& v) {
    const int base = static_cast<int>(pts.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) pts.push_back(o + u * (double(i) / n) + v * (double(j) / n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int p = base + j * (n + 1) + i;
        tris.push_back({p, p + 1, p + n + 2});
        tris.push_back({p, p + n + 2, p + n + 1});
      }
  };
  const fem::Vec3 X(a, 0, 0), Y(0, b, 0), Z(0, 0, c), O = fem::Vec3::Zero();
  grid(O, Y, X);  // z = 0, normal -z
  grid(Z, X, Y);  // z = c, normal +z
  grid(O, X, Z);  // y = 0, normal -y
  grid(Y, Z, X);  // y = b, normal +y
  grid(O, Z, Y);  // x = 0, normal -x
  grid(X, Y, Z);  // x = a, normal +x
  // Merge the duplicated edge points so that the surface is closed.
  std::vector<int> remap(pts.size());
  std::vector<fem::Vec3> unique;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int found = -1;
    for (std::size_t k = 0; k < unique.size() && found < 0; ++k)
      if ((unique[k] - pts[i]).norm() < 1e-12) found = static_cast<int>(k);
    if (found < 0) found = static_cast<int>(unique.size()), unique.push_back(pts[i]);
    remap[i] = found;
  }
  for (auto& t : tris)
    for (int& v : t) v = remap[v];
  pts = unique;
}

/// A closed, outward plate [-L/2, L/2] x [-W/2, W/2] x [0, t] with a through hole: an N-gon of radius d/2
/// with corners at angles 2πi/N about the z axis. Each corner i is joined by K quads to the i-th of N
/// points evenly spaced along the outer rectangle from (L/2, 0), at (k / K)^2 of the way (finer near the
/// hole): N must make the rectangle's corners
/// among them (e.g. N = 8 for a square, N = 16 for L = 3 W). wall: the hole wall's triangle indices.
struct HolePlate {
  std::vector<fem::Vec3> points;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> wall;
};
inline HolePlate plate_with_hole(double L, double W, double t, double d, int N, int K) {
  HolePlate plate;
  const double perimeter = 2 * (L + W);
  auto outer =
      [&](int i) {  // the point a fraction i / N along the rectangle, from (L/2, 0) counter-clockwise
        double s = perimeter * i / N;
        const double legs[5] = {W / 2, L, W, L, W / 2};
        const fem::Vec3 dirs[5] = {{0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 0, 0}, {0, 1, 0}};
        fem::Vec3 p(L / 2, 0, 0);
        for (int leg = 0; leg < 5; ++leg) {
          const double step = std::min(s, legs[leg]);
          p += step * dirs[leg];
          s -= step;
        }
        return p;
      };
  auto index = [&](int i, int k, int layer) { return ((i % N) * (K + 1) + k) * 2 + layer; };
  for (int i = 0; i < N; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / N;
    const fem::Vec3 hole(0.5 * d * std::cos(a), 0.5 * d * std::sin(a), 0), rim = outer(i);
    for (int k = 0; k <= K; ++k)
      for (int layer = 0; layer < 2; ++layer)
        plate.points.push_back(hole + (rim - hole) * std::pow(double(k) / K, 2) + fem::Vec3(0, 0, layer * t));
  }
  auto& tris = plate.triangles;
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < K; ++k) {
      const int A = index(i, k, 1), B = index(i + 1, k, 1), C = index(i + 1, k + 1, 1),
                D = index(i, k + 1, 1);
      tris.push_back({A, D, C}), tris.push_back({A, C, B});  // top, +z
      const int a = index(i, k, 0), b = index(i + 1, k, 0), c = index(i + 1, k + 1, 0),
                e = index(i, k + 1, 0);
      tris.push_back({a, c, e}), tris.push_back({a, b, c});  // bottom, -z
    }
    const int a0 = index(i, 0, 0), b0 = index(i + 1, 0, 0), a1 = index(i, 0, 1), b1 = index(i + 1, 0, 1);
    plate.wall.push_back(static_cast<int>(tris.size()));
    tris.push_back({a0, a1, b1});
    plate.wall.push_back(static_cast<int>(tris.size()));
    tris.push_back({a0, b1, b0});  // hole wall, normal toward the axis
    const int c0 = index(i, K, 0), d0 = index(i + 1, K, 0), c1 = index(i, K, 1), d1 = index(i + 1, K, 1);
    tris.push_back({c0, d0, d1}), tris.push_back({c0, d1, c1});  // outer wall
  }
  return plate;
}

}  // namespace orthocast::test
