// Planar operations of PaperCraft3D §4.1 (crease = SPLIT, fold = ROTATE, cut, extend), rigid
// transforms, undo and redo (§4.4), and selector resolution.

#include "papercraft/model/operations.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "import.hpp"
#include "kernel_ops.hpp"
#include "sheet.hpp"
#include "tools.hpp"
#include "transaction.hpp"

namespace papercraft::model {

std::string operation_name(const Operation& op) {
  struct Namer {
    std::string operator()(const CreateSheet&) const { return "create_sheet"; }
    std::string operator()(const Crease&) const { return "crease"; }
    std::string operator()(const Fold&) const { return "fold"; }
    std::string operator()(const Cut&) const { return "cut"; }
    std::string operator()(const Extend&) const { return "extend"; }
    std::string operator()(const Transform&) const { return "transform"; }
    std::string operator()(const ImportMesh&) const { return "import_mesh"; }
    std::string operator()(const CornerFold&) const { return "corner_fold"; }
    std::string operator()(const EdgeFold&) const { return "edge_fold"; }
    std::string operator()(const AngledFold&) const { return "angled_fold"; }
    std::string operator()(const Bend&) const { return "bend"; }
    std::string operator()(const SymmetricFold&) const { return "symmetric_fold"; }
    std::string operator()(const MovePeak&) const { return "move_peak"; }
    std::string operator()(const Bridge&) const { return "bridge"; }
    std::string operator()(const ExtendFace&) const { return "extend_face"; }
    std::string operator()(const ExtendComponent&) const { return "extend_component"; }
    std::string operator()(const Scale&) const { return "scale"; }
    std::string operator()(const Paint&) const { return "paint"; }
    std::string operator()(const Undo&) const { return "undo"; }
    std::string operator()(const Redo&) const { return "redo"; }
  };
  return std::visit(Namer{}, op);
}

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;


void require_finite(double x, const std::string& what) {
  if (!std::isfinite(x)) throw InputError(what + " is " + format_significant(x, 6) + "; it must be a finite number");
}

void require_finite(const Vector3d& p, const std::string& what) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p[i])) {
      throw InputError(what + " has a non-finite coordinate " + format_significant(p[i], 6));
    }
  }
}

// Paper operations need a flat sheet; a rigid transform needs only some geometry.
void require_geometry(const Component& c) {
  if (c.empty()) {
    throw InputError("the component is empty (start its log with create_sheet or import_mesh)");
  }
}

void require_sheet(const Component& c) {
  if (c.empty()) throw InputError("the component has no sheet yet (start its log with create_sheet)");
  if (!c.has_sheet()) {
    throw InputError("the component was imported from a mesh without a flat sheet (no material "
                     "coordinates: it may not be developable); paper operations need a sheet");
  }
}

void require_finite(const PointSpec& p, const std::string& what) { require_finite(p.value, what); }

void require_finite(const FaceSelector& s, const std::string& what) {
  if (s.kind != FaceSelector::Kind::Id) require_finite(s.point, what + " point");
}

void require_finite(const EdgeSelector& s, const std::string& what) {
  if (s.kind == EdgeSelector::Kind::NearMaterialPoint || s.kind == EdgeSelector::Kind::NearPoint) {
    require_finite(s.point, what + " point");
  }
}

// Vertex slots used by live faces outside `excluded` (a stamp per face slot).
std::vector<char> vertices_used_outside(const Component& c, const std::vector<char>& excluded) {
  std::vector<char> used(c.vertex_slots(), 0);
  for (std::size_t i = 0; i < c.face_slots(); ++i) {
    const Face& f = c.face(FaceId(static_cast<std::uint32_t>(i)));
    if (f.state != ElementState::Live || excluded[i]) continue;
    for (VertexId v : f.vertices) used[v.index()] = 1;
  }
  return used;
}

// The line through an edge, for hinge and axis tests.
struct Axis {
  Vector3d point;
  Vector3d direction;
  double tolerance;
  bool contains(const Vector3d& p) const {
    return geom::line_distance(point, direction, p) <= tolerance;
  }
};

Axis axis_of(const Component& c, EdgeId e) {
  const Edge& edge = c.edge(e);
  const Vector3d a = c.position(edge.vertices[0]);
  const Vector3d b = c.position(edge.vertices[1]);
  return {a, (b - a).normalized(), c.axis_tolerance()};
}

bool on_axis(const Component& c, const Axis& axis, const Edge& edge) {
  return axis.contains(c.position(edge.vertices[0])) && axis.contains(c.position(edge.vertices[1]));
}

// Faces connected to `start` without crossing an interior edge on the axis; a stamp per slot.
std::vector<char> flood_side(const Component& c, const Axis& axis, FaceId start,
                             std::vector<FaceId>* order) {
  std::vector<char> in(c.face_slots(), 0);
  std::vector<FaceId> queue{start};
  in[start.index()] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Face& f = c.face(queue[head]);
    for (EdgeId e : f.edges) {
      const Edge& edge = c.edge(e);
      if (!edge.is_interior()) continue;
      const FaceId g = edge.faces[0] == queue[head] ? edge.faces[1] : edge.faces[0];
      if (in[g.index()]) continue;
      if (on_axis(c, axis, edge)) continue;
      in[g.index()] = 1;
      queue.push_back(g);
    }
  }
  if (order) {
    std::sort(queue.begin(), queue.end());
    *order = std::move(queue);
  }
  return in;
}

// The moving side of a hinge, checked: it holds exactly one of the edge's two faces.
struct Side {
  std::vector<FaceId> faces;    // sorted
  std::vector<char> in;         // stamp per face slot
  FaceId fixed_face, moving_face;  // the hinge edge's two faces
};

Side side_of(const Component& c, EdgeId hinge, FaceId start) {
  const Edge& edge = c.edge(hinge);
  const Axis axis = axis_of(c, hinge);
  Side side;
  side.in = flood_side(c, axis, start, &side.faces);
  const bool has0 = side.in[edge.faces[0].index()] != 0;
  const bool has1 = side.in[edge.faces[1].index()] != 0;
  if (has0 && has1) {
    throw InputError("the line of edge " + to_string(hinge) +
                     " does not separate the paper: faces " + to_string(edge.faces[0]) + " and " +
                     to_string(edge.faces[1]) +
                     " stay connected around the end of the line (a partial crease), so turning "
                     "one side would tear the sheet");
  }
  if (!has0 && !has1) {
    throw InputError("face " + to_string(start) + " is on neither side of edge " +
                     to_string(hinge) + " (it is not connected to the edge's faces without "
                     "crossing the edge's line)");
  }
  side.moving_face = has0 ? edge.faces[0] : edge.faces[1];
  side.fixed_face = has0 ? edge.faces[1] : edge.faces[0];
  return side;
}

double total_area(const Component& c, const std::vector<FaceId>& faces) {
  double a = 0.0;
  for (FaceId f : faces) a += c.face_material_area(f);
  return a;
}

// In-plane unit direction from the line of edge `e` into face `f`.
Vector3d inward_direction(const Component& c, const Axis& axis, FaceId f) {
  const Vector3d r = c.face_centroid(f) - axis.point;
  return (r - r.dot(axis.direction) * axis.direction).normalized();
}

