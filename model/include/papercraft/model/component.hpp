#pragma once
// The paper kernel (PaperCraft3D §3.2, §4.3, §4.4): a component of convex planar faces, edges
// and vertices with stable ids, material (flat-sheet) coordinates for every vertex, and the
// history of every operation.
//
// Storage follows CGAL's Surface_mesh / pmp-library / geometry-central: flat attribute arrays
// indexed by typed handles instead of the paper's maps of pointers (§4.3). Elements are never
// erased: a face that is split stays as a hidden parent of its two children (Fig. 5), and an
// element created by an operation that was undone stays as an absent slot, so ids are never
// reused.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/model/ids.hpp"
#include "papercraft/model/operation.hpp"

namespace papercraft::model {

/// §3.2: "Every edge ... is classified as a boundary edge (belongs to a single face ...), a fold
/// (between two non-coplanar faces), or a crease (between two coplanar faces)." An edge whose two
/// faces are folded flat over each other (fold angle ±π) is a Fold here with is_folded_flat();
/// the paper counts such edges as boundary edges when it looks for corners.
enum class EdgeKind : std::uint8_t { Boundary, Crease, Fold };

/// Live: part of the current model. Hidden: replaced or removed by an operation, kept as history
/// (§4.4: "the parent face f0 is labeled as hidden"). Absent: created by an operation that has
/// been undone; the slot keeps its id reserved.
enum class ElementState : std::uint8_t { Live, Hidden, Absent };

constexpr std::uint32_t kNoOperation = 0xFFFFFFFFu;

struct Vertex {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, metres
  Eigen::Vector2d material = Eigen::Vector2d::Zero();  // on the flat sheet, metres
  ElementState state = ElementState::Live;
  std::uint32_t created_by = kNoOperation;  // index of the history record
  std::uint32_t hidden_by = kNoOperation;
  bool operator==(const Vertex&) const = default;
};

struct Edge {
  std::array<VertexId, 2> vertices;
  /// faces[0] traverses the edge from vertices[0] to vertices[1] in its counter-clockwise
  /// (front-side) order; faces[1], if valid, traverses it the other way.
  std::array<FaceId, 2> faces;
  EdgeKind kind = EdgeKind::Boundary;
  double fold_angle_rad = 0.0;  // signed: + valley, - mountain (FOLD convention)
  EdgeId parent;
  std::array<EdgeId, 2> children;
  ElementState state = ElementState::Live;
  std::uint32_t created_by = kNoOperation;
  std::uint32_t hidden_by = kNoOperation;

  bool is_interior() const { return faces[1].valid(); }
  bool operator==(const Edge&) const = default;
};

struct Face {
  /// Counter-clockwise in material coordinates; the front normal follows the right-hand rule.
  std::vector<VertexId> vertices;
  /// edges[i] joins vertices[i] and vertices[(i + 1) % n].
  std::vector<EdgeId> edges;
  FaceId parent;
  std::array<FaceId, 2> children;  // §4.4: "Each face has a parent face and two children"
  ElementState state = ElementState::Live;
  std::uint32_t created_by = kNoOperation;
  std::uint32_t hidden_by = kNoOperation;
  /// §4.2 colour/texture: an index into the scene's appearance table, -1 for the component's
  /// own colour. Children of a split keep their parent's.
  std::int32_t appearance = -1;
  bool operator==(const Face&) const = default;
};

/// The strips of a fold, bend or symmetric fold made by one record: the lines (one edge each, in
/// order along `direction_m`), where they lie on the sheet, and how the chain was solved, so a
/// later operation (MovePeak) can turn the same strips again.
struct StripChain {
  enum class Kind { Single, Bend, SymmetricFold, SymmetricBend };
  Kind kind = Kind::Single;
  std::vector<EdgeId> lines;           // one edge on each line, base first
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();     // material point on the first line
  Eigen::Vector2d direction_m = Eigen::Vector2d::UnitX();  // unit, across the lines
  std::vector<double> offsets_m;       // of each line from the first, along direction_m
  std::vector<double> angles_rad;      // signed fold angle at each line
  double total_width_m = 0.0;          // material width the chain spans (bends: to the corner)
  int strips_per_half = 0;             // symmetric bends
  bool operator==(const StripChain&) const = default;
};

/// Ids grouped by element type.
struct ElementSets {
  std::vector<VertexId> vertices;
  std::vector<EdgeId> edges;
  std::vector<FaceId> faces;
  bool empty() const { return vertices.empty() && edges.empty() && faces.empty(); }
  bool operator==(const ElementSets&) const = default;
};

/// §4.4: a record per operation of what it created, hid and changed, plus the before and after
/// images that let undo restore the exact previous state and redo reproduce the exact result.
struct OperationRecord {
  std::uint32_t index = 0;
  Operation operation;
  ElementSets created;
  ElementSets hidden;   // live before, hidden after
  ElementSets changed;  // live before and after, with different data
  /// Crease: the new edges along the line. Fold and cut: the hinge edges.
  std::vector<EdgeId> line_edges;
  /// Cut into a new component: the name it was given.
  std::string split_off_component;
  /// Folds, bends and symmetric folds: the strips they made.
  std::optional<StripChain> chain;

