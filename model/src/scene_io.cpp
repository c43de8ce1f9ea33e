#include "papercraft/model/scene_io.hpp"

#include <algorithm>
#include <deque>
#include <nlohmann/json.hpp>
#include <set>

#include "json_object.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/limits.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/json_reader.hpp"

namespace papercraft::model {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

std::string describe(const json& j) { return JsonObject::describe(j); }

// A scene's integer fields: an integer that does not fit an int wraps (get<int>), unlike the
// session reader's range-checked JsonObject::integer_or.
int integer_or(JsonObject& o, const std::string& key, int fallback) {
  const json* v = o.find(key);
  if (!v) return fallback;
  if (!v->is_number_integer()) o.fail(key, "must be an integer, not " + describe(*v));
  return v->get<int>();
}

// --- selectors and points --------------------------------------------------------------------

PointSpec point_from(JsonObject& o, const std::string& key) {
  const json& v = o.at(key);
  if (v.is_array() && v.size() == 2) {
    const Vector2d m = o.as_vec2(v, key);
    return PointSpec::material(m.x(), m.y());
  }
  if (v.is_array() && v.size() == 3) return PointSpec::world(o.as_vec3(v, key));
  if (v.is_object()) {
    JsonObject p(v, o.where() + ": field '" + key + "'");
    PointSpec out;
    if (p.has("material")) {
      const Vector2d m = p.vec2("material");
      out = PointSpec::material(m.x(), m.y());
    } else if (p.has("world")) {
      out = PointSpec::world(p.vec3("world"));
    } else {
      p.fail("needs 'material' [u, v] or 'world' [x, y, z]");
    }
    p.finish();
    return out;
  }
  o.fail(key, "must be a material point [u, v], a world point [x, y, z], or "
              "{\"material\": [u, v]} / {\"world\": [x, y, z]}, not " + describe(v));
}

json point_to(const PointSpec& p) {
  if (p.space == PointSpec::Space::Material) return json::array({p.value.x(), p.value.y()});
  return json::array({p.value.x(), p.value.y(), p.value.z()});
}

FaceSelector face_from(JsonObject& o, const std::string& key) {
  const json& v = o.at(key);
  if (v.is_number_integer()) {
    if (v.get<long long>() < 0) o.fail(key, "must be a non-negative face id");
    return FaceSelector::by_id(FaceId(v.get<std::uint32_t>()));
  }
  if (v.is_array() && v.size() == 2) {
    const Vector2d m = o.as_vec2(v, key);
    return FaceSelector::containing_material(m.x(), m.y());
  }
  if (v.is_array() && v.size() == 3) return FaceSelector::containing(o.as_vec3(v, key));
  if (v.is_object()) {
    JsonObject s(v, o.where() + ": field '" + key + "'");
    FaceSelector out;
    if (s.has("contains_material")) {
      const Vector2d m = s.vec2("contains_material");
      out = FaceSelector::containing_material(m.x(), m.y());
    } else if (s.has("contains")) {
      out = FaceSelector::containing(s.vec3("contains"));
    } else if (s.has("id")) {
      const int id = integer_or(s, "id", -1);
      if (id < 0) s.fail("id", "must be a non-negative face id");
      out = FaceSelector::by_id(FaceId(static_cast<std::uint32_t>(id)));
    } else {
      s.fail("needs 'contains_material' [u, v], 'contains' [x, y, z] or 'id'");
    }
    s.finish();
    return out;
  }
  o.fail(key, "must be a face id, a material point [u, v], a world point [x, y, z] or a "
              "selector object, not " + describe(v));
}

json face_to(const FaceSelector& s) {
  switch (s.kind) {
    case FaceSelector::Kind::Id: return s.id.value;
    case FaceSelector::Kind::ContainsMaterialPoint:
      return json{{"contains_material", json::array({s.point.x(), s.point.y()})}};
    case FaceSelector::Kind::ContainsPoint:
      return json{{"contains", json::array({s.point.x(), s.point.y(), s.point.z()})}};
  }
  return nullptr;
}

EdgeSelector edge_from(JsonObject& o, const std::string& key) {
  const json& v = o.at(key);
  if (v.is_number_integer()) {
    if (v.get<long long>() < 0) o.fail(key, "must be a non-negative edge id");
    return EdgeSelector::by_id(EdgeId(v.get<std::uint32_t>()));
  }
  if (v.is_array() && v.size() == 2) {
    const Vector2d m = o.as_vec2(v, key);
    return EdgeSelector::near_material(m.x(), m.y());
  }
  if (v.is_array() && v.size() == 3) return EdgeSelector::near(o.as_vec3(v, key));
  if (v.is_object()) {
    JsonObject s(v, o.where() + ": field '" + key + "'");
    EdgeSelector out;
    if (s.has("material")) {
      const Vector2d m = s.vec2("material");
      out = EdgeSelector::near_material(m.x(), m.y());
    } else if (s.has("world")) {
      out = EdgeSelector::near(s.vec3("world"));
    } else if (s.has("created_by")) {
      const int k = integer_or(s, "created_by", -1);
      if (k < 0) s.fail("created_by", "must be a non-negative history record index");
      out = EdgeSelector::created_by(static_cast<std::uint32_t>(k));
    } else if (s.has("id")) {
      const int id = integer_or(s, "id", -1);
      if (id < 0) s.fail("id", "must be a non-negative edge id");
      out = EdgeSelector::by_id(EdgeId(static_cast<std::uint32_t>(id)));
    } else {
      s.fail("needs 'material' [u, v], 'world' [x, y, z], 'created_by' or 'id'");
    }
    s.finish();
    return out;
  }
  o.fail(key, "must be an edge id, a material point [u, v] on the edge, a world point, or a "
              "selector object, not " + describe(v));
}

json edge_to(const EdgeSelector& s) {
  switch (s.kind) {
    case EdgeSelector::Kind::Id: return s.id.value;
    case EdgeSelector::Kind::NearMaterialPoint:
      return json{{"material", json::array({s.point.x(), s.point.y()})}};
    case EdgeSelector::Kind::NearPoint:
      return json{{"world", json::array({s.point.x(), s.point.y(), s.point.z()})}};
    case EdgeSelector::Kind::CreatedBy: return json{{"created_by", s.operation}};
  }
  return nullptr;
}

// --- operations ------------------------------------------------------------------------------

Turn turn_from(JsonObject& o) {
  const std::string direction = o.string_or("direction", "valley");
  if (direction == "valley") return Turn::Valley;
  if (direction == "mountain") return Turn::Mountain;
  o.fail("direction", "must be 'valley' or 'mountain', not '" + direction + "'");
}

const char* turn_name(Turn t) { return t == Turn::Valley ? "valley" : "mountain"; }

// An unsigned angle with a direction, as the log writes folds: + valley, - mountain.
double signed_angle_from(JsonObject& o, const std::string& key) {
  const double angle = o.number(key);
  if (angle < 0.0) o.fail(key, "must be >= 0; use \"direction\": \"mountain\"");
  return turn_from(o) == Turn::Valley ? angle : -angle;
}

std::optional<FaceSelector> optional_face(JsonObject& o) {
  if (!o.has("face")) {
    o.find("face");
    return std::nullopt;
  }
  return face_from(o, "face");
}

int positive_int_or(JsonObject& o, const std::string& key, int fallback) {
  const int v = integer_or(o, key, fallback);
  if (v < 1) o.fail(key, "must be a positive integer");
  return v;
}

// One reader per operation: the fields of its JSON object (op_from dispatches on "op").
Operation create_sheet_from(JsonObject& o) {
  CreateSheet s;
  const std::string shape = o.string("shape");
  if (shape == "rectangle") {
    s.shape = CreateSheet::Shape::Rectangle;
    s.width_m = o.number("width_m");
    s.height_m = o.number("height_m");
  } else if (shape == "polygon") {
    s.shape = CreateSheet::Shape::RegularPolygon;
    s.sides = integer_or(o, "sides", 0);
    if (!o.has("sides")) o.fail("needs the field 'sides'");
    s.radius_m = o.number("radius_m");
  } else if (shape == "circle") {
    s.shape = CreateSheet::Shape::Circle;
    s.radius_m = o.number("radius_m");
    s.segments = integer_or(o, "segments", 32);
  } else if (shape == "outline") {
    s.shape = CreateSheet::Shape::Outline;
    const json& pts = o.at("outline_m");
    if (!pts.is_array()) o.fail("outline_m", "must be an array of [u, v] points");
    for (const json& p : pts) s.outline.push_back(o.as_vec2(p, "outline_m"));
  } else {
    o.fail("shape", "must be 'rectangle', 'polygon', 'circle' or 'outline', not '" + shape + "'");
  }
  return s;
}

Operation crease_from(JsonObject& o) {
  Crease c;
  if (o.has("face")) c.face = face_from(o, "face");
  c.p0 = point_from(o, "p0");
  c.p1 = point_from(o, "p1");
  const std::string scope = o.string_or("scope", "region");
  if (scope == "region") {
    c.scope = Crease::Scope::Region;
  } else if (scope == "face") {
    c.scope = Crease::Scope::Face;
  } else {
    o.fail("scope", "must be 'region' or 'face', not '" + scope + "'");
  }
  return c;
}

Operation fold_from(JsonObject& o) {
  Fold f;
  f.edge = edge_from(o, "edge");
  const double angle = o.number("angle_deg");
  const std::string direction = o.string_or("direction", "valley");
  if (direction != "valley" && direction != "mountain") {
    o.fail("direction", "must be 'valley' or 'mountain', not '" + direction + "'");
  }
  if (angle < 0.0) o.fail("angle_deg", "must be >= 0; use \"direction\": \"mountain\"");
  f.angle_deg = direction == "valley" ? angle : -angle;
  if (o.has("moving")) f.moving_side = face_from(o, "moving");
  return f;
}

Operation cut_from(JsonObject& o) {
  Cut c;
  c.edge = edge_from(o, "edge");
  c.side = face_from(o, "side");
  const std::string mode = o.string_or("mode", "remove");
  if (mode == "remove") {
    c.mode = Cut::Mode::Remove;
  } else if (mode == "new_component") {
    c.mode = Cut::Mode::NewComponent;
    c.new_component = o.string("into");
  } else {
    o.fail("mode", "must be 'remove' or 'new_component', not '" + mode + "'");
  }
  return c;
}

Operation extend_from(JsonObject& o) {
  Extend e;
  e.edge = edge_from(o, "edge");
  e.p0 = point_from(o, "p0");
  e.p1 = point_from(o, "p1");
  return e;
}

Operation transform_from(JsonObject& o) {
  Transform t;
  t.angle_deg = o.number_or("rotate_deg", 0.0);
  t.axis = o.vec3_or("axis", Vector3d::UnitZ());
  t.pivot = o.vec3_or("pivot", Vector3d::Zero());
  t.translation = o.vec3_or("translate", Vector3d::Zero());
  return t;
}

Operation corner_fold_from(JsonObject& o) {
  CornerFold f;
  f.face = optional_face(o);
  f.p_start = point_from(o, "p_start");
  f.p_end = point_from(o, "p_end");
  f.turn = turn_from(o);
  return f;
}

Operation edge_fold_from(JsonObject& o) {
  EdgeFold f;
  f.face = optional_face(o);
  f.p0_start = point_from(o, "p0_start");
  f.p0_end = point_from(o, "p0_end");
  f.p1_start = point_from(o, "p1_start");
  f.p1_end = point_from(o, "p1_end");
  f.turn = turn_from(o);
  return f;
}

Operation angled_fold_from(JsonObject& o) {
  AngledFold f;
  f.face = optional_face(o);
  f.p0_start = point_from(o, "p0_start");
  f.p1_end = point_from(o, "p1_end");
  if (o.has("p0_end")) {
    f.p0_end = o.vec3("p0_end");
    if (o.has("direction")) o.fail("direction", "goes with angle_deg; p0_end gives the angle's sign");
  }
  if (o.has("angle_deg")) f.angle_deg = signed_angle_from(o, "angle_deg");
  if (f.p0_end.has_value() == f.angle_deg.has_value()) o.fail("needs exactly one of 'p0_end' and 'angle_deg'");
  return f;
}

Operation bend_from(JsonObject& o) {
  Bend b;
  b.face = optional_face(o);
  b.p0_start = point_from(o, "p0_start");
  b.p1_end = point_from(o, "p1_end");
  if (o.has("p0_end")) b.p0_end = o.vec3("p0_end");
  if (o.has("target_m")) b.target_m = o.vec2("target_m");
  if (b.p0_end.has_value() == b.target_m.has_value()) o.fail("needs exactly one of 'p0_end' and 'target_m'");
  b.strips = positive_int_or(o, "strips", b.strips);
  const std::string mode = o.string_or("mode", "energy");
  if (mode == "energy") {
    b.mode = Bend::Mode::Energy;
  } else if (mode == "cylinder") {
    b.mode = Bend::Mode::Cylinder;
  } else {
    o.fail("mode", "must be 'energy' or 'cylinder', not '" + mode + "'");
  }
  b.turn = turn_from(o);
  b.alpha = o.number_or("alpha", b.alpha);
  b.beta = o.number_or("beta", b.beta);
  return b;
}

Operation symmetric_fold_from(JsonObject& o) {
  SymmetricFold f;
  f.face = optional_face(o);
  f.p0_start = point_from(o, "p0_start");
  f.p1_start = point_from(o, "p1_start");
  f.p0_end = point_from(o, "p0_end");
  f.p1_end = point_from(o, "p1_end");
  if (const json* curved = o.find("curved")) {
    if (!curved->is_boolean()) o.fail("curved", "must be true or false");
    f.curved = curved->get<bool>();
  }
  f.strips = positive_int_or(o, "strips", f.strips);
  f.turn = turn_from(o);
  f.alpha = o.number_or("alpha", f.alpha);
  f.beta = o.number_or("beta", f.beta);
  return f;
}

Operation move_peak_from(JsonObject& o) {
  MovePeak m;
  const int k = integer_or(o, "operation", -1);
  if (k < 0) o.fail("operation", "must be the history record index of the symmetric fold or bend");
  m.operation = static_cast<std::uint32_t>(k);
  m.offset_m = o.vec2("offset_m");
  return m;
}

Operation bridge_from(JsonObject& o) {
  Bridge b;
  b.edge = edge_from(o, "edge");
  const json& to = o.at("to");
  if (!to.is_array() || to.size() != 2) o.fail("to", "must be the far edge's two world points [[x, y, z], [x, y, z]]");
  b.to_a = o.as_vec3(to[0], "to");
  b.to_b = o.as_vec3(to[1], "to");
  return b;
}

Operation extend_face_from(JsonObject& o) {
  ExtendFace e;
  e.face = face_from(o, "face");
  e.width_m = o.number("width_m");
  if (o.has("angle_deg")) e.angle_deg = signed_angle_from(o, "angle_deg");
  return e;
}

Operation extend_component_from(JsonObject& o) {
  ExtendComponent e;
  e.thickness_m = o.number("thickness_m");
  return e;
}

Operation scale_from(JsonObject& o) {
  Scale sc;
  sc.factor = o.number("factor");
  sc.center = o.vec3_or("center", Vector3d::Zero());
  return sc;
}

Operation paint_from(JsonObject& o) {
  Paint pt;
  pt.face = optional_face(o);
  pt.appearance = o.string("appearance");
  return pt;
}

Operation import_mesh_from(JsonObject& o) {
  ImportMesh m;
  m.source = o.string_or("source", "");
  const json& positions = o.at("positions_m");
  if (!positions.is_array()) o.fail("positions_m", "must be an array of [x, y, z] points");
  for (const json& p : positions) m.positions.push_back(o.as_vec3(p, "positions_m"));
  if (const json* material = o.find("material_m")) {
    if (!material->is_array()) o.fail("material_m", "must be an array of [u, v] points");
    for (const json& p : *material) m.material.push_back(o.as_vec2(p, "material_m"));
  }
  const json& faces = o.at("faces");
  if (!faces.is_array()) o.fail("faces", "must be an array of vertex index lists");
  if (faces.size() > kMaxMeshPolygons) {
    o.fail("faces", std::to_string(faces.size()) + " faces: more than the " + std::to_string(kMaxMeshPolygons) +
                        " papercraft handles in one mesh (about 1.5 kB of memory a face)");
  }
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const json& f = faces[k];
    if (!f.is_array()) o.fail("faces", "entry " + std::to_string(k) + " must be an array of indices");
    std::vector<std::uint32_t> face;
    for (const json& i : f) {
      if (!i.is_number_integer() || i.get<long long>() < 0 || i.get<long long>() > 0xFFFFFFFELL) {
        o.fail("faces", "entry " + std::to_string(k) + " has a bad vertex index " + describe(i));
      }
      face.push_back(i.get<std::uint32_t>());
    }
    m.faces.push_back(std::move(face));
  }
  return m;
}

