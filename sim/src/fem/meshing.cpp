// Polygon surfaces to conforming triangle meshes with CGAL's 2D constrained Delaunay mesher.
// The only CGAL translation unit of sim/ (heavy headers stay in .cpp files: docs/architecture.md,
// "Modules").

#include "papercraft/sim/fem/meshing.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"

namespace papercraft::sim::fem {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using Fb = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
using Mesher = CGAL::Delaunay_mesher_2<Cdt, Criteria>;
using Point2 = Kernel::Point_2;

constexpr double kPi = 3.14159265358979323846;

struct FacePlane {
  Eigen::Vector3d origin, u, v, normal;
  double diameter = 0.0;
  double area = 0.0;
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return {d.dot(u), d.dot(v)};
  }
  Eigen::Vector3d lift(double x, double y) const { return origin + x * u + y * v; }
};

std::string face_name(const PolygonSurface& s, size_t f) {
  const long id = s.face_ids.empty() ? static_cast<long>(f) : s.face_ids[f];
  return "face " + std::to_string(f) + " (id " + std::to_string(id) + ")";
}

FacePlane face_plane(const PolygonSurface& s, size_t f, double tol) {
  const std::vector<int>& poly = s.faces[f];
  const std::string name = face_name(s, f);
  FacePlane fp;
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = s.vertices[static_cast<size_t>(poly[i])];
    const Eigen::Vector3d& b = s.vertices[static_cast<size_t>(poly[(i + 1) % poly.size()])];
    c += a;
    n += a.cross(b);  // Newell's method
    for (int q : poly)
      fp.diameter = std::max(fp.diameter, (a - s.vertices[static_cast<size_t>(q)]).norm());
  }
  c /= static_cast<double>(poly.size());
  fp.area = 0.5 * n.norm();
  const double d = fp.diameter;
  if (!(d > 0.0) || fp.area <= (tol * d) * d)
    throw InputError(name, "is degenerate (area " + format_double(fp.area) + " m² for diameter " +
                               format_double(d) + " m)");
  fp.normal = n.normalized();
  for (int q : poly) {
    const double off = std::abs((s.vertices[static_cast<size_t>(q)] - c).dot(fp.normal));
    if (off > tol * d)
      throw InputError(name, "is not planar: vertex " + std::to_string(q) + " is " +
                                 format_double(off) + " m off the face's plane (tolerance " +
                                 format_double(tol * d) + " m)");
  }
  fp.origin = c;
  const Eigen::Vector3d e =
      s.vertices[static_cast<size_t>(poly[1])] - s.vertices[static_cast<size_t>(poly[0])];
  fp.u = (e - e.dot(fp.normal) * fp.normal).normalized();
  fp.v = fp.normal.cross(fp.u);
  // Convexity: every turn in the face's orientation is a left turn (collinear allowed), and the
  // turns add up to one full turn (no star polygons).
  double turning = 0.0;
  const size_t m = poly.size();
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d p0 = fp.project(s.vertices[static_cast<size_t>(poly[(i + m - 1) % m])]);
    const Eigen::Vector2d p1 = fp.project(s.vertices[static_cast<size_t>(poly[i])]);
    const Eigen::Vector2d p2 = fp.project(s.vertices[static_cast<size_t>(poly[(i + 1) % m])]);
    const Eigen::Vector2d a = p1 - p0, b = p2 - p1;
    if (a.norm() <= tol * d || b.norm() <= tol * d)
      throw InputError(name, "has a zero-length edge at vertex " + std::to_string(poly[i]));
    const double cross = a.x() * b.y() - a.y() * b.x();
    if (cross < -tol * a.norm() * b.norm())
      throw InputError(name, "is not convex at vertex " + std::to_string(poly[i]));
    turning += std::atan2(cross, a.dot(b));
  }
  if (std::abs(turning - 2 * kPi) > 1e-6)
    throw InputError(name, "is not a simple convex polygon (it winds " +
                               format_double(turning / (2 * kPi)) + " times)");
  return fp;
}