  // Undo data (before images of every pre-existing element touched, after images of every
  // element touched or created).
  std::vector<std::pair<VertexId, Vertex>> vertices_before, vertices_after;
  std::vector<std::pair<EdgeId, Edge>> edges_before, edges_after;
  std::vector<std::pair<FaceId, Face>> faces_before, faces_after;
  struct Header {
    double length_scale = 0.0;
    bool has_sheet = false;
    bool operator==(const Header&) const = default;
  };
  Header header_before, header_after;
};

/// An isometry from material coordinates of one face to world coordinates (and back).
struct FaceFrame {
  Eigen::Vector3d origin;  // world position of material point `material_origin`
  Eigen::Vector2d material_origin;
  Eigen::Vector3d axis_u, axis_v, normal;  // world images of material +u, +v, and the front normal
  Eigen::Vector3d to_world(const Eigen::Vector2d& m) const {
    const Eigen::Vector2d d = m - material_origin;
    return origin + d.x() * axis_u + d.y() * axis_v;
  }
  Eigen::Vector2d to_material(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return material_origin + Eigen::Vector2d(d.dot(axis_u), d.dot(axis_v));
  }
  double distance_to_plane(const Eigen::Vector3d& p) const { return (p - origin).dot(normal); }
};

/// The kernel's working range, one factor either way: a component's length scale (its sheet's
/// extent) lies in [1 / kGeometryRange, kGeometryRange] metres, and every coordinate of its
/// vertices, in the world and on the sheet, lies within kGeometryRange length scales of the
/// origin. Rounding of such a coordinate (2.2e-16 x 1e4 = 2.2e-12 length scales) stays under the
/// smallest tolerance (snap_tolerance, 1e-11 length scales), and areas and their squares stay far
/// from overflow and underflow. Every operation that would leave the range is refused with an
/// InputError (docs/scene-format.md, "Range").
inline constexpr double kGeometryRange = 1e4;

class Component {
 public:
  Component() = default;

  // --- elements ---------------------------------------------------------------------------
  /// Number of ids ever allocated (live, hidden and absent).
  std::size_t vertex_slots() const { return vertices_.size(); }
  std::size_t edge_slots() const { return edges_.size(); }
  std::size_t face_slots() const { return faces_.size(); }

  /// Element data by id; throws InputError naming the id if it was never allocated.
  const Vertex& vertex(VertexId v) const;
  const Edge& edge(EdgeId e) const;
  const Face& face(FaceId f) const;