Operation undo_from(JsonObject&) { return Undo{}; }
Operation redo_from(JsonObject&) { return Redo{}; }

struct OperationReader {
  const char* name;
  Operation (*read)(JsonObject& o);
};

constexpr OperationReader kOperationReaders[] = {
    {"create_sheet", create_sheet_from},
    {"crease", crease_from},
    {"fold", fold_from},
    {"cut", cut_from},
    {"extend", extend_from},
    {"transform", transform_from},
    {"corner_fold", corner_fold_from},
    {"edge_fold", edge_fold_from},
    {"angled_fold", angled_fold_from},
    {"bend", bend_from},
    {"symmetric_fold", symmetric_fold_from},
    {"move_peak", move_peak_from},
    {"bridge", bridge_from},
    {"extend_face", extend_face_from},
    {"extend_component", extend_component_from},
    {"scale", scale_from},
    {"paint", paint_from},
    {"import_mesh", import_mesh_from},
    {"undo", undo_from},
    {"redo", redo_from},
};

Operation op_from(const json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where, "must be a JSON object, not " + describe(j));
  JsonObject o(j, where);
  const std::string name = o.string("op");
  const auto* reader = std::find_if(std::begin(kOperationReaders), std::end(kOperationReaders),
                                    [&](const OperationReader& r) { return name == r.name; });
  if (reader == std::end(kOperationReaders)) {
    o.fail("op", "names an unknown operation '" + name +
                     "' (known: create_sheet, crease, fold, cut, extend, transform, corner_fold, "
                     "edge_fold, angled_fold, bend, symmetric_fold, move_peak, bridge, extend_face, "
                     "extend_component, scale, paint, import_mesh, undo, redo)");
  }
  Operation result = reader->read(o);
  o.finish();
  return result;
}