// First live descendant of an edge (an edge split by later creases lives on in its children).
EdgeId live_descendant(const Component& c, EdgeId e) {
  const Edge& edge = c.edge(e);
  if (edge.state == ElementState::Live) return e;
  if (edge.state == ElementState::Hidden) {
    for (EdgeId child : edge.children) {
      if (!child.valid()) continue;
      const EdgeId found = live_descendant(c, child);
      if (found.valid()) return found;
    }
  }
  return EdgeId();
}

using detail::EdgePreference;

EdgeId find_edge(const Component& c, const EdgeSelector& s, EdgePreference preference) {
  switch (s.kind) {
    case EdgeSelector::Kind::Id: {
      const Edge& edge = c.edge(s.id);  // throws for unallocated ids
      if (edge.state == ElementState::Absent) {
        throw InputError("edge " + to_string(s.id) + " was created by an operation that is undone");
      }
      const EdgeId found = live_descendant(c, s.id);
      if (!found.valid()) {
        throw InputError("edge " + to_string(s.id) + " was removed by operation " +
                         std::to_string(edge.hidden_by));
      }
      return found;
    }
    case EdgeSelector::Kind::CreatedBy: {
      if (s.operation >= c.applied_count()) {
        throw InputError("there is no applied history record " + std::to_string(s.operation));
      }
      const OperationRecord& r = c.records()[s.operation];
      if (r.line_edges.empty()) {
        throw InputError("history record " + std::to_string(s.operation) + " (" +
                         operation_name(r.operation) + ") made no crease line");
      }
      const EdgeId found = live_descendant(c, r.line_edges.front());
      if (!found.valid()) {
        throw InputError("the crease made by record " + std::to_string(s.operation) +
                         " has been removed");
      }
      return found;
    }
    case EdgeSelector::Kind::NearMaterialPoint:
    case EdgeSelector::Kind::NearPoint: {
      const bool material = s.kind == EdgeSelector::Kind::NearMaterialPoint;
      const double tolerance = 1e-6 * c.length_scale();
      EdgeId best;
      double best_d = INFINITY;
      int best_rank = 1;
      for (EdgeId e : c.live_edges()) {
        const Edge& edge = c.edge(e);
        double d;
        if (material) {
          d = geom::segment_distance<Vector2d>(c.material(edge.vertices[0]),
                                               c.material(edge.vertices[1]), s.point.head<2>());
        } else {
          d = geom::segment_distance<Vector3d>(c.position(edge.vertices[0]),
                                               c.position(edge.vertices[1]), s.point);
        }
        // Prefer the kind the operation needs when several edges pass through the point
        // (extensions can overlap on the sheet).
        const bool wanted = preference == EdgePreference::Any ||
                            (preference == EdgePreference::Interior) == edge.is_interior();
        const int rank = wanted ? 0 : 1;
        const bool tie = std::abs(d - best_d) <= 1e-12 * c.length_scale();
        if ((d < best_d && !tie) || (tie && rank < best_rank)) {
          best = e;
          best_d = d;
          best_rank = rank;
        }
      }
      if (!best.valid() || best_d > tolerance) {
        throw InputError("no edge passes through " + std::string(material ? "material" : "world") +
                         " point " + geom::point_text(s.point, material) +
                         (best.valid() ? " (nearest: " + to_string(best) + " at " + format_significant(best_d, 6) + " m)"
                                       : ""));
      }
      return best;
    }
  }
  throw InvariantError("unknown edge selector");
}

// --- the operations --------------------------------------------------------------------------

std::uint32_t do_create_sheet(Component& c, const CreateSheet& op) {
  if (c.applied_count() != 0 || c.live_face_count() != 0) {
    throw InputError("the component already has a sheet; create_sheet must come first");
  }
  const detail::SheetOutline outline = detail::sheet_outline(op);  // validates
  Transaction tx(c, op);
  std::vector<VertexId> ids;
  for (const Vector2d& m : outline.points) ids.push_back(tx.add_vertex(Vector3d(m.x(), m.y(), 0.0), m));
  // Edges keyed by vertex pair; the first face to use an edge traverses it forwards (faces[0]).
  std::unordered_map<std::uint64_t, EdgeId> edge_of;
  for (const auto& poly : outline.faces) {
    std::vector<VertexId> fv;
    std::vector<EdgeId> fe;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const std::size_t a = poly[k], b = poly[(k + 1) % poly.size()];
      fv.push_back(ids[a]);
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      auto it = edge_of.find(key);
      if (it == edge_of.end()) {
        const EdgeId e = tx.add_edge(ids[a], ids[b], EdgeKind::Boundary, 0.0);
        edge_of.emplace(key, e);
        fe.push_back(e);
      } else {
        fe.push_back(it->second);
      }
    }
    const FaceId f = tx.add_face(fv, fe);
    for (std::size_t k = 0; k < fe.size(); ++k) {
      Edge& edge = tx.edge(fe[k]);
      if (edge.vertices[0] == fv[k]) {
        edge.faces[0] = f;
      } else {
        edge.faces[1] = f;
        edge.kind = EdgeKind::Crease;  // a diagonal of the convex partition
      }
    }
  }
  tx.set_length_scale(outline.length_scale);
  tx.set_has_sheet(true);
  return tx.commit();
}

// One split face, planned before anything is changed.
struct SplitPlan {
  FaceId face;
  // The boundary with crossing points inserted: vertex (existing id or crossing index into
  // `crossings`) and the edge slot it starts (-1 for the second half of a split edge).
  struct Node {
    VertexId vertex;         // valid for existing vertices
    int crossing = -1;       // index into crossings otherwise
    EdgeId edge;             // the original edge leaving this node towards the next
    bool second_half = false;  // the node is a crossing: the part from it to the edge's end
    double s = 0.0;
    Vector2d material;
  };
  std::vector<Node> nodes;
  std::size_t on_line[2] = {0, 0};  // node indices of the two line points
  bool left_first = true;           // nodes on_line[0]..on_line[1] are the left (s > 0) part
};

// A crossed edge: the crossing point in material coordinates, and the vertex and two child
// edges it becomes once split.
struct Crossing {
  EdgeId edge;
  Vector2d material;
};
struct SplitEdge {
  VertexId vertex;
  EdgeId first, second;  // edge.vertices[0] -> x, x -> edge.vertices[1]
};

// The flat region: faces joined to the seed by creases (same plane, same sheet frame); the seed
// alone for Crease::Scope::Face.
std::vector<FaceId> flat_region(const Component& c, FaceId seed, Crease::Scope scope) {
  std::vector<FaceId> region{seed};
  std::vector<char> in(c.face_slots(), 0);
  in[seed.index()] = 1;
  if (scope == Crease::Scope::Region) {
    for (std::size_t head = 0; head < region.size(); ++head) {
      for (EdgeId e : c.face(region[head]).edges) {
        const Edge& edge = c.edge(e);
        if (edge.kind != EdgeKind::Crease) continue;
        const FaceId g = edge.faces[0] == region[head] ? edge.faces[1] : edge.faces[0];
        if (!in[g.index()]) {
          in[g.index()] = 1;
          region.push_back(g);
        }
      }
    }
  }
  std::sort(region.begin(), region.end());
  return region;
}

