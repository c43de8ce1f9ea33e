// Paper grain on the printed sheets: fab/include/papercraft/fab/print/grain.hpp.
#include "papercraft/fab/print/grain.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/model/operations.hpp"

namespace papercraft::fab {

using Eigen::Vector2d;
using Eigen::Vector3d;

SheetGrain parse_sheet_grain(const std::string& text) {
  if (text == "long") return SheetGrain::Long;
  if (text == "short") return SheetGrain::Short;
  throw InputError("--grain '" + text + "'", "must be long or short");
}

std::string to_string(SheetGrain grain) { return grain == SheetGrain::Long ? "long" : "short"; }

GrainAlign parse_grain_align(const std::string& text) {
  if (text == "none") return GrainAlign::None;
  if (text == "cantilevers") return GrainAlign::Cantilevers;
  throw InputError("--grain-align '" + text + "'", "must be none or cantilevers");
}

std::string to_string(GrainAlign align) { return align == GrainAlign::None ? "none" : "cantilevers"; }

double sheet_md_angle_rad(double width_mm, double height_mm, SheetGrain grain) {
  const bool long_is_y = height_mm >= width_mm;
  return (grain == SheetGrain::Long) == long_is_y ? std::numbers::pi / 2 : 0.0;
}

namespace {

// The faces of each component that are held other than along their edges (a pin glues them) and
// the edges held by a scene tape.
struct Holds {
  std::map<std::string, std::set<std::uint32_t>> pinned_faces, taped_edges;
};

Holds scene_holds(const model::Scene& scene) {
  Holds h;
  for (const model::Pin& p : scene.pins) {
    for (const model::FaceAnchor* a : {&p.a, &p.b}) {
      if (!scene.has_component(a->component)) continue;
      h.pinned_faces[a->component].insert(model::resolve(scene.component(a->component).component, a->face).value);
    }
  }
  for (const model::Tape& t : scene.tapes) {
    for (const model::EdgeAnchor* a : {&t.a, &t.b}) {
      if (!scene.has_component(a->component)) continue;
      h.taped_edges[a->component].insert(model::resolve(scene.component(a->component).component, a->edge).value);
    }
  }
  return h;
}

// The lowest height of the scene's vertices: faces all of whose corners lie there rest on the
// ground, not on a fold.
double lowest_z(const model::Scene& scene) {
  double z = std::numeric_limits<double>::infinity();
  for (const model::SceneComponent& sc : scene.components())
    for (model::FaceId f : sc.component.live_faces())
      for (model::VertexId v : sc.component.face(f).vertices) z = std::min(z, sc.component.position(v).z());
  return z;
}

// Face k of `piece` as a cantilever: its one held edge and its span, or face = -1.
CantileverSpan face_span(const model::SceneComponent& sc, const Piece& piece, int k, const Holds& holds,
                         double ground_z) {
  CantileverSpan out;
  const model::Component& c = sc.component;
  const PieceFace& pf = piece.faces[static_cast<std::size_t>(k)];
  const auto pinned = holds.pinned_faces.find(sc.name);
  if (pinned != holds.pinned_faces.end() && pinned->second.count(pf.source.value)) return out;
  const model::Face& face = c.face(pf.source);
  double extent = 0.0;
  bool grounded = true;
  for (model::VertexId v : face.vertices) grounded = grounded && c.position(v).z() <= ground_z + 1e-9;
  if (grounded) return out;
  const auto taped = holds.taped_edges.find(sc.name);
  int held = -1, held_count = 0;
  for (std::size_t i = 0; i < face.edges.size(); ++i) {
    const bool tape = taped != holds.taped_edges.end() && taped->second.count(face.edges[i].value);
    if (c.edge(face.edges[i]).is_interior() || tape) {
      held = static_cast<int>(i);
      ++held_count;
    }
  }
  if (held_count != 1) return out;
  const std::size_t n = pf.corners.size();
  const Vector2d a = piece.vertices[static_cast<std::size_t>(pf.corners[static_cast<std::size_t>(held)])].position_mm;
  const Vector2d b = piece.vertices[static_cast<std::size_t>(pf.corners[(static_cast<std::size_t>(held) + 1) % n])].position_mm;
  const Vector2d along = (b - a).normalized();
  Vector2d far = Vector2d::Zero();
  for (int corner : pf.corners) {
    const Vector2d d = piece.vertices[static_cast<std::size_t>(corner)].position_mm - a;
    const Vector2d across = d - d.dot(along) * along;
    if (across.norm() > extent) {
      extent = across.norm();
      far = across;
    }
  }
  if (!(extent > 0.0)) return out;
  out.face = k;
  out.source = pf.source;
  out.span_mm = extent;
  out.direction_rad = std::atan2(far.y(), far.x());
  return out;
}

}  // namespace

std::vector<CantileverSpan> cantilever_spans(const model::Scene& scene, const Unfolding& unfolding) {
  const Holds holds = scene_holds(scene);
  const double ground_z = lowest_z(scene);
  std::vector<CantileverSpan> spans(unfolding.pieces.size());
  for (const Piece& piece : unfolding.pieces) {
    if (piece.component < 0 || static_cast<std::size_t>(piece.component) >= scene.components().size()) continue;
    const model::SceneComponent& sc = scene.components()[static_cast<std::size_t>(piece.component)];
    CantileverSpan& best = spans[static_cast<std::size_t>(piece.id)];
    for (int k = 0; k < static_cast<int>(piece.faces.size()); ++k) {
      const CantileverSpan s = face_span(sc, piece, k, holds, ground_z);
      if (s.face >= 0 && s.span_mm > best.span_mm) best = s;  // ties: the first face
    }
  }
  return spans;
}

std::vector<std::vector<double>> grain_turns(const std::vector<CantileverSpan>& spans, double sheet_md_rad,
                                             const GrainOptions& options) {
  std::vector<std::vector<double>> turns(spans.size());
  if (options.align == GrainAlign::None) return turns;
  for (std::size_t p = 0; p < spans.size(); ++p) {
    if (spans[p].face < 0) continue;
    // A turn r maps the span's direction δ to δ + r; along the MD for r = MD − δ (mod π).
    const double r = sheet_md_rad - spans[p].direction_rad;
    turns[p] = {r, r + std::numbers::pi};
  }
  return turns;
}

namespace {

using Json = nlohmann::ordered_json;

const Json& member(const Json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where, std::string("has no \"") + key + "\"");
  return j.at(key);
}

double number(const Json& j, const char* key, const std::string& where) {
  const Json& v = member(j, key, where);
  if (!v.is_number()) throw InputError(where, std::string("\"") + key + "\" must be a number");
  return v.get<double>();
}

// The 3D direction on face `f` of `c` whose image on the sheet is `md`, from the face's polygon
// on the sheet (corners in the face's vertex order): md = a e1 + b e2 on the sheet gives
// a E1 + b E2 in space, with the best-conditioned pair of edges from corner 0.
Vector3d face_direction(const model::Component& c, const model::Face& face, const std::vector<Vector2d>& poly,
                        const Vector2d& md) {
  std::size_t best = 1;
  double best_cross = 0.0;
  for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
    const Vector2d e1 = poly[k] - poly[0], e2 = poly[k + 1] - poly[0];
    const double cross = std::abs(e1.x() * e2.y() - e1.y() * e2.x());
    if (cross > best_cross) best_cross = cross, best = k;
  }
  const Vector2d e1 = poly[best] - poly[0], e2 = poly[best + 1] - poly[0];
  Eigen::Matrix2d m;
  m << e1, e2;
  const Vector2d ab = m.inverse() * md;
  const Vector3d x0 = c.position(face.vertices[0]);
  const Vector3d d = ab.x() * (c.position(face.vertices[best]) - x0) + ab.y() * (c.position(face.vertices[best + 1]) - x0);
  return d.normalized();
}

}  // namespace