// Writes one operation's fields into its JSON object ("op" is written by op_to).
struct OperationWriter {
  json& j;
  void operator()(const CreateSheet& s) {
    switch (s.shape) {
      case CreateSheet::Shape::Rectangle:
        j["shape"] = "rectangle";
        j["width_m"] = s.width_m;
        j["height_m"] = s.height_m;
        break;
      case CreateSheet::Shape::RegularPolygon:
        j["shape"] = "polygon";
        j["sides"] = s.sides;
        j["radius_m"] = s.radius_m;
        break;
      case CreateSheet::Shape::Circle:
        j["shape"] = "circle";
        j["radius_m"] = s.radius_m;
        j["segments"] = s.segments;
        break;
      case CreateSheet::Shape::Outline: {
        j["shape"] = "outline";
        json pts = json::array();
        for (const auto& p : s.outline) pts.push_back(json::array({p.x(), p.y()}));
        j["outline_m"] = pts;
        break;
      }
    }
  }
  void operator()(const Crease& c) {
    if (c.face) j["face"] = face_to(*c.face);
    j["p0"] = point_to(c.p0);
    j["p1"] = point_to(c.p1);
    if (c.scope == Crease::Scope::Face) j["scope"] = "face";
  }
  void operator()(const Fold& f) {
    j["edge"] = edge_to(f.edge);
    j["angle_deg"] = std::abs(f.angle_deg);
    j["direction"] = f.angle_deg < 0.0 ? "mountain" : "valley";
    if (f.moving_side) j["moving"] = face_to(*f.moving_side);
  }
  void operator()(const Cut& c) {
    j["edge"] = edge_to(c.edge);
    j["side"] = face_to(c.side);
    if (c.mode == Cut::Mode::NewComponent) {
      j["mode"] = "new_component";
      j["into"] = c.new_component;
    }
  }
  void operator()(const Extend& e) {
    j["edge"] = edge_to(e.edge);
    j["p0"] = point_to(e.p0);
    j["p1"] = point_to(e.p1);
  }
  void operator()(const Transform& t) {
    // Everything that is not a default is written, so replay does exactly the same arithmetic.
    if (t.angle_deg != 0.0) j["rotate_deg"] = t.angle_deg;
    if (t.angle_deg != 0.0 || t.axis != Vector3d::UnitZ()) {
      j["axis"] = json::array({t.axis.x(), t.axis.y(), t.axis.z()});
    }
    if (t.pivot != Vector3d::Zero()) j["pivot"] = json::array({t.pivot.x(), t.pivot.y(), t.pivot.z()});
    j["translate"] = json::array({t.translation.x(), t.translation.y(), t.translation.z()});
  }
  void angle(double a) {
    j["angle_deg"] = std::abs(a);
    j["direction"] = a < 0.0 ? "mountain" : "valley";
  }
  void operator()(const CornerFold& f) {
    if (f.face) j["face"] = face_to(*f.face);
    j["p_start"] = point_to(f.p_start);
    j["p_end"] = point_to(f.p_end);
    j["direction"] = turn_name(f.turn);
  }
  void operator()(const EdgeFold& f) {
    if (f.face) j["face"] = face_to(*f.face);
    j["p0_start"] = point_to(f.p0_start);
    j["p0_end"] = point_to(f.p0_end);
    j["p1_start"] = point_to(f.p1_start);
    j["p1_end"] = point_to(f.p1_end);
    j["direction"] = turn_name(f.turn);
  }
  void operator()(const AngledFold& f) {
    if (f.face) j["face"] = face_to(*f.face);
    j["p0_start"] = point_to(f.p0_start);
    j["p1_end"] = point_to(f.p1_end);
    if (f.p0_end) j["p0_end"] = json::array({f.p0_end->x(), f.p0_end->y(), f.p0_end->z()});
    if (f.angle_deg) angle(*f.angle_deg);
  }
  void operator()(const Bend& b) {
    if (b.face) j["face"] = face_to(*b.face);
    j["p0_start"] = point_to(b.p0_start);
    j["p1_end"] = point_to(b.p1_end);
    if (b.p0_end) j["p0_end"] = json::array({b.p0_end->x(), b.p0_end->y(), b.p0_end->z()});
    if (b.target_m) j["target_m"] = json::array({b.target_m->x(), b.target_m->y()});
    j["strips"] = b.strips;
    j["mode"] = b.mode == Bend::Mode::Energy ? "energy" : "cylinder";
    j["direction"] = turn_name(b.turn);
    if (b.alpha != Bend{}.alpha) j["alpha"] = b.alpha;
    if (b.beta != Bend{}.beta) j["beta"] = b.beta;
  }
  void operator()(const SymmetricFold& f) {
    if (f.face) j["face"] = face_to(*f.face);
    j["p0_start"] = point_to(f.p0_start);
    j["p1_start"] = point_to(f.p1_start);
    j["p0_end"] = point_to(f.p0_end);
    j["p1_end"] = point_to(f.p1_end);
    if (f.curved) {
      j["curved"] = true;
      j["strips"] = f.strips;
    }
    j["direction"] = turn_name(f.turn);
    if (f.alpha != SymmetricFold{}.alpha) j["alpha"] = f.alpha;
    if (f.beta != SymmetricFold{}.beta) j["beta"] = f.beta;
  }
  void operator()(const MovePeak& m) {
    j["operation"] = m.operation;
    j["offset_m"] = json::array({m.offset_m.x(), m.offset_m.y()});
  }
  void operator()(const Bridge& b) {
    j["edge"] = edge_to(b.edge);
    j["to"] = json::array({json::array({b.to_a.x(), b.to_a.y(), b.to_a.z()}),
                           json::array({b.to_b.x(), b.to_b.y(), b.to_b.z()})});
  }
  void operator()(const ExtendFace& e) {
    j["face"] = face_to(e.face);
    j["width_m"] = e.width_m;
    if (e.angle_deg != 0.0) angle(e.angle_deg);
  }
  void operator()(const ExtendComponent& e) { j["thickness_m"] = e.thickness_m; }
  void operator()(const Scale& sc) {
    j["factor"] = sc.factor;
    j["center"] = json::array({sc.center.x(), sc.center.y(), sc.center.z()});
  }
  void operator()(const Paint& pt) {
    if (pt.face) j["face"] = face_to(*pt.face);
    j["appearance"] = pt.appearance;
  }
  void operator()(const ImportMesh& m) {
    if (!m.source.empty()) j["source"] = m.source;
    json positions = json::array();
    for (const auto& p : m.positions) positions.push_back(json::array({p.x(), p.y(), p.z()}));
    j["positions_m"] = positions;
    if (!m.material.empty()) {
      json material = json::array();
      for (const auto& p : m.material) material.push_back(json::array({p.x(), p.y()}));
      j["material_m"] = material;
    }
    j["faces"] = m.faces;
  }
  void operator()(const Undo&) {}
  void operator()(const Redo&) {}
};