  bool is_live(VertexId v) const { return v.index() < vertices_.size() && vertices_[v.index()].state == ElementState::Live; }
  bool is_live(EdgeId e) const { return e.index() < edges_.size() && edges_[e.index()].state == ElementState::Live; }
  bool is_live(FaceId f) const { return f.index() < faces_.size() && faces_[f.index()].state == ElementState::Live; }

  std::vector<VertexId> live_vertices() const;
  std::vector<EdgeId> live_edges() const;
  std::vector<FaceId> live_faces() const;
  std::size_t live_face_count() const;
  bool empty() const { return faces_.empty() || live_face_count() == 0; }

  // --- geometry (derived, never stored) -------------------------------------------------------
  Eigen::Vector3d position(VertexId v) const { return vertex(v).position; }
  Eigen::Vector2d material(VertexId v) const { return vertex(v).material; }
  /// Unit front normal (Newell's method).
  Eigen::Vector3d face_normal(FaceId f) const;
  Eigen::Vector3d face_centroid(FaceId f) const;       // vertex average, as §5.2 Eq. 3 uses
  Eigen::Vector2d face_material_centroid(FaceId f) const;
  double face_area(FaceId f) const;                    // 3D
  double face_material_area(FaceId f) const;           // signed, > 0 for CCW
  FaceFrame face_frame(FaceId f) const;
  /// The index of `e` in face `f`'s edge list; throws InvariantError if absent.
  std::size_t edge_slot_in_face(FaceId f, EdgeId e) const;
  /// The other face of an interior edge.
  FaceId other_face(EdgeId e, FaceId f) const;
  /// Signed dihedral fold angle measured from the geometry (valley > 0). Its sign is undefined
  /// when the faces are coplanar or folded flat; the stored fold_angle_rad is authoritative.
  double measured_fold_angle(EdgeId e) const;
  static bool is_folded_flat(const Edge& e);

  /// Length scale of the component (the extent of its sheet), the base of every tolerance.
  double length_scale() const { return length_scale_; }
  /// True if the component is made from a flat sheet (create_sheet, or a mesh imported with
  /// material coordinates): material coordinates are meaningful and paper operations apply.
  /// An imported mesh without a development has no sheet.
  bool has_sheet() const { return has_sheet_; }
  /// Points closer than this to a crease line count as on it (rounding-level).
  double snap_tolerance() const { return 1e-11 * length_scale_; }
  /// Edges within this of a fold axis lie on it.
  double axis_tolerance() const { return 1e-9 * length_scale_; }
  /// No operation may create a face narrower than this (slivers are refused).
  double feature_tolerance() const { return 1e-6 * length_scale_; }

  // --- history ------------------------------------------------------------------------------
  /// Every record, including undone ones waiting for redo after the applied ones.
  const std::vector<OperationRecord>& records() const { return records_; }
  std::size_t applied_count() const { return applied_; }
  bool can_undo() const { return applied_ > 0; }
  bool can_redo() const { return applied_ < records_.size(); }
  /// The operation log as it was given (including undo/redo entries): what a scene file stores.
  const std::vector<Operation>& log() const { return log_; }

  // --- validation ---------------------------------------------------------------------------
  /// Validates every structural, geometric and history invariant; throws InvariantError naming
  /// the first violation. Cheap enough to run after every operation in tests.
  void check_invariants() const;

  /// True if both components hold the same elements (absent slots ignored), the same applied
  /// history and the same length scale, compared exactly (bit for bit on coordinates).
  static bool same_state(const Component& a, const Component& b, std::string* difference = nullptr);

 private:
  friend class Transaction;
  friend struct ComponentAccess;  // operations (model/src) and tests

  std::vector<Vertex> vertices_;
  std::vector<Edge> edges_;
  std::vector<Face> faces_;
  std::vector<OperationRecord> records_;
  std::size_t applied_ = 0;
  std::vector<Operation> log_;
  double length_scale_ = 0.0;
  bool has_sheet_ = false;
};

std::string to_string(EdgeKind kind);

}  // namespace papercraft::model
