#pragma once
// Internal: every mutation of a component goes through a Transaction, which keeps the before
// image of each element on first touch. commit() turns the touched set into a history record
// (created / hidden / changed, with before and after images, §4.4); destroying an uncommitted
// transaction rolls every change back, so a failing operation leaves the component untouched.

#include <unordered_map>

#include "papercraft/model/component.hpp"

namespace papercraft::model {

/// Internal access to a component's storage, for the kernel's own sources and tests.
struct ComponentAccess {
  static std::vector<Vertex>& vertices(Component& c) { return c.vertices_; }
  static std::vector<Edge>& edges(Component& c) { return c.edges_; }
  static std::vector<Face>& faces(Component& c) { return c.faces_; }
  static std::vector<OperationRecord>& records(Component& c) { return c.records_; }
  static std::size_t& applied(Component& c) { return c.applied_; }
  static std::vector<Operation>& log(Component& c) { return c.log_; }
  static double& length_scale(Component& c) { return c.length_scale_; }
  static bool& has_sheet(Component& c) { return c.has_sheet_; }
};

/// "sheets must be 0.0001 m to 10000 m across (the kernel's range, ...)": the reason of every
/// refusal of a length scale outside kGeometryRange.
std::string geometry_range_text();

class Transaction {
 public:
  Transaction(Component& component, Operation operation);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();

  const Component& component() const { return c_; }
  /// Index the record will have when committed (also `created_by` of new elements).
  std::uint32_t index() const { return index_; }

  /// Write access; the first call for an element records its before image. References are
  /// invalidated by add_*().
  Vertex& vertex(VertexId v);
  Edge& edge(EdgeId e);
  Face& face(FaceId f);

  VertexId add_vertex(const Eigen::Vector3d& position, const Eigen::Vector2d& material);
  EdgeId add_edge(VertexId a, VertexId b, EdgeKind kind, double fold_angle_rad);
  FaceId add_face(std::vector<VertexId> vertices, std::vector<EdgeId> edges);

  void hide(VertexId v);
  void hide(EdgeId e);
  void hide(FaceId f);

  void set_length_scale(double scale);
  void set_has_sheet(bool sheet);
  OperationRecord& record() { return record_; }

  /// Finalises the record and appends it; returns its index. InputError (and the transaction
  /// rolls back) if the operation leaves the kernel's range (kGeometryRange).
  std::uint32_t commit();

 private:
  void check_range() const;
  void check_vertex_range(VertexId v, const Vertex& data, double limit) const;

  template <class IdT, class Elem>
  Elem& touch(std::vector<Elem>& storage, std::size_t first_new,
              std::unordered_map<std::uint32_t, std::size_t>& seen,
              std::vector<std::pair<IdT, Elem>>& before, IdT id);

  Component& c_;
  std::uint32_t index_;
  OperationRecord record_;
  std::size_t first_new_vertex_, first_new_edge_, first_new_face_;
  std::unordered_map<std::uint32_t, std::size_t> seen_vertices_, seen_edges_, seen_faces_;
  OperationRecord::Header header_before_;
  bool committed_ = false;
};

}  // namespace papercraft::model