json op_to(const Operation& op) {
  json j;
  j["op"] = operation_name(op);
  std::visit(OperationWriter{j}, op);
  return j;
}

json vec(const Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json vec(const Vector2d& v) { return json::array({v.x(), v.y()}); }

Vector3d color_from(JsonObject& o, const std::string& key, const Vector3d& fallback) {
  const Vector3d c = o.vec3_or(key, fallback);
  if ((c.array() < 0.0).any() || (c.array() > 1.0).any()) {
    o.fail(key, "must hold RGB values in [0, 1]");
  }
  return c;
}

// Pretty printing: objects and arrays on several lines unless they fit compactly on one.
void pretty(const json& j, int indent, std::string& out) {
  const std::string compact = j.dump();
  if (!j.is_structured() || compact.size() + static_cast<std::size_t>(indent) <= 96 || j.empty()) {
    out += compact;
    return;
  }
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (j.is_object()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + json(it.key()).dump() + ": ";
      pretty(it.value(), indent + 2, out);
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
  } else {
    out += "[\n";
    bool first = true;
    for (const json& v : j) {
      if (!first) out += ",\n";
      first = false;
      out += pad;
      pretty(v, indent + 2, out);
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
  }
}

struct FileComponent {
  std::string name;
  std::string where;
  bool origin_operation_given = true;
  std::optional<Vector3d> color, back_color;  // split-off components inherit their source's
  std::optional<ComponentOrigin> origin;
  std::vector<Operation> log;
  bool replayed = false;
};

// --- assembly entries (§4.2) ---------------------------------------------------------------

FaceAnchor face_anchor_from(JsonObject& parent, const std::string& key) {
  JsonObject o(parent.at(key), parent.where() + ": field '" + key + "'");
  FaceAnchor a;
  a.component = o.string("component");
  if (o.has("point")) a.point_m = o.vec2("point");
  if (o.has("face")) {
    a.face = face_from(o, "face");
  } else if (a.point_m) {
    a.face = FaceSelector::containing_material(a.point_m->x(), a.point_m->y());
  } else {
    o.fail("needs 'face' or 'point'");
  }
  o.finish();
  return a;
}

json face_anchor_to(const FaceAnchor& a) {
  json j{{"component", a.component}, {"face", face_to(a.face)}};
  if (a.point_m) j["point"] = json::array({a.point_m->x(), a.point_m->y()});
  return j;
}

EdgeAnchor edge_anchor_from(JsonObject& parent, const std::string& key) {
  JsonObject o(parent.at(key), parent.where() + ": field '" + key + "'");
  EdgeAnchor a;
  a.component = o.string("component");
  a.edge = edge_from(o, "edge");
  o.finish();
  return a;
}

json edge_anchor_to(const EdgeAnchor& a) { return {{"component", a.component}, {"edge", edge_to(a.edge)}}; }

bool bool_or(JsonObject& o, const std::string& key, bool fallback) {
  const json* v = o.find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) o.fail(key, "must be true or false");
  return v->get<bool>();
}

// Runs one assembly entry on the scene (after every component's log has been replayed).
void run_assembly(Scene& scene, const json& j, const std::string& where) {
  JsonObject o(j, where);
  const std::string op = o.string("op");
  const std::string at = where + " (" + op + ")";
  try {
    if (op == "group") {
      const std::string name = o.string("name");
      const json& members = o.at("members");
      if (!members.is_array()) o.fail("members", "must be an array of component names");
      std::vector<std::string> names;
      for (const json& m : members) {
        if (!m.is_string()) o.fail("members", "must hold component names");
        names.push_back(m.get<std::string>());
      }
      o.finish();
      scene.define_group(name, names);
    } else if (op == "pin") {
      Pin p;
      p.a = face_anchor_from(o, "a");
      p.b = face_anchor_from(o, "b");
      p.flip = bool_or(o, "flip", false);
      p.front_down = bool_or(o, "front_down", false);
      p.rotate_deg = o.number_or("rotate_deg", 0.0);
      p.offset_m = o.vec2_or("offset_m", Eigen::Vector2d::Zero());
      p.gap_m = o.number_or("gap_m", p.gap_m);
      const bool move = bool_or(o, "move", true);
      o.finish();
      scene.pin(p, move);
    } else if (op == "tape") {
      Tape t;
      t.a = edge_anchor_from(o, "a");
      t.b = edge_anchor_from(o, "b");
      t.angle_deg = o.number_or("angle_deg", 0.0);
      if (o.has("direction")) {
        t.angle_deg = turn_from(o) == Turn::Valley ? std::abs(t.angle_deg) : -std::abs(t.angle_deg);
      }
      t.slide_m = o.number_or("slide_m", 0.0);
      t.reversed = bool_or(o, "reversed", false);
      const bool move = bool_or(o, "move", true);
      o.finish();
      scene.tape(t, move);
    } else if (op == "rotate") {
      const std::string target = o.string("target");
      const double angle = o.number("angle_deg");
      Transform motion;
      motion.angle_deg = angle;
      if (o.has("about_edge")) {
        // A temporary tape as the pivot: the line of an edge.
        const EdgeAnchor e = edge_anchor_from(o, "about_edge");
        const Component& c = scene.component(e.component).component;
        const Edge& edge = c.edge(resolve(c, e.edge));
        motion.pivot = c.position(edge.vertices[0]);
        motion.axis = c.position(edge.vertices[1]) - motion.pivot;
      } else if (o.has("about_pin")) {
        // A temporary pin: the axis through a point of a face, along its normal.
        const FaceAnchor f = face_anchor_from(o, "about_pin");
        motion.pivot = scene.anchor_point(f);
        motion.axis = scene.anchor_normal(f);
      } else {
        motion.pivot = o.vec3_or("pivot", Eigen::Vector3d::Zero());
        motion.axis = o.vec3("axis");
      }
      o.finish();
      scene.move(target, motion);
    } else if (op == "translate") {
      const std::string target = o.string("target");
      Transform motion;
      if (o.has("in_face")) {
        // §4.2: "translation within the plane of any face of the model".
        const FaceAnchor f = face_anchor_from(o, "in_face");
        const Eigen::Vector2d d = o.vec2("offset_m");
        const Component& c = scene.component(f.component).component;
        const FaceFrame frame = c.face_frame(resolve(c, f.face));
        motion.translation = d.x() * frame.axis_u + d.y() * frame.axis_v;
      } else if (o.has("along_edge")) {
        const EdgeAnchor e = edge_anchor_from(o, "along_edge");
        const Component& c = scene.component(e.component).component;
        const Edge& edge = c.edge(resolve(c, e.edge));
        motion.translation = o.number("distance_m") *
                             (c.position(edge.vertices[1]) - c.position(edge.vertices[0])).normalized();
      } else {
        motion.translation = o.vec3("by_m");
      }
      o.finish();
      scene.move(target, motion);
    } else if (op == "scale") {
      const std::string target = o.string("target");
      const double factor = o.number("factor");
      const Eigen::Vector3d center = o.vec3_or("center", Eigen::Vector3d::Zero());
      o.finish();
      scene.scale(target, factor, center);
    } else if (op == "paint") {
      const std::string target = o.string("target");
      std::optional<FaceSelector> face;
      if (o.has("face")) face = face_from(o, "face");
      const std::string appearance = o.string("appearance");
      o.finish();
      scene.paint(target, face, appearance);
    } else if (op == "duplicate") {
      const std::string source = o.string("source");
      const std::string as = o.string("as");
      o.finish();
      scene.duplicate(source, as);
    } else if (op == "texture_mapping") {
      const int index = scene.appearance_index(o.string("appearance"));
      Appearance& a = scene.appearances[static_cast<std::size_t>(index)];
      a.texture_size_m = o.number_or("size_m", a.texture_size_m);
      a.texture_rotate_deg = o.number_or("rotate_deg", a.texture_rotate_deg);
      a.texture_offset_m = o.vec2_or("offset_m", a.texture_offset_m);
      o.finish();
      if (!(a.texture_size_m > 0.0)) o.fail("size_m", "must be positive");
    } else {
      o.fail("op", "names an unknown assembly operation '" + op +
                       "' (known: group, pin, tape, rotate, translate, scale, paint, duplicate, "
                       "texture_mapping)");
    }
  } catch (const InputError& e) {
    if (e.where().rfind(where, 0) == 0) throw;
    throw e.within(at);
  }
}

Appearance appearance_from(const json& j, const std::string& where) {
  JsonObject o(j, where);
  Appearance a;
  a.name = o.string("name");
  a.color = color_from(o, "color", a.color);
  a.texture = o.string_or("texture", "");
  a.texture_size_m = o.number_or("texture_size_m", a.texture_size_m);
  a.texture_rotate_deg = o.number_or("texture_rotate_deg", 0.0);
  a.texture_offset_m = o.vec2_or("texture_offset_m", Eigen::Vector2d::Zero());
  o.finish();
  return a;
}

json appearance_to(const Appearance& a) {
  json j{{"name", a.name}, {"color", vec(a.color)}};
  if (!a.texture.empty()) {
    j["texture"] = a.texture;
    j["texture_size_m"] = a.texture_size_m;
    if (a.texture_rotate_deg != 0.0) j["texture_rotate_deg"] = a.texture_rotate_deg;
    if (a.texture_offset_m != Eigen::Vector2d::Zero()) j["texture_offset_m"] = vec(a.texture_offset_m);
  }
  return j;
}

// The file's format, version, name and units.
void read_scene_header(JsonObject& top, Scene& scene) {
  const std::string format = top.string("format");
  if (format != kSceneFormat) {
    top.fail("format", "must be '" + std::string(kSceneFormat) + "', not '" + format + "'");
  }
  const json& version = top.at("version");
  if (!version.is_number_integer()) top.fail("version", "must be an integer");
  if (version.get<int>() != kSceneFormatVersion) {
    top.fail("version", "is " + version.dump() + "; this program reads version " +
                            std::to_string(kSceneFormatVersion));
  }
  scene.name = top.string_or("name", "scene");
  scene.description = top.string_or("description", "");
  const std::string units = top.string_or("units", "m");
  // SI metres inside (docs/architecture.md, "Data model"); the message text is checked by tests.
  if (units != "m") top.fail("units", "must be 'm' (SI metres inside, docs/scene-format.md)");
}

void read_ground(const json& ground, const std::string& source, GroundPlane& gp) {
  JsonObject g(ground, source + ": settings.ground");
  gp.height_m = g.number_or("height_m", 0.0);
  gp.center_m = g.vec2_or("center_m", gp.center_m);
  gp.size_m = g.vec2_or("size_m", gp.size_m);
  if (!(gp.size_m.x() > 0.0 && gp.size_m.y() > 0.0)) g.fail("size_m", "must be positive");
  gp.color = color_from(g, "color", gp.color);
  g.finish();
}

// settings.supports' lists: the key views and the support thicknesses.
void read_support_lists(JsonObject& o, SupportSettings& ss) {
  if (const json* v = o.find("views")) {
    if (!v->is_array()) o.fail("views", "must be an array of view names");
    ss.views.emplace();
    for (const json& name : *v) {
      if (!name.is_string() || name.get<std::string>().empty()) o.fail("views", "must hold view names, not " + describe(name));
      ss.views->push_back(name.get<std::string>());
    }
  }
  if (const json* t = o.find("thicknesses_m")) {
    if (!t->is_array() || t->empty()) o.fail("thicknesses_m", "must be a non-empty array of side lengths");
    ss.thicknesses_m.emplace();
    for (const json& x : *t) {
      const double side = o.as_number(x, "thicknesses_m");
      if (!(side > 0.0)) o.fail("thicknesses_m", "must hold positive lengths, not " + format_double(side));
      ss.thicknesses_m->push_back(side);
    }
  }
}

// §6.1's weights and thresholds; the search checks how they combine (kI + kD = 1 after
// command-line overrides), the file's values are checked one by one here.
void read_support_settings(const json& supports, const std::string& source, SupportSettings& ss) {
  JsonObject o(supports, source + ": settings.supports");
  auto fraction = [&](const char* key, std::optional<double>& out) {
    if (!o.has(key)) return;
    out = o.number(key);
    if (!(*out >= 0.0 && *out <= 1.0)) o.fail(key, "must lie in [0, 1], not " + format_double(*out));
  };
  auto positive = [&](const char* key, std::optional<double>& out, bool zero_ok) {
    if (!o.has(key)) return;
    out = o.number(key);
    if (!(*out > 0.0 || (zero_ok && *out == 0.0))) {
      o.fail(key, std::string(zero_ok ? "must not be negative" : "must be positive") + ", not " + format_double(*out));
    }
  };
  fraction("k_visibility", ss.k_visibility);
  fraction("k_deformation", ss.k_deformation);
  positive("s_min_m", ss.s_min_m, true);
  if (o.has("min_margin_m")) ss.min_margin_m = o.number("min_margin_m");  // any length: < 0 tolerates, > 0 asks for room
  if (o.has("base")) {
    ss.base = o.string("base");
    if (*ss.base != "support_polygon" && *ss.base != "contact_area") {
      o.fail("base", "must be \"support_polygon\" or \"contact_area\", not \"" + *ss.base + "\"");
    }
  }
  positive("d_m_m", ss.d_m_m, false);
  positive("candidate_spacing_m", ss.candidate_spacing_m, false);
  read_support_lists(o, ss);
  if (o.has("resolution_px")) {
    ss.resolution_px = integer_or(o, "resolution_px", 0);
    if (*ss.resolution_px < 16 || *ss.resolution_px > 8192) {
      o.fail("resolution_px", "must lie in [16, 8192], not " + std::to_string(*ss.resolution_px));
    }
  }
  if (const json* g = o.find("geodesic_distance")) {
    if (!g->is_boolean()) o.fail("geodesic_distance", "must be true or false, not " + describe(*g));
    ss.geodesic_distance = g->get<bool>();
  }
  if (o.has("physics")) {
    ss.physics = o.string("physics");
    if (*ss.physics != "none" && *ss.physics != "shell") {
      o.fail("physics", "must be \"none\" or \"shell\", not \"" + *ss.physics + "\"");
    }
  }
  if (o.has("fold_rule")) {
    ss.fold_rule = o.string("fold_rule");
    if (*ss.fold_rule != "paper" && *ss.fold_rule != "supported_far_side") {
      o.fail("fold_rule", "must be \"paper\" or \"supported_far_side\", not \"" + *ss.fold_rule + "\"");
    }
  }
  o.finish();
}

void read_settings(const json& settings, const std::string& source, SceneSettings& out) {
  JsonObject s(settings, source + ": settings");
  out.physical_scale = s.number_or("physical_scale", 1.0);
  if (!(out.physical_scale > 0.0)) s.fail("physical_scale", "must be positive");
  out.paper_type = s.string_or("paper_type", out.paper_type);
  if (out.paper_type.empty()) s.fail("paper_type", "must not be empty");
  if (const json* ground = s.find("ground")) read_ground(*ground, source, out.ground);
  if (const json* supports = s.find("supports")) read_support_settings(*supports, source, out.supports);
  s.finish();
}

// The key views, each a valid camera with its own name; settings.supports.views name them.
void read_views(JsonObject& top, const std::string& source, Scene& scene) {
  if (const json* views = top.find("views")) {
    if (!views->is_array()) top.fail("views", "must be an array");
    for (std::size_t i = 0; i < views->size(); ++i) {
      JsonObject v((*views)[i], source + ": views[" + std::to_string(i) + "]");
      Camera cam;
      cam.name = v.string("name");
      cam.eye = v.vec3("eye");
      cam.target = v.vec3("target");
      cam.up = v.vec3_or("up", cam.up);
      cam.vertical_fov_deg = v.number_or("fov_deg", cam.vertical_fov_deg);
      cam.width_px = integer_or(v, "width_px", cam.width_px);
      cam.height_px = integer_or(v, "height_px", cam.height_px);
      v.finish();
      try {
        cam.validate();
      } catch (const InputError& e) {
        throw e.within(source + ": views[" + std::to_string(i) + "]");
      }
      for (const Camera& other : scene.views) {
        if (other.name == cam.name) v.fail("name", "'" + cam.name + "' is used by two views");
      }
      scene.views.push_back(cam);
    }
  }
  for (const std::string& name : scene.settings.supports.views.value_or(std::vector<std::string>{})) {
    const bool known = std::any_of(scene.views.begin(), scene.views.end(), [&](const Camera& c) { return c.name == name; });
    if (!known) throw InputError(source + ": settings.supports", "field 'views' names '" + name + "', which is not a key view");
  }
}

void read_appearances(JsonObject& top, const std::string& source, Scene& scene) {
  const json* appearances = top.find("appearances");
  if (!appearances) return;
  if (!appearances->is_array()) top.fail("appearances", "must be an array");
  for (std::size_t i = 0; i < appearances->size(); ++i) {
    const std::string where = source + ": appearances[" + std::to_string(i) + "]";
    try {
      scene.add_appearance(appearance_from((*appearances)[i], where));
    } catch (const InputError& e) {
      if (e.where().rfind(where, 0) == 0) throw;
      throw e.within(where);
    }
  }
}

// A component's origin: the cut that made it, or §4.2's duplicate of another component.
ComponentOrigin read_origin(const json& origin, FileComponent& fc) {
  JsonObject o(origin, fc.where + ": origin");
  ComponentOrigin org;
  if (o.has("duplicate_of")) {
    // §4.2 duplicate: a copy of another component after `operation` of its log entries
    // (all of them if not given).
    org.kind = ComponentOrigin::Kind::Duplicate;
    org.component = o.string("duplicate_of");
    fc.origin_operation_given = o.has("operation");
    const int op = integer_or(o, "operation", 0);
    if (op < 0) o.fail("operation", "must be a non-negative number of log entries");
    org.operation = static_cast<std::uint32_t>(op);
  } else {
    org.component = o.string("component");
    const int op = integer_or(o, "operation", -1);
    if (op < 0) o.fail("operation", "must be the non-negative index of the cut in that log");
    org.operation = static_cast<std::uint32_t>(op);
  }
  o.finish();
  return org;
}

// The components' names, colours, origins and logs, each name used once.
std::deque<FileComponent> read_components(JsonObject& top, const std::string& source) {
  const json& comps = top.at("components");
  if (!comps.is_array()) top.fail("components", "must be an array");
  check_size(source + ": components", "components", comps.size(), kMaxSceneComponents,
             "4,000 components take about 0.5 GiB in fabricate; split the scene into several");
  std::deque<FileComponent> file_components;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const std::string where = source + ": components[" + std::to_string(i) + "]";
    JsonObject c(comps[i], where);
    FileComponent fc;
    fc.name = c.string("name");
    fc.where = where + " ('" + fc.name + "')";
    if (c.has("color")) fc.color = color_from(c, "color", Vector3d::Zero());
    if (c.has("back_color")) fc.back_color = color_from(c, "back_color", Vector3d::Zero());
    c.find("color");
    c.find("back_color");
    if (const json* origin = c.find("origin")) fc.origin = read_origin(*origin, fc);
    const json& log = c.at("log");
    if (!log.is_array()) c.fail("log", "must be an array of operations");
    for (std::size_t k = 0; k < log.size(); ++k) {
      const std::string op_where = fc.where + ": operation " + std::to_string(k);
      fc.log.push_back(op_from(log[k], op_where));
    }
    c.finish();
    for (const FileComponent& other : file_components) {
      if (other.name == fc.name) c.fail("name", "'" + fc.name + "' is used by two components");
    }
    file_components.push_back(std::move(fc));
  }
  return file_components;
}

