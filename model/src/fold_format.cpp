#include "papercraft/model/fold_format.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "geometry.hpp"
#include "mesh_surface.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/json_reader.hpp"
#include "papercraft/model/operations.hpp"

namespace papercraft::model {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using json = nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;

// FOLD's quote of a value: its dump, cut to 40 characters and "..." when longer.
std::string describe(const json& j) { return quote_json(j, 40, 40); }

// A frame's properties with inheritance resolved, and how to name it in messages.
struct Frame {
  json props = json::object();
  std::string where;  // "source: frame 2"

  const json* find(const char* key) const {
    auto it = props.find(key);
    return it == props.end() ? nullptr : &*it;
  }
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw InputError(where + ": " + field, reason);
  }
  std::vector<std::string> strings(const char* key) const {
    std::vector<std::string> out;
    const json* j = find(key);
    if (!j) return out;
    if (!j->is_array()) fail(key, "must be an array of strings");
    for (std::size_t i = 0; i < j->size(); ++i) {
      if (!(*j)[i].is_string()) fail(std::string(key) + "[" + std::to_string(i) + "]", "must be a string, not " + describe((*j)[i]));
      out.push_back((*j)[i].get<std::string>());
    }
    return out;
  }
  bool has_class(const char* name) const {
    const auto classes = strings("frame_classes");
    return std::find(classes.begin(), classes.end(), name) != classes.end();
  }
  /// vertices_coords as 3D points (2D ones get z = 0); `planar` tells whether all z are 0.
  std::vector<Vector3d> coords(bool* planar) const {
    const json* j = find("vertices_coords");
    std::vector<Vector3d> out;
    if (!j) return out;
    if (!j->is_array()) fail("vertices_coords", "must be an array of [x, y] or [x, y, z] points");
    bool flat = true;
    for (std::size_t i = 0; i < j->size(); ++i) {
      const json& p = (*j)[i];
      const std::string field = "vertices_coords[" + std::to_string(i) + "]";
      if (!p.is_array() || p.size() < 2) fail(field, "must be [x, y] or [x, y, z], not " + describe(p));
      Vector3d q = Vector3d::Zero();
      for (std::size_t c = 0; c < p.size(); ++c) {
        if (!p[c].is_number()) fail(field, "has a non-number " + describe(p[c]));
        const double v = p[c].get<double>();
        if (!std::isfinite(v)) fail(field, "has a non-finite coordinate");
        if (c < 3) {
          q[static_cast<int>(c)] = v;
        } else if (v != 0.0) {
          fail(field, "has " + std::to_string(p.size()) + " coordinates; only 2D and 3D are supported");
        }
      }
      flat = flat && q.z() == 0.0;
      out.push_back(q);
    }
    if (planar) *planar = flat;
    return out;
  }
  std::vector<std::vector<std::uint32_t>> index_lists(const char* key, std::size_t vertices, std::size_t min_size) const {
    std::vector<std::vector<std::uint32_t>> out;
    const json* j = find(key);
    if (!j) return out;
    if (!j->is_array()) fail(key, "must be an array of vertex index arrays");
    for (std::size_t i = 0; i < j->size(); ++i) {
      const json& list = (*j)[i];
      const std::string field = std::string(key) + "[" + std::to_string(i) + "]";
      if (!list.is_array()) fail(field, "must be an array of vertex indices, not " + describe(list));
      if (list.size() < min_size) fail(field, "has " + std::to_string(list.size()) + " vertices, needs at least " + std::to_string(min_size));
      std::vector<std::uint32_t> ids;
      for (const json& v : list) {
        if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() >= static_cast<long long>(vertices)) {
          fail(field, "names vertex " + describe(v) + ", but the frame has vertices 0 to " + std::to_string(vertices) +
                          " - 1 (" + std::to_string(vertices) + " in vertices_coords)");
        }
        ids.push_back(v.get<std::uint32_t>());
      }
      out.push_back(std::move(ids));
    }
    return out;
  }
};

std::vector<Frame> resolve_frames(const json& root, const std::string& source) {
  std::vector<json> raw;
  json key = json::object();
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (it.key().rfind("file_", 0) != 0) key[it.key()] = it.value();
  }
  raw.push_back(key);
  if (auto it = root.find("file_frames"); it != root.end()) {
    if (!it->is_array()) throw InputError(source + ": file_frames", "must be an array of frame objects");
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_object()) {
        throw InputError(source + ": file_frames[" + std::to_string(i) + "]", "must be an object, not " + describe((*it)[i]));
      }
      raw.push_back((*it)[i]);
    }
  }
  std::vector<Frame> frames(raw.size());
  std::vector<int> state(raw.size(), 0);  // 0 not done, 1 in progress, 2 done
  std::function<void(std::size_t)> resolve = [&](std::size_t i) {
    if (state[i] == 2) return;
    const std::string where = source + ": frame " + std::to_string(i);
    if (state[i] == 1) throw InputError(where, "frame_parent links form a cycle");
    state[i] = 1;
    json props = json::object();
    const json& own = raw[i];
    if (own.contains("frame_inherit") && own["frame_inherit"] == true) {
      if (!own.contains("frame_parent") || !own["frame_parent"].is_number_integer()) {
        throw InputError(where + ": frame_parent", "frame_inherit is true but frame_parent is missing or not an integer");
      }
      const long long p = own["frame_parent"].get<long long>();
      if (p < 0 || p >= static_cast<long long>(raw.size()) || p == static_cast<long long>(i)) {
        throw InputError(where + ": frame_parent", "names frame " + std::to_string(p) + ", but the file has frames 0 to " +
                                                       std::to_string(raw.size() - 1));
      }
      resolve(static_cast<std::size_t>(p));
      props = frames[static_cast<std::size_t>(p)].props;
    }
    for (auto it = own.begin(); it != own.end(); ++it) props[it.key()] = it.value();
    frames[i] = Frame{props, where};
    state[i] = 2;
  };
  for (std::size_t i = 0; i < raw.size(); ++i) resolve(i);
  return frames;
}

