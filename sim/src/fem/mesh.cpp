#include "papercraft/sim/fem/mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"

namespace papercraft::sim::fem {

double triangle_shape_ratio(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  const double two_area = (b - a).cross(c - a).norm();
  const double longest =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest > 0.0 ? two_area / longest : 0.0;
}

void TriangleMesh::validate(const std::string& where, double min_shape_ratio) const {
  const int nv = static_cast<int>(vertices.size());
  if (triangles.empty()) throw InputError(where, "mesh has no triangles");
  for (int v = 0; v < nv; ++v)
    if (!vertices[static_cast<size_t>(v)].allFinite())
      throw InputError(where, "vertex " + std::to_string(v) + " has a non-finite coordinate");
  std::vector<char> used(static_cast<size_t>(nv), 0);
  for (size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    const std::string name = "triangle " + std::to_string(t) + " (vertices " +
                             std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
                             std::to_string(tri[2]) + ")";
    for (int v : tri)
      if (v < 0 || v >= nv)
        throw InputError(where,
                         name + ": vertex index out of range [0, " + std::to_string(nv) + ")");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InputError(where, name + " is degenerate: a vertex is repeated");
    const double q = triangle_shape_ratio(vertices[static_cast<size_t>(tri[0])],
                                          vertices[static_cast<size_t>(tri[1])],
                                          vertices[static_cast<size_t>(tri[2])]);
    if (!(q >= min_shape_ratio))
      throw InputError(where, name + " is degenerate: shape ratio 2·area/(longest edge)² = " +
                                  format_double(q) + " below " + format_double(min_shape_ratio));
    for (int v : tri) used[static_cast<size_t>(v)] = 1;
  }
  for (int v = 0; v < nv; ++v)
    if (!used[static_cast<size_t>(v)])
      throw InputError(where, "vertex " + std::to_string(v) + " belongs to no triangle");
}

TriangleMesh unit_square_grid(int nx, int ny, GridDiagonal diagonal) {
  if (nx < 1 || ny < 1)
    throw InputError("unit_square_grid", "needs at least one cell in each direction, got " +
                                             std::to_string(nx) + " x " + std::to_string(ny));
  TriangleMesh m;
  m.vertices.reserve(static_cast<size_t>((nx + 1) * (ny + 1)));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.vertices.emplace_back(static_cast<double>(i) / nx, static_cast<double>(j) / ny, 0.0);
  m.triangles.reserve(static_cast<size_t>(2 * nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = grid_vertex(nx, i, j), b = grid_vertex(nx, i + 1, j);
      const int c = grid_vertex(nx, i + 1, j + 1), d = grid_vertex(nx, i, j + 1);
      const bool flip = diagonal == GridDiagonal::Alternating && ((i + j) % 2 == 1);
      if (!flip) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  return m;
}

}  // namespace papercraft::sim::fem