// Replays the components' logs into the scene. Root components first, in file order; a cut into
// a new component creates that component during its source's replay, and its own log is
// replayed afterwards. Duplicates are made once their original's log reaches their entry.
class SceneReplay {
 public:
  SceneReplay(Scene& scene, std::deque<FileComponent>& files) : scene_(scene), files_(files) {}

  void run() {
    for (FileComponent& fc : files_) {
      if (fc.origin) continue;
      scene_.add_component(fc.name);
      replay(fc);
    }
    replay_cut_components();
    check_all_replayed();
  }

 private:
  // Duplicates of `original` to be made once its log has `entries` entries replayed.
  void make_duplicates(const std::string& original, std::size_t entries, bool at_end) {
    for (FileComponent& d : files_) {
      if (!d.origin || d.origin->kind != ComponentOrigin::Kind::Duplicate || d.origin->component != original ||
          scene_.has_component(d.name)) {
        continue;
      }
      if (!d.origin_operation_given) {
        if (!at_end) continue;
        d.origin->operation = static_cast<std::uint32_t>(entries);
      } else if (d.origin->operation != entries) {
        continue;
      }
      try {
        scene_.duplicate(original, d.name);
      } catch (const InputError& e) {
        throw e.within(d.where + ": origin");
      }
    }
  }

