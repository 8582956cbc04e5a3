#include "fem/round_holes.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace orthocast::fem {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// 1 on the wall, 0 at x = 1, flat at both ends (smoothstep); |w'| <= 1.5.
double falloff_weight(double x) {
  if (x <= 0) return 1.0;
  if (x >= 1) return 0.0;
  return 1.0 - x * x * (3.0 - 2.0 * x);
}

}  // namespace

// The radius at which the ray at `phi` crosses the polygon.
double HoleRounding::Rim::chord_radius(double phi) const {
  const std::size_t n = angle.size();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(angle.begin(), angle.end(), phi) - angle.begin());
  double a0, a1;
  std::size_t j;
  if (i == 0 || i == n) {  // between the last corner and the first, across ±π
    i = n - 1, j = 0;
    a0 = angle[i], a1 = angle[0] + 2 * kPi;
    if (phi < angle[0]) phi += 2 * kPi;
  } else {
    --i, j = i + 1;
    a0 = angle[i], a1 = angle[j];
  }
  const double px = radius[i] * std::cos(a0), py = radius[i] * std::sin(a0);
  const double dx = radius[j] * std::cos(a1) - px, dy = radius[j] * std::sin(a1) - py;
  const double denom = cross2(std::cos(phi), std::sin(phi), dx, dy);
  return std::abs(denom) < 1e-300 ? radius[i] : cross2(px, py, dx, dy) / denom;
}

double HoleRounding::Rim::longest_side() const {
  double longest = 0;
  for (std::size_t i = 0; i < angle.size(); ++i) {
    const std::size_t j = (i + 1) % angle.size();
    longest = std::max(longest, std::hypot(radius[j] * std::cos(angle[j]) - radius[i] * std::cos(angle[i]),
                                           radius[j] * std::sin(angle[j]) - radius[i] * std::sin(angle[i])));
  }
  return longest;
}

std::optional<HoleRounding::Rim> HoleRounding::rim_through(std::vector<std::pair<double, double>> corners,
                                                           double height) {
  std::sort(corners.begin(), corners.end());
  const std::size_t n = corners.size();
  double widest_turn = n > 0 ? corners[0].first + 2 * kPi - corners[n - 1].first : 2 * kPi;
  for (std::size_t i = 1; i < n; ++i) widest_turn = std::max(widest_turn, corners[i].first - corners[i - 1].first);
  if (n < 3 || widest_turn >= kPi ||
      !std::all_of(corners.begin(), corners.end(), [](const auto& c) { return c.second > 1e-9; }))
    return std::nullopt;
  Rim r;
  r.height = height;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && corners[i].first - r.angle.back() < 1e-12) continue;  // one corner per angle
    r.angle.push_back(corners[i].first);
    r.radius.push_back(corners[i].second);
  }
  return r;
}

HoleRounding::HoleRounding(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                           const std::vector<RoundHole>& holes)
    : hole_of_wall_triangle_(triangles.size(), -1) {
  for (std::size_t k = 0; k < holes.size(); ++k) {
    const std::string name = "round hole " + std::to_string(k);  // for errors
    Hole hole;
    hole.centre = holes[k].centre;
    if (!(holes[k].axis.norm() > 0)) throw std::invalid_argument(name + ": its axis has zero length");
    hole.axis = holes[k].axis.normalized();
    if (!(holes[k].radius_mm > 0) || !std::isfinite(holes[k].radius_mm))
      throw std::invalid_argument(name + ": its radius must be > 0 mm");
    hole.radius = holes[k].radius_mm;
    hole.e1 = hole.axis.unitOrthogonal();
    hole.e2 = hole.axis.cross(hole.e1);
    std::set<int> corners;
    for (int t : select_required(points, triangles, holes[k].wall, "round hole wall")) {
      corners.insert(triangles[t].begin(), triangles[t].end());
      if (hole_of_wall_triangle_[t] < 0) hole_of_wall_triangle_[t] = static_cast<int>(k);
    }
    double lo = INFINITY, hi = -INFINITY;
    for (int v : corners) {
      const double h = (points[v] - hole.centre).dot(hole.axis);
      lo = std::min(lo, h), hi = std::max(hi, h);
    }
    std::array<std::vector<std::pair<double, double>>, 2> polar;  // (angle, radius) per rim
    std::array<double, 2> height_sum{0, 0};
    for (int v : corners) {
      const Vec3 d = points[v] - hole.centre;
      const double h = d.dot(hole.axis);
      const int rim = h < 0.5 * (lo + hi) ? 0 : 1;
      const Vec3 q = d - h * hole.axis;
      polar[rim].emplace_back(std::atan2(q.dot(hole.e2), q.dot(hole.e1)), q.norm());
      height_sum[rim] += h;
    }
    double longest_side = 0;
    bool ring = true;
    for (int rim = 0; rim < 2 && ring; ++rim) {
      const double height = polar[rim].empty() ? 0 : height_sum[rim] / static_cast<double>(polar[rim].size());
      std::optional<Rim> r = rim_through(std::move(polar[rim]), height);
      ring = r.has_value();
      if (!ring) break;  // no polygon round the axis to map from: left faceted
      for (double rho : r->radius) hole.max_radius = std::max(hole.max_radius, rho);
      longest_side = std::max(longest_side, r->longest_side());
      hole.rims[rim] = std::move(*r);
    }
    hole.falloff_mm = ring ? longest_side : 0;
    holes_.push_back(std::move(hole));
  }
  for (Hole& hole : holes_) hole.max_radius = std::max(hole.max_radius, hole.radius);
  // Keep each hole's fall-off zone clear of its neighbours' so that every point moves for one hole at most.
  for (std::size_t k = 0; k < holes_.size(); ++k)
    for (std::size_t j = 0; j < holes_.size(); ++j) {
      if (j == k) continue;
      const double clearance =
          (holes_[k].centre - holes_[j].centre).norm() - holes_[k].max_radius - holes_[j].max_radius;
      holes_[k].falloff_mm = std::min(holes_[k].falloff_mm, 0.45 * std::max(clearance, 0.0));
    }
  for (Hole& hole : holes_) {
    double gap = 0;  // outward: largest at a corner or a side's middle
    for (const Rim& r : hole.rims)
      for (std::size_t i = 0; i < r.angle.size(); ++i) {
        double mid = 0.5 * (r.angle[i] + (i + 1 < r.angle.size() ? r.angle[i + 1] : r.angle[0] + 2 * kPi));
        if (mid >= kPi) mid -= 2 * kPi;
        gap = std::max({gap, hole.radius - r.chord_radius(mid), hole.radius - r.radius[i]});
      }
    if (!(1.5 * gap < hole.falloff_mm)) {  // no room for a one-to-one map: the hole stays faceted
      hole.falloff_mm = 0;
      ++skipped_;
      continue;
    }
    double inward = 0;
    for (const Rim& r : hole.rims)
      for (double rho : r.radius) inward = std::max(inward, rho - hole.radius);
    max_gap_mm_ = std::max({max_gap_mm_, gap, inward});
  }
}