// Is p (2D, in the face's plane) strictly inside the convex face, by more than `margin`?
bool strictly_inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p,
                     double margin) {
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = b - a;
    const double dist = (e.x() * (p - a).y() - e.y() * (p - a).x()) / e.norm();
    if (dist <= margin) return false;
  }
  return true;
}

std::array<int, 2> key_of(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

// Input checks of mesh_polygons: indices in range, finite vertices, no repeated face vertex.
void check_surface_indices(const PolygonSurface& s) {
  const int nv = static_cast<int>(s.vertices.size());
  if (s.faces.empty()) throw InputError("polygon surface", "has no faces");
  if (!s.face_ids.empty() && s.face_ids.size() != s.faces.size())
    throw InputError("polygon surface", "face_ids must be empty or have one id per face");
  for (int v = 0; v < nv; ++v)
    if (!s.vertices[static_cast<size_t>(v)].allFinite())
      throw InputError("polygon surface", "vertex " + std::to_string(v) + " is not finite");
  auto check_vertex = [&](int v, const std::string& what) {
    if (v < 0 || v >= nv)
      throw InputError(what, "vertex index " + std::to_string(v) + " out of range [0, " +
                                 std::to_string(nv) + ")");
  };
  for (size_t f = 0; f < s.faces.size(); ++f) {
    if (s.faces[f].size() < 3) throw InputError(face_name(s, f), "has fewer than three vertices");
    for (int v : s.faces[f]) check_vertex(v, face_name(s, f));
    std::vector<int> sorted = s.faces[f];
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw InputError(face_name(s, f), "repeats a vertex");
  }
  for (int v : s.interior_points) check_vertex(v, "interior point");
  for (const auto& seg : s.interior_segments) {
    check_vertex(seg[0], "interior segment");
    check_vertex(seg[1], "interior segment");
    if (seg[0] == seg[1])
      throw InputError("interior segment", "has equal ends " + std::to_string(seg[0]));
  }
}

// A straight segment between two input vertices (an edge of a face after T-junction splits,
// or an interior segment), shared by every face that uses it. Its nodes: the uniform
// subdivision into pieces no longer than h, plus every point a face's mesher adds on it while
// refining (Steiner points), which all faces using the segment then insert too.
struct Segment {
  Eigen::Vector3d p0, p1;
  int n0 = -1, n1 = -1;
  std::vector<std::pair<double, int>> inner;  // (parameter along p0 → p1, node), sorted
  std::vector<int> faces;                     // faces using it
};

// The mesh of one face: local vertices (a known node, or a new interior point) and triangles.
struct FaceMesh {
  std::vector<int> node;               // per local vertex: mesh node, or −1 if new
  std::vector<Eigen::Vector2d> point;  // per local vertex, 2D
  std::vector<std::array<int, 3>> triangles;
};

// A point a face's mesher put on a constrained segment: (segment key, parameter along it).
using SteinerPoint = std::pair<std::array<int, 2>, double>;

// The state of one mesh_polygons call, built up step by step in the order the steps run (the
// order fixes the node numbering).
class PolygonMesher {
 public:
  PolygonMesher(const PolygonSurface& s, const MeshingOptions& options)
      : s_(s),
        options_(options),
        h_(options.max_edge_length_m),
        tol_(options.relative_tolerance),
        nv_(static_cast<int>(s.vertices.size())) {}

  SurfaceMesh run() {
    plan_faces();
    add_vertex_nodes();
    place_interior_constraints();
    split_face_boundaries();
    refine_until_shared();
    emit_triangles();
    emit_edge_chains();
    out_.mesh.validate("meshed surface", 1e-9);
    return std::move(out_);
  }

 private:
  void plan_faces();
  void add_vertex_nodes();
  std::vector<int> split_edge(int a, int b) const;
  Segment& segment(int a, int b);
  std::vector<int> segment_nodes(int a, int b);
  size_t containing_face(int v, const std::string& what) const;
  void place_interior_constraints();
  void split_face_boundaries();
  void mesh_face(size_t f, std::vector<SteinerPoint>& steiner);
  bool on_constraint(const Cdt& cdt, Cdt::Vertex_handle v) const;
  SteinerPoint locate_on_constraint(size_t f, const Eigen::Vector2d& p,
                                    const std::vector<std::array<int, 2>>& constrained) const;
  void refine_until_shared();
  void emit_triangles();
  void emit_edge_chains();

  const PolygonSurface& s_;
  const MeshingOptions& options_;
  const double h_, tol_;
  const int nv_;
  SurfaceMesh out_;
  std::vector<FacePlane> planes_;
  std::vector<char> used_;  // per input vertex: used by a face or a constraint
  std::vector<int> by_x_;   // used vertices sorted by x
  std::map<std::array<int, 2>, Segment> segments_;
  // Interior points and segments: the face that contains them.
  std::vector<std::vector<int>> face_points_;
  std::vector<std::vector<std::array<int, 2>>> face_segments_;
  std::vector<std::vector<Eigen::Vector2d>> projected_;
  // Each face's boundary as a cycle of (segment ends a → b) after T-junction splits, and the
  // chains of the original face edges for edge_nodes().
  std::vector<std::vector<std::array<int, 2>>> face_cycle_;
  std::map<std::array<int, 2>, std::vector<std::array<int, 2>>> face_edge_parts_;
  std::vector<FaceMesh> face_mesh_;
};

// Each face's plane (checked planar and convex), and the triangle budget.
void PolygonMesher::plan_faces() {
  double total_area = 0.0;
  for (size_t f = 0; f < s_.faces.size(); ++f) {
    planes_.push_back(face_plane(s_, f, tol_));
    total_area += planes_.back().area;
  }
  // A triangle with longest edge ≤ h has area ≤ √3/4 h²; Delaunay refinement with the 20.7°
  // bound produces triangles of about half that on average.
  const double estimate = 2.0 * total_area / (0.433 * h_ * h_);
  if (estimate > static_cast<double>(options_.max_triangles))
    throw InputError(
        "meshing",
        "a size bound of " + format_double(h_) + " m on " + format_double(total_area) +
            " m² would need about " + std::to_string(static_cast<long long>(estimate)) +
            " triangles, more than max_triangles = " + std::to_string(options_.max_triangles));
}

// Every input vertex a face or constraint uses becomes a node, in vertex order.
void PolygonMesher::add_vertex_nodes() {
  out_.vertex_node.assign(static_cast<size_t>(nv_), -1);
  used_.assign(static_cast<size_t>(nv_), 0);
  for (const auto& poly : s_.faces)
    for (int v : poly) used_[static_cast<size_t>(v)] = 1;
  for (int v : s_.interior_points) used_[static_cast<size_t>(v)] = 1;
  for (const auto& seg : s_.interior_segments)
    used_[static_cast<size_t>(seg[0])] = used_[static_cast<size_t>(seg[1])] = 1;
  for (int v = 0; v < nv_; ++v)
    if (used_[static_cast<size_t>(v)]) {
      out_.vertex_node[static_cast<size_t>(v)] = static_cast<int>(out_.mesh.vertices.size());
      out_.mesh.vertices.push_back(s_.vertices[static_cast<size_t>(v)]);
    }
  // Vertices sorted by x, to find those lying inside an edge (T-junctions) quickly.
  for (int v = 0; v < nv_; ++v)
    if (used_[static_cast<size_t>(v)]) by_x_.push_back(v);
  std::sort(by_x_.begin(), by_x_.end(), [&](int a, int b) {
    return s_.vertices[static_cast<size_t>(a)].x() < s_.vertices[static_cast<size_t>(b)].x();
  });
}

// Edge a → b as the chain of input vertices from a to b, through every used vertex that lies
// inside it (T-junctions).
std::vector<int> PolygonMesher::split_edge(int a, int b) const {
  const Eigen::Vector3d pa = s_.vertices[static_cast<size_t>(a)],
                        pb = s_.vertices[static_cast<size_t>(b)];
  const double len = (pb - pa).norm(), eps = tol_ * std::max(len, 1e-300);
  const double lo = std::min(pa.x(), pb.x()) - eps, hi = std::max(pa.x(), pb.x()) + eps;
  auto first = std::lower_bound(by_x_.begin(), by_x_.end(), lo, [&](int v, double x) {
    return s_.vertices[static_cast<size_t>(v)].x() < x;
  });
  std::vector<std::pair<double, int>> inside;
  for (auto it = first; it != by_x_.end() && s_.vertices[static_cast<size_t>(*it)].x() <= hi;
       ++it) {
    const int v = *it;
    if (v == a || v == b) continue;
    const Eigen::Vector3d p = s_.vertices[static_cast<size_t>(v)];
    const double t = (p - pa).dot(pb - pa) / (len * len);
    if (t * len <= eps || (1 - t) * len <= eps) continue;
    if ((pa + t * (pb - pa) - p).norm() <= eps) inside.emplace_back(t, v);
  }
  std::sort(inside.begin(), inside.end());
  std::vector<int> chain = {a};
  for (const auto& [t, v] : inside) chain.push_back(v);
  chain.push_back(b);
  return chain;
}

// The segment between input vertices a and b, created with its uniform subdivision on first use.
Segment& PolygonMesher::segment(int a, int b) {
  const std::array<int, 2> k = key_of(a, b);
  auto it = segments_.find(k);
  if (it == segments_.end()) {
    Segment sg;
    sg.p0 = s_.vertices[static_cast<size_t>(k[0])];
    sg.p1 = s_.vertices[static_cast<size_t>(k[1])];
    sg.n0 = out_.vertex_node[static_cast<size_t>(k[0])];
    sg.n1 = out_.vertex_node[static_cast<size_t>(k[1])];
    // Pieces no longer than h (to round-off; the mesher's bound has 1e-9 of slack for it).
    const int n =
        std::max(1, static_cast<int>(std::ceil((sg.p1 - sg.p0).norm() / h_ * (1.0 - 1e-12))));
    for (int i = 1; i < n; ++i) {
      const double t = static_cast<double>(i) / n;
      sg.inner.emplace_back(t, static_cast<int>(out_.mesh.vertices.size()));
      out_.mesh.vertices.push_back(sg.p0 + (sg.p1 - sg.p0) * t);
    }
    it = segments_.emplace(k, std::move(sg)).first;
  }
  return it->second;
}

// The segment's nodes in order from a to b, ends included.
std::vector<int> PolygonMesher::segment_nodes(int a, int b) {
  const Segment& sg = segment(a, b);
  std::vector<int> nodes = {sg.n0};
  for (const auto& [t, n] : sg.inner) nodes.push_back(n);
  nodes.push_back(sg.n1);
  if (a > b) std::reverse(nodes.begin(), nodes.end());
  return nodes;
}

size_t PolygonMesher::containing_face(int v, const std::string& what) const {
  const Eigen::Vector3d p = s_.vertices[static_cast<size_t>(v)];
  for (size_t f = 0; f < s_.faces.size(); ++f) {
    const FacePlane& fp = planes_[f];
    if (std::abs((p - fp.origin).dot(fp.normal)) > tol_ * fp.diameter) continue;
    if (strictly_inside(projected_[f], fp.project(p), tol_ * fp.diameter)) return f;
  }
  throw InputError(what, "vertex " + std::to_string(v) + " lies strictly inside no face");
}

// Interior points and segments: the face that contains them.
void PolygonMesher::place_interior_constraints() {
  face_points_.resize(s_.faces.size());
  face_segments_.resize(s_.faces.size());
  projected_.resize(s_.faces.size());
  for (size_t f = 0; f < s_.faces.size(); ++f)
    for (int v : s_.faces[f])
      projected_[f].push_back(planes_[f].project(s_.vertices[static_cast<size_t>(v)]));
  for (int v : s_.interior_points) face_points_[containing_face(v, "interior point")].push_back(v);
  for (const auto& seg : s_.interior_segments) {
    const size_t f = containing_face(seg[0], "interior segment");
    if (containing_face(seg[1], "interior segment") != f)
      throw InputError("interior segment", "ends " + std::to_string(seg[0]) + " and " +
                                               std::to_string(seg[1]) + " lie in different faces");
    face_segments_[f].push_back(seg);
  }
}

// Each face's boundary as a cycle of (segment ends a → b) after T-junction splits, and the
// chains of the original face edges for edge_nodes().
void PolygonMesher::split_face_boundaries() {
  face_cycle_.resize(s_.faces.size());
  for (size_t f = 0; f < s_.faces.size(); ++f) {
    const std::vector<int>& poly = s_.faces[f];
    for (size_t i = 0; i < poly.size(); ++i) {
      const int a = poly[i], b = poly[(i + 1) % poly.size()];
      const std::vector<int> split = split_edge(a, b);
      std::vector<std::array<int, 2>> parts;
      for (size_t j = 0; j + 1 < split.size(); ++j) {
        parts.push_back({split[j], split[j + 1]});
        segment(split[j], split[j + 1]).faces.push_back(static_cast<int>(f));
      }
      face_cycle_[f].insert(face_cycle_[f].end(), parts.begin(), parts.end());
      const std::array<int, 2> k = key_of(a, b);
      if (!face_edge_parts_.count(k)) {
        if (a > b) {
          std::reverse(parts.begin(), parts.end());
          for (auto& pr : parts) std::swap(pr[0], pr[1]);
        }
        face_edge_parts_.emplace(k, std::move(parts));
      }
    }
    for (const auto& seg : face_segments_[f])
      segment(seg[0], seg[1]).faces.push_back(static_cast<int>(f));
  }
}

// Is the mesher's vertex v on a constrained edge (a face boundary or an interior segment)?
bool PolygonMesher::on_constraint(const Cdt& cdt, Cdt::Vertex_handle v) const {
  bool on = false;
  Cdt::Edge_circulator e = cdt.incident_edges(v), done = e;
  if (e != nullptr) do {
      if (!cdt.is_infinite(*e) && cdt.is_constrained(*e)) on = true;
    } while (++e != done);
  return on;
}

// The constrained segment of face f that the new point p (2D) lies on, and where along it.
SteinerPoint PolygonMesher::locate_on_constraint(
    size_t f, const Eigen::Vector2d& p, const std::vector<std::array<int, 2>>& constrained) const {
  const FacePlane& fp = planes_[f];
  double best = std::numeric_limits<double>::infinity();
  SteinerPoint where{};
  for (const auto& [a, b] : constrained) {
    const std::array<int, 2> k = key_of(a, b);
    const Eigen::Vector2d q0 = fp.project(s_.vertices[static_cast<size_t>(k[0])]);
    const Eigen::Vector2d q1 = fp.project(s_.vertices[static_cast<size_t>(k[1])]);
    const double t = (p - q0).dot(q1 - q0) / (q1 - q0).squaredNorm();
    const double d = (q0 + t * (q1 - q0) - p).norm();
    if (t > 0 && t < 1 && d < best) {
      best = d;
      where = {k, t};
    }
  }
  PAPERCRAFT_ASSERT(best <= 1e-6 * fp.diameter,
                    face_name(s_, f) + ": a mesher point on a constraint matches no segment");
  return where;
}

// Meshes face f with CGAL's Delaunay refinement (edges are refined too, so the size and angle
// bounds hold everywhere). Points the mesher puts on the face's boundary or constrained
// segments are returned as (segment key, parameter) for the caller to share.
void PolygonMesher::mesh_face(size_t f, std::vector<SteinerPoint>& steiner) {
  const FacePlane& fp = planes_[f];
  Cdt cdt;
  std::map<std::pair<double, double>, int> known;
  auto insert = [&](int node) {
    const Eigen::Vector2d p = fp.project(out_.mesh.vertices[static_cast<size_t>(node)]);
    known.emplace(std::make_pair(p.x(), p.y()), node);
    return cdt.insert(Point2(p.x(), p.y()));
  };
  std::vector<std::array<int, 2>> constrained;  // segment ends (input vertices) of this face
  auto insert_chain = [&](int a, int b) {
    const std::vector<int> nodes = segment_nodes(a, b);
    Cdt::Vertex_handle prev = insert(nodes[0]);
    for (size_t i = 1; i < nodes.size(); ++i) {
      Cdt::Vertex_handle next = insert(nodes[i]);
      cdt.insert_constraint(prev, next);
      prev = next;
    }
    constrained.push_back({a, b});
  };
  for (const auto& [a, b] : face_cycle_[f]) insert_chain(a, b);
  for (const auto& seg : face_segments_[f]) insert_chain(seg[0], seg[1]);
  for (int v : face_points_[f]) insert(out_.vertex_node[static_cast<size_t>(v)]);
  Mesher mesher(cdt, Criteria(options_.shape_bound, h_ * (1.0 + 1e-9)));
  mesher.refine_mesh();
  FaceMesh fm;
  std::map<Cdt::Vertex_handle, int> local;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    const Eigen::Vector2d p(v->point().x(), v->point().y());
    const auto it = known.find({p.x(), p.y()});
    const int node = it != known.end() ? it->second : -1;
    // A new point on a constrained segment is a Steiner point the neighbours must share.
    if (node < 0 && on_constraint(cdt, v))
      steiner.push_back(locate_on_constraint(f, p, constrained));
    local.emplace(v, static_cast<int>(fm.node.size()));
    fm.node.push_back(node);
    fm.point.push_back(p);
  }
  for (auto fh = cdt.finite_faces_begin(); fh != cdt.finite_faces_end(); ++fh)
    if (fh->is_in_domain())
      fm.triangles.push_back(
          {local.at(fh->vertex(0)), local.at(fh->vertex(1)), local.at(fh->vertex(2))});
  if (fm.triangles.size() > options_.max_triangles)
    throw InputError("meshing", "more than max_triangles = " +
                                    std::to_string(options_.max_triangles) + " triangles");
  face_mesh_[f] = std::move(fm);
}