// SPLIT along one material line (§4.1, §4.4): plans every face split first (nothing changes
// until all are known to be valid), then splits the crossed edges, the faces, and gives the
// faces beside a split edge its new vertex.
class LineSplit {
 public:
  LineSplit(Transaction& tx, const Vector2d& m0, const Vector2d& m1)
      : tx_(tx), c_(tx.component()), m0_(m0), dir_((m1 - m0).normalized()),
        snap_(c_.snap_tolerance()), s_of_(c_.vertex_slots(), std::numeric_limits<double>::quiet_NaN()) {}

  // Signed distance of a vertex to the line (material coordinates), 0 within the snap tolerance.
  double s(VertexId v) {
    double& d = s_of_[v.index()];
    if (std::isnan(d)) {
      d = geom::cross2(dir_, c_.material(v) - m0_);
      if (std::abs(d) <= snap_) d = 0.0;
    }
    return d;
  }

  // Plans the split of every face of `region` the line crosses; returns how many it found.
  std::size_t plan(const std::vector<FaceId>& region) {
    for (FaceId f : region) {
      if (auto p = plan_face(f)) plans_.push_back(std::move(*p));
    }
    return plans_.size();
  }

  // Carries the plans out; returns the new edges along the line, sorted.
  std::vector<EdgeId> apply() {
    split_crossed_edges();
    std::vector<char> is_split_face(c_.face_slots(), 0);
    for (const SplitPlan& plan : plans_) is_split_face[plan.face.index()] = 1;
    std::vector<EdgeId> line_edges;
    for (const SplitPlan& plan : plans_) line_edges.push_back(split_face(plan));
    add_vertices_beside(is_split_face);
    std::sort(line_edges.begin(), line_edges.end());
    return line_edges;
  }

 private:
  // The crossing on edge `e` (shared by both faces of the edge), made on first use.
  int crossing_on(EdgeId e) {
    auto it = crossing_of_edge_.find(e.value);
    if (it != crossing_of_edge_.end()) return it->second;
    // Interpolate along the edge's own direction so both faces agree on the point.
    const Edge& edge = c_.edge(e);
    const VertexId e0 = edge.vertices[0], e1 = edge.vertices[1];
    const double t = s(e0) / (s(e0) - s(e1));
    const int index = static_cast<int>(crossings_.size());
    crossings_.push_back({e, c_.material(e0) + t * (c_.material(e1) - c_.material(e0))});
    crossing_of_edge_.emplace(e.value, index);
    return index;
  }

