#include "transaction.hpp"

#include <cmath>

#include "geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::model {

Transaction::Transaction(Component& component, Operation operation)
    : c_(component),
      index_(static_cast<std::uint32_t>(ComponentAccess::applied(component))),
      first_new_vertex_(ComponentAccess::vertices(component).size()),
      first_new_edge_(ComponentAccess::edges(component).size()),
      first_new_face_(ComponentAccess::faces(component).size()),
      header_before_{ComponentAccess::length_scale(component), ComponentAccess::has_sheet(component)} {
  record_.index = index_;
  record_.operation = std::move(operation);
}

Transaction::~Transaction() {
  if (committed_) return;
  // Roll back: before images restore touched elements; created elements were appended at the
  // end and are dropped (their ids were never published).
  auto& vs = ComponentAccess::vertices(c_);
  auto& es = ComponentAccess::edges(c_);
  auto& fs = ComponentAccess::faces(c_);
  for (auto& [id, data] : record_.vertices_before) vs[id.index()] = data;
  for (auto& [id, data] : record_.edges_before) es[id.index()] = data;
  for (auto& [id, data] : record_.faces_before) fs[id.index()] = data;
  vs.resize(first_new_vertex_);
  es.resize(first_new_edge_);
  fs.resize(first_new_face_);
  ComponentAccess::length_scale(c_) = header_before_.length_scale;
  ComponentAccess::has_sheet(c_) = header_before_.has_sheet;
}

template <class IdT, class Elem>
Elem& Transaction::touch(std::vector<Elem>& storage, std::size_t first_new,
                         std::unordered_map<std::uint32_t, std::size_t>& seen,
                         std::vector<std::pair<IdT, Elem>>& before, IdT id) {
  PAPERCRAFT_ASSERT(id.valid() && id.index() < storage.size(),
                    "transaction touches unallocated " + to_string(id));
  if (id.index() < first_new && seen.emplace(id.value, before.size()).second) {
    before.emplace_back(id, storage[id.index()]);
  }
  return storage[id.index()];
}

Vertex& Transaction::vertex(VertexId v) {
  return touch(ComponentAccess::vertices(c_), first_new_vertex_, seen_vertices_,
               record_.vertices_before, v);
}
Edge& Transaction::edge(EdgeId e) {
  return touch(ComponentAccess::edges(c_), first_new_edge_, seen_edges_, record_.edges_before, e);
}
Face& Transaction::face(FaceId f) {
  return touch(ComponentAccess::faces(c_), first_new_face_, seen_faces_, record_.faces_before, f);
}

VertexId Transaction::add_vertex(const Eigen::Vector3d& position, const Eigen::Vector2d& material) {
  auto& vs = ComponentAccess::vertices(c_);
  Vertex v;
  v.position = position;
  v.material = material;
  v.created_by = index_;
  vs.push_back(v);
  return VertexId(static_cast<std::uint32_t>(vs.size() - 1));
}

EdgeId Transaction::add_edge(VertexId a, VertexId b, EdgeKind kind, double fold_angle_rad) {
  auto& es = ComponentAccess::edges(c_);
  Edge e;
  e.vertices = {a, b};
  e.kind = kind;
  e.fold_angle_rad = fold_angle_rad;
  e.created_by = index_;
  es.push_back(e);
  return EdgeId(static_cast<std::uint32_t>(es.size() - 1));
}

FaceId Transaction::add_face(std::vector<VertexId> vertices, std::vector<EdgeId> edges) {
  auto& fs = ComponentAccess::faces(c_);
  Face f;
  f.vertices = std::move(vertices);
  f.edges = std::move(edges);
  f.created_by = index_;
  fs.push_back(std::move(f));
  return FaceId(static_cast<std::uint32_t>(fs.size() - 1));
}

void Transaction::hide(VertexId v) {
  Vertex& data = vertex(v);
  data.state = ElementState::Hidden;
  data.hidden_by = index_;
}
void Transaction::hide(EdgeId e) {
  Edge& data = edge(e);
  data.state = ElementState::Hidden;
  data.hidden_by = index_;
}
void Transaction::hide(FaceId f) {
  Face& data = face(f);
  data.state = ElementState::Hidden;
  data.hidden_by = index_;
}

