#pragma once
// Plain triangle meshes: what the shell model takes (sim takes plain meshes and boundary
// conditions, never model/ components: docs/architecture.md, "Modules"). Units: metres.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace papercraft::sim::fem {

/// A triangulated surface: vertex positions and triangles as vertex indices. Triangles of one
/// mesh may be oriented either way (the shell element does not care); every vertex must belong to
/// some triangle.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;

  /// Throws InputError (prefixed by `where`) for an index out of range, a non-finite coordinate,
  /// an unused vertex, or a degenerate triangle: one with a repeated vertex or with
  /// a shape ratio 2·area / (longest edge)² below `min_shape_ratio` (triangle_shape_ratio():
  /// √3/2 for an equilateral triangle). The message names the triangle and its vertices.
  void validate(const std::string& where, double min_shape_ratio = 1e-6) const;
};

/// 2·area / (longest edge)²: √3/2 ≈ 0.866 for an equilateral triangle, 0 for a degenerate one.
double triangle_shape_ratio(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c);

/// How the cells of a structured grid are split into two triangles.
enum class GridDiagonal {
  Right,        ///< every cell along the same diagonal (0,0)-(1,1)
  Alternating,  ///< diagonals alternate from cell to cell (a "union-jack"-free criss-cross)
};

/// Structured triangulation of [0, 1]² with nx × ny cells (vertex (i, j) at (i/nx, j/ny, 0),
/// index j·(nx+1) + i). Callers map the coordinates onto their geometry (plates, cylinders,
/// twisted strips). Throws InputError for nx or ny < 1.
TriangleMesh unit_square_grid(int nx, int ny, GridDiagonal diagonal = GridDiagonal::Alternating);

/// Vertex index of grid point (i, j) in unit_square_grid(nx, ny).
inline int grid_vertex(int nx, int i, int j) { return j * (nx + 1) + i; }

}  // namespace papercraft::sim::fem