  // The face's boundary with crossing points inserted.
  void add_nodes(const Face& face, SplitPlan& plan) {
    const std::size_t n = face.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      const VertexId a = face.vertices[i], b = face.vertices[(i + 1) % n];
      SplitPlan::Node node;
      node.vertex = a;
      node.edge = face.edges[i];
      node.s = s(a);
      node.material = c_.material(a);
      plan.nodes.push_back(node);
      if (s(a) * s(b) < 0.0) {
        const EdgeId e = face.edges[i];
        const int index = crossing_on(e);
        SplitPlan::Node x;
        x.crossing = index;
        x.edge = e;
        x.second_half = true;
        x.s = 0.0;
        x.material = crossings_[static_cast<std::size_t>(index)].material;
        plan.nodes.push_back(x);
      }
    }
  }

  // Refuse a crossing nearer than the feature tolerance to an end of the edge it splits: the
  // piece of edge it leaves would be too short for its direction (and the fold angle measured
  // along it) to mean anything.
  void refuse_short_edge(EdgeId e) {
    const VertexId a = c_.edge(e).vertices[0], b = c_.edge(e).vertices[1];
    const double t = s(a) / (s(a) - s(b));
    const double length = (c_.material(b) - c_.material(a)).norm();
    const double to_a = t * length, to_b = (1.0 - t) * length;
    if (std::min(to_a, to_b) >= c_.feature_tolerance()) return;
    const VertexId near_v = to_a < to_b ? a : b;
    throw InputError("the crease line crosses edge " + to_string(e) + " " + format_significant(std::min(to_a, to_b), 6) +
                     " m from its vertex " + to_string(near_v) + ", which would leave an edge shorter than " +
                     format_significant(c_.feature_tolerance(), 6) + " m; move the line or pass it through the vertex");
  }

  // Refuse slivers: each part must be wider than the feature tolerance.
  void refuse_sliver(FaceId f, const Face& face, const SplitPlan& plan) {
    const std::size_t m = plan.nodes.size();
    std::vector<Vector2d> part_a, part_b;
    for (std::size_t k = plan.on_line[0];; k = (k + 1) % m) {
      part_a.push_back(plan.nodes[k].material);
      if (k == plan.on_line[1]) break;
    }
    for (std::size_t k = plan.on_line[1];; k = (k + 1) % m) {
      part_b.push_back(plan.nodes[k].material);
      if (k == plan.on_line[0]) break;
    }
    const double width = std::min(geom::convex_width(part_a), geom::convex_width(part_b));
    if (width >= c_.feature_tolerance()) return;
    double nearest = INFINITY;
    VertexId near_v;
    for (VertexId v : face.vertices) {
      if (s(v) != 0.0 && std::abs(s(v)) < nearest) {
        nearest = std::abs(s(v));
        near_v = v;
      }
    }
    throw InputError("the crease line passes " + format_significant(nearest, 6) + " m from vertex " +
                     to_string(near_v) + " of face " + to_string(f) +
                     ", which would leave a sliver narrower than " +
                     format_significant(c_.feature_tolerance(), 6) + " m; move the line or pass it through the vertex");
  }

  // The split of face `f`, or nothing when the line does not cross it.
  std::optional<SplitPlan> plan_face(FaceId f) {
    const Face& face = c_.face(f);
    bool pos = false, neg = false;
    for (VertexId v : face.vertices) {
      pos = pos || s(v) > 0.0;
      neg = neg || s(v) < 0.0;
    }
    if (!(pos && neg)) return std::nullopt;
    SplitPlan plan;
    plan.face = f;
    add_nodes(face, plan);
    std::vector<std::size_t> zeros;
    for (std::size_t k = 0; k < plan.nodes.size(); ++k) {
      if (plan.nodes[k].s == 0.0) zeros.push_back(k);
    }
    if (zeros.size() != 2) {
      throw InputError("the crease line crosses face " + to_string(f) + " degenerately (" +
                       std::to_string(zeros.size()) + " boundary points on the line)");
    }
    plan.on_line[0] = zeros[0];
    plan.on_line[1] = zeros[1];
    plan.left_first = plan.nodes[(zeros[0] + 1) % plan.nodes.size()].s > 0.0;
    refuse_sliver(f, face, plan);
    for (const SplitPlan::Node& node : plan.nodes) {
      if (node.crossing >= 0) refuse_short_edge(node.edge);
    }
    return plan;
  }

  // Split every crossed edge once: a new vertex and two child edges.
  void split_crossed_edges() {
    split_.resize(crossings_.size());
    for (std::size_t k = 0; k < crossings_.size(); ++k) {
      const EdgeId e = crossings_[k].edge;
      const Edge parent = c_.edge(e);
      const VertexId e0 = parent.vertices[0], e1 = parent.vertices[1];
      const double t = s(e0) / (s(e0) - s(e1));
      const Vector3d p = c_.position(e0) + t * (c_.position(e1) - c_.position(e0));
      const VertexId x = tx_.add_vertex(p, crossings_[k].material);
      const EdgeId first = tx_.add_edge(e0, x, parent.kind, parent.fold_angle_rad);
      const EdgeId second = tx_.add_edge(x, e1, parent.kind, parent.fold_angle_rad);
      for (EdgeId child : {first, second}) {
        Edge& ce = tx_.edge(child);
        ce.faces = parent.faces;
        ce.parent = e;
      }
      Edge& pe = tx_.edge(e);
      pe.children = {first, second};
      tx_.hide(e);
      split_[k] = {x, first, second};
    }
  }

  // Concrete vertex and outgoing edge for every node of a plan.
  void resolve_nodes(const SplitPlan& plan, std::vector<VertexId>& vid, std::vector<EdgeId>& out) const {
    const std::size_t m = plan.nodes.size();
    vid.resize(m);
    out.resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      const SplitPlan::Node& node = plan.nodes[k];
      vid[k] = node.crossing >= 0 ? split_[static_cast<std::size_t>(node.crossing)].vertex : node.vertex;
    }
    for (std::size_t k = 0; k < m; ++k) {
      const SplitPlan::Node& node = plan.nodes[k];
      const auto it = crossing_of_edge_.find(node.edge.value);
      if (it == crossing_of_edge_.end()) {
        out[k] = node.edge;
        continue;
      }
      const SplitEdge& se = split_[static_cast<std::size_t>(it->second)];
      const Edge& parent = c_.edge(node.edge);
      const bool forwards = node.crossing >= 0
                                ? vid[(k + 1) % m] == parent.vertices[1]
                                : node.vertex == parent.vertices[0];
      // From vertices[0] towards x is `first`; from x towards vertices[1] is `second`.
      if (node.crossing >= 0) {
        out[k] = forwards ? se.second : se.first;
      } else {
        out[k] = forwards ? se.first : se.second;
      }
    }
  }

  // Divides one planned face into its two parts; returns the new crease between them.
  EdgeId split_face(const SplitPlan& plan) {
    const std::size_t m = plan.nodes.size();
    std::vector<VertexId> vid;
    std::vector<EdgeId> out;
    resolve_nodes(plan, vid, out);
    const std::size_t z0 = plan.on_line[0], z1 = plan.on_line[1];
    // The new crease between the two line points; faces[0] traverses z0 -> z1.
    const EdgeId crease_edge = tx_.add_edge(vid[z0], vid[z1], EdgeKind::Crease, 0.0);
    auto build_part = [&](std::size_t from, std::size_t to) {
      std::vector<VertexId> pv;
      std::vector<EdgeId> pe;
      for (std::size_t k = from;; k = (k + 1) % m) {
        pv.push_back(vid[k]);
        if (k == to) break;
        pe.push_back(out[k]);
      }
      pe.push_back(crease_edge);  // closes to -> from
      return std::make_pair(pv, pe);
    };
    auto [va, ea] = build_part(z0, z1);  // closes z1 -> z0: traverses the crease backwards
    auto [vb, eb] = build_part(z1, z0);  // closes z0 -> z1: forwards
    const FaceId part_a = tx_.add_face(va, ea);
    const FaceId part_b = tx_.add_face(vb, eb);
    {
      Edge& ce = tx_.edge(crease_edge);
      ce.faces = {part_b, part_a};
    }
    const std::int32_t appearance = c_.face(plan.face).appearance;
    for (auto [part, edges] : {std::make_pair(part_a, &ea), std::make_pair(part_b, &eb)}) {
      Face& pf = tx_.face(part);
      pf.parent = plan.face;
      pf.appearance = appearance;
      for (std::size_t k = 0; k + 1 < edges->size(); ++k) {
        Edge& edge = tx_.edge((*edges)[k]);
        for (FaceId& slot : edge.faces) {
          if (slot == plan.face) slot = part;
        }
      }
    }
    Face& old = tx_.face(plan.face);
    // §4.4: children[0] is the part left of the line direction p0 -> p1.
    old.children = plan.left_first ? std::array<FaceId, 2>{part_a, part_b}
                                   : std::array<FaceId, 2>{part_b, part_a};
    tx_.hide(plan.face);
    return crease_edge;
  }

  // Faces beside a split edge that are not split themselves (across a fold, or outside the
  // scope) gain the new vertex on that edge; they stay convex with a straight angle there.
  void add_vertices_beside(const std::vector<char>& is_split_face) {
    for (std::size_t k = 0; k < crossings_.size(); ++k) {
      const EdgeId e = crossings_[k].edge;
      const Edge parent = c_.edge(e);
      for (FaceId g : parent.faces) {
        if (!g.valid() || is_split_face[g.index()]) continue;
        const std::size_t slot = c_.edge_slot_in_face(g, e);
        Face& gf = tx_.face(g);
        const bool forwards = gf.vertices[slot] == parent.vertices[0];
        gf.vertices.insert(gf.vertices.begin() + static_cast<std::ptrdiff_t>(slot) + 1, split_[k].vertex);
        gf.edges[slot] = forwards ? split_[k].first : split_[k].second;
        gf.edges.insert(gf.edges.begin() + static_cast<std::ptrdiff_t>(slot) + 1,
                        forwards ? split_[k].second : split_[k].first);
      }
    }
  }

  Transaction& tx_;
  const Component& c_;
  Vector2d m0_, dir_;
  double snap_;
  std::vector<double> s_of_;
  std::vector<SplitPlan> plans_;
  std::vector<Crossing> crossings_;
  std::unordered_map<std::uint32_t, int> crossing_of_edge_;
  std::vector<SplitEdge> split_;
};

}  // namespace

// SPLIT (§4.1, §4.4) along the material line through m0 and m1, within `tx`: every face of the
// flat region around `seed` (or `seed` alone) that the line crosses is divided. Returns the new
// edges along the line. Throws InputError before changing anything if the line is unusable.
std::vector<EdgeId> crease_in(Transaction& tx, FaceId seed, const Vector2d& m0, const Vector2d& m1,
                              Crease::Scope scope, bool allow_existing) {
  const Component& c = tx.component();
  if ((m1 - m0).norm() < c.feature_tolerance()) {
    throw InputError("the crease points coincide; they must define a line");
  }
  LineSplit split(tx, m0, m1);
  if (split.plan(flat_region(c, seed, scope)) == 0) {
    bool touches = false;
    for (VertexId v : c.face(seed).vertices) touches = touches || split.s(v) == 0.0;
    if (touches && allow_existing) return {};
    if (!touches) {
      throw InputError("the crease line through " + geom::point_text(Vector2d(m0.x(), m0.y())) +
                       " and " + geom::point_text(Vector2d(m1.x(), m1.y())) + " misses face " +
                       to_string(seed) +
                       (scope == Crease::Scope::Region ? " and its flat region" : ""));
    }
    throw InputError("the crease line runs along existing edges of face " + to_string(seed) +
                     " (or touches only a corner); there is nothing to split");
  }
  return split.apply();
}