double unit_to_m(const Frame& frame, std::string& unit) {
  const json* j = frame.find("frame_unit");
  if (!j) {
    unit = "unit";
    return 1.0;
  }
  if (!j->is_string()) frame.fail("frame_unit", "must be a string");
  unit = j->get<std::string>();
  static const std::map<std::string, double> units = {{"unit", 1.0}, {"m", 1.0},      {"cm", 0.01},
                                                      {"mm", 1e-3},  {"um", 1e-6},    {"nm", 1e-9},
                                                      {"in", 0.0254}, {"pt", 0.0254 / 72.0}};
  auto it = units.find(unit);
  if (it == units.end()) frame.fail("frame_unit", "'" + unit + "' is not a unit this reader knows (unit, m, cm, mm, um, nm, in, pt)");
  return it->second;
}

std::uint64_t key_of(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

/// Faces of a plane graph traced from its edges (faces_vertices absent): at every vertex the
/// walk turns to the next edge clockwise, which traces each bounded face counter-clockwise;
/// the unbounded face (negative area) is dropped.
std::vector<std::vector<std::uint32_t>> trace_faces(const std::vector<Vector3d>& p,
                                                    const std::vector<std::vector<std::uint32_t>>& edges,
                                                    const Frame& frame) {
  const std::size_t n = p.size();
  std::vector<std::vector<std::uint32_t>> around(n);  // neighbours, sorted counter-clockwise
  for (const auto& e : edges) {
    around[e[0]].push_back(e[1]);
    around[e[1]].push_back(e[0]);
  }
  for (std::size_t v = 0; v < n; ++v) {
    auto angle = [&](std::uint32_t w) { return std::atan2(p[w].y() - p[v].y(), p[w].x() - p[v].x()); };
    std::sort(around[v].begin(), around[v].end(), [&](std::uint32_t a, std::uint32_t b) {
      return angle(a) < angle(b) || (angle(a) == angle(b) && a < b);
    });
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> used;
  std::vector<std::vector<std::uint32_t>> faces;
  for (const auto& e : edges) {
    for (int side = 0; side < 2; ++side) {
      std::uint32_t a = e[side], b = e[1 - side];
      if (used.count({a, b})) continue;
      std::vector<std::uint32_t> face;
      const std::pair<std::uint32_t, std::uint32_t> start{a, b};
      std::pair<std::uint32_t, std::uint32_t> h = start;
      do {
        used.insert(h);
        face.push_back(h.first);
        const auto& ring = around[h.second];
        const std::size_t back = static_cast<std::size_t>(std::find(ring.begin(), ring.end(), h.first) - ring.begin());
        const std::uint32_t next = ring[(back + ring.size() - 1) % ring.size()];
        h = {h.second, next};
        if (face.size() > edges.size() * 2 + 2) frame.fail("edges_vertices", "cannot trace the faces of this graph");
      } while (h != start);
      std::vector<Vector2d> q;
      for (std::uint32_t v : face) q.push_back(p[v].head<2>());
      if (geom::signed_area(q) > 0.0) faces.push_back(std::move(face));
    }
  }
  return faces;
}

// Rotation about the line through `a` with unit direction `d` by `angle` (right hand).
struct Rigid {
  Matrix3d r = Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
  Vector3d operator()(const Vector3d& x) const { return r * x + t; }
};

// The file's assignments and fold angles against what the kernel measures on the imported
// component (`file_vertex`: the file's vertex of each kernel vertex id).
void compare_angles(const Component& c, const std::vector<std::uint32_t>& file_vertex,
                    const std::unordered_map<std::uint64_t, std::size_t>& edge_of, const std::vector<char>& assignment,
                    const std::vector<double>& angle_deg, bool has_angles, double share, FoldImportReport& report) {
  for (EdgeId e : c.live_edges()) {
    const Edge& edge = c.edge(e);
    if (!edge.is_interior()) continue;
    auto it = edge_of.find(key_of(file_vertex[edge.vertices[0].index()], file_vertex[edge.vertices[1].index()]));
    if (it == edge_of.end()) continue;  // a side made by dividing a face
    const double measured = edge.fold_angle_rad;
    const bool flat = Component::is_folded_flat(edge);
    report.flat_folded_edges += flat;
    if (has_angles) {
      const double expected = angle_deg[it->second] * kDeg * share;
      report.max_angle_difference_rad =
          std::max(report.max_angle_difference_rad, std::abs(std::remainder(measured - expected, 2.0 * std::numbers::pi)));
    }
    const char a = assignment[it->second];
    if ((a == 'M' && measured > 0.0) || (a == 'V' && measured < 0.0)) {
      ++report.sign_mismatches;
      report.flat_sign_mismatches += flat;
    }
  }
}

}  // namespace

void FoldImportOptions::validate() const {
  mesh.validate();
  if (!std::isfinite(fold_fraction) || fold_fraction < 0.0 || fold_fraction > 1.0) {
    throw InputError("fold fraction", "must be in [0, 1], not " + format_significant(fold_fraction, 6));
  }
  if (frame < -1) throw InputError("frame", "must be a frame index (0, 1, ...) or -1 for automatic");
}

namespace {

// What parse_fold reads from the file before it builds a mesh: the chosen frames, the
// topology frame's vertices, edges (with assignments and fold angles) and faces.
struct FoldPattern {
  std::vector<Frame> frames;
  int cp = -1;      // the crease pattern's frame, or -1
  int folded = -1;  // the folded state's frame, or -1
  std::size_t topo_frame = 0;
  std::vector<Vector3d> cp_coords, folded_coords;
  std::size_t nv = 0;
  std::vector<std::vector<std::uint32_t>> edges;
  std::vector<char> assignment;
  std::vector<double> angle_deg;
  bool has_angles = false;  // the file gives edges_foldAngle
  std::unordered_map<std::uint64_t, std::size_t> edge_of;
  std::vector<std::vector<std::uint32_t>> faces;

  const Frame& topo() const { return frames[topo_frame]; }
  const Frame& frame(int i) const { return frames[static_cast<std::size_t>(i)]; }
};

// The file's title, creator and spec version for the report.
void read_file_metadata(const json& root, FoldImportReport& report) {
  auto text_field = [&](const char* key) {
    auto it = root.find(key);
    return it != root.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  report.title = text_field("file_title");
  if (report.title.empty()) report.title = text_field("frame_title");
  report.creator = text_field("file_creator");
  if (auto it = root.find("file_spec"); it != root.end() && it->is_number()) report.file_spec = it->get<double>();
}

// Which frame is the crease pattern and which the folded state.
void choose_frames(FoldPattern& fp, const FoldImportOptions& options, const std::string& source) {
  const std::vector<Frame>& frames = fp.frames;
  auto is_pattern = [&](std::size_t i) {
    if (frames[i].has_class("creasePattern")) return true;
    if (frames[i].has_class("foldedForm")) return false;
    bool planar = false;
    const auto c = frames[i].coords(&planar);
    return !c.empty() && planar;
  };
  auto vertex_count = [&](std::size_t i) {
    const json* j = frames[i].find("vertices_coords");
    return j && j->is_array() ? j->size() : 0;
  };
  int& cp = fp.cp;
  int& folded = fp.folded;
  if (options.frame >= 0) {
    if (options.frame >= static_cast<int>(frames.size())) {
      throw InputError(source, "frame " + std::to_string(options.frame) + " was asked for, but the file has " +
                                   std::to_string(frames.size()) + " frames");
    }
    const auto f = static_cast<std::size_t>(options.frame);
    if (is_pattern(f)) {
      cp = options.frame;
    } else {
      folded = options.frame;
      for (std::size_t i = 0; i < frames.size() && cp < 0; ++i) {
        if (i != f && frames[i].has_class("creasePattern") && vertex_count(i) == vertex_count(f)) cp = static_cast<int>(i);
      }
    }
  } else {
    for (std::size_t i = 0; i < frames.size() && cp < 0; ++i) {
      if (frames[i].has_class("creasePattern")) cp = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < frames.size() && cp < 0; ++i) {
      if (is_pattern(i)) cp = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < frames.size() && folded < 0; ++i) {
      if (static_cast<int>(i) == cp || !frames[i].has_class("foldedForm")) continue;
      if (cp < 0 || vertex_count(i) == vertex_count(static_cast<std::size_t>(cp))) folded = static_cast<int>(i);
    }
    if (cp < 0 && folded < 0) folded = 0;
  }
  fp.topo_frame = static_cast<std::size_t>(cp >= 0 ? cp : folded);
}

// Vertices: the crease pattern's (flat) and the folded state's, one count.
void read_vertices(FoldPattern& fp, FoldImportReport& report) {
  const int cp = fp.cp, folded = fp.folded;
  bool cp_planar = true;
  if (cp >= 0) fp.cp_coords = fp.frame(cp).coords(&cp_planar);
  if (folded >= 0) fp.folded_coords = fp.frame(folded).coords(nullptr);
  const std::size_t nv = cp >= 0 ? fp.cp_coords.size() : fp.folded_coords.size();
  if (nv == 0) fp.topo().fail("vertices_coords", "is missing or empty; the file holds no geometry");
  if (cp >= 0 && !cp_planar) {
    fp.frame(cp).fail("vertices_coords", "a crease pattern must be flat (z = 0), but a vertex has z != 0");
  }
  if (cp >= 0 && folded >= 0 && fp.folded_coords.size() != nv) {
    fp.frame(folded).fail("vertices_coords", "has " + std::to_string(fp.folded_coords.size()) +
                                                 " vertices, but the crease pattern has " + std::to_string(nv));
  }
  fp.nv = nv;
  report.vertices = nv;
  report.unit_m = unit_to_m(folded >= 0 ? fp.frame(folded) : fp.topo(), report.unit);
}

// edges_assignment: one of B, M, V, F, U, C, J per edge (U when absent).
void read_assignments(FoldPattern& fp) {
  const Frame& topo = fp.topo();
  const auto& edges = fp.edges;
  fp.assignment.assign(edges.size(), 'U');
  const json* j = topo.find("edges_assignment");
  if (!j) return;
  if (!j->is_array() || j->size() != edges.size()) {
    topo.fail("edges_assignment", "must be an array with one entry per edge (" + std::to_string(edges.size()) + ")");
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const json& a = (*j)[e];
    const std::string s = a.is_string() ? a.get<std::string>() : std::string();
    const std::string known = "BMVFUCJ";
    if (s.size() != 1 || known.find(static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])))) == std::string::npos) {
      topo.fail("edges_assignment[" + std::to_string(e) + "]", "is " + describe(a) + " (known: B, M, V, F, U, C, J)");
    }
    fp.assignment[e] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  }
}

