// Meshing polygon surfaces (CGAL constrained Delaunay per face): size and angle bounds,
// conformity across shared edges, folds and T-junctions, interior constraints, bad input, and
// mesh-convergence studies of shell solutions on these meshes.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "fem_test_util.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/sim/fem/meshing.hpp"

namespace papercraft::sim::fem {
namespace {

using test::printer_paper;
constexpr double kPi = 3.14159265358979323846;

MeshingOptions size(double h) {
  MeshingOptions o;
  o.max_edge_length_m = h;
  return o;
}

PolygonSurface square(double a) {
  PolygonSurface s;
  s.vertices = {{0, 0, 0}, {a, 0, 0}, {a, a, 0}, {0, a, 0}};
  s.faces = {{0, 1, 2, 3}};
  return s;
}

// An L-shaped fold: a horizontal a × b face and a vertical a × c flap hanging from its edge y = b.
PolygonSurface folded_sheet(double a, double b, double c) {
  PolygonSurface s;
  s.vertices = {{0, 0, c}, {a, 0, c}, {a, b, c}, {0, b, c}, {a, b, 0}, {0, b, 0}};
  s.faces = {{0, 1, 2, 3}, {3, 2, 4, 5}};
  s.face_ids = {10, 11};
  return s;
}

// Undirected mesh edge → number of triangles using it.
std::map<std::pair<int, int>, int> edge_use(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> use;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) {
      const int a = t[static_cast<size_t>(i)], b = t[static_cast<size_t>((i + 1) % 3)];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  return use;
}

double min_angle_deg(const TriangleMesh& m) {
  double worst = 180;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& p = m.vertices[static_cast<size_t>(t[static_cast<size_t>(i)])];
      const Eigen::Vector3d& q =
          m.vertices[static_cast<size_t>(t[static_cast<size_t>((i + 1) % 3)])];
      const Eigen::Vector3d& r =
          m.vertices[static_cast<size_t>(t[static_cast<size_t>((i + 2) % 3)])];
      worst =
          std::min(worst, std::acos((q - p).normalized().dot((r - p).normalized())) * 180 / kPi);
    }
  return worst;
}

double max_edge(const TriangleMesh& m) {
  double longest = 0;
  for (const auto& [e, n] : edge_use(m))
    longest = std::max(longest, (m.vertices[static_cast<size_t>(e.first)] -
                                 m.vertices[static_cast<size_t>(e.second)])
                                    .norm());
  return longest;
}

double area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles)
    a += 0.5 *
         (m.vertices[static_cast<size_t>(t[1])] - m.vertices[static_cast<size_t>(t[0])])
             .cross(m.vertices[static_cast<size_t>(t[2])] - m.vertices[static_cast<size_t>(t[0])])
             .norm();
  return a;
}

TEST(FemMeshing, SquareMeetsSizeAndAngleBounds) {
  const SurfaceMesh m = mesh_polygons(square(0.2), size(0.02));
  EXPECT_LE(max_edge(m.mesh), 0.02 * (1 + 1e-9));
  EXPECT_GE(min_angle_deg(m.mesh), 20.0);
  EXPECT_NEAR(area(m.mesh), 0.04, 1e-14);
  // Each side holds its uniform subdivision into ceil(0.2 / 0.02) = 10 pieces, plus whatever
  // points the Delaunay refinement added to keep the boundary conforming, in order along it.
  const std::vector<int> side = m.edge_nodes(0, 1);
  ASSERT_GE(side.size(), 11u);
  EXPECT_EQ(side.front(), m.vertex_node[0]);
  EXPECT_EQ(side.back(), m.vertex_node[1]);
  int uniform = 0;
  for (size_t i = 0; i < side.size(); ++i) {
    const Eigen::Vector3d& p = m.mesh.vertices[static_cast<size_t>(side[i])];
    EXPECT_EQ(p.y(), 0.0);
    if (i > 0) {
      EXPECT_GT(p.x(), m.mesh.vertices[static_cast<size_t>(side[i - 1])].x());
    }
    const double k = p.x() / 0.02;
    uniform += std::abs(k - std::round(k)) < 1e-9;
  }
  EXPECT_EQ(uniform, 11);
  EXPECT_EQ(m.edge_nodes(1, 0).front(), m.vertex_node[1]);  // reversed on request
  // Manifold: boundary mesh edges are used once (exactly the sides' pieces), the others twice.
  size_t boundary = 0, sides = 0;
  for (const auto& [e, n] : edge_use(m.mesh)) {
    EXPECT_TRUE(n == 1 || n == 2);
    boundary += n == 1;
  }
  for (const auto& [u, v] : {std::pair{0, 1}, {1, 2}, {2, 3}, {3, 0}})
    sides += m.edge_nodes(u, v).size() - 1;
  EXPECT_EQ(boundary, sides);
  // Triangles face the polygon's way (+z here).
  for (const auto& t : m.mesh.triangles) {
    const Eigen::Vector3d n =
        (m.mesh.vertices[static_cast<size_t>(t[1])] - m.mesh.vertices[static_cast<size_t>(t[0])])
            .cross(m.mesh.vertices[static_cast<size_t>(t[2])] -
                   m.mesh.vertices[static_cast<size_t>(t[0])]);
    EXPECT_GT(n.z(), 0);
  }
}

