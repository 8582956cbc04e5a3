#include "fem/selectors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orthocast::fem {
namespace {

bool picks(const Selector& s, const Vec3& a, const Vec3& b, const Vec3& c) {
  switch (s.kind) {
    case Selector::Kind::plane: {
      const Vec3 n = s.direction.normalized();
      for (const Vec3* p : {&a, &b, &c})
        if (std::abs(n.dot(*p - s.point)) > s.tolerance_mm) return false;
      return true;
    }
    case Selector::Kind::cylinder: {
      const Vec3 axis = s.direction.normalized();
      for (const Vec3* p : {&a, &b, &c}) {
        const Vec3 d = *p - s.point;
        if (std::abs((d - d.dot(axis) * axis).norm() - s.radius_mm) > s.tolerance_mm) return false;
      }
      return true;
    }
    case Selector::Kind::sphere:
      return ((a + b + c) / 3.0 - s.point).norm() <= s.radius_mm;
    case Selector::Kind::box: {
      const Vec3 m = (a + b + c) / 3.0;
      return (m.array() >= s.box_min.array()).all() && (m.array() <= s.box_max.array()).all();
    }
    default:
      return false;
  }
}

}  // namespace

Selector triangle_selector(std::vector<int> triangles, std::string label) {
  Selector s;
  s.kind = Selector::Kind::triangles;
  s.triangles = std::move(triangles);
  s.label = std::move(label);
  return s;
}

std::vector<int> select_triangles(const std::vector<Vec3>& points,
                                  const std::vector<std::array<int, 3>>& triangles, const Selector& s) {
  std::vector<int> out;
  if (s.kind == Selector::Kind::triangles) {
    for (int t : s.triangles) {
      if (t < 0 || static_cast<std::size_t>(t) >= triangles.size())
        throw std::invalid_argument("selector " + s.label + " names triangle " + std::to_string(t) +
                                    " but the solid has " + std::to_string(triangles.size()));
      out.push_back(t);
    }
  } else if (s.kind == Selector::Kind::any) {
    for (const Selector& sub : s.any) {
      const auto part = select_triangles(points, triangles, sub);
      out.insert(out.end(), part.begin(), part.end());
    }
  } else {
    for (std::size_t t = 0; t < triangles.size(); ++t)
      if (picks(s, points[triangles[t][0]], points[triangles[t][1]], points[triangles[t][2]]))
        out.push_back(static_cast<int>(t));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<int> select_required(const std::vector<Vec3>& points,
                                 const std::vector<std::array<int, 3>>& triangles, const Selector& s,
                                 const char* role) {
  std::vector<int> picked = select_triangles(points, triangles, s);
  if (picked.empty())
    throw std::invalid_argument(
        std::string("the ") + role + " selector " + (s.label.empty() ? "" : "'" + s.label + "' ") +
        "selects no triangle of the solid; check its position, size and tolerance_mm");
  return picked;
}

}  // namespace orthocast::fem