  void replay(FileComponent& fc) {
    SceneComponent& sc = scene_.component(fc.name);
    if (fc.color) sc.color = *fc.color;
    // The back side is the front colour unless given (one sheet of coloured paper).
    if (fc.back_color) {
      sc.back_color = *fc.back_color;
    } else if (fc.color) {
      sc.back_color = *fc.color;
    }
    for (std::size_t k = 0; k < fc.log.size(); ++k) {
      make_duplicates(fc.name, k, false);
      try {
        scene_.apply(fc.name, fc.log[k]);
      } catch (const InputError& e) {
        // Scene::apply prefixes "component 'NAME': operation K (...)"; use the file's path.
        const std::string prefix = "component '" + fc.name + "': ";
        std::string where = e.where();
        if (where.rfind(prefix, 0) == 0) where = where.substr(prefix.size());
        throw InputError(fc.where + ": " + where, e.reason());
      }
    }
    make_duplicates(fc.name, fc.log.size(), true);
    fc.replayed = true;
  }

  // Components made by cuts, once the cut that makes them has been replayed.
  void replay_cut_components() {
    for (bool progress = true; progress;) {
      progress = false;
      for (FileComponent& fc : files_) {
        if (fc.replayed || !fc.origin || !scene_.has_component(fc.name)) continue;
        const SceneComponent& sc = scene_.component(fc.name);
        if (!sc.origin || !(*sc.origin == *fc.origin)) {
          throw InputError(fc.where + ": origin",
                           "says operation " + std::to_string(fc.origin->operation) + " of '" +
                               fc.origin->component + "' made it, but it was made by " +
                               (sc.origin ? "operation " + std::to_string(sc.origin->operation) +
                                                " of '" + sc.origin->component + "'"
                                          : "no cut"));
        }
        replay(fc);
        progress = true;
      }
    }
  }