TEST(FemMeshing, Deterministic) {
  const SurfaceMesh a = mesh_polygons(folded_sheet(0.1, 0.08, 0.05), size(0.007));
  const SurfaceMesh b = mesh_polygons(folded_sheet(0.1, 0.08, 0.05), size(0.007));
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  for (size_t i = 0; i < a.mesh.vertices.size(); ++i)
    EXPECT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
}

// The fold line is shared: its mesh segments belong to one triangle of each face, so the mesh is
// conforming across the fold (no mesh edge is used once except on the outer boundary).
TEST(FemMeshing, FoldIsConforming) {
  const PolygonSurface s = folded_sheet(0.1, 0.08, 0.05);
  const SurfaceMesh m = mesh_polygons(s, size(0.01));
  const std::vector<int> fold = m.edge_nodes(3, 2);
  ASSERT_GE(fold.size(), 11u);
  const auto use = edge_use(m.mesh);
  for (size_t i = 0; i + 1 < fold.size(); ++i)
    EXPECT_EQ(use.at({std::min(fold[i], fold[i + 1]), std::max(fold[i], fold[i + 1])}), 2);
  size_t boundary_edges = 0, outer = 0;
  for (const auto& [e, n] : use) boundary_edges += n == 1;
  for (const auto& [u, v] : {std::pair{0, 1}, {1, 2}, {3, 0}, {2, 4}, {4, 5}, {5, 3}})
    outer += m.edge_nodes(u, v).size() - 1;
  EXPECT_EQ(boundary_edges, outer);
  EXPECT_LE(max_edge(m.mesh), 0.01 * (1 + 1e-9));
  EXPECT_GE(min_angle_deg(m.mesh), 20.0);
  EXPECT_NEAR(area(m.mesh), 0.1 * 0.08 + 0.1 * 0.05, 1e-14);
  ASSERT_EQ(m.triangle_face_id.size(), m.mesh.triangles.size());
  EXPECT_EQ(m.triangle_face_id.front(), 10);
  EXPECT_EQ(m.triangle_face_id.back(), 11);
}

// A vertex of two faces lies inside an edge of a third (a T-junction): that edge is split there,
// so the mesh still conforms.
TEST(FemMeshing, TJunctionSplitsTheLongEdge) {
  PolygonSurface s;
  s.vertices = {{0, 0, 0},  {2, 0, 0},  {2, 1, 0}, {0, 1, 0},
                {0, -1, 0}, {1, -1, 0}, {1, 0, 0}, {2, -1, 0}};
  s.faces = {{0, 1, 2, 3}, {4, 5, 6, 0}, {5, 7, 1, 6}};
  const SurfaceMesh m = mesh_polygons(s, size(0.3));
  size_t once = 0, outer = 0;
  for (const auto& [e, n] : edge_use(m.mesh)) once += n == 1;
  // Only the outer boundary of the 2 × 2 square is used once: no hanging node along y = 0.
  for (const auto& [u, v] : {std::pair{1, 2}, {2, 3}, {3, 0}, {0, 4}, {4, 5}, {5, 7}, {7, 1}})
    outer += m.edge_nodes(u, v).size() - 1;
  EXPECT_EQ(once, outer);
  const std::vector<int> long_edge = m.edge_nodes(0, 1);
  EXPECT_NE(std::find(long_edge.begin(), long_edge.end(), m.vertex_node[6]), long_edge.end());
  EXPECT_NEAR(area(m.mesh), 4.0, 1e-13);
}

TEST(FemMeshing, InteriorPointsAndSegmentsBecomeNodesAndEdges) {
  PolygonSurface s = square(0.1);
  s.vertices.push_back({0.05, 0.05, 0});  // 4: a point load
  s.vertices.push_back({0.02, 0.03, 0});  // 5, 6: a support's glued outline edge
  s.vertices.push_back({0.08, 0.03, 0});
  s.interior_points = {4};
  s.interior_segments = {{5, 6}};
  const SurfaceMesh m = mesh_polygons(s, size(0.01));
  ASSERT_GE(m.vertex_node[4], 0);
  EXPECT_EQ(m.mesh.vertices[static_cast<size_t>(m.vertex_node[4])], s.vertices[4]);
  const std::vector<int> seg = m.edge_nodes(5, 6);
  ASSERT_GE(seg.size(), 7u);
  EXPECT_EQ(seg.front(), m.vertex_node[5]);
  EXPECT_EQ(seg.back(), m.vertex_node[6]);
  const auto use = edge_use(m.mesh);
  for (size_t i = 0; i + 1 < seg.size(); ++i)
    EXPECT_EQ(use.at({std::min(seg[i], seg[i + 1]), std::max(seg[i], seg[i + 1])}), 2);
}

