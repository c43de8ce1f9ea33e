#pragma once
// Meshing polygon surfaces into triangles with a size bound (CGAL's 2D constrained Delaunay
// mesher, one planar face at a time). docs/fem.md §5.
//
// Input is plain data (sim never sees model/ components: docs/architecture.md, "Modules"): 3D
// vertices and faces as convex planar polygons over shared vertex ids, as a component's faces are.
// Every polygon edge is subdivided once into equal segments no longer than the size bound, and
// both faces that share it use that same subdivision, so the mesh is conforming across folds and
// creases. A vertex of one face lying inside an edge of another (a T-junction) splits that edge,
// so it is conforming there too. Optional interior points and segments (e.g. where a support's top
// outline or a point load sits) become mesh nodes and edges.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "papercraft/sim/fem/mesh.hpp"

namespace papercraft::sim::fem {

struct PolygonSurface {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<int>> faces;  ///< convex planar polygons, either orientation
  /// The caller's id of each face (for messages and for triangle_face_id); empty = 0, 1, 2, ...
  std::vector<long> face_ids;
  /// Vertices that must become nodes inside a face (not on an edge).
  std::vector<int> interior_points;
  /// Segments (vertex pairs) inside a face that must become mesh edges.
  std::vector<std::array<int, 2>> interior_segments;
};

struct MeshingOptions {
  /// Upper bound on every triangle's edge length (CGAL's size criterion), metres.
  double max_edge_length_m = 0.0;
  /// CGAL's shape bound B = sin² of the smallest angle allowed: 0.125, the largest for which
  /// CGAL guarantees termination, keeps every angle above 20.7° (away from sharper input corners).
  double shape_bound = 0.125;
  /// Planarity / collinearity tolerance relative to each face's diameter.
  double relative_tolerance = 1e-7;
  /// Refuse to produce more triangles than this (InputError): a typo in the size bound should
  /// not eat the machine.
  std::size_t max_triangles = 4'000'000;
  void validate() const;
};

struct SurfaceMesh {
  TriangleMesh mesh;
  /// Index of the input face each triangle lies in, and that face's id.
  std::vector<int> triangle_face;
  std::vector<long> triangle_face_id;
  /// Mesh node of each input vertex (−1 for vertices no face or constraint uses).
  std::vector<int> vertex_node;

  /// The nodes along input edge a → b (both input vertex ids), in order from a to b, including
  /// the end nodes; empty if no face has that edge. Edges split at T-junctions are followed
  /// through the splitting vertices.
  std::vector<int> edge_nodes(int a, int b) const;

  // Internal: subdivided edges, keyed by (min, max) vertex id, nodes from min to max.
  std::vector<std::array<int, 2>> edge_keys;
  std::vector<std::vector<int>> edge_chains;
};

/// Meshes the surface. Throws InputError naming the face (index and id) for a face that is not
/// planar, not convex, degenerate or has an index out of range, and naming the vertex for an
/// interior point or segment that lies in no face.
SurfaceMesh mesh_polygons(const PolygonSurface& surface, const MeshingOptions& options);

}  // namespace papercraft::sim::fem