  void check_all_replayed() const {
    for (const FileComponent& fc : files_) {
      if (fc.replayed) continue;
      if (fc.origin->kind == ComponentOrigin::Kind::Duplicate) {
        throw InputError(fc.where + ": origin",
                         "'" + fc.origin->component + "' has no state after " +
                             std::to_string(fc.origin->operation) +
                             " log entries to duplicate (no such component, or its log is shorter)");
      }
      throw InputError(fc.where + ": origin",
                       "no cut made a component '" + fc.name + "' (operation " +
                           std::to_string(fc.origin->operation) + " of '" + fc.origin->component +
                           "' is not a cut into it, or a later undo removed it)");
    }
  }

  Scene& scene_;
  std::deque<FileComponent>& files_;
};

}  // namespace

Scene parse_scene(std::string_view text, const std::string& source, const std::string& base_directory) {
  const json root = parse_json<json>(text, source);
  JsonObject top(root, source);
  Scene scene;
  read_scene_header(top, scene);
  if (const json* settings = top.find("settings")) read_settings(*settings, source, scene.settings);
  read_views(top, source, scene);
  scene.base_directory = base_directory;
  read_appearances(top, source, scene);
  std::deque<FileComponent> file_components = read_components(top, source);
  const json* assembly = top.find("assembly");
  if (assembly && !assembly->is_array()) top.fail("assembly", "must be an array");
  top.finish();

  SceneReplay(scene, file_components).run();
  std::vector<std::string> order;
  for (const FileComponent& fc : file_components) order.push_back(fc.name);
  scene.order_components(order);
  // Assembly (§4.2) after every log: relations, groups, and moves of whole models.
  if (assembly) {
    for (std::size_t i = 0; i < assembly->size(); ++i) {
      run_assembly(scene, (*assembly)[i], source + ": assembly[" + std::to_string(i) + "]");
    }
  }
  scene.check_invariants();
  return scene;
}

