// CGAL's AABB tree (closest points on the reference's triangles), kd tree (nearest scan points)
// and Polygon_mesh_processing's one-sided Hausdorff distances, behind scan/src/closest.hpp.

#include "closest.hpp"

#include <Eigen/Geometry>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace papercraft::scan::detail {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using Mesh = CGAL::Surface_mesh<Point>;
using KnnTraits = CGAL::Search_traits_3<Kernel>;
using Knn = CGAL::Orthogonal_k_neighbor_search<KnnTraits>;

Point to_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d to_eigen(const Point& p) { return {p.x(), p.y(), p.z()}; }

/// Every triangle with vertices of its own: a valid Surface_mesh whatever the soup.
Mesh soup_mesh(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles) {
  Mesh mesh;
  for (const auto& t : triangles) {
    const auto a = mesh.add_vertex(to_point(vertices[static_cast<std::size_t>(t[0])]));
    const auto b = mesh.add_vertex(to_point(vertices[static_cast<std::size_t>(t[1])]));
    const auto c = mesh.add_vertex(to_point(vertices[static_cast<std::size_t>(t[2])]));
    mesh.add_face(a, b, c);
  }
  return mesh;
}

}  // namespace

void parallel_ranges(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t)>& fn) {
  std::size_t count = threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  count = std::max<std::size_t>(1, std::min(count, n / 1024 + 1));
  if (count == 1) {
    fn(0, n);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(count);
  for (std::size_t k = 0; k < count; ++k) {
    pool.emplace_back([&, k] {
      try {
        fn(n * k / count, n * (k + 1) / count);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
  }
  for (auto& t : pool) t.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

struct ClosestTriangles::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
};

ClosestTriangles::ClosestTriangles(const std::vector<Eigen::Vector3d>& vertices,
                                   const std::vector<std::array<int, 3>>& triangles)
    : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(triangles.size());
  normals_.reserve(triangles.size());
  for (const auto& t : triangles) {
    const Eigen::Vector3d& a = vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = vertices[static_cast<std::size_t>(t[2])];
    impl_->triangles.emplace_back(to_point(a), to_point(b), to_point(c));
    normals_.push_back((b - a).cross(c - a).normalized());
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  // The tree and its search structure are built lazily: one query here, so that the queries
  // from several threads only read.
  if (!impl_->triangles.empty()) (void)closest(vertices.empty() ? Eigen::Vector3d::Zero() : vertices.front());
}

ClosestTriangles::~ClosestTriangles() = default;

Hit ClosestTriangles::closest(const Eigen::Vector3d& p) const {
  const Point q = to_point(p);
  const auto [point, id] = impl_->tree.closest_point_and_primitive(q);
  Hit hit;
  hit.point = to_eigen(point);
  hit.triangle = static_cast<int>(id - impl_->triangles.cbegin());
  hit.distance = (hit.point - p).norm();
  return hit;
}

std::vector<Hit> ClosestTriangles::closest_all(const std::vector<Eigen::Vector3d>& points, int threads,
                                               const std::function<void(std::size_t)>& done) const {
  std::vector<Hit> hits(points.size());
  parallel_ranges(points.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      hits[i] = closest(points[i]);
      if (done && begin == 0 && (i & 0xFFFF) == 0) done(i * points.size() / end);
    }
  });
  return hits;
}

struct NearestPoints::Impl {
  Knn::Tree tree;
};

NearestPoints::NearestPoints(const std::vector<Eigen::Vector3d>& points) : impl_(std::make_unique<Impl>()) {
  std::vector<Point> p;
  p.reserve(points.size());
  for (const auto& v : points) p.push_back(to_point(v));
  impl_->tree.insert(p.begin(), p.end());
  impl_->tree.build();
}

NearestPoints::~NearestPoints() = default;

std::vector<double> NearestPoints::distances(const std::vector<Eigen::Vector3d>& queries, int threads) const {
  std::vector<double> out(queries.size(), 0.0);
  parallel_ranges(queries.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Knn search(impl_->tree, to_point(queries[i]), 1);
      out[i] = std::sqrt(search.begin()->second);
    }
  });
  return out;
}

double pmp_max_distance_to_triangles(const std::vector<Eigen::Vector3d>& points,
                                     const std::vector<Eigen::Vector3d>& vertices,
                                     const std::vector<std::array<int, 3>>& triangles) {
  const Mesh mesh = soup_mesh(vertices, triangles);
  std::vector<Point> p;
  p.reserve(points.size());
  for (const auto& v : points) p.push_back(to_point(v));
  return CGAL::Polygon_mesh_processing::max_distance_to_triangle_mesh<CGAL::Sequential_tag>(p, mesh);
}

double pmp_max_distance_to_point_set(const std::vector<Eigen::Vector3d>& vertices,
                                     const std::vector<std::array<int, 3>>& triangles,
                                     const std::vector<Eigen::Vector3d>& points, double precision_m) {
  const Mesh mesh = soup_mesh(vertices, triangles);
  std::vector<Point> p;
  p.reserve(points.size());
  for (const auto& v : points) p.push_back(to_point(v));
  return CGAL::Polygon_mesh_processing::approximate_max_distance_to_point_set(mesh, p, precision_m);
}

}  // namespace papercraft::scan::detail