// edges_foldAngle in degrees (valley > 0), consistent with each edge's assignment.
void read_fold_angles(FoldPattern& fp) {
  const Frame& topo = fp.topo();
  const auto& edges = fp.edges;
  fp.angle_deg.assign(edges.size(), 0.0);
  const json* angles = topo.find("edges_foldAngle");
  if (!angles) angles = topo.find("edges_foldAngles");  // the name before spec 1.1
  fp.has_angles = angles != nullptr;
  if (!angles) return;
  if (!angles->is_array() || angles->size() != edges.size()) {
    topo.fail("edges_foldAngle", "must be an array with one number per edge (" + std::to_string(edges.size()) + ")");
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const json& a = (*angles)[e];
    const std::string field = "edges_foldAngle[" + std::to_string(e) + "]";
    if (!a.is_number()) topo.fail(field, "must be a number (degrees), not " + describe(a));
    const double deg = a.get<double>();
    if (!std::isfinite(deg) || deg < -180.0 || deg > 180.0) topo.fail(field, "is " + format_significant(deg, 6) + "; fold angles lie in [-180, 180] degrees");
    const char as = fp.assignment[e];
    const bool wrong = (as == 'M' && deg > 0.0) || (as == 'V' && deg < 0.0) ||
                       ((as == 'B' || as == 'F' || as == 'J' || as == 'C') && deg != 0.0);
    if (wrong) {
      topo.fail(field, "is " + format_significant(deg, 6) + " but the edge is assigned '" + std::string(1, as) +
                           "' (valley > 0, mountain < 0, flat, border, cut and join edges 0)");
    }
    fp.angle_deg[e] = deg;
  }
}

