#pragma once
// Small geometric helpers shared by the kernel's sources (internal header).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "papercraft/common/format.hpp"

namespace papercraft::model::geom {

/// A point in messages: "(x, y, z)", each coordinate with 6 significant digits
/// (format_significant, as an std::ostream with precision(6) prints it).
inline std::string point_text(const Eigen::Vector3d& p) {
  return "(" + format_significant(p.x(), 6) + ", " + format_significant(p.y(), 6) + ", " +
         format_significant(p.z(), 6) + ")";
}
/// A material point in messages: "(u, v)".
inline std::string point_text(const Eigen::Vector2d& p) {
  return "(" + format_significant(p.x(), 6) + ", " + format_significant(p.y(), 6) + ")";
}
/// A point given as 3D that may be a material point: "(u, v)" when `material`.
inline std::string point_text(const Eigen::Vector3d& p, bool material) {
  return material ? point_text(Eigen::Vector2d(p.x(), p.y())) : point_text(p);
}

inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Signed area of a polygon (> 0 counter-clockwise).
inline double signed_area(const std::vector<Eigen::Vector2d>& p) {
  // Relative to the first vertex: the plain shoelace sum cancels terms of size |p|^2 and loses
  // all accuracy for small faces far from the origin.
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) twice += cross2(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * twice;
}

/// Vector area of a 3D polygon (Newell): its length is the area, its direction the normal.
inline Eigen::Vector3d vector_area(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  // Relative to the first vertex for accuracy far from the origin.
  for (std::size_t i = 1; i + 1 < p.size(); ++i) sum += (p[i] - p[0]).cross(p[i + 1] - p[0]);
  return 0.5 * sum;
}

/// Smallest width of a convex polygon: the minimum over edges of the farthest vertex from the
/// edge's line (the minimum-width direction of a convex polygon is normal to one of its edges).
inline double convex_width(const std::vector<Eigen::Vector2d>& p) {
  double width = INFINITY;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p[i], b = p[(i + 1) % n];
    const double len = (b - a).norm();
    if (len == 0.0) continue;
    double far = 0.0;
    for (std::size_t j = 0; j < n; ++j) far = std::max(far, std::abs(cross2(b - a, p[j] - a)) / len);
    width = std::min(width, far);
  }
  return width;
}

/// True if the polygon turns left (or goes straight, within `tolerance` as a distance) at every
/// vertex.
inline bool is_convex_ccw(const std::vector<Eigen::Vector2d>& p, double tolerance) {
  const std::size_t n = p.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
    const double len = (c - a).norm();
    if (len == 0.0) return false;
    // A convex counter-clockwise polygon has every vertex right of its neighbours' chord; a
    // vertex left of it by more than `tolerance` is reflex.
    if (cross2(c - a, b - a) / len > tolerance) return false;
  }
  return true;
}

/// Point in a convex counter-clockwise polygon, with `tolerance` as a distance outside allowed.
inline bool convex_contains(const std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& q,
                            double tolerance) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p[i], b = p[(i + 1) % n];
    const double len = (b - a).norm();
    if (len == 0.0) continue;
    if (cross2(b - a, q - a) / len < -tolerance) return false;
  }
  return true;
}

template <class Vec>
double segment_distance(const Vec& a, const Vec& b, const Vec& q) {
  const Vec ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (q - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - q).norm();
}

/// Distance from q to the infinite line through a with unit direction d.
inline double line_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                            const Eigen::Vector3d& q) {
  const Eigen::Vector3d r = q - a;
  return (r - r.dot(d) * d).norm();
}

}  // namespace papercraft::model::geom