void Transaction::set_length_scale(double scale) { ComponentAccess::length_scale(c_) = scale; }
void Transaction::set_has_sheet(bool sheet) { ComponentAccess::has_sheet(c_) = sheet; }

namespace {

// Splits the touched elements into hidden and changed; drops images of elements left equal.
template <class IdT, class Elem>
void classify(const std::vector<Elem>& storage, std::size_t first_new,
              std::vector<std::pair<IdT, Elem>>& before, std::vector<std::pair<IdT, Elem>>& after,
              std::vector<IdT>& created, std::vector<IdT>& hidden, std::vector<IdT>& changed) {
  std::vector<std::pair<IdT, Elem>> kept;
  kept.reserve(before.size());
  for (auto& [id, old] : before) {
    const Elem& now = storage[id.index()];
    if (now == old) continue;
    if (old.state == ElementState::Live && now.state == ElementState::Hidden) {
      hidden.push_back(id);
    } else {
      changed.push_back(id);
    }
    after.emplace_back(id, now);
    kept.emplace_back(id, std::move(old));
  }
  before = std::move(kept);
  for (std::size_t i = first_new; i < storage.size(); ++i) {
    const IdT id(static_cast<std::uint32_t>(i));
    created.push_back(id);
    after.emplace_back(id, storage[i]);
  }
}

}  // namespace

std::string geometry_range_text() {
  return "sheets must be " + format_significant(1.0 / kGeometryRange, 6) + " m to " +
         format_significant(kGeometryRange, 6) +
         " m across (the kernel's range, docs/scene-format.md \"Range\")";
}

void Transaction::check_range() const {
  const double scale = ComponentAccess::length_scale(c_);
  if (!(scale >= 1.0 / kGeometryRange && scale <= kGeometryRange)) {
    throw InputError("makes the sheet " + format_significant(scale, 6) + " m across; " +
                     geometry_range_text());
  }
  const double limit = kGeometryRange * scale;
  const auto& vertices = ComponentAccess::vertices(c_);
  for (const auto& [id, before] : record_.vertices_before) check_vertex_range(id, vertices[id.index()], limit);
  for (std::size_t i = first_new_vertex_; i < vertices.size(); ++i) {
    check_vertex_range(VertexId(static_cast<std::uint32_t>(i)), vertices[i], limit);
  }
}

void Transaction::check_vertex_range(VertexId v, const Vertex& data, double limit) const {
  const char* space = nullptr;
  double value = 0.0;
  if (!(data.position.cwiseAbs().maxCoeff() <= limit)) {
    space = "in the world";
    value = data.position.cwiseAbs().maxCoeff();
  } else if (!(data.material.cwiseAbs().maxCoeff() <= limit)) {
    space = "on the sheet";
    value = data.material.cwiseAbs().maxCoeff();
  } else {
    return;
  }
  const double scale = ComponentAccess::length_scale(c_);
  throw InputError("puts vertex " + to_string(v) + " " + format_significant(value, 6) + " m from the origin " +
                   space + ", beyond the kernel's range of " + format_significant(kGeometryRange, 6) +
                   " sheet extents (" + format_significant(limit, 6) + " m for this " +
                   format_significant(scale, 6) + " m sheet; docs/scene-format.md, \"Range\")");
}

std::uint32_t Transaction::commit() {
  PAPERCRAFT_ASSERT(!committed_, "transaction committed twice");
  check_range();
  classify(ComponentAccess::vertices(c_), first_new_vertex_, record_.vertices_before,
           record_.vertices_after, record_.created.vertices, record_.hidden.vertices,
           record_.changed.vertices);
  classify(ComponentAccess::edges(c_), first_new_edge_, record_.edges_before, record_.edges_after,
           record_.created.edges, record_.hidden.edges, record_.changed.edges);
  classify(ComponentAccess::faces(c_), first_new_face_, record_.faces_before, record_.faces_after,
           record_.created.faces, record_.hidden.faces, record_.changed.faces);
  record_.header_before = header_before_;
  record_.header_after = {ComponentAccess::length_scale(c_), ComponentAccess::has_sheet(c_)};

  auto& records = ComponentAccess::records(c_);
  auto& applied = ComponentAccess::applied(c_);
  // A new operation discards the redo branch; its created elements stay absent for good.
  records.resize(applied);
  records.push_back(std::move(record_));
  ++applied;
  committed_ = true;
  return index_;
}

}  // namespace papercraft::model