// Edges and their assignments and fold angles; each vertex pair names one edge.
void read_edges(FoldPattern& fp, FoldImportReport& report) {
  const Frame& topo = fp.topo();
  fp.edges = topo.index_lists("edges_vertices", fp.nv, 2);
  const auto& edges = fp.edges;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (edges[e].size() != 2 || edges[e][0] == edges[e][1]) {
      topo.fail("edges_vertices[" + std::to_string(e) + "]", "must join two different vertices");
    }
  }
  report.edges = edges.size();
  read_assignments(fp);
  read_fold_angles(fp);
  for (char a : fp.assignment) {
    report.boundary += a == 'B';
    report.mountain += a == 'M';
    report.valley += a == 'V';
    report.flat += a == 'F';
    report.unassigned += a == 'U';
    report.cut += a == 'C';
    report.join += a == 'J';
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (!fp.edge_of.emplace(key_of(edges[e][0], edges[e][1]), e).second) {
      topo.fail("edges_vertices[" + std::to_string(e) + "]", "repeats the edge " + std::to_string(edges[e][0]) + "-" +
                                                               std::to_string(edges[e][1]) + " of edge " +
                                                               std::to_string(fp.edge_of.at(key_of(edges[e][0], edges[e][1]))));
    }
  }
}

// Every edge is a side of its faces: B and C of one face, the others of two.
void check_edge_sides(const FoldPattern& fp) {
  const Frame& topo = fp.topo();
  const auto& faces = fp.faces;
  const auto& edges = fp.edges;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> faces_on;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < faces[f].size(); ++k) faces_on[key_of(faces[f][k], faces[f][(k + 1) % faces[f].size()])].push_back(f);
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    auto it = faces_on.find(key_of(edges[e][0], edges[e][1]));
    const std::size_t count = it == faces_on.end() ? 0 : it->second.size();
    const std::string field = "edges_vertices[" + std::to_string(e) + "]";
    const std::string name = "edge " + std::to_string(e) + " (" + std::to_string(edges[e][0]) + "-" + std::to_string(edges[e][1]) + ")";
    if (count == 0) topo.fail(field, name + " is a side of no face");
    const char a = fp.assignment[e];
    if (a == 'B' && count == 2) {
      topo.fail(field, name + " is assigned 'B' (border) but faces " + std::to_string(it->second[0]) + " and " +
                           std::to_string(it->second[1]) + " share it");
    }
    if (a != 'B' && a != 'C' && a != 'U' && count == 1) {
      topo.fail(field, name + " is assigned '" + std::string(1, a) + "' but only face " + std::to_string(it->second[0]) +
                           " has it; a crease needs a face on each side");
    }
  }
}

// Faces: given, or traced from the edges of a crease pattern.
void read_faces(FoldPattern& fp, const FoldImportOptions& options, const std::string& source, FoldImportReport& report) {
  const Frame& topo = fp.topo();
  auto& faces = fp.faces;
  faces = topo.index_lists("faces_vertices", fp.nv, 3);
  if (!topo.find("faces_vertices")) {
    if (fp.cp < 0) topo.fail("faces_vertices", "is missing; faces can be traced from edges only in a flat crease pattern");
    if (fp.edges.empty()) topo.fail("faces_vertices", "is missing, and there are no edges_vertices to trace faces from");
    if (report.cut > 0) topo.fail("faces_vertices", "is missing; tracing faces around cut ('C') edges is not supported");
    faces = trace_faces(fp.cp_coords, fp.edges, topo);
    report.faces_from_edges = true;
    if (faces.empty()) topo.fail("edges_vertices", "encloses no face");
  }
  report.faces = faces.size();
  if (faces.empty()) topo.fail("faces_vertices", "is empty");
  if (options.root_face >= faces.size()) {
    throw InputError(source, "root face " + std::to_string(options.root_face) + " was asked for, but the file has " +
                                 std::to_string(faces.size()) + " faces");
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::vector<std::uint32_t> sorted = faces[f];
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      topo.fail("faces_vertices[" + std::to_string(f) + "]", "visits a vertex twice (a slit inside a face); split it with 'C' edges instead");
    }
  }
  check_edge_sides(fp);
}

// The pairs of vertices of the 'C' (cut) edges.
std::set<std::pair<std::uint32_t, std::uint32_t>> cut_edges(const FoldPattern& fp) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> cuts;
  for (std::size_t e = 0; e < fp.edges.size(); ++e) {
    if (fp.assignment[e] == 'C') cuts.insert({fp.edges[e][0], fp.edges[e][1]});
  }
  return cuts;
}