namespace {


std::uint32_t do_crease(Component& c, const Crease& op) {
  require_sheet(c);
  if (op.face) require_finite(*op.face, "crease face");
  require_finite(op.p0, "crease p0");
  require_finite(op.p1, "crease p1");
  if (op.p0.space != op.p1.space) {
    throw InputError("crease p0 and p1 must both be material points or both world points");
  }
  FaceId seed;
  if (op.face) {
    seed = resolve(c, *op.face);
  } else {
    const Vector3d mid = 0.5 * (op.p0.value + op.p1.value);
    seed = resolve(c, op.p0.space == PointSpec::Space::Material
                          ? FaceSelector::containing_material(mid.x(), mid.y())
                          : FaceSelector::containing(mid));
  }
  const Vector2d m0 = material_point(c, seed, op.p0);
  const Vector2d m1 = material_point(c, seed, op.p1);
  if ((m1 - m0).norm() < c.feature_tolerance()) {
    throw InputError("crease points p0 " + geom::point_text(op.p0.value) + " and p1 " + geom::point_text(op.p1.value) +
                     " coincide; they must define a line");
  }
  Transaction tx(c, op);
  tx.record().line_edges = crease_in(tx, seed, m0, m1, op.scope);
  return tx.commit();
}

// A vertex where the turning side meets the fixed side stays put while the rest turns, so it must
// lie on the axis to rounding, not only within the axis tolerance: one off it by more (a face of a
// stack folded nearly, not exactly, flat onto the line) would stretch the faces turning about it.
void refuse_hinge_near_the_line(const Component& c, const Axis& axis, EdgeId e, VertexId v) {
  const Vector3d p = c.position(v);
  const double off = geom::line_distance(axis.point, axis.direction, p);
  const double rounding = 1e-12 * std::max(c.length_scale(), p.cwiseAbs().maxCoeff());
  if (off <= rounding) return;
  throw InputError("vertex " + to_string(v) + " joins the turning side to the fixed side " +
                   format_significant(off, 3) + " m off the line of edge " + to_string(e) +
                   ": within the kernel's tolerance of the line but not on it (a nearly flat fold "
                   "left it there), so folding would stretch the faces hinged at it; fold that "
                   "fold flat or open it first");
}

// A fold angle so near flat (±pi) that no face of the turning side would lie farther than the
// axis tolerance from its flat position is made flat. Otherwise the faces would stack within the
// tolerance at which later operations take an edge as on a line, and a later fold along that line
// would turn them as one rigid stack about an axis their edges miss by up to the tolerance,
// stretching the faces hinged there.
double snap_to_flat(const Component& c, const Axis& axis, const Side& side, double target) {
  const double pi = std::numbers::pi;
  const double short_of_flat = pi - std::abs(target);
  if (short_of_flat <= 0.0) return target;
  double reach = 0.0;
  for (FaceId f : side.faces) {
    for (VertexId v : c.face(f).vertices) {
      reach = std::max(reach, geom::line_distance(axis.point, axis.direction, c.position(v)));
    }
  }
  // The chord of the missing angle at the farthest vertex, 2 r sin(short/2) ~ r * short.
  if (reach * short_of_flat > axis.tolerance) return target;
  return std::copysign(pi, target);
}

}  // namespace


// ROTATE (§4.1) within `tx`: sets the signed fold angle of edge `e` to `target` (radians; + valley)
// by turning every face connected to the moving side of the edge's line (`moving`, or by default
// the side of smaller area). Returns the hinge edges. Throws InputError before changing anything
// if the edge is a boundary, the line does not separate the paper, or a face would pass through
// another.
std::vector<EdgeId> fold_in(Transaction& tx, EdgeId e, double target, std::optional<FaceId> moving) {
  const Component& c = tx.component();
  const double pi = std::numbers::pi;
  const Edge hinge = c.edge(e);
  if (!hinge.is_interior()) {
    throw InputError("edge " + to_string(e) +
                     " is a boundary edge; fold needs a crease or fold edge");
  }
  Side side;
  if (moving) {
    side = side_of(c, e, *moving);
  } else {
    // The side of smaller area turns (the flap, not the sheet); ties turn faces[1]'s side.
    Side a = side_of(c, e, hinge.faces[0]);
    Side b = side_of(c, e, hinge.faces[1]);
    side = total_area(c, a.faces) < total_area(c, b.faces) ? std::move(a) : std::move(b);
  }
  Axis axis = axis_of(c, e);
  target = snap_to_flat(c, axis, side, target);
  // Hinge edges: one face turning, one staying. All lie on the axis by construction.
  std::vector<EdgeId> hinges;
  for (FaceId f : side.faces) {
    for (EdgeId he : c.face(f).edges) {
      const Edge& edge = c.edge(he);
      if (!edge.is_interior()) continue;
      const FaceId g = edge.faces[0] == f ? edge.faces[1] : edge.faces[0];
      if (!side.in[g.index()]) hinges.push_back(he);
    }
  }
  std::sort(hinges.begin(), hinges.end());
  hinges.erase(std::unique(hinges.begin(), hinges.end()), hinges.end());
  // The rotation axis runs through the two hinge vertices farthest apart: a short edge would
  // define its direction poorly, and vertices far along the line would leave the axis.
  {
    double lo = INFINITY, hi = -INFINITY;
    Vector3d p_lo = axis.point, p_hi = axis.point;
    for (EdgeId he : hinges) {
      for (VertexId v : c.edge(he).vertices) {
        const Vector3d p = c.position(v);
        const double t = (p - axis.point).dot(axis.direction);
        if (t < lo) { lo = t; p_lo = p; }
        if (t > hi) { hi = t; p_hi = p; }
      }
    }
    axis.point = p_lo;
    axis.direction = (p_hi - p_lo).normalized();
  }
  // Oriented so that a positive angle lifts the moving face towards the fixed face's front
  // (a = u_F x n_F); the fold angle then changes by -theta.
  const Vector3d u_fixed = inward_direction(c, axis, side.fixed_face);
  const Vector3d n_fixed = c.face_normal(side.fixed_face);
  const Vector3d rot_axis =
      u_fixed.cross(n_fixed).dot(axis.direction) >= 0.0 ? axis.direction : Vector3d(-axis.direction);
  const double theta = hinge.fold_angle_rad - target;

  // New fold angles of the hinge edges; refuse a turn that would push a face through another.
  std::vector<double> new_angles(hinges.size());
  for (std::size_t k = 0; k < hinges.size(); ++k) {
    const Edge& edge = c.edge(hinges[k]);
    PAPERCRAFT_ASSERT(on_axis(c, axis, edge), "hinge edge off the axis");
    if (hinges[k] == e) {
      new_angles[k] = target;
      continue;
    }
    const FaceId fixed = side.in[edge.faces[0].index()] ? edge.faces[1] : edge.faces[0];
    const Vector3d a2 = inward_direction(c, axis, fixed).cross(c.face_normal(fixed));
    const double orientation = a2.dot(rot_axis) >= 0.0 ? 1.0 : -1.0;
    double rho = edge.fold_angle_rad - theta * orientation;
    if (std::abs(rho) > pi * (1.0 + 1e-9)) {
      throw InputError("folding edge " + to_string(e) + " to " + format_significant(target * 180.0 / pi, 6) +
                       " degrees would turn edge " + to_string(hinges[k]) + " on the same line to " +
                       format_significant(rho * 180.0 / pi, 6) + " degrees, through face " + to_string(fixed));
    }
    new_angles[k] = std::clamp(rho, -pi, pi);
  }

  // Vertices shared with the fixed side stay put; they must lie on the axis.
  std::vector<char> moving_vertex(c.vertex_slots(), 0);
  for (FaceId f : side.faces) {
    for (VertexId v : c.face(f).vertices) moving_vertex[v.index()] = 1;
  }
  const std::vector<char> fixed_vertex = vertices_used_outside(c, side.in);
  for (std::size_t i = 0; i < moving_vertex.size(); ++i) {
    if (moving_vertex[i] && fixed_vertex[i]) {
      const VertexId v(static_cast<std::uint32_t>(i));
      if (!axis.contains(c.position(v))) {
        throw InputError("vertex " + to_string(v) + " joins the turning side to the fixed side off "
                         "the line of edge " + to_string(e) + "; folding would tear the paper there");
      }
      refuse_hinge_near_the_line(c, axis, e, v);
      moving_vertex[i] = 0;
    }
  }

  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(theta, rot_axis).toRotationMatrix();
  for (std::size_t i = 0; i < moving_vertex.size(); ++i) {
    if (!moving_vertex[i]) continue;
    Vertex& v = tx.vertex(VertexId(static_cast<std::uint32_t>(i)));
    v.position = axis.point + rotation * (v.position - axis.point);
  }
  for (std::size_t k = 0; k < hinges.size(); ++k) {
    Edge& edge = tx.edge(hinges[k]);
    edge.fold_angle_rad = new_angles[k];
    edge.kind = new_angles[k] == 0.0 ? EdgeKind::Crease : EdgeKind::Fold;
  }
  return hinges;
}