// Mesh every face; share the points added on shared segments and re-mesh the faces that use
// them, until no face adds any (each pass only adds points, halving segment pieces).
void PolygonMesher::refine_until_shared() {
  face_mesh_.resize(s_.faces.size());
  std::vector<char> dirty(s_.faces.size(), 1);
  for (int pass = 0;; ++pass) {
    PAPERCRAFT_ASSERT(pass < 64, "meshing: boundary refinement did not settle");
    std::vector<SteinerPoint> steiner;
    for (size_t f = 0; f < s_.faces.size(); ++f)
      if (dirty[f]) mesh_face(f, steiner);
    std::fill(dirty.begin(), dirty.end(), 0);
    if (steiner.empty()) break;
    std::sort(steiner.begin(), steiner.end());
    for (const auto& [k, t] : steiner) {
      Segment& sg = segments_.at(k);
      const double len = (sg.p1 - sg.p0).norm();
      bool present = false;
      for (const auto& [ti, n] : sg.inner)
        present = present || std::abs(ti - t) * len <= 1e-9 * len;
      if (present) continue;
      sg.inner.emplace_back(t, static_cast<int>(out_.mesh.vertices.size()));
      out_.mesh.vertices.push_back(sg.p0 + (sg.p1 - sg.p0) * t);
      std::sort(sg.inner.begin(), sg.inner.end());
      for (int face : sg.faces) dirty[static_cast<size_t>(face)] = 1;
    }
  }
}