// Only a folded state: a mesh to develop (slits along 'C' edges first).
FoldImport import_folded_state(FoldPattern& fp, const FoldImportOptions& options, const std::string& source,
                               FoldImport out) {
  FoldImportReport& report = out.report;
  auto& faces = fp.faces;
  std::vector<Vector3d> positions = fp.folded_coords;
  std::vector<Vector2d> none;
  const auto cuts = cut_edges(fp);
  std::vector<std::uint32_t> file_of(positions.size());
  std::iota(file_of.begin(), file_of.end(), 0u);
  detail::split_along_edges(positions, none, faces, cuts, &file_of);
  PolygonSoup soup;
  soup.positions = positions;
  for (auto& p : soup.positions) p *= report.unit_m;
  soup.polygons = faces;
  soup.polygon_lines.resize(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) soup.polygon_lines[f] = static_cast<std::uint32_t>(f);
  soup.polygon_lines_are_lines = false;
  MeshImportOptions mesh_options = options.mesh;
  mesh_options.merge_vertices = MeshImportOptions::Merge::Never;  // coincident FOLD vertices are distinct paper
  MeshImport m = prepare_mesh_import(soup, MeshFormat::Obj, mesh_options, source);
  out.mesh = std::move(m.mesh);
  report.surface = std::move(m.report);
  for (std::uint32_t v : m.vertex_origin) out.vertex_origin.push_back(file_of[v]);
  Component trial;
  apply(trial, out.mesh);  // prepare_mesh_import made sure the kernel accepts it
  compare_angles(trial, out.vertex_origin, fp.edge_of, fp.assignment, fp.angle_deg, fp.has_angles, 1.0, report);
  report.method = "folded state from frame " + std::to_string(fp.folded) + "; " +
                  (report.surface.has_sheet ? "material coordinates by developing it" : "no crease pattern, and it does not develop");
  return out;
}

// A crease pattern laid out for meshing: its flat coordinates, its faces (counter-clockwise,
// cut along 'C' edges, non-convex ones divided) and, for each vertex and face, the file's.
struct FlatPattern {
  std::vector<Vector3d> positions;  // the folded state once fold_pattern has run
  std::vector<Vector2d> pattern;
  double scale = 0.0;
  std::vector<std::uint32_t> original;   // vertex copies made by cuts -> file vertex
  std::vector<std::size_t> face_origin;  // file face of each (divided) face
  detail::Faces faces;
};

// Counter-clockwise faces: a file drawn with y down may run them all the other way.
void orient_pattern_faces(const Frame& topo, FlatPattern& flat) {
  auto& faces = flat.faces;
  std::size_t clockwise = 0;
  for (const auto& f : faces) {
    std::vector<Vector2d> q;
    for (std::uint32_t v : f) q.push_back(flat.pattern[v]);
    const double a = geom::signed_area(q);
    if (!(std::abs(a) > 1e-12 * flat.scale * flat.scale)) {
      topo.fail("faces_vertices[" + std::to_string(&f - faces.data()) + "]", "has zero area in the crease pattern");
    }
    clockwise += a < 0.0;
  }
  if (clockwise == faces.size()) {
    for (auto& f : faces) std::reverse(f.begin(), f.end());
  } else if (clockwise > 0) {
    for (std::size_t f = 0; f < faces.size(); ++f) {
      std::vector<Vector2d> q;
      for (std::uint32_t v : faces[f]) q.push_back(flat.pattern[v]);
      if (geom::signed_area(q) < 0.0) {
        topo.fail("faces_vertices[" + std::to_string(f) + "]", "runs clockwise in the crease pattern while other faces run "
                                                               "counter-clockwise (faces overlap, or the orientation is mixed)");
      }
    }
  }
}

// 'C' edges cut: the vertices along them get one copy per side.
void cut_pattern(const FoldPattern& fp, FlatPattern& flat) {
  flat.original.resize(fp.nv);
  for (std::uint32_t v = 0; v < fp.nv; ++v) flat.original[v] = v;
  const auto cuts = cut_edges(fp);
  if (cuts.empty()) return;
  std::vector<Vector3d> copies = flat.positions;
  const std::size_t before = copies.size();
  detail::Faces split = flat.faces;
  detail::split_along_edges(copies, flat.pattern, split, cuts);
  // Each copy is a copy of the vertex it replaces in the same face corner.
  flat.original.resize(copies.size());
  for (std::size_t f = 0; f < flat.faces.size(); ++f) {
    for (std::size_t k = 0; k < flat.faces[f].size(); ++k) {
      if (split[f][k] >= before) flat.original[split[f][k]] = flat.faces[f][k];
    }
  }
  flat.positions = std::move(copies);
  flat.faces = std::move(split);
}

// Non-convex faces divided in the flat pattern.
void divide_pattern_faces(const Frame& topo, FlatPattern& flat, FoldImportReport& report) {
  detail::Faces divided;
  for (std::size_t f = 0; f < flat.faces.size(); ++f) {
    std::vector<Vector2d> q;
    for (std::uint32_t v : flat.faces[f]) q.push_back(flat.pattern[v]);
    if (geom::is_convex_ccw(q, 0.5e-9 * flat.scale)) {
      divided.push_back(flat.faces[f]);
      flat.face_origin.push_back(f);
      continue;
    }
    for (const auto& part : detail::divide_polygon_2d(q, topo.where + ": faces_vertices[" + std::to_string(f) + "]")) {
      std::vector<std::uint32_t> piece;
      for (std::size_t i : part) piece.push_back(flat.faces[f][i]);
      divided.push_back(std::move(piece));
      flat.face_origin.push_back(f);
    }
    ++report.surface.split_polygons;
  }
  flat.faces = std::move(divided);
}