Vec3 HoleRounding::operator()(const Vec3& p) const { return map(p, nullptr); }

void HoleRounding::leave_faceted(int k) {
  if (holes_[k].falloff_mm <= 0) return;
  holes_[k].falloff_mm = 0;
  ++skipped_;
}

void HoleRounding::apply(std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                         const std::vector<int>& source) {
  std::vector<int> on_wall(points.size(), -1);  // the hole whose wall a point lies on
  if (!source.empty())
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      if (const int k = hole_of_wall_triangle_[source[t]]; k >= 0)
        for (int v : triangles[t]) on_wall[v] = k;
    }
  for (;;) {
    std::vector<Vec3> moved(points.size());
    std::vector<int> mover(points.size(), -1);
    for (std::size_t v = 0; v < points.size(); ++v) {
      const int k = on_wall[v];
      if (k >= 0 && holes_[k].falloff_mm > 0) {
        const Hole& hole = holes_[k];
        const Vec3 d = points[v] - hole.centre;
        const Vec3 along = d.dot(hole.axis) * hole.axis, q = d - along;
        if (q.norm() > 1e-12) {
          moved[v] = hole.centre + along + hole.radius / q.norm() * q;
          mover[v] = k;
          continue;
        }
      }
      moved[v] = map(points[v], &mover[v]);
    }
    std::set<int> folding;
    for (const auto& t : triangles) {
      const Vec3 before = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
      const Vec3 after = (moved[t[1]] - moved[t[0]]).cross(moved[t[2]] - moved[t[0]]);
      if (after.dot(before) > 0.5 * after.norm() * before.norm()) continue;  // turned by less than 60°
      for (int v : t)
        if (mover[v] >= 0) folding.insert(mover[v]);
    }
    if (folding.empty()) {
      points.swap(moved);
      return;
    }
    for (int k : folding) leave_faceted(k);
  }
}

Vec3 HoleRounding::map(const Vec3& p, int* mover) const {
  if (mover) *mover = -1;
  for (std::size_t k = 0; k < holes_.size(); ++k) {
    const Hole& hole = holes_[k];
    if (hole.falloff_mm <= 0) continue;
    const Vec3 d = p - hole.centre;
    const double reach =
        hole.max_radius + 2 * hole.falloff_mm + std::abs(hole.rims[1].height - hole.rims[0].height);
    if (d.squaredNorm() > reach * reach) continue;
    const double h = d.dot(hole.axis);
    const Rim &lower = hole.rims[0], &upper = hole.rims[1];
    if (h < lower.height - hole.falloff_mm || h > upper.height + hole.falloff_mm) continue;
    const Vec3 q = d - h * hole.axis;
    const double rho = q.norm();
    if (rho < 1e-12) continue;
    const double phi = std::atan2(q.dot(hole.e2), q.dot(hole.e1));
    const double s = std::clamp((h - lower.height) / (upper.height - lower.height), 0.0, 1.0);
    auto wall_at = [&](double angle) {
      return (1 - s) * lower.chord_radius(angle) + s * upper.chord_radius(angle);
    };
    const double wall = wall_at(phi);
    const double x = (rho - wall) / hole.falloff_mm;
    if (x >= 1) continue;
    // The gap kinks along each corner's ray (the faceted wall's own kink); off the wall it is averaged over
    // an arc as long as twice the distance from the wall, which rounds the kink off (a mesh finer than the
    // move would fold across it) and still moves the wall itself exactly onto the cylinder.
    const double half_window = std::max(rho - wall, 0.0) / rho;
    double gap = 0;
    constexpr int kSamples = 8;
    for (int i = 0; i <= kSamples; ++i) {
      double angle = phi + half_window * (2.0 * i / kSamples - 1);
      if (angle >= kPi) angle -= 2 * kPi;
      if (angle < -kPi) angle += 2 * kPi;
      gap += (i == 0 || i == kSamples ? 0.5 : 1.0) * (hole.radius - wall_at(angle)) / kSamples;
    }
    if (mover) *mover = static_cast<int>(k);
    return p + gap * falloff_weight(x) / rho * q;
  }
  return p;
}

}  // namespace orthocast::fem