namespace {


std::uint32_t do_fold(Component& c, const Fold& op) {
  require_sheet(c);
  require_finite(op.edge, "fold edge");
  require_finite(op.angle_deg, "fold angle");
  if (op.moving_side) require_finite(*op.moving_side, "fold moving side");
  const double pi = std::numbers::pi;
  if (std::abs(op.angle_deg) > 180.0) {
    throw InputError("fold angle " + format_significant(op.angle_deg, 6) +
                     " degrees is outside [-180, 180] (a face cannot pass through another)");
  }
  const double target = std::clamp(op.angle_deg * (pi / 180.0), -pi, pi);
  const EdgeId e = find_edge(c, op.edge, EdgePreference::Interior);
  std::optional<FaceId> moving;
  if (op.moving_side) moving = resolve(c, *op.moving_side);
  Transaction tx(c, op);
  tx.record().line_edges = fold_in(tx, e, target, moving);
  return tx.commit();
}

std::uint32_t do_cut(Component& c, const Cut& op, std::optional<SplitOff>* split_off) {
  require_sheet(c);
  require_finite(op.edge, "cut edge");
  require_finite(op.side, "cut side");
  const EdgeId e = find_edge(c, op.edge, EdgePreference::Interior);
  if (!c.edge(e).is_interior()) {
    throw InputError("edge " + to_string(e) + " is a boundary edge; cut needs a crease or fold edge");
  }
  if (op.mode == Cut::Mode::NewComponent && op.new_component.empty()) {
    throw InputError("cut into a new component needs the new component's name ('into')");
  }
  const Side side = side_of(c, e, resolve(c, op.side));
  const std::vector<char> used_outside = vertices_used_outside(c, side.in);

  // The split-off part, copied before the source changes (fresh ids, provenance kept).
  if (op.mode == Cut::Mode::NewComponent && split_off) {
    SplitOff out;
    Component& nc = out.component;
    auto& nv = ComponentAccess::vertices(nc);
    auto& ne = ComponentAccess::edges(nc);
    auto& nf = ComponentAccess::faces(nc);
    std::unordered_map<std::uint32_t, VertexId> vmap;
    std::unordered_map<std::uint32_t, EdgeId> emap;
    for (FaceId f : side.faces) {
      const Face& face = c.face(f);
      Face copy;
      for (VertexId v : face.vertices) {
        auto [it, inserted] = vmap.emplace(v.value, VertexId(static_cast<std::uint32_t>(nv.size())));
        if (inserted) {
          Vertex vc = c.vertex(v);
          vc.created_by = kNoOperation;
          vc.hidden_by = kNoOperation;
          nv.push_back(vc);
          out.vertex_origin.push_back(v);
        }
        copy.vertices.push_back(it->second);
      }
      const FaceId nfid(static_cast<std::uint32_t>(nf.size()));
      for (std::size_t k = 0; k < face.edges.size(); ++k) {
        const EdgeId oe = face.edges[k];
        auto [it, inserted] = emap.emplace(oe.value, EdgeId(static_cast<std::uint32_t>(ne.size())));
        if (inserted) {
          Edge ec;
          ec.created_by = kNoOperation;
          // Orient the copy so its first face traverses it forwards.
          ec.vertices = {copy.vertices[k], copy.vertices[(k + 1) % face.vertices.size()]};
          ec.faces[0] = nfid;
          ne.push_back(ec);
          out.edge_origin.push_back(oe);
        } else {
          Edge& ec = ne[it->second.index()];
          ec.faces[1] = nfid;
          const Edge& original = c.edge(oe);
          ec.kind = original.kind;
          // The copy's faces[0] may be the original's faces[1]: the angle is symmetric.
          ec.fold_angle_rad = original.fold_angle_rad;
        }
        copy.edges.push_back(it->second);
      }
      copy.appearance = face.appearance;
      nf.push_back(std::move(copy));
      out.face_origin.push_back(f);
    }
    ComponentAccess::length_scale(nc) = c.length_scale();
    ComponentAccess::has_sheet(nc) = c.has_sheet();
    *split_off = std::move(out);
  }

  Transaction tx(c, op);
  std::vector<EdgeId> hinges;
  for (FaceId f : side.faces) {
    for (EdgeId he : c.face(f).edges) {
      const Edge edge = c.edge(he);
      const FaceId g = edge.faces[0] == f ? edge.faces[1] : edge.faces[0];
      if (g.valid() && !side.in[g.index()]) {
        // The remaining face keeps the edge as a boundary, traversing it forwards.
        Edge& me = tx.edge(he);
        if (me.faces[0] == f) {
          me.faces[0] = me.faces[1];
          std::swap(me.vertices[0], me.vertices[1]);
        }
        me.faces[1] = FaceId();
        me.kind = EdgeKind::Boundary;
        me.fold_angle_rad = 0.0;
        hinges.push_back(he);
      } else if (c.edge(he).state == ElementState::Live) {
        tx.hide(he);
      }
    }
    for (VertexId v : c.face(f).vertices) {
      if (!used_outside[v.index()] && c.vertex(v).state == ElementState::Live) tx.hide(v);
    }
    tx.hide(f);
  }
  std::sort(hinges.begin(), hinges.end());
  tx.record().line_edges = std::move(hinges);
  if (op.mode == Cut::Mode::NewComponent) tx.record().split_off_component = op.new_component;
  return tx.commit();
}

}  // namespace