// The crease pattern flat, counter-clockwise, cut and divided.
FlatPattern lay_out_pattern(const FoldPattern& fp, FoldImportReport& report) {
  const Frame& topo = fp.topo();
  FlatPattern flat;
  flat.positions = fp.cp_coords;  // placeholder for the folded state
  flat.faces = fp.faces;
  for (const Vector3d& p : fp.cp_coords) flat.pattern.push_back(p.head<2>());
  Eigen::AlignedBox2d box;
  for (const auto& f : flat.faces) {
    for (std::uint32_t v : f) box.extend(flat.pattern[v]);
  }
  flat.scale = (box.max() - box.min()).maxCoeff();
  if (!(flat.scale > 0.0)) topo.fail("vertices_coords", "the crease pattern has zero extent");
  orient_pattern_faces(topo, flat);
  cut_pattern(fp, flat);
  divide_pattern_faces(topo, flat, report);
  return flat;
}

// Each face's rigid motion, breadth first from the root face: each face the rigid image of its
// parent's frame turned about the shared crease. A face g right of its parent's side a -> b rises
// towards the parent's front for a valley (rho > 0): a turn by -rho about a -> b. `order` gets
// the faces in the order they were reached.
std::vector<std::optional<Rigid>> face_motions(const FoldPattern& fp, const FlatPattern& flat,
                                               const FoldImportOptions& options, std::vector<std::size_t>& order) {
  const auto& faces = flat.faces;
  auto edge_angle_rad = [&](std::uint32_t a, std::uint32_t b) -> std::optional<double> {
    auto it = fp.edge_of.find(key_of(flat.original[a], flat.original[b]));
    if (it == fp.edge_of.end()) return std::nullopt;  // a side made by dividing a face
    return fp.angle_deg[it->second] * kDeg;
  };
  const std::size_t root_piece = static_cast<std::size_t>(
      std::find(flat.face_origin.begin(), flat.face_origin.end(), options.root_face) - flat.face_origin.begin());
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> half;  // a->b: (face, k)
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < faces[f].size(); ++k) {
      half.emplace((std::uint64_t{faces[f][k]} << 32) | faces[f][(k + 1) % faces[f].size()], std::make_pair(f, k));
    }
  }
  std::vector<std::optional<Rigid>> motion(faces.size());
  for (std::size_t seed : {root_piece}) {
    motion[seed] = Rigid{};
    std::deque<std::size_t> queue{seed};
    while (!queue.empty()) {
      const std::size_t f = queue.front();
      queue.pop_front();
      order.push_back(f);
      for (std::size_t k = 0; k < faces[f].size(); ++k) {
        const std::uint32_t a = faces[f][k], b = faces[f][(k + 1) % faces[f].size()];
        auto it = half.find((std::uint64_t{b} << 32) | a);
        if (it == half.end() || motion[it->second.first]) continue;
        const double rho = edge_angle_rad(a, b).value_or(0.0) * options.fold_fraction;
        const Vector3d pa = flat.positions[a], d = (flat.positions[b] - pa).normalized();
        const Matrix3d turn = Eigen::AngleAxisd(-rho, d).toRotationMatrix();
        Rigid local{turn, pa - turn * pa};
        const Rigid& parent = *motion[f];
        motion[it->second.first] = Rigid{parent.r * local.r, parent.r * local.t + parent.t};
        queue.push_back(it->second.first);
      }
    }
  }
  return motion;
}

// Folds the pattern by its fold angles; each vertex lands where its first face puts it, and the
// others must agree (the rotations around every vertex close).
void fold_pattern(const FoldPattern& fp, FlatPattern& flat, const FoldImportOptions& options, const std::string& source,
                  FoldImportReport& report) {
  const auto& faces = flat.faces;
  std::vector<std::size_t> order;
  const std::vector<std::optional<Rigid>> motion = face_motions(fp, flat, options, order);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (!motion[f]) {
      throw InputError(source, "face " + std::to_string(flat.face_origin[f]) + " is not connected to root face " +
                                   std::to_string(options.root_face) + " through creases; a crease pattern is one sheet");
    }
  }
  std::vector<Vector3d> folded_at(flat.positions.size(), Vector3d::Constant(NAN));
  std::vector<std::size_t> placed_by(flat.positions.size(), 0);
  double worst = 0.0;
  std::string worst_text;
  for (std::size_t f : order) {
    for (std::uint32_t v : faces[f]) {
      const Vector3d p = (*motion[f])(flat.positions[v]);
      if (!folded_at[v].allFinite()) {
        folded_at[v] = p;
        placed_by[v] = f;
        continue;
      }
      const double gap = (p - folded_at[v]).norm();
      if (gap > worst) {
        worst = gap;
        worst_text = "vertex " + std::to_string(flat.original[v]) + " lands at " + geom::point_text(Vector3d(folded_at[v] * report.unit_m)) +
                     " folded with face " + std::to_string(flat.face_origin[placed_by[v]]) + " and at " +
                     geom::point_text(Vector3d(p * report.unit_m)) + " with face " + std::to_string(flat.face_origin[f]);
      }
    }
  }
  report.closure_mismatch_m = worst * report.unit_m;
  if (worst > detail::kMaterialTolerance * flat.scale) {
    throw InputError(source, "the fold angles are not consistent: " + worst_text + ", " + format_significant(worst * report.unit_m, 6) +
                                 " m apart (the rotations around that vertex do not close; check edges_foldAngle, or "
                                 "import the pattern flat with fold fraction 0)");
  }
  flat.positions = folded_at;
}

// The folded state of the pattern: the file's, the pattern laid flat, or folded here.
void place_pattern(const FoldPattern& fp, FlatPattern& flat, const FoldImportOptions& options, const std::string& source,
                   FoldImportReport& report) {
  const int cp = fp.cp, folded = fp.folded;
  if (folded >= 0) {
    for (std::size_t v = 0; v < flat.positions.size(); ++v) flat.positions[v] = fp.folded_coords[flat.original[v]];
    report.method = "crease pattern from frame " + std::to_string(cp) + ", folded state from frame " + std::to_string(folded);
  } else if (!fp.has_angles || options.fold_fraction == 0.0) {
    report.method = !fp.has_angles ? "crease pattern from frame " + std::to_string(cp) + ", laid flat (the file has no edges_foldAngle)"
                                   : "crease pattern from frame " + std::to_string(cp) + ", laid flat (fold fraction 0)";
  } else {
    fold_pattern(fp, flat, options, source, report);
    report.method = "crease pattern from frame " + std::to_string(cp) + ", folded here by its fold angles" +
                    (options.fold_fraction != 1.0 ? " x " + format_significant(options.fold_fraction, 6) : std::string());
  }
}