Scene load_scene(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.parent_path();
  return parse_scene(read_text_file(path), path.string(), folder.empty() ? "." : folder.string());
}

std::string serialize_scene(const Scene& scene) {
  json root;
  root["format"] = kSceneFormat;
  root["version"] = kSceneFormatVersion;
  root["name"] = scene.name;
  if (!scene.description.empty()) root["description"] = scene.description;
  root["units"] = "m";
  json settings;
  settings["physical_scale"] = scene.settings.physical_scale;
  settings["paper_type"] = scene.settings.paper_type;
  const GroundPlane& g = scene.settings.ground;
  settings["ground"] = json{{"height_m", g.height_m},
                            {"center_m", vec(g.center_m)},
                            {"size_m", vec(g.size_m)},
                            {"color", vec(g.color)}};
  const SupportSettings& sup = scene.settings.supports;
  if (!(sup == SupportSettings{})) {
    json o = json::object();
    if (sup.k_visibility) o["k_visibility"] = *sup.k_visibility;
    if (sup.k_deformation) o["k_deformation"] = *sup.k_deformation;
    if (sup.s_min_m) o["s_min_m"] = *sup.s_min_m;
    if (sup.min_margin_m) o["min_margin_m"] = *sup.min_margin_m;
    if (sup.base) o["base"] = *sup.base;
    if (sup.d_m_m) o["d_m_m"] = *sup.d_m_m;
    if (sup.views) o["views"] = *sup.views;
    if (sup.candidate_spacing_m) o["candidate_spacing_m"] = *sup.candidate_spacing_m;
    if (sup.thicknesses_m) o["thicknesses_m"] = *sup.thicknesses_m;
    if (sup.resolution_px) o["resolution_px"] = *sup.resolution_px;
    if (sup.geodesic_distance) o["geodesic_distance"] = *sup.geodesic_distance;
    if (sup.physics) o["physics"] = *sup.physics;
    if (sup.fold_rule) o["fold_rule"] = *sup.fold_rule;
    settings["supports"] = o;
  }
  root["settings"] = settings;
  json views = json::array();
  for (const Camera& c : scene.views) {
    views.push_back(json{{"name", c.name},
                         {"eye", vec(c.eye)},
                         {"target", vec(c.target)},
                         {"up", vec(c.up)},
                         {"fov_deg", c.vertical_fov_deg},
                         {"width_px", c.width_px},
                         {"height_px", c.height_px}});
  }
  root["views"] = views;
  if (!scene.appearances.empty()) {
    json appearances = json::array();
    for (const Appearance& a : scene.appearances) appearances.push_back(appearance_to(a));
    root["appearances"] = appearances;
  }
  json comps = json::array();
  for (const SceneComponent& sc : scene.components()) {
    json c;
    c["name"] = sc.name;
    c["color"] = vec(sc.color);
    if (sc.back_color != sc.color) c["back_color"] = vec(sc.back_color);
    if (sc.origin) {
      c["origin"] = sc.origin->kind == ComponentOrigin::Kind::Duplicate
                        ? json{{"duplicate_of", sc.origin->component}, {"operation", sc.origin->operation}}
                        : json{{"component", sc.origin->component}, {"operation", sc.origin->operation}};
    }
    json log = json::array();
    for (const Operation& op : sc.component.log()) log.push_back(op_to(op));
    c["log"] = log;
    comps.push_back(c);
  }
  root["components"] = comps;
  // Moves made by assembly are in the logs now; what remains are the relations and groups.
  json assembly = json::array();
  for (const Group& group : scene.groups) {
    assembly.push_back(json{{"op", "group"}, {"name", group.name}, {"members", group.members}});
  }
  for (const Pin& p : scene.pins) {
    json j{{"op", "pin"}, {"a", face_anchor_to(p.a)}, {"b", face_anchor_to(p.b)}};
    if (p.flip) j["flip"] = true;
    if (p.front_down) j["front_down"] = true;
    if (p.rotate_deg != 0.0) j["rotate_deg"] = p.rotate_deg;
    if (p.offset_m != Eigen::Vector2d::Zero()) j["offset_m"] = vec(p.offset_m);
    j["gap_m"] = p.gap_m;
    j["move"] = false;
    assembly.push_back(j);
  }
  for (const Tape& t : scene.tapes) {
    json j{{"op", "tape"}, {"a", edge_anchor_to(t.a)}, {"b", edge_anchor_to(t.b)}};
    if (t.angle_deg != 0.0) j["angle_deg"] = t.angle_deg;
    if (t.slide_m != 0.0) j["slide_m"] = t.slide_m;
    if (t.reversed) j["reversed"] = true;
    j["move"] = false;
    assembly.push_back(j);
  }
  if (!assembly.empty()) root["assembly"] = assembly;
  std::string out;
  pretty(root, 0, out);
  out += "\n";
  return out;
}

void save_scene(const Scene& scene, const std::filesystem::path& path) {
  write_file_atomically(path, serialize_scene(scene));
}

std::string operation_to_json(const Operation& operation) { return op_to(operation).dump(); }

Operation operation_from_json(std::string_view text, const std::string& source) {
  // Single operations keep nlohmann's whole message for syntax errors.
  const json j = parse_json<json>(text, source, {.short_message = false});
  return op_from(j, source);
}

}  // namespace papercraft::model
