#pragma once
// Closest points on triangles (CGAL's AABB tree) and nearest points of a point set (CGAL's kd
// tree), queried for many points on several threads; each point's answer is its own, so the
// results are the same for any thread count. Private to scan/ (CGAL stays in the .cpp).

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace papercraft::scan::detail {

/// Runs fn(begin, end) over [0, n) in contiguous chunks on `threads` threads (0: the machine's).
void parallel_ranges(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t)>& fn);

struct Hit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int triangle = -1;
  double distance = 0.0;
};

class ClosestTriangles {
 public:
  ClosestTriangles(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles);
  ~ClosestTriangles();
  ClosestTriangles(const ClosestTriangles&) = delete;
  ClosestTriangles& operator=(const ClosestTriangles&) = delete;
  Hit closest(const Eigen::Vector3d& p) const;
  /// Unit normal of a triangle (its winding's).
  const Eigen::Vector3d& normal(int triangle) const { return normals_[static_cast<std::size_t>(triangle)]; }
  /// closest() of every point; `done(k)` (may be empty) is called from the first chunk's thread
  /// with its progress, for a progress line.
  std::vector<Hit> closest_all(const std::vector<Eigen::Vector3d>& points, int threads,
                               const std::function<void(std::size_t)>& done = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<Eigen::Vector3d> normals_;
};

class NearestPoints {
 public:
  explicit NearestPoints(const std::vector<Eigen::Vector3d>& points);
  ~NearestPoints();
  NearestPoints(const NearestPoints&) = delete;
  NearestPoints& operator=(const NearestPoints&) = delete;
  /// Distance from each query to its nearest point of the set.
  std::vector<double> distances(const std::vector<Eigen::Vector3d>& queries, int threads) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// max over `points` of the distance to the triangle mesh: CGAL
/// Polygon_mesh_processing::max_distance_to_triangle_mesh (exact per point, Sequential_tag).
double pmp_max_distance_to_triangles(const std::vector<Eigen::Vector3d>& points,
                                     const std::vector<Eigen::Vector3d>& vertices,
                                     const std::vector<std::array<int, 3>>& triangles);
/// The triangles' largest distance to a point set: CGAL
/// Polygon_mesh_processing::approximate_max_distance_to_point_set (the triangles refined until
/// the bound is within `precision_m`).
double pmp_max_distance_to_point_set(const std::vector<Eigen::Vector3d>& vertices,
                                     const std::vector<std::array<int, 3>>& triangles,
                                     const std::vector<Eigen::Vector3d>& points, double precision_m);

}  // namespace papercraft::scan::detail