// The ImportMesh: unused vertices dropped so its indices are the kernel's ids. Returns the
// file's vertex of each mesh vertex.
std::vector<std::uint32_t> build_pattern_mesh(const FlatPattern& flat, const FoldImportOptions& options,
                                              const std::string& source, const FoldImportReport& report,
                                              ImportMesh& mesh) {
  mesh.source = source;
  std::vector<std::uint32_t> remap(flat.positions.size(), 0xFFFFFFFFu), file_vertex;
  for (const auto& f : flat.faces) {
    for (std::uint32_t v : f) remap[v] = 0;
  }
  for (std::size_t v = 0; v < flat.positions.size(); ++v) {  // in file order
    if (remap[v] == 0xFFFFFFFFu) continue;
    remap[v] = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back(options.mesh.placement.apply(flat.positions[v] * report.unit_m));
    mesh.material.push_back(flat.pattern[v] * (report.unit_m * options.mesh.placement.scale));
    file_vertex.push_back(flat.original[v]);
  }
  mesh.faces = flat.faces;
  for (auto& f : mesh.faces) {
    for (std::uint32_t& v : f) v = remap[v];
  }
  return file_vertex;
}

// The surface report of the pattern's mesh (pieces, boundary loops, Euler characteristic).
void describe_pattern_surface(const ImportMesh& mesh, const FlatPattern& flat, std::size_t nv, const std::string& source,
                              FoldImportReport& report) {
  MeshImportReport& surface = report.surface;
  surface.source = source;
  surface.file_vertices = nv;
  surface.file_polygons = report.faces;
  surface.unused_vertices = nv - std::min<std::size_t>(nv, mesh.positions.size());
  surface.vertices = mesh.positions.size();
  surface.faces = mesh.faces.size();
  std::vector<Vector3d> p = mesh.positions;
  std::vector<Vector2d> none;
  detail::Faces f = mesh.faces;
  try {
    const detail::SurfaceStats stats =
        detail::orient_surface(p, none, f, [&](std::size_t k) { return "face " + std::to_string(flat.face_origin[k]); });
    surface.pieces = stats.pieces;
    surface.closed_pieces = stats.closed_pieces;
    surface.boundary_loops = stats.boundary_loops;
    surface.euler_characteristic = stats.euler;
  } catch (const InputError& e) {
    throw e.within(source);
  }
}

// A crease pattern: laid out flat, placed (folded), meshed and checked by the kernel.
FoldImport import_crease_pattern(const FoldPattern& fp, const FoldImportOptions& options, const std::string& source,
                                 FoldImport out) {
  FoldImportReport& report = out.report;
  FlatPattern flat = lay_out_pattern(fp, report);
  place_pattern(fp, flat, options, source, report);
  ImportMesh& mesh = out.mesh;
  const std::vector<std::uint32_t> file_vertex = build_pattern_mesh(flat, options, source, report, mesh);
  describe_pattern_surface(mesh, flat, fp.nv, source, report);
  MeshImportReport& surface = report.surface;
  Component trial;
  try {
    analyse_defects(mesh, options.mesh.developable_tolerance_rad, surface);
    apply(trial, mesh);
  } catch (const InputError& e) {
    throw e.within(source + ": the " + std::string(fp.folded >= 0 ? "folded state of frame " + std::to_string(fp.folded)
                                                                  : std::string("folded crease pattern")) +
                   " is not a paper surface the kernel accepts");
  }
  surface.has_sheet = true;
  surface.sheet_from = "crease pattern";
  out.vertex_origin = file_vertex;
  // Laid flat, the assigned angles are not applied: nothing to compare them with.
  const bool applied = fp.folded >= 0 || (fp.has_angles && options.fold_fraction > 0.0);
  compare_angles(trial, file_vertex, fp.edge_of, fp.assignment, fp.angle_deg, applied,
                 fp.folded >= 0 ? 1.0 : options.fold_fraction, report);
  return out;
}

}  // namespace

FoldImport parse_fold(std::string_view text, const std::string& source, const FoldImportOptions& options) {
  options.validate();
  const json root = parse_json<json>(text, source);
  if (!root.is_object()) throw InputError(source, "a FOLD file is a JSON object, not " + describe(root));
  FoldImport out;
  FoldImportReport& report = out.report;
  report.source = source;
  report.fold_fraction = options.fold_fraction;
  read_file_metadata(root, report);
  FoldPattern fp;
  fp.frames = resolve_frames(root, source);
  report.frames = fp.frames.size();
  choose_frames(fp, options, source);
  report.crease_pattern_frame = fp.cp;
  report.folded_frame = fp.folded;
  read_vertices(fp, report);
  read_edges(fp, report);
  read_faces(fp, options, source, report);
  if (fp.cp < 0) return import_folded_state(fp, options, source, std::move(out));
  return import_crease_pattern(fp, options, source, std::move(out));
}

FoldImport read_fold_file(const std::filesystem::path& path, const FoldImportOptions& options) {
  options.validate();
  return parse_fold(read_text_file(path), path.string(), options);
}