// EXTEND (§4.1) within `tx`: a new face on boundary edge `e` reaching the material points q0 and
// q1 (one triangle if they coincide), coplanar with the edge's face and joined to it by a crease.
// Returns the new face.
FaceId extend_in(Transaction& tx, EdgeId e, const Vector2d& q0, const Vector2d& q1) {
  const Component& c = tx.component();
  const Edge edge = c.edge(e);
  if (edge.is_interior()) {
    throw InputError("edge " + to_string(e) + " is a " + to_string(edge.kind) +
                     "; extend needs a boundary edge");
  }
  const FaceId f = edge.faces[0];
  const VertexId a = edge.vertices[0], b = edge.vertices[1];  // f traverses a -> b
  const Vector2d ma = c.material(a), mb = c.material(b);
  const double len = (mb - ma).norm();
  const double tol = c.feature_tolerance();
  for (const auto& [q, name] : {std::make_pair(q0, "p0"), std::make_pair(q1, "p1")}) {
    const double outward = -geom::cross2(mb - ma, q - ma) / len;
    if (outward < tol) {
      throw InputError(std::string("extend ") + name + " " +
                       geom::point_text(Vector2d(q.x(), q.y())) +
                       " (material) is not outside edge " + to_string(e) + " of face " +
                       to_string(f) + "; the new face must lie beyond the boundary edge");
    }
  }
  std::vector<Vector2d> extra;
  if ((q1 - q0).norm() < tol) {
    extra = {q0};
  } else {
    // The new face is (b, a, q_a, q_b): pick the order of p0, p1 that makes it convex.
    const std::vector<Vector2d> first{mb, ma, q0, q1}, second{mb, ma, q1, q0};
    const double ctol = 1e-9 * c.length_scale();
    if (geom::is_convex_ccw(first, ctol) && geom::signed_area(first) > 0.0) {
      extra = {q0, q1};
    } else if (geom::is_convex_ccw(second, ctol) && geom::signed_area(second) > 0.0) {
      extra = {q1, q0};
    } else {
      throw InputError("extend points p0 and p1 make a non-convex face with edge " + to_string(e) +
                       " (faces must be convex, §3.2)");
    }
  }
  std::vector<Vector2d> poly{mb, ma};
  poly.insert(poly.end(), extra.begin(), extra.end());
  if (geom::convex_width(poly) < tol) {
    throw InputError("the extension of edge " + to_string(e) + " would be narrower than " +
                     format_significant(tol, 6) + " m");
  }
  const FaceFrame frame = c.face_frame(f);
  std::vector<VertexId> fv{b, a};
  for (const Vector2d& q : extra) fv.push_back(tx.add_vertex(frame.to_world(q), q));
  std::vector<EdgeId> fe{e};
  for (std::size_t k = 1; k < fv.size(); ++k) {
    fe.push_back(tx.add_edge(fv[k], fv[(k + 1) % fv.size()], EdgeKind::Boundary, 0.0));
  }
  const FaceId nf = tx.add_face(fv, fe);
  for (std::size_t k = 1; k < fe.size(); ++k) tx.edge(fe[k]).faces[0] = nf;
  Edge& shared = tx.edge(e);
  shared.faces[1] = nf;
  shared.kind = EdgeKind::Crease;
  shared.fold_angle_rad = 0.0;
  return nf;
}

namespace {

std::uint32_t do_extend(Component& c, const Extend& op) {
  require_sheet(c);
  require_finite(op.edge, "extend edge");
  require_finite(op.p0, "extend p0");
  require_finite(op.p1, "extend p1");
  const EdgeId e = find_edge(c, op.edge, EdgePreference::Boundary);
  const FaceId f = c.edge(e).faces[0];
  const Vector2d q0 = material_point(c, f, op.p0);
  const Vector2d q1 = material_point(c, f, op.p1);
  Transaction tx(c, op);
  extend_in(tx, e, q0, q1);
  return tx.commit();
}

std::uint32_t do_transform(Component& c, const Transform& op) {
  require_geometry(c);
  require_finite(op.axis, "transform axis");
  require_finite(op.angle_deg, "transform angle");
  require_finite(op.pivot, "transform pivot");
  require_finite(op.translation, "transform translation");
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  if (op.angle_deg != 0.0) {
    if (op.axis.norm() == 0.0) throw InputError("transform axis is zero but the angle is not");
    rotation = Eigen::AngleAxisd(op.angle_deg * (std::numbers::pi / 180.0), op.axis.normalized())
                   .toRotationMatrix();
  }
  Transaction tx(c, op);
  for (VertexId v : c.live_vertices()) {
    Vertex& data = tx.vertex(v);
    data.position = op.pivot + rotation * (data.position - op.pivot) + op.translation;
  }
  return tx.commit();
}

std::uint32_t do_undo(Component& c) {
  if (!c.can_undo()) {
    throw InputError(c.applied_count() == 0 && !c.empty()
                         ? "nothing to undo (this component was split off from another; undo "
                           "that cut instead)"
                         : "nothing to undo");
  }
  auto& vs = ComponentAccess::vertices(c);
  auto& es = ComponentAccess::edges(c);
  auto& fs = ComponentAccess::faces(c);
  auto& applied = ComponentAccess::applied(c);
  const OperationRecord& r = ComponentAccess::records(c)[applied - 1];
  for (const auto& [id, data] : r.vertices_before) vs[id.index()] = data;
  for (const auto& [id, data] : r.edges_before) es[id.index()] = data;
  for (const auto& [id, data] : r.faces_before) fs[id.index()] = data;
  for (VertexId v : r.created.vertices) vs[v.index()].state = ElementState::Absent;
  for (EdgeId e : r.created.edges) es[e.index()].state = ElementState::Absent;
  for (FaceId f : r.created.faces) fs[f.index()].state = ElementState::Absent;
  ComponentAccess::length_scale(c) = r.header_before.length_scale;
  ComponentAccess::has_sheet(c) = r.header_before.has_sheet;
  --applied;
  return r.index;
}

std::uint32_t do_redo(Component& c) {
  if (!c.can_redo()) throw InputError("nothing to redo");
  auto& vs = ComponentAccess::vertices(c);
  auto& es = ComponentAccess::edges(c);
  auto& fs = ComponentAccess::faces(c);
  auto& applied = ComponentAccess::applied(c);
  const OperationRecord& r = ComponentAccess::records(c)[applied];
  for (const auto& [id, data] : r.vertices_after) vs[id.index()] = data;
  for (const auto& [id, data] : r.edges_after) es[id.index()] = data;
  for (const auto& [id, data] : r.faces_after) fs[id.index()] = data;
  ComponentAccess::length_scale(c) = r.header_after.length_scale;
  ComponentAccess::has_sheet(c) = r.header_after.has_sheet;
  ++applied;
  return r.index;
}

}  // namespace

