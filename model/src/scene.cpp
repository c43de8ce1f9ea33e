#include "papercraft/model/scene.hpp"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>

#include <Eigen/Geometry>
#include <deque>
#include <filesystem>
#include <numbers>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "texture.hpp"
#include "transaction.hpp"

namespace papercraft::model {

void Camera::validate() const {
  const std::string where = "view '" + name + "'";
  if (name.empty()) throw InputError("view", "a view needs a name");
  if (!eye.allFinite() || !target.allFinite() || !up.allFinite()) {
    throw InputError(where, "eye, target and up must be finite");
  }
  const Eigen::Vector3d forward = target - eye;
  if (forward.norm() == 0.0) throw InputError(where, "eye and target coincide");
  if (up.norm() == 0.0 || forward.normalized().cross(up.normalized()).norm() < 1e-6) {
    throw InputError(where, "up is zero or parallel to the viewing direction");
  }
  if (!(vertical_fov_deg > 0.0 && vertical_fov_deg < 180.0)) {
    throw InputError(where, "fov_deg must be in (0, 180), not " + format_double(vertical_fov_deg));
  }
  if (width_px < 16 || height_px < 16 || width_px > 16384 || height_px > 16384) {
    throw InputError(where, "image size " + std::to_string(width_px) + " x " +
                                std::to_string(height_px) + " px is outside 16..16384");
  }
}

SceneComponent& Scene::add_component(const std::string& component_name) {
  if (component_name.empty()) throw InputError("component", "a component needs a name");
  if (has_component(component_name)) {
    throw InputError("component '" + component_name + "'", "the name is used twice");
  }
  components_.emplace_back();
  components_.back().name = component_name;
  return components_.back();
}

bool Scene::has_component(const std::string& component_name) const {
  return std::any_of(components_.begin(), components_.end(),
                     [&](const SceneComponent& c) { return c.name == component_name; });
}

namespace {
template <class Vec>
auto& find_component(Vec& components, const std::string& name) {
  for (auto& c : components) {
    if (c.name == name) return c;
  }
  std::string names;
  for (const auto& c : components) names += (names.empty() ? "" : ", ") + ("'" + c.name + "'");
  throw InputError("component '" + name + "'",
                   "no such component (the scene has " + (names.empty() ? "none" : names) + ")");
}
}  // namespace

SceneComponent& Scene::component(const std::string& n) { return find_component(components_, n); }
const SceneComponent& Scene::component(const std::string& n) const {
  return find_component(components_, n);
}

const Camera& Scene::view(const std::string& view_name) const {
  for (const Camera& v : views) {
    if (v.name == view_name) return v;
  }
  std::string names;
  for (const Camera& v : views) names += (names.empty() ? "" : ", ") + ("'" + v.name + "'");
  throw InputError("view '" + view_name + "'",
                   "no such view (the scene has " + (names.empty() ? "none" : names) + ")");
}

ApplyResult Scene::apply(const std::string& component_name, const Operation& operation) {
  SceneComponent& target = component(component_name);
  const std::string where = "component '" + component_name + "'";
  Component& c = target.component;
  const std::string op_where = "operation " + std::to_string(c.log().size()) + " (" +
                               operation_name(operation) + ")";

  if (const auto* cut_op = std::get_if<Cut>(&operation);
      cut_op && cut_op->mode == Cut::Mode::NewComponent) {
    if (has_component(cut_op->new_component)) {
      throw InputError(where + ": " + op_where,
                       "a component named '" + cut_op->new_component + "' already exists");
    }
  }
  // Undoing a cut that split off a component removes that component.
  std::string undo_child;
  if (std::holds_alternative<Undo>(operation) && c.can_undo()) {
    const OperationRecord& r = c.records()[c.applied_count() - 1];
    if (!r.split_off_component.empty()) {
      const SceneComponent& child = component(r.split_off_component);
      // Its own operations must be undone first; then it is exactly what the cut made and can
      // be set aside (a redo of the cut brings it back, redo stack included).
      if (child.component.applied_count() != 0) {
        throw InputError(where + ": " + op_where,
                         "undoing the cut would discard component '" + child.name + "' and its " +
                             std::to_string(child.component.applied_count()) +
                             " applied operations; undo those first");
      }
      undo_child = r.split_off_component;
    }
  }
  std::string redo_child;
  std::uint32_t redo_record = 0;
  if (std::holds_alternative<Redo>(operation) && c.can_redo()) {
    const OperationRecord& r = c.records()[c.applied_count()];
    redo_child = r.split_off_component;
    redo_record = r.index;
    if (!redo_child.empty() && has_component(redo_child)) {
      throw InputError(where + ": " + op_where,
                       "redoing the cut would add component '" + redo_child +
                           "', but that name is taken now");
    }
  }

  ApplyResult result;
  const std::uint32_t log_index = static_cast<std::uint32_t>(c.log().size());
  try {
    if (const auto* paint_op = std::get_if<Paint>(&operation)) {
      // Appearances are named in logs; the kernel stores their index.
      Paint resolved = *paint_op;
      resolved.appearance_index = resolved.appearance.empty() ? -1 : appearance_index(resolved.appearance);
      result = model::apply(c, resolved);
    } else {
      result = model::apply(c, operation);
    }
  } catch (const InputError& e) {
    throw e.within(where);
  }
  // `target` and `c` may dangle after the components vector grows: use names from here on.
  if (result.split_off) {
    const auto& cut_op = std::get<Cut>(operation);
    const Eigen::Vector3d color = target.color, back = target.back_color;
    SceneComponent child;
    child.name = cut_op.new_component;
    child.color = color;
    child.back_color = back;
    child.origin = ComponentOrigin{ComponentOrigin::Kind::Cut, component_name, log_index};
    child.component = std::move(result.split_off->component);
    child.vertex_origin = std::move(result.split_off->vertex_origin);
    child.edge_origin = std::move(result.split_off->edge_origin);
    child.face_origin = std::move(result.split_off->face_origin);
    result.split_off.reset();
    components_.push_back(std::move(child));
  }
  if (!undo_child.empty()) {
    auto it = std::find_if(components_.begin(), components_.end(),
                           [&](const SceneComponent& sc) { return sc.name == undo_child; });
    detached_[{component_name, result.record_index}] = std::move(*it);
    components_.erase(it);
  }
  if (!redo_child.empty()) {
    auto it = detached_.find({component_name, redo_record});
    if (it != detached_.end()) {
      components_.push_back(std::move(it->second));
      detached_.erase(it);
    }
  }
  return result;
}

void Scene::order_components(const std::vector<std::string>& names) {
  std::stable_sort(components_.begin(), components_.end(),
                   [&](const SceneComponent& a, const SceneComponent& b) {
                     auto rank = [&](const std::string& n) {
                       auto it = std::find(names.begin(), names.end(), n);
                       return static_cast<std::size_t>(it - names.begin());
                     };
                     return rank(a.name) < rank(b.name);
                   });
}

void Scene::check_invariants() const {
  for (const SceneComponent& sc : components_) {
    try {
      sc.component.check_invariants();
    } catch (const InvariantError& e) {
      throw InvariantError("component '" + sc.name + "': " + e.what());
    }
  }
}


// --- §4.2 assembly ---------------------------------------------------------------------------

namespace {

// A component with the same live geometry and no history: the start of a duplicate. Ids are kept
// (history and undone slots become absent), so selectors by id mean the same elements in both.
Component rebase(const Component& source) {
  Component copy = source;
  auto clear = [](auto& elements) {
    for (auto& e : elements) {
      if (e.state != ElementState::Live) {
        e.state = ElementState::Absent;
      } else {
        e.created_by = kNoOperation;
        e.hidden_by = kNoOperation;
      }
    }
  };
  auto& vs = ComponentAccess::vertices(copy);
  auto& es = ComponentAccess::edges(copy);
  auto& fs = ComponentAccess::faces(copy);
  clear(vs);
  clear(es);
  clear(fs);
  for (auto& e : es) {
    e.parent = EdgeId();
    e.children = {};
  }
  for (auto& f : fs) {
    f.parent = FaceId();
    f.children = {};
  }
  ComponentAccess::records(copy).clear();
  ComponentAccess::applied(copy) = 0;
  ComponentAccess::log(copy).clear();
  return copy;
}

// Rotation taking one right-handed orthonormal frame (columns) to another.
Eigen::Matrix3d frame_rotation(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to) {
  return to * from.transpose();
}

// A kernel transform for p -> R (p - pivot) + target.
Transform rigid_motion(const Eigen::Matrix3d& R, const Eigen::Vector3d& pivot, const Eigen::Vector3d& target) {
  const Eigen::AngleAxisd aa(R);
  Transform t;
  t.angle_deg = aa.angle() * 180.0 / std::numbers::pi;
  t.axis = t.angle_deg == 0.0 ? Eigen::Vector3d::UnitZ() : aa.axis();
  t.pivot = pivot;
  t.translation = target - pivot;
  return t;
}

}  // namespace

bool Pin::operator==(const Pin& o) const {
  return a.component == o.a.component && a.face == o.a.face && a.point_m == o.a.point_m &&
         b.component == o.b.component && b.face == o.b.face && b.point_m == o.b.point_m &&
         flip == o.flip && front_down == o.front_down && rotate_deg == o.rotate_deg &&
         offset_m == o.offset_m && gap_m == o.gap_m;
}

bool Tape::operator==(const Tape& o) const {
  return a.component == o.a.component && a.edge == o.a.edge && b.component == o.b.component &&
         b.edge == o.b.edge && angle_deg == o.angle_deg && slide_m == o.slide_m && reversed == o.reversed;
}

Eigen::Vector2d Appearance::texture_coordinates(const Eigen::Vector2d& material) const {
  if (texture.empty() || texture_width_px <= 0) return Eigen::Vector2d::Zero();
  const double a = -texture_rotate_deg * std::numbers::pi / 180.0;
  const Eigen::Vector2d d = material - texture_offset_m;
  const Eigen::Vector2d r(std::cos(a) * d.x() - std::sin(a) * d.y(), std::sin(a) * d.x() + std::cos(a) * d.y());
  const double height_m = texture_size_m * texture_height_px / texture_width_px;
  return {r.x() / texture_size_m, r.y() / height_m};
}

void Scene::add_appearance(Appearance appearance) {
  const std::string where = "appearance '" + appearance.name + "'";
  if (appearance.name.empty()) throw InputError("appearance", "an appearance needs a name");
  for (const Appearance& other : appearances) {
    if (other.name == appearance.name) throw InputError(where, "the name is used twice");
  }
  if ((appearance.color.array() < 0.0).any() || (appearance.color.array() > 1.0).any() ||
      !appearance.color.allFinite()) {
    throw InputError(where, "color must hold RGB values in [0, 1]");
  }
  if (!(appearance.texture_size_m > 0.0) || !std::isfinite(appearance.texture_size_m) ||
      !std::isfinite(appearance.texture_rotate_deg) || !appearance.texture_offset_m.allFinite()) {
    throw InputError(where, "texture_size_m must be positive and the mapping finite");
  }
  if (!appearance.texture.empty()) {
    std::filesystem::path path(appearance.texture);
    if (path.is_relative()) path = std::filesystem::path(base_directory) / path;
    appearance.texture_path = path.lexically_normal().string();
    try {
      const detail::ImageSize size = detail::probe_image(appearance.texture_path);
      appearance.texture_width_px = size.width_px;
      appearance.texture_height_px = size.height_px;
    } catch (const InputError& e) {
      throw e.within(where);
    }
  }
  appearances.push_back(std::move(appearance));
}

int Scene::appearance_index(const std::string& appearance_name) const {
  for (std::size_t i = 0; i < appearances.size(); ++i) {
    if (appearances[i].name == appearance_name) return static_cast<int>(i);
  }
  std::string names;
  for (const Appearance& a : appearances) names += (names.empty() ? "" : ", ") + ("'" + a.name + "'");
  throw InputError("appearance '" + appearance_name + "'",
                   "no such appearance (the scene has " + (names.empty() ? "none" : names) + ")");
}

std::vector<std::string> Scene::members_of(const std::string& target) const {
  for (const Group& g : groups) {
    if (g.name == target) return g.members;
  }
  if (has_component(target)) return {target};
  std::string names;
  for (const Group& g : groups) names += (names.empty() ? "" : ", ") + ("'" + g.name + "'");
  throw InputError("'" + target + "'", "is neither a component nor a group (groups: " +
                                           (names.empty() ? "none" : names) + ")");
}

std::vector<std::string> Scene::attached(const std::string& component_name) const {
  component(component_name);  // names it in an error if missing
  std::vector<std::string> out{component_name};
  std::set<std::string> seen{component_name};
  for (std::size_t head = 0; head < out.size(); ++head) {
    const std::string current = out[head];
    auto visit = [&](const std::string& other) {
      if (seen.insert(other).second) out.push_back(other);
    };
    for (const Group& g : groups) {
      if (std::find(g.members.begin(), g.members.end(), current) != g.members.end()) {
        for (const std::string& m : g.members) visit(m);
      }
    }
    for (const Pin& p : pins) {
      if (p.a.component == current) visit(p.b.component);
      if (p.b.component == current) visit(p.a.component);
    }
    for (const Tape& t : tapes) {
      if (t.a.component == current) visit(t.b.component);
      if (t.b.component == current) visit(t.a.component);
    }
  }
  return out;
}

void Scene::define_group(const std::string& group_name, const std::vector<std::string>& members) {
  const std::string where = "group '" + group_name + "'";
  if (group_name.empty()) throw InputError("group", "a group needs a name");
  if (has_component(group_name)) throw InputError(where, "a component has that name");
  for (const Group& g : groups) {
    if (g.name == group_name) throw InputError(where, "the name is used twice");
  }
  if (members.empty()) throw InputError(where, "a group needs members");
  for (std::size_t i = 0; i < members.size(); ++i) {
    const std::string& m = members[i];
    if (!has_component(m)) throw InputError(where, "member '" + m + "' is not a component");
    // A member listed twice would be moved twice, and duplicated twice under one name.
    if (std::find(members.begin(), members.begin() + static_cast<std::ptrdiff_t>(i), m) != members.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw InputError(where, "member '" + m + "' is listed twice");
    }
  }
  groups.push_back({group_name, members});
}

Eigen::Vector3d Scene::anchor_point(const FaceAnchor& anchor) const {
  const Component& c = component(anchor.component).component;
  try {
    const FaceId f = resolve(c, anchor.face);
    const Eigen::Vector2d m = anchor.point_m ? *anchor.point_m : c.face_material_centroid(f);
    if (!c.has_sheet()) return c.face_centroid(f);
    return c.face_frame(f).to_world(m);
  } catch (const InputError& e) {
    throw e.within("component '" + anchor.component + "'");
  }
}

Eigen::Vector3d Scene::anchor_normal(const FaceAnchor& anchor) const {
  const Component& c = component(anchor.component).component;
  try {
    return c.face_normal(resolve(c, anchor.face));
  } catch (const InputError& e) {
    throw e.within("component '" + anchor.component + "'");
  }
}

void Scene::move(const std::string& target, const Transform& motion) {
  for (const std::string& m : members_of(target)) apply(m, motion);
}

void Scene::scale(const std::string& target, double factor, const Eigen::Vector3d& center) {
  for (const std::string& m : members_of(target)) apply(m, Scale{factor, center});
}

void Scene::paint(const std::string& target, const std::optional<FaceSelector>& face,
                  const std::string& appearance) {
  if (!appearance.empty()) appearance_index(appearance);  // names a missing one before any change
  for (const std::string& m : members_of(target)) {
    Paint p;
    p.face = face;
    p.appearance = appearance;
    apply(m, p);
  }
}

void Scene::pin(const Pin& p, bool do_move) {
  const std::string where = "pin of '" + p.a.component + "' on '" + p.b.component + "'";
  if (p.a.component == p.b.component) throw InputError(where, "a model cannot be pinned to itself");
  if (!std::isfinite(p.rotate_deg) || !p.offset_m.allFinite() || !std::isfinite(p.gap_m) || p.gap_m < 0.0) {
    throw InputError(where, "rotate_deg, offset_m and a non-negative gap_m must be finite");
  }
  const Eigen::Vector3d pa = anchor_point(p.a), na = anchor_normal(p.a);
  const Eigen::Vector3d pb = anchor_point(p.b), nb = anchor_normal(p.b);
  if (do_move) {
    const std::vector<std::string> moving = attached(p.a.component);
    if (std::find(moving.begin(), moving.end(), p.b.component) != moving.end()) {
      throw InputError(where, "'" + p.a.component + "' is already attached to '" + p.b.component +
                                  "' (through pins, tapes or groups); pin them without moving");
    }
    // The side of b a lies on, and which of a's sides touches it, fix a's normal; then it turns
    // about the pin axis.
    const double side = p.flip ? -1.0 : 1.0;
    const Eigen::Vector3d target_normal = (p.front_down ? -side : side) * nb;
    const Eigen::Matrix3d align = Eigen::Quaterniond::FromTwoVectors(na, target_normal).toRotationMatrix();
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(p.rotate_deg * std::numbers::pi / 180.0, target_normal).toRotationMatrix();
    const Component& b_component = component(p.b.component).component;
    const FaceFrame b_frame = b_component.face_frame(resolve(b_component, p.b.face));
    const Eigen::Vector3d target = pb + (p.flip ? -p.gap_m : p.gap_m) * nb +
                                   p.offset_m.x() * b_frame.axis_u + p.offset_m.y() * b_frame.axis_v;
    const Transform motion = rigid_motion(turn * align, pa, target);
    for (const std::string& m : moving) apply(m, motion);
  }
  pins.push_back(p);
}

void Scene::tape(const Tape& t, bool do_move) {
  const std::string where = "tape of '" + t.a.component + "' to '" + t.b.component + "'";
  // A component taped to itself is a seam (a tube folded from one sheet, its last panel's free
  // edge taped to its first's): two different edges, and nothing to move.
  const bool seam = t.a.component == t.b.component;
  if (seam) do_move = false;
  if (!std::isfinite(t.angle_deg) || !std::isfinite(t.slide_m) || std::abs(t.angle_deg) > 180.0) {
    throw InputError(where, "angle_deg must be in [-180, 180] and slide_m finite");
  }
  struct Frame {
    Eigen::Vector3d mid, d, u, n;
  };
  auto frame_of = [&](const EdgeAnchor& anchor) {
    const Component& c = component(anchor.component).component;
    try {
      const EdgeId e = resolve(c, anchor.edge);
      const Edge& edge = c.edge(e);
      if (edge.is_interior()) {
        throw InputError("edge " + to_string(e) + " is a " + to_string(edge.kind) + "; tape joins boundary edges");
      }
      const Eigen::Vector3d p0 = c.position(edge.vertices[0]), p1 = c.position(edge.vertices[1]);
      Frame f;
      f.mid = 0.5 * (p0 + p1);
      f.d = (p1 - p0).normalized();
      f.n = c.face_normal(edge.faces[0]);
      f.u = f.n.cross(f.d);  // into the face (it lies left of the edge)
      return f;
    } catch (const InputError& e) {
      throw e.within("component '" + anchor.component + "'");
    }
  };
  const Frame fa = frame_of(t.a), fb = frame_of(t.b);
  if (seam) {
    const Component& c = component(t.a.component).component;
    if (resolve(c, t.a.edge) == resolve(c, t.b.edge)) throw InputError(where, "an edge cannot be taped to itself");
  }
  if (do_move) {
    const std::vector<std::string> moving = attached(t.a.component);
    if (std::find(moving.begin(), moving.end(), t.b.component) != moving.end()) {
      throw InputError(where, "'" + t.a.component + "' is already attached to '" + t.b.component +
                                  "' (through pins, tapes or groups); tape them without moving");
    }
    // a's edge along b's (the other way, as one sheet's interior edge), a's face at the fold angle.
    const double rho = t.angle_deg * std::numbers::pi / 180.0;
    const Eigen::Vector3d d = t.reversed ? fb.d : Eigen::Vector3d(-fb.d);
    const Eigen::Vector3d u = -std::cos(rho) * fb.u + std::sin(rho) * fb.n;
    Eigen::Matrix3d from, to;
    from << fa.d, fa.u, fa.n;
    to << d, u, d.cross(u);
    const Transform motion = rigid_motion(frame_rotation(from, to), fa.mid, fb.mid + t.slide_m * fb.d);
    for (const std::string& m : moving) apply(m, motion);
  }
  tapes.push_back(t);
}

std::vector<std::string> Scene::duplicate(const std::string& target, const std::string& name_or_suffix) {
  const std::vector<std::string> members = members_of(target);
  const bool is_group = !(members.size() == 1 && members[0] == target && has_component(target));
  if (name_or_suffix.empty()) throw InputError("duplicate of '" + target + "'", "needs a new name or suffix");
  std::vector<std::string> names;
  for (const std::string& m : members) names.push_back(is_group ? m + name_or_suffix : name_or_suffix);
  for (const std::string& n : names) {
    if (has_component(n)) throw InputError("duplicate of '" + target + "'", "a component named '" + n + "' exists");
  }
  for (std::size_t i = 0; i < members.size(); ++i) {
    const SceneComponent& source = component(members[i]);
    SceneComponent copy;
    copy.name = names[i];
    copy.color = source.color;
    copy.back_color = source.back_color;
    copy.component = rebase(source.component);
    copy.origin = ComponentOrigin{ComponentOrigin::Kind::Duplicate, source.name,
                                  static_cast<std::uint32_t>(source.component.log().size())};
    components_.push_back(std::move(copy));
  }
  if (is_group) {
    auto renamed = [&](const std::string& n) {
      const auto it = std::find(members.begin(), members.end(), n);
      return it == members.end() ? std::string() : names[static_cast<std::size_t>(it - members.begin())];
    };
    const std::size_t pin_count = pins.size(), tape_count = tapes.size();
    for (std::size_t i = 0; i < pin_count; ++i) {
      Pin p = pins[i];
      if (renamed(p.a.component).empty() || renamed(p.b.component).empty()) continue;
      p.a.component = renamed(p.a.component);
      p.b.component = renamed(p.b.component);
      pins.push_back(p);
    }
    for (std::size_t i = 0; i < tape_count; ++i) {
      Tape t = tapes[i];
      if (renamed(t.a.component).empty() || renamed(t.b.component).empty()) continue;
      t.a.component = renamed(t.a.component);
      t.b.component = renamed(t.b.component);
      tapes.push_back(t);
    }
    define_group(target + name_or_suffix, names);
  }
  return names;
}

}  // namespace papercraft::model