FaceGrain face_grain_from_layout(const std::string& json_text, const std::string& where, const model::Scene& scene) {
  Json doc;
  try {
    doc = Json::parse(json_text);
  } catch (const Json::exception& e) {
    throw InputError(where, std::string("is not JSON: ") + e.what());
  }
  if (!doc.is_object() || doc.value("format", std::string()) != "papercraft3d-layout")
    throw InputError(where, "is not a layout (format \"papercraft3d-layout\")");
  const Json& grain = member(doc, "grain", where + " (a layout written before grain was recorded)");
  const double angle = number(grain, "md_on_sheet_deg", where + ": grain") * std::numbers::pi / 180.0;
  const Vector2d md(std::cos(angle), std::sin(angle));
  FaceGrain out;
  const Json& pieces = member(doc, "pieces", where);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const std::string at = where + ": piece " + std::to_string(i);
    const std::string name = member(pieces[i], "source", at).get<std::string>();
    if (!scene.has_component(name))
      throw InputError(at, "is of component '" + name + "', which the scene does not have (verify the scene the layout was made from)");
    const model::Component& c = scene.component(name).component;
    std::set<std::uint32_t> live;
    for (model::FaceId f : c.live_faces()) live.insert(f.value);
    for (const Json& f : member(pieces[i], "faces", at)) {
      const long id = member(f, "face", at).get<long>();
      const model::FaceId fid(static_cast<std::uint32_t>(id));
      std::vector<Vector2d> poly;
      for (const Json& p : member(f, "polygon_mm", at)) poly.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      if (id < 0 || !live.count(fid.value) || c.face(fid).vertices.size() != poly.size() || poly.size() < 3)
        throw InputError(at + " face " + std::to_string(id),
                         "does not match a face of component '" + name + "' in the scene");
      // The polygon must be the face's shape at one scale (the unfolding is an isometry up to the
      // print scale; 1 % leaves room for the chords of bent strips): otherwise the layout is of
      // another scene.
      const model::Face& face = c.face(fid);
      double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
      for (std::size_t k = 0; k < poly.size(); ++k) {
        const std::size_t n = (k + 1) % poly.size();
        const double r = (poly[n] - poly[k]).norm() / (c.position(face.vertices[n]) - c.position(face.vertices[k])).norm();
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
      if (!(hi <= lo * 1.01))
        throw InputError(at + " face " + std::to_string(id),
                         "has a polygon on the sheet that is not the shape of face " + std::to_string(id) +
                             " of component '" + name + "' (edge ratios " + format_double(lo) + " to " +
                             format_double(hi) + "): the layout was made from another scene");
      out[name][id] = face_direction(c, face, poly, md);
    }
  }
  return out;
}

}  // namespace papercraft::fab