// --- public API --------------------------------------------------------------------------------

FaceId resolve(const Component& c, const FaceSelector& s) {
  switch (s.kind) {
    case FaceSelector::Kind::Id: {
      const Face& face = c.face(s.id);  // throws for unallocated ids
      if (face.state == ElementState::Live) return s.id;
      if (face.state == ElementState::Absent) {
        throw InputError("face " + to_string(s.id) + " was created by an operation that is undone");
      }
      if (face.children[0].valid()) {
        throw InputError("face " + to_string(s.id) + " was split by operation " +
                         std::to_string(face.hidden_by) + " into " + to_string(face.children[0]) +
                         " and " + to_string(face.children[1]) + "; name one of them");
      }
      throw InputError("face " + to_string(s.id) + " was removed by operation " +
                       std::to_string(face.hidden_by));
    }
    case FaceSelector::Kind::ContainsMaterialPoint:
    case FaceSelector::Kind::ContainsPoint: {
      const bool material = s.kind == FaceSelector::Kind::ContainsMaterialPoint;
      const double tol = 1e-9 * c.length_scale();
      const double plane_tol = 1e-6 * c.length_scale();
      FaceId best;
      double best_score = INFINITY;
      for (FaceId f : c.live_faces()) {
        const Face& face = c.face(f);
        Vector2d q;
        double off_plane = 0.0;
        if (material) {
          q = s.point.head<2>();
        } else {
          const FaceFrame frame = c.face_frame(f);
          off_plane = std::abs(frame.distance_to_plane(s.point));
          if (off_plane > plane_tol) continue;
          q = frame.to_material(s.point);
        }
        std::vector<Vector2d> poly;
        for (VertexId v : face.vertices) poly.push_back(c.material(v));
        if (!geom::convex_contains(poly, q, tol)) continue;
        // Prefer the face nearest the point's plane, then the lowest id (deterministic).
        if (off_plane < best_score - 1e-12 * c.length_scale()) {
          best = f;
          best_score = off_plane;
        }
      }
      if (!best.valid()) {
        throw InputError("no face contains " + std::string(material ? "material" : "world") +
                         " point " + geom::point_text(s.point, material));
      }
      return best;
    }
  }
  throw InvariantError("unknown face selector");
}

EdgeId resolve(const Component& c, const EdgeSelector& s) {
  return find_edge(c, s, EdgePreference::Any);
}

Eigen::Vector2d material_point(const Component& c, FaceId f, const PointSpec& p) {
  if (p.space == PointSpec::Space::Material) return p.value.head<2>();
  const FaceFrame frame = c.face_frame(f);
  const double off = frame.distance_to_plane(p.value);
  if (std::abs(off) > 1e-6 * c.length_scale()) {
    throw InputError("world point " + geom::point_text(p.value) + " is " + format_significant(std::abs(off), 6) +
                     " m from the plane of face " + to_string(f) +
                     " (project touches onto the face's plane first)");
  }
  return frame.to_material(p.value);
}

std::vector<FaceId> hinge_side(const Component& c, EdgeId hinge, FaceId moving) {
  return side_of(c, hinge, moving).faces;
}

ApplyResult apply(Component& c, const Operation& op) {
  const std::size_t log_index = c.log().size();
  ApplyResult result;
  try {
    struct Visitor {
      Component& c;
      ApplyResult& result;
      void operator()(const CreateSheet& o) { result.record_index = do_create_sheet(c, o); }
      void operator()(const Crease& o) { result.record_index = do_crease(c, o); }
      void operator()(const Fold& o) { result.record_index = do_fold(c, o); }
      void operator()(const Cut& o) { result.record_index = do_cut(c, o, &result.split_off); }
      void operator()(const Extend& o) { result.record_index = do_extend(c, o); }
      void operator()(const Transform& o) { result.record_index = do_transform(c, o); }
      void operator()(const ImportMesh& o) { result.record_index = detail::import_mesh(c, o); }
      void operator()(const CornerFold& o) { result.record_index = detail::corner_fold(c, o); }
      void operator()(const EdgeFold& o) { result.record_index = detail::edge_fold(c, o); }
      void operator()(const AngledFold& o) { result.record_index = detail::angled_fold(c, o); }
      void operator()(const Bend& o) { result.record_index = detail::bend(c, o); }
      void operator()(const SymmetricFold& o) { result.record_index = detail::symmetric_fold(c, o); }
      void operator()(const MovePeak& o) { result.record_index = detail::move_peak(c, o); }
      void operator()(const Bridge& o) { result.record_index = detail::bridge(c, o); }
      void operator()(const ExtendFace& o) { result.record_index = detail::extend_face(c, o); }
      void operator()(const ExtendComponent& o) { result.record_index = detail::extend_component(c, o); }
      void operator()(const Scale& o) { result.record_index = detail::scale(c, o); }
      void operator()(const Paint& o) { result.record_index = detail::paint(c, o); }
      void operator()(const Undo&) { result.record_index = do_undo(c); }
      void operator()(const Redo&) { result.record_index = do_redo(c); }
    };
    std::visit(Visitor{c, result}, op);
  } catch (const InputError& error) {
    throw error.within("operation " + std::to_string(log_index) + " (" + operation_name(op) + ")");
  }
  ComponentAccess::log(c).push_back(op);
  return result;
}

std::uint32_t create_sheet(Component& c, const CreateSheet& op) { return apply(c, op).record_index; }
std::uint32_t crease(Component& c, const Crease& op) { return apply(c, op).record_index; }
std::uint32_t fold(Component& c, const Fold& op) { return apply(c, op).record_index; }
std::uint32_t extend(Component& c, const Extend& op) { return apply(c, op).record_index; }
std::uint32_t transform(Component& c, const Transform& op) { return apply(c, op).record_index; }
std::uint32_t cut(Component& c, const Cut& op, std::optional<SplitOff>* split_off) {
  ApplyResult r = apply(c, op);
  if (split_off) *split_off = std::move(r.split_off);
  return r.record_index;
}
std::uint32_t undo(Component& c) { return apply(c, Undo{}).record_index; }
std::uint32_t redo(Component& c) { return apply(c, Redo{}).record_index; }

namespace detail {
EdgeId resolve_edge(const Component& c, const EdgeSelector& s, EdgePreference preference) {
  return model::find_edge(c, s, preference);
}
void require_sheet(const Component& c) { model::require_sheet(c); }
void require_geometry(const Component& c) { model::require_geometry(c); }
void require_finite(double x, const std::string& what) { model::require_finite(x, what); }
void require_finite(const Vector3d& p, const std::string& what) { model::require_finite(p, what); }
void require_finite(const PointSpec& p, const std::string& what) { model::require_finite(p, what); }
void require_finite(const FaceSelector& s, const std::string& what) { model::require_finite(s, what); }
void require_finite(const EdgeSelector& s, const std::string& what) { model::require_finite(s, what); }
EdgeId live_descendant(const Component& c, EdgeId e) { return model::live_descendant(c, e); }
}  // namespace detail

}  // namespace papercraft::model