// Emit: new interior points become nodes, face by face.
void PolygonMesher::emit_triangles() {
  for (size_t f = 0; f < s_.faces.size(); ++f) {
    FaceMesh& fm = face_mesh_[f];
    for (size_t i = 0; i < fm.node.size(); ++i)
      if (fm.node[i] < 0) {
        fm.node[i] = static_cast<int>(out_.mesh.vertices.size());
        out_.mesh.vertices.push_back(planes_[f].lift(fm.point[i].x(), fm.point[i].y()));
      }
    for (const auto& t : fm.triangles) {
      out_.mesh.triangles.push_back({fm.node[static_cast<size_t>(t[0])],
                                     fm.node[static_cast<size_t>(t[1])],
                                     fm.node[static_cast<size_t>(t[2])]});
      out_.triangle_face.push_back(static_cast<int>(f));
      out_.triangle_face_id.push_back(s_.face_ids.empty() ? static_cast<long>(f) : s_.face_ids[f]);
    }
    if (out_.mesh.triangles.size() > options_.max_triangles)
      throw InputError("meshing", "more than max_triangles = " +
                                      std::to_string(options_.max_triangles) + " triangles");
  }
}

// The node chains of the input face edges (through their T-junction splits) and of the interior
// segments, sorted by key for SurfaceMesh::edge_nodes.
void PolygonMesher::emit_edge_chains() {
  std::map<std::array<int, 2>, std::vector<int>> face_edge_chains;
  for (const auto& [k, parts] : face_edge_parts_) {
    std::vector<int> chain;
    for (const auto& pr : parts) {
      const std::vector<int> nodes = segment_nodes(pr[0], pr[1]);
      chain.insert(chain.end(), nodes.begin() + (chain.empty() ? 0 : 1), nodes.end());
    }
    face_edge_chains.emplace(k, std::move(chain));
  }
  for (auto& [k, chain] : face_edge_chains) {
    out_.edge_keys.push_back(k);
    out_.edge_chains.push_back(std::move(chain));
  }
  for (const auto& [k, sg] : segments_) {
    if (face_edge_chains.count(k)) continue;
    out_.edge_keys.push_back(k);
    out_.edge_chains.push_back(segment_nodes(k[0], k[1]));
  }
  // Sort keys (and chains along).
  std::vector<size_t> order(out_.edge_keys.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return out_.edge_keys[a] < out_.edge_keys[b]; });
  std::vector<std::array<int, 2>> keys;
  std::vector<std::vector<int>> chains;
  for (size_t i : order) {
    keys.push_back(out_.edge_keys[i]);
    chains.push_back(std::move(out_.edge_chains[i]));
  }
  out_.edge_keys = std::move(keys);
  out_.edge_chains = std::move(chains);
}

}  // namespace