std::string FoldImportReport::to_text() const {
  std::string s = "read " + source + " (FOLD";
  if (file_spec > 0.0) s += " " + format_significant(file_spec, 6);
  if (!creator.empty()) s += ", by " + creator;
  s += ")" + (title.empty() ? std::string() : ": '" + title + "'") + "\n";
  s += "frames: " + std::to_string(frames) + "; " + method + "\n";
  s += "pattern: " + std::to_string(vertices) + " vertices, " + std::to_string(edges) + " edges (" + std::to_string(boundary) +
       " B, " + std::to_string(mountain) + " M, " + std::to_string(valley) + " V, " + std::to_string(flat) + " F, " +
       std::to_string(unassigned) + " U, " + std::to_string(cut) + " C, " + std::to_string(join) + " J), " +
       std::to_string(faces) + " faces" + (faces_from_edges ? " traced from the edges" : "") + "; unit '" + unit + "' = " +
       format_significant(unit_m, 6) + " m\n";
  if (crease_pattern_frame >= 0 && folded_frame < 0 && closure_mismatch_m > 0.0) {
    s += "folding closes to " + format_significant(closure_mismatch_m, 6) + " m\n";
  }
  s += "fold angles:";
  if (max_angle_difference_rad > 0.0 || crease_pattern_frame >= 0) {
    s += " assigned and measured agree to " + format_significant(max_angle_difference_rad * 180.0 / std::numbers::pi, 6) + " deg;";
  }
  s += " " + std::to_string(flat_folded_edges) + " edges folded flat (180 deg); " + std::to_string(sign_mismatches) +
       " M/V edges measure the other sign";
  if (sign_mismatches) {
    s += " (" + std::to_string(flat_sign_mismatches) + " of them folded flat, where the faces coincide and the kernel "
         "reads the sign from the geometry)";
  }
  s += "\n";
  s += surface.to_text().substr(surface.to_text().find('\n') + 1);  // without the mesh 'read' line
  return s;
}

// --- export ------------------------------------------------------------------------------------

std::string component_to_fold(const Component& c, const std::string& title) {
  const std::vector<VertexId> vertices = c.live_vertices();
  std::unordered_map<std::uint32_t, std::size_t> index_of;
  for (std::size_t i = 0; i < vertices.size(); ++i) index_of.emplace(vertices[i].value, i);
  auto str = [](const std::string& s) { return json(s).dump(); };
  auto list = [](const std::vector<std::string>& items, const std::string& indent) {
    std::string s = "[\n";
    for (std::size_t i = 0; i < items.size(); ++i) s += indent + "  " + items[i] + (i + 1 < items.size() ? ",\n" : "\n");
    return s + indent + "]";
  };
  std::vector<std::string> material, positions, edges, assignments, angles, faces;
  for (VertexId v : vertices) {
    const Vector2d m = c.material(v);
    const Vector3d p = c.position(v);
    material.push_back("[" + format_double(m.x()) + ", " + format_double(m.y()) + "]");
    positions.push_back("[" + format_double(p.x()) + ", " + format_double(p.y()) + ", " + format_double(p.z()) + "]");
  }
  for (EdgeId e : c.live_edges()) {
    const Edge& edge = c.edge(e);
    edges.push_back("[" + std::to_string(index_of.at(edge.vertices[0].value)) + ", " +
                    std::to_string(index_of.at(edge.vertices[1].value)) + "]");
    std::string a = "B";
    double deg = 0.0;
    if (edge.kind == EdgeKind::Crease) a = "F";
    if (edge.kind == EdgeKind::Fold) {
      a = edge.fold_angle_rad > 0.0 ? "V" : "M";
      deg = edge.fold_angle_rad / kDeg;
    }
    assignments.push_back(str(a));
    angles.push_back(format_double(deg));
  }
  for (FaceId f : c.live_faces()) {
    std::string s = "[";
    for (VertexId v : c.face(f).vertices) s += (s.size() > 1 ? ", " : "") + std::to_string(index_of.at(v.value));
    faces.push_back(s + "]");
  }
  std::string s = "{\n";
  s += "  \"file_spec\": 1.2,\n";
  s += "  \"file_creator\": \"PaperCraft3D\",\n";
  s += "  \"file_title\": " + str(title) + ",\n";
  s += "  \"file_classes\": [\"singleModel\"],\n";
  if (c.has_sheet()) {
    s += "  \"frame_title\": \"crease pattern\",\n";
    s += "  \"frame_classes\": [\"creasePattern\"],\n";
    s += "  \"frame_attributes\": [\"2D\", \"manifold\", \"orientable\", \"convexFaces\"],\n";
  } else {
    s += "  \"frame_title\": \"folded state (no flat sheet)\",\n";
    s += "  \"frame_classes\": [\"foldedForm\"],\n";
    s += "  \"frame_attributes\": [\"3D\", \"manifold\", \"orientable\", \"convexFaces\"],\n";
  }
  s += "  \"frame_unit\": \"m\",\n";
  s += "  \"vertices_coords\": " + list(c.has_sheet() ? material : positions, "  ") + ",\n";
  s += "  \"edges_vertices\": " + list(edges, "  ") + ",\n";
  s += "  \"edges_assignment\": " + list(assignments, "  ") + ",\n";
  s += "  \"edges_foldAngle\": " + list(angles, "  ") + ",\n";
  s += "  \"faces_vertices\": " + list(faces, "  ");
  if (c.has_sheet()) {
    s += ",\n  \"file_frames\": [\n    {\n";
    s += "      \"frame_title\": \"folded state\",\n";
    s += "      \"frame_classes\": [\"foldedForm\"],\n";
    s += "      \"frame_attributes\": [\"3D\", \"manifold\", \"orientable\", \"convexFaces\"],\n";
    s += "      \"frame_parent\": 0,\n";
    s += "      \"frame_inherit\": true,\n";
    s += "      \"vertices_coords\": " + list(positions, "      ") + "\n";
    s += "    }\n  ]";
  }
  s += "\n}\n";
  return s;
}

}  // namespace papercraft::model