TEST(FemMeshing, BadInputIsNamed) {
  auto message = [](const PolygonSurface& s, const MeshingOptions& o) {
    try {
      mesh_polygons(s, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PolygonSurface warped = square(1.0);
  warped.vertices[2].z() = 0.01;
  EXPECT_NE(message(warped, size(0.1)).find("face 0 (id 0): is not planar"), std::string::npos);
  PolygonSurface dart;
  dart.vertices = {{0, 0, 0}, {2, 0, 0}, {1, 0.3, 0}, {1, 2, 0}};
  dart.faces = {{0, 1, 2, 3}};
  EXPECT_NE(message(dart, size(0.1)).find("is not convex at vertex 2"), std::string::npos);
  PolygonSurface sliver;
  sliver.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 1e-12, 0}};
  sliver.faces = {{0, 1, 2}};
  sliver.face_ids = {42};
  EXPECT_NE(message(sliver, size(0.1)).find("face 0 (id 42): is degenerate"), std::string::npos);
  PolygonSurface out_of_range = square(1.0);
  out_of_range.faces[0].push_back(9);
  EXPECT_NE(message(out_of_range, size(0.1)).find("vertex index 9 out of range"),
            std::string::npos);
  PolygonSurface outside = square(1.0);
  outside.vertices.push_back({2, 2, 0});
  outside.interior_points = {4};
  EXPECT_NE(message(outside, size(0.1)).find("vertex 4 lies strictly inside no face"),
            std::string::npos);
  EXPECT_NE(message(square(1.0), size(0.0)).find("max_edge_length_m must be positive"),
            std::string::npos);
  EXPECT_NE(message(square(1.0), size(1e-5)).find("more than max_triangles"), std::string::npos);
}

// Mesh convergence on unstructured CGAL meshes: the clamped square plate under uniform load
// (Timoshenko: 0.00126 q a⁴/D, three figures) converges as the size bound halves.
TEST(FemMeshing, ClampedPlateConvergesOnDelaunayMeshes) {
  const double a = 0.2;
  const ShellMaterial m = printer_paper();
  double previous_error = 1.0;
  for (double h : {a / 4, a / 8, a / 16, a / 32}) {
    PolygonSurface s = square(a);
    s.vertices.push_back({a / 2, a / 2, 0});
    s.interior_points = {4};
    const SurfaceMesh mesh = mesh_polygons(s, size(h));
    ShellModel model;
    const int p = model.add_part("plate", 1, mesh.mesh, m);
    std::vector<int> edge;
    for (const auto& [u, v] : {std::pair{0, 1}, {1, 2}, {2, 3}, {3, 0}})
      for (int node : mesh.edge_nodes(u, v)) edge.push_back(model.node(p, node));
    model.fix(edge, kAllDofs);
    model.add_surface_load(p, Eigen::Vector3d(0, 0, -1.0));
    const ShellStaticResult r = solve_linear_static(model);
    const double w =
        -r.displacements_m[static_cast<size_t>(model.node(p, mesh.vertex_node[4]))].z();
    // Exact value 0.0012653 (docs/references.md's 0.00126 is its three-figure rounding).
    const double error = std::abs(w / (0.0012653 * std::pow(a, 4) / m.bending_stiffness_n_m()) - 1);
    EXPECT_LT(error, previous_error) << "h = a/" << a / h;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.01);
}

// Self-convergence of a folded sheet (no closed-form solution): an L-shaped printer-paper fold
// clamped along the top face's far edge, under gravity. The flap's lowest point converges: the
// successive changes shrink by more than half per halving of the size bound.
TEST(FemMeshing, FoldedSheetSelfConverges) {
  std::vector<double> tip;
  for (double h : {0.02, 0.01, 0.005}) {
    const PolygonSurface s = folded_sheet(0.06, 0.05, 0.03);
    const SurfaceMesh mesh = mesh_polygons(s, size(h));
    ShellModel model;
    const int p = model.add_part("fold", 7, mesh.mesh, printer_paper());
    for (int node : mesh.edge_nodes(0, 1)) model.fix(model.node(p, node), kAllDofs);
    model.set_gravity(Eigen::Vector3d(0, 0, -9.80665));
    const ShellStaticResult r = solve_linear_static(model);
    tip.push_back(r.displacements_m[static_cast<size_t>(model.node(p, mesh.vertex_node[4]))].z());
  }
  EXPECT_LT(tip[0], 0.0);
  EXPECT_LT(std::abs(tip[2] - tip[1]), 0.5 * std::abs(tip[1] - tip[0]));
  EXPECT_LT(std::abs(tip[2] - tip[1]), 0.02 * std::abs(tip[2]));
}

}  // namespace
}  // namespace papercraft::sim::fem