void MeshingOptions::validate() const {
  if (!(max_edge_length_m > 0.0) || !std::isfinite(max_edge_length_m))
    throw InputError("meshing options", "max_edge_length_m must be positive and finite, got " +
                                            format_double(max_edge_length_m));
  if (!(shape_bound > 0.0 && shape_bound <= 0.125))
    throw InputError("meshing options",
                     "shape_bound must lie in (0, 0.125] (CGAL's termination "
                     "guarantee), got " +
                         format_double(shape_bound));
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-2))
    throw InputError("meshing options", "relative_tolerance must lie in (0, 0.01)");
  if (max_triangles < 1) throw InputError("meshing options", "max_triangles must be at least 1");
}

std::vector<int> SurfaceMesh::edge_nodes(int a, int b) const {
  const std::array<int, 2> k = key_of(a, b);
  const auto it = std::lower_bound(edge_keys.begin(), edge_keys.end(), k);
  if (it == edge_keys.end() || *it != k) return {};
  std::vector<int> chain = edge_chains[static_cast<size_t>(it - edge_keys.begin())];
  if (a > b) std::reverse(chain.begin(), chain.end());
  return chain;
}

SurfaceMesh mesh_polygons(const PolygonSurface& s, const MeshingOptions& options) {
  options.validate();
  check_surface_indices(s);
  return PolygonMesher(s, options).run();
}

}  // namespace papercraft::sim::fem
