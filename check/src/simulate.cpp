// The shell model of a fabricated scene and its comparison with D(m) and Eq. 4 (docs/fem.md
// §11). The physics is sim/fem's; this file only turns components, supports, pins,
// tapes and the ground into parts, ties and fixed nodes.

#include "papercraft/check/simulate.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/limits.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/sim/cantilever.hpp"
#include "papercraft/sim/column.hpp"
#include "papercraft/sim/constants.hpp"

namespace papercraft::check {

using Eigen::Vector3d;
namespace fem = sim::fem;

std::string to_string(BucklingStatus status, const std::string& solver_message) {
  switch (status) {
    case BucklingStatus::Ok:
      return "ok";
    case BucklingStatus::OkBracing:
      return "ok (no axial load from the ground: it braces the model)";
    case BucklingStatus::Tab:
      return "tab (part of the model's face, not a column)";
    case BucklingStatus::NoComponent:
      return "no component";
    case BucklingStatus::NoGluedTopTab:
      return "no glued top tab off the ground";
    case BucklingStatus::NoGluedFoot:
      return "no glued foot";
    case BucklingStatus::NotComputed:
      return "not computed (--no-buckling)";
    case BucklingStatus::SolveFailed:
      return solver_message;
    case BucklingStatus::ClosedEndsSolveFailed:
      return "closed ends: " + solver_message;
    case BucklingStatus::OpenSeamSolveFailed:
      return "open seam: " + solver_message;
  }
  return "";
}

std::string SupportBuckling::status_text() const { return to_string(status, solver_message); }

std::string SupportBuckling::mode_kind() const {
  if (std::isnan(global_share)) return "";
  return global_share >= 0.5 ? "global" : "local";
}

GroundHold parse_ground_hold(const std::string& text) {
  // A scene's faces always rest on something that holds them sideways: not frictionless.
  return fem::parse_ground_contact(text, {GroundHold::Glued, GroundHold::Sticking});
}

void SimulateOptions::validate() const {
  auto positive = [](const char* what, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(what, "must be positive, not " + format_double(v));
  };
  positive("mesh size", mesh_size_m);
  positive("support mesh factor", support_mesh_factor);
  positive("buckling mesh factor", buckling_mesh_factor);
  positive("tie tolerance", tie_tolerance_m);
  if (buckling_threads < 1 || buckling_threads > 64) {
    throw InputError("buckling threads", "must be 1..64, not " + std::to_string(buckling_threads));
  }
  if (buckling_modes < 1 || buckling_modes > 50) {
    throw InputError("buckling modes", "must be 1..50, not " + std::to_string(buckling_modes));
  }
  // Material overrides are checked with the material (ShellMaterial::validate names them).
  ground_options.validate();
}

std::vector<SimSupport> sim_supports(const SupportResult& result, const std::vector<AddedSupport>& added) {
  std::vector<SimSupport> out;
  for (const AddedSupport& a : added) {
    const Candidate& c = result.candidates.at(static_cast<std::size_t>(a.candidate));
    SimSupport s;
    s.candidate = c.id;
    s.kind = c.kind;
    s.component = a.component;
    s.attached_to = a.attached_to;
    s.side_m = c.side_m;
    s.length_m = c.length_m;
    s.top = c.top;
    s.bottom = c.bottom;
    if (static_cast<std::size_t>(c.id) < result.support_load_n.size()) s.placement_load_n = result.support_load_n[static_cast<std::size_t>(c.id)];
    if (static_cast<std::size_t>(c.id) < result.support_critical_n.size()) {
      s.placement_critical_n = result.support_critical_n[static_cast<std::size_t>(c.id)];
    }
    out.push_back(s);
  }
  return out;
}

GrainDefault parse_grain_default(const std::string& text) {
  if (text == "material-x") return GrainDefault::MaterialX;
  if (text == "material-y") return GrainDefault::MaterialY;
  throw InputError("grain default '" + text + "'", "must be material-x or material-y");
}

std::string to_string(GrainDefault grain) { return grain == GrainDefault::MaterialX ? "material-x" : "material-y"; }

namespace {

bool orthotropic_paper(const sim::PaperType& paper, const SimulateOptions& options) {
  return !options.isotropic && !options.young_modulus_pa && paper.young_modulus_md_pa && paper.young_modulus_cd_pa;
}

}  // namespace

std::string material_model_text(const sim::PaperType& paper, const SimulateOptions& options) {
  if (orthotropic_paper(paper, options)) {
    return "orthotropic: E_MD " + format_double(paper.young_modulus_md_pa->value) + " Pa, E_CD " +
           format_double(paper.young_modulus_cd_pa->value) + " Pa (the paper type's), G12 by Huber's approximation";
  }
  std::string why;
  if (options.young_modulus_pa) {
    why = "--young-modulus";
  } else if (options.isotropic) {
    why = "asked for (--isotropic)";
  } else if (paper.young_modulus_md_pa || paper.young_modulus_cd_pa) {
    why = std::string("the paper type gives only E_") + (paper.young_modulus_md_pa ? "MD" : "CD");
  } else {
    why = "the paper type gives no E_MD and E_CD";
  }
  return "isotropic (" + why + "): E " +
         format_double(options.young_modulus_pa ? *options.young_modulus_pa : paper.young_modulus_pa()) + " Pa";
}

fem::ShellMaterial paper_material(const sim::PaperType& paper, const SimulateOptions& options, std::string* source) {
  fem::ShellMaterial m;
  std::ostringstream why;
  const bool ortho = orthotropic_paper(paper, options);
  if (ortho) {
    m.young_modulus_pa = paper.young_modulus_md_pa->value;
    m.young_modulus_2_pa = paper.young_modulus_cd_pa->value;
    why << "E_MD " << format_double(m.young_modulus_pa) << " Pa: " << paper.young_modulus_md_pa->source << "; E_CD "
        << format_double(m.young_modulus_2_pa) << " Pa: " << paper.young_modulus_cd_pa->source << "; ";
  } else {
    m.young_modulus_pa = options.young_modulus_pa ? *options.young_modulus_pa : paper.young_modulus_pa();
    why << "E " << format_double(m.young_modulus_pa) << " Pa: "
        << (options.young_modulus_pa ? std::string("--young-modulus") : paper.young_modulus_bending_pa.source) << "; ";
  }
  if (options.poisson_ratio) {
    m.poisson_ratio = *options.poisson_ratio;
    why << "nu " << format_double(m.poisson_ratio) << ": --poisson; ";
  } else if (ortho) {
    // ν12 = ν_MD,CD; ν21 follows from reciprocity (ShellMaterial), not from the file's CD-MD value.
    m.poisson_ratio = paper.poisson_ratio_md_cd ? paper.poisson_ratio_md_cd->value : 0.3;
    why << "nu_MD,CD " << format_double(m.poisson_ratio) << ": "
        << (paper.poisson_ratio_md_cd ? paper.poisson_ratio_md_cd->source
                                      : std::string("paper MD-CD, docs/references.md (Niskanen, Paper Physics)"))
        << " (nu_CD,MD = nu_MD,CD E_CD / E_MD = " << format_double(m.poisson_ratio_21()) << " by reciprocity); G12 "
        << format_double(m.shear_modulus()) << " Pa: Huber 1923, sqrt(E_MD E_CD) / (2 (1 + sqrt(nu12 nu21))); ";
  } else if (paper.poisson_ratio_md_cd && paper.poisson_ratio_cd_md) {
    m.poisson_ratio = std::sqrt(paper.poisson_ratio_md_cd->value * paper.poisson_ratio_cd_md->value);
    why << "nu " << format_double(m.poisson_ratio) << ": geometric mean of the paper type's MD-CD "
        << format_double(paper.poisson_ratio_md_cd->value) << " and CD-MD " << format_double(paper.poisson_ratio_cd_md->value)
        << " (" << paper.poisson_ratio_md_cd->source << "); ";
  } else if (paper.poisson_ratio_md_cd || paper.poisson_ratio_cd_md) {
    const sim::SourcedValue& v = paper.poisson_ratio_md_cd ? *paper.poisson_ratio_md_cd : *paper.poisson_ratio_cd_md;
    m.poisson_ratio = v.value;
    why << "nu " << format_double(m.poisson_ratio) << ": " << v.source << "; ";
  } else {
    m.poisson_ratio = 0.3;
    why << "nu 0.3: paper MD-CD, docs/references.md (Niskanen, Paper Physics), the paper type gives none; ";
  }
  m.thickness_m = options.thickness_m ? *options.thickness_m : paper.thickness_m.value;
  why << "t " << format_double(m.thickness_m) << " m: " << (options.thickness_m ? std::string("--thickness") : paper.thickness_m.source)
      << "; ";
  // The self-weight per area stays the grammage whatever the thickness (density = grammage / t).
  m.density_kg_m3 = m.thickness_m > 0.0 ? paper.grammage_kg_m2.value / m.thickness_m : 0.0;
  why << "grammage " << format_double(paper.grammage_kg_m2.value) << " kg/m2: " << paper.grammage_kg_m2.source;
  m.validate("paper '" + paper.name + "' material");
  if (source) *source = why.str();
  return m;
}

const SimPart* SimulationResult::part_of_component(int scene_component) const {
  for (const SimPart& p : parts) {
    if (p.scene_component == scene_component) return &p;
  }
  return nullptr;
}

namespace {

constexpr double kPi = std::numbers::pi;

// A component's live faces as sim's polygon surface, in physical metres.
fem::PolygonSurface surface_of(const model::Component& c, double scale, std::vector<model::VertexId>* vertices) {
  fem::PolygonSurface s;
  std::map<std::size_t, int> index;
  for (model::FaceId f : c.live_faces()) {
    std::vector<int> face;
    for (model::VertexId v : c.face(f).vertices) {
      auto [it, fresh] = index.emplace(v.index(), static_cast<int>(s.vertices.size()));
      if (fresh) {
        s.vertices.push_back(scale * c.position(v));
        vertices->push_back(v);
      }
      face.push_back(it->second);
    }
    s.faces.push_back(std::move(face));
    s.face_ids.push_back(static_cast<long>(f.index()));
  }
  return s;
}

// Orthotropic paper (docs/verify.md "Orthotropic paper"): the MD of every triangle of `part`, its
// face's from options.face_md (a layout) or else the default, turned by `turn` (the buckling
// model's rotation). Counts the faces of each kind into *from_layout and *by_default.
void set_grain(fem::ShellModel& model, int part, const model::SceneComponent& sc, const fem::SurfaceMesh& mesh,
               const SimulateOptions& options, const Eigen::Matrix3d& turn, long* from_layout, long* by_default) {
  if (!model.part(part).material.orthotropic()) return;
  const model::Component& c = sc.component;
  const auto listed = options.face_md.find(sc.name);
  std::map<long, Vector3d> md;
  for (std::size_t t = 0; t < mesh.mesh.triangles.size(); ++t) {
    const long f = mesh.triangle_face_id[t];
    auto it = md.find(f);
    if (it == md.end()) {
      Vector3d d;
      if (listed != options.face_md.end() && listed->second.count(f)) {
        d = listed->second.at(f);
        ++*from_layout;
      } else {
        const model::FaceId id(static_cast<std::uint32_t>(f));
        if (c.has_sheet()) {
          const model::FaceFrame frame = c.face_frame(id);
          d = options.grain_default == GrainDefault::MaterialX ? frame.axis_u : frame.axis_v;
        } else {
          const std::vector<model::VertexId>& v = c.face(id).vertices;
          d = c.position(v[1]) - c.position(v[0]);
        }
        ++*by_default;
      }
      it = md.emplace(f, turn * d).first;
    }
    model.set_material_direction(model.part(part).first_element + static_cast<int>(t), it->second);
  }
}

// Mesh-local nodes of the triangles of face `face_id`, ascending.
std::vector<int> face_nodes(const fem::SurfaceMesh& mesh, long face_id) {
  std::set<int> nodes;
  for (std::size_t t = 0; t < mesh.mesh.triangles.size(); ++t) {
    if (mesh.triangle_face_id[t] != face_id) continue;
    for (int v : mesh.mesh.triangles[t]) nodes.insert(v);
  }
  return {nodes.begin(), nodes.end()};
}

// Pairs (a, b), a < b, of distinct mesh vertices at the same place: a support tube's seam, where
// the last panel's free edge meets the first's (support_components.hpp folds three panels into a
// tube without joining them).
std::vector<std::pair<int, int>> coincident_vertices(const fem::TriangleMesh& mesh, double tolerance) {
  std::vector<int> order(mesh.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return mesh.vertices[static_cast<std::size_t>(a)].x() < mesh.vertices[static_cast<std::size_t>(b)].x();
  });
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Vector3d& p = mesh.vertices[static_cast<std::size_t>(order[i])];
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      const Vector3d& q = mesh.vertices[static_cast<std::size_t>(order[j])];
      if (q.x() - p.x() > tolerance) break;
      if ((q - p).norm() <= tolerance) pairs.emplace_back(std::min(order[i], order[j]), std::max(order[i], order[j]));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// The mesh nodes along edge `e` of component `c` (local indices of `mesh`, in order), where
// surface vertex k of the mesh is the component's vertices[k].
std::vector<int> edge_mesh_nodes(const fem::SurfaceMesh& mesh, const std::vector<model::VertexId>& vertices,
                                 const model::Component& c, model::EdgeId e, const std::string& label) {
  std::array<int, 2> ends{-1, -1};
  for (int j = 0; j < 2; ++j) {
    const std::size_t want = c.edge(e).vertices[static_cast<std::size_t>(j)].index();
    for (std::size_t v = 0; v < vertices.size(); ++v) {
      if (vertices[v].index() == want) ends[static_cast<std::size_t>(j)] = static_cast<int>(v);
    }
  }
  if (ends[0] < 0 || ends[1] < 0) throw InvariantError(label + ": an edge vertex is not in the part's surface");
  return mesh.edge_nodes(ends[0], ends[1]);
}

// A seam (a tape between two edges of one component, as a support tube's): each node along
// edge a with where it lies on edge b, within `tolerance`: on b's node b0 (b1 < 0), or between b0
// and b1 with weight w1 on b1. Local node indices.
struct SeamPoint {
  int a = -1, b0 = -1, b1 = -1;
  double w1 = 0.0;
};
std::vector<SeamPoint> seam_points(const fem::TriangleMesh& mesh, const std::vector<int>& along_a, const std::vector<int>& along_b,
                                   double tolerance) {
  std::vector<SeamPoint> out;
  auto at = [&](int v) -> const Vector3d& { return mesh.vertices[static_cast<std::size_t>(v)]; };
  for (int a : along_a) {
    SeamPoint best;
    double nearest = INFINITY;
    for (std::size_t k = 0; k + 1 < along_b.size() || (k == 0 && along_b.size() == 1); ++k) {
      const int b0 = along_b[k], b1 = along_b.size() == 1 ? b0 : along_b[k + 1];
      const Vector3d d = at(b1) - at(b0);
      const double t = d.squaredNorm() > 0.0 ? std::clamp((at(a) - at(b0)).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      const double dist = (at(b0) + t * d - at(a)).norm();
      if (dist < nearest) {
        nearest = dist;
        best = {a, b0, b1, t};
      }
    }
    if (!(nearest <= tolerance)) continue;
    // On a node of b if within round-off of it (matching meshes), else between two.
    const double len = (at(best.b1) - at(best.b0)).norm(), snap = 1e-9 + 1e-6 * len;
    if (best.w1 * len <= snap) {
      best.b1 = -1;
    } else if ((1.0 - best.w1) * len <= snap) {
      best.b0 = best.b1;
      best.b1 = -1;
    }
    if (best.b1 < 0 && best.b0 == a) continue;  // the edges share this vertex
    out.push_back(best);
  }
  return out;
}

struct Polygon {
  std::vector<Vector3d> points;
  Vector3d normal = Vector3d::UnitZ();
};

Polygon face_polygon(const model::Component& c, model::FaceId f, double scale) {
  Polygon p;
  for (model::VertexId v : c.face(f).vertices) p.points.push_back(scale * c.position(v));
  p.normal = c.face_normal(f);
  return p;
}

// Distance from q to the plane of a convex polygon, if q projects inside it (within `margin`).
std::optional<double> over_polygon(const Polygon& poly, const Vector3d& q, double margin) {
  const Vector3d& n = poly.normal;
  const double height = (q - poly.points[0]).dot(n);
  const Vector3d p = q - height * n;
  const std::size_t k = poly.points.size();
  int sign = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const Vector3d a = poly.points[i], b = poly.points[(i + 1) % k];
    const Vector3d edge = b - a;
    const double len = edge.norm();
    if (len <= 0.0) continue;
    const double side = edge.cross(p - a).dot(n) / len;  // signed distance to the edge's line
    if (std::abs(side) <= margin) continue;
    const int s = side > 0.0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) return std::nullopt;
  }
  return std::abs(height);
}

double segment_distance(const Vector3d& a, const Vector3d& b, const Vector3d& q) {
  const Vector3d d = b - a;
  const double t = d.squaredNorm() > 0.0 ? std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * d - q).norm();
}

int component_index(const model::Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.components().size(); ++i) {
    if (scene.components()[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// Whether each face of each component rests on the ground, as fab_scene.hpp decides.
struct GroundFaces {
  std::vector<bool> ground_component;
  std::set<std::pair<int, long>> on_ground;  // (component, face id)
};

GroundFaces ground_faces(const model::Scene& scene, const GroundOptions& options) {
  GroundFaces out;
  const double s = scene.settings.physical_scale;
  const double ground = scene.settings.ground.height_m * s;
  const double cos_tilt = std::cos(options.tilt_tolerance_deg * kPi / 180.0);
  out.ground_component.assign(scene.components().size(), false);
  for (std::size_t ci = 0; ci < scene.components().size(); ++ci) {
    const model::Component& c = scene.components()[ci].component;
    bool all = true, any = false;
    for (model::FaceId f : c.live_faces()) {
      bool low = true;
      for (model::VertexId v : c.face(f).vertices) low = low && std::abs(s * c.position(v).z() - ground) <= options.height_tolerance_m;
      const bool on = low && std::abs(c.face_normal(f).z()) >= cos_tilt;
      if (on) out.on_ground.emplace(static_cast<int>(ci), static_cast<long>(f.index()));
      all = all && on;
      any = true;
    }
    out.ground_component[ci] = any && all;
  }
  return out;
}

// The glued tie bookkeeping that keeps the tie graph acyclic: a node may become a slave only if
// it is neither fixed, nor a slave already, nor a master of an earlier tie (then every tie points
// to masters that became slaves earlier or never do).
struct TieBook {
  std::vector<char> fixed, slave, master;
  explicit TieBook(int nodes) : fixed(static_cast<std::size_t>(nodes), 0), slave(fixed), master(fixed) {}
  bool can_slave(int n) const {
    const auto k = static_cast<std::size_t>(n);
    return !fixed[k] && !slave[k] && !master[k];
  }
};

// Marks the masters of the ties added since `from`.
void note_ties(const fem::ShellModel& model, std::size_t from, TieBook& book) {
  for (std::size_t t = from; t < model.ties().size(); ++t) {
    const fem::Tie& tie = model.ties()[t];
    book.slave[static_cast<std::size_t>(tie.slave)] = 1;
    for (int m : tie.masters) book.master[static_cast<std::size_t>(m)] = 1;
  }
}

std::string pin_label(std::size_t k, const model::Pin& p, long fa, long fb) {
  return "pin " + std::to_string(k) + " (face " + std::to_string(fa) + " of '" + p.a.component + "' on face " +
         std::to_string(fb) + " of '" + p.b.component + "')";
}

std::string tape_label(std::size_t k, const model::Tape& t) {
  return "tape " + std::to_string(k) + " ('" + t.a.component + "' to '" + t.b.component + "')";
}

// A support's glued faces (face ids): where pins hold it, and where it rests on the ground.
struct SupportEnds {
  std::set<long> top_faces, foot_faces;
};

// add_supports_to_scene pins the top tab first and the foot tab second; other pins onto it go by
// the nearer end. A face on the ground is a foot face.
SupportEnds support_ends(const model::Scene& scene, int component, const SimSupport& support,
                         const GroundFaces& ground) {
  const double s = scene.settings.physical_scale;
  const model::SceneComponent& sc = scene.components()[static_cast<std::size_t>(component)];
  const model::Component& c = sc.component;
  SupportEnds ends;
  std::set<long>& top_faces = ends.top_faces;
  std::set<long>& foot_faces = ends.foot_faces;
  int pin_number = 0;
  for (const model::Pin& p : scene.pins) {
    for (const model::FaceAnchor* anchor : {&p.a, &p.b}) {
      if (anchor->component != sc.name) continue;
      const model::FaceId f = model::resolve(c, anchor->face);
      const Vector3d centre = s * c.face_centroid(f);
      const bool nearer_top = (centre - support.top).norm() <= (centre - support.bottom).norm();
      const bool top = pin_number == 0 ? true : pin_number == 1 ? false : nearer_top;
      (top ? top_faces : foot_faces).insert(static_cast<long>(f.index()));
      ++pin_number;
    }
  }
  for (const auto& [ci, f] : ground.on_ground) {
    if (ci == component) foot_faces.insert(f);
  }
  for (long f : foot_faces) top_faces.erase(f);
  return ends;
}

// How much of a buckling mode of a tube whose axis runs along -z is a global (Euler) mode: the
// nodes binned along the axis in slices `slice_m` thick, the share of the lateral (x, y) motion's
// squared norm that the slices' mean lateral translations carry. A column bowing as a whole moves
// its cross-sections rigidly (share near 1); walls rippling locally (docs/fem.md §9) move the
// panels of one section in opposite directions (share near 0).
double global_mode_share(const fem::TriangleMesh& mesh, const fem::ShellModel& model, int part,
                         const fem::BucklingMode& mode, double slice_m) {
  std::map<long long, std::pair<Eigen::Vector2d, int>> slices;
  double total = 0.0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vector3d& u = mode.displacements.at(static_cast<std::size_t>(model.node(part, static_cast<int>(v))));
    const Eigen::Vector2d lateral(u.x(), u.y());
    // (Eigen's vectors are not zeroed by default construction.)
    auto& slice = slices.try_emplace(std::llround(mesh.vertices[v].z() / slice_m), Eigen::Vector2d::Zero(), 0).first->second;
    slice.first += lateral;
    ++slice.second;
    total += lateral.squaredNorm();
  }
  if (!(total > 0.0)) return 0.0;
  double translated = 0.0;
  for (const auto& [key, slice] : slices) translated += slice.first.squaredNorm() / slice.second;
  return translated / total;
}

// The isolated buckling model of one prism support (docs/fem.md §3, §11): its own mesh, rotated
// so its axis runs down -z; foot faces clamped, top faces on a rigid plate free only along the
// axis (§5.3's fixed-fixed column), in three variants (SupportBuckling).
SupportBuckling buckle_support(const model::Scene& scene, int component, const SimSupport& support,
                               const GroundFaces& ground, const fem::ShellMaterial& material,
                               const SimulateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SupportBuckling out;
  const double s = scene.settings.physical_scale;
  const model::SceneComponent& sc = scene.components()[static_cast<std::size_t>(component)];
  const model::Component& c = sc.component;
  const Vector3d axis = (support.bottom - support.top).normalized();
  // Named members, not a structured binding: lambdas capture no structured bindings before clang 16.
  const SupportEnds ends = support_ends(scene, component, support, ground);
  const std::set<long>& top_faces = ends.top_faces;
  const std::set<long>& foot_faces = ends.foot_faces;
  if (top_faces.empty() || foot_faces.empty()) {
    out.status = top_faces.empty() ? BucklingStatus::NoGluedTopTab : BucklingStatus::NoGluedFoot;
    return out;
  }
  std::vector<model::VertexId> vertices;
  fem::PolygonSurface surface = surface_of(c, s, &vertices);
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(axis, -Vector3d::UnitZ()).toRotationMatrix();
  for (Vector3d& v : surface.vertices) v = R * v;
  fem::MeshingOptions mo;
  mo.max_edge_length_m = options.buckling_mesh_factor * support.side_m;
  fem::SurfaceMesh mesh;
  try {
    mesh = fem::mesh_polygons(surface, mo);
  } catch (const InputError& e) {
    throw e.within("support component '" + sc.name + "' (buckling model)");
  }
  // The planes of the glued tabs (rotated): a tube's open end outline lies in them too.
  auto plane_of = [&](long f) {
    const model::FaceId id(static_cast<std::uint32_t>(f));
    return std::pair<Vector3d, Vector3d>(R * (s * c.position(c.face(id).vertices.front())), R * c.face_normal(id));
  };
  // Its seam: the scene's tapes between two of its own edges (support_components.hpp tapes the
  // last panel's free edge to the first's).
  std::vector<SeamPoint> seam;
  for (std::size_t k = 0; k < scene.tapes.size(); ++k) {
    const model::Tape& t = scene.tapes[k];
    if (t.a.component != sc.name || t.b.component != sc.name) continue;
    const std::string label = tape_label(k, t);
    const std::vector<SeamPoint> points =
        seam_points(mesh.mesh, edge_mesh_nodes(mesh, vertices, c, model::resolve(c, t.a.edge), label),
                    edge_mesh_nodes(mesh, vertices, c, model::resolve(c, t.b.edge), label), options.tie_tolerance_m);
    seam.insert(seam.end(), points.begin(), points.end());
  }
  // One variant: its critical load into *critical, or why there is none (the solver's status).
  auto solve = [&](bool glued_seam, bool closed_ends, double* critical) -> std::optional<std::string> {
    fem::ShellModel model;
    const int part = model.add_part(sc.name, component, mesh.mesh, material);
    long from_layout = 0, by_default = 0;  // counted for the scene model, not again here
    set_grain(model, part, sc, mesh, options, R, &from_layout, &by_default);
    std::set<int> foot, top;
    for (long f : foot_faces) {
      for (int v : face_nodes(mesh, f)) foot.insert(model.node(part, v));
    }
    for (long f : top_faces) {
      for (int v : face_nodes(mesh, f)) top.insert(model.node(part, v));
    }
    if (closed_ends) {
      const double near = 1e-6 + 1e-3 * support.side_m;
      for (auto [faces, set] : {std::pair{&foot_faces, &foot}, std::pair{&top_faces, &top}}) {
        for (long f : *faces) {
          const auto [p, n] = plane_of(f);
          for (int v = 0; v < static_cast<int>(mesh.mesh.vertices.size()); ++v) {
            if (std::abs((mesh.mesh.vertices[static_cast<std::size_t>(v)] - p).dot(n)) <= near) set->insert(model.node(part, v));
          }
        }
      }
    }
    for (int n : foot) top.erase(n);
    if (glued_seam) {
      // A node held at an end (clamped, or on the plate) is not tied again: its partner follows it.
      auto held = [&](int n) { return foot.count(n) > 0 || top.count(n) > 0; };
      for (const SeamPoint& q : seam) {
        const int na = model.node(part, q.a), nb0 = model.node(part, q.b0);
        const std::string label = "seam of '" + sc.name + "'";
        if (q.b1 >= 0) {
          if (!held(na)) model.tie_interpolated(na, {nb0, model.node(part, q.b1)}, {1.0 - q.w1, q.w1}, fem::TieKind::Rigid, label);
        } else if (!held(na)) {
          model.tie(na, nb0, fem::TieKind::Rigid, label);
        } else if (!held(nb0)) {
          model.tie(nb0, na, fem::TieKind::Rigid, label);
        }
      }
    }
    Vector3d centre = Vector3d::Zero();
    for (int n : top) centre += model.position(n);
    centre /= static_cast<double>(top.size());
    const int plate = model.add_reference_node(centre, "top plate of '" + sc.name + "'");
    model.fix(std::vector<int>(foot.begin(), foot.end()), fem::kAllDofs);
    model.tie_rigid_body(plate, std::vector<int>(top.begin(), top.end()), "top of '" + sc.name + "'");
    model.fix(plate, fem::kUx | fem::kUy | fem::kRotations);
    model.add_nodal_load(plate, Vector3d(0.0, 0.0, -1.0));  // 1 N along the axis (reference load)
    fem::BucklingOptions bo;
    bo.modes = options.buckling_modes;
    bo.solver.show_progress = false;
    const fem::BucklingResult r = fem::solve_linear_buckling(model, bo);
    out.dofs = r.stats.dofs;
    if (r.status != fem::AnalysisStatus::Success || r.modes.empty()) {
      return std::string(fem::to_string(r.status)) + (r.reason.empty() ? "" : ": " + r.reason);
    }
    *critical = r.modes.front().load_factor * 1.0;
    if (glued_seam && !closed_ends) out.global_share = global_mode_share(mesh.mesh, model, part, r.modes.front(), mo.max_edge_length_m);
    return std::nullopt;
  };
  out.triangles = static_cast<int>(mesh.mesh.triangles.size());
  const std::optional<std::string> built = solve(true, false, &out.critical_load_n);
  const std::optional<std::string> closed =
      options.buckling_variants ? solve(true, true, &out.closed_critical_load_n) : std::nullopt;
  const std::optional<std::string> open =
      options.buckling_variants ? solve(false, false, &out.open_seam_critical_load_n) : std::nullopt;
  // The first variant that has no critical load names the status.
  if (built) {
    out.status = BucklingStatus::SolveFailed;
    out.solver_message = *built;
  } else if (closed) {
    out.status = BucklingStatus::ClosedEndsSolveFailed;
    out.solver_message = *closed;
  } else if (open) {
    out.status = BucklingStatus::OpenSeamSolveFailed;
    out.solver_message = *open;
  } else {
    out.status = BucklingStatus::Ok;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

namespace {

// The supports' index by their component's name (a tab support has none).
std::map<std::string, int> supports_by_component(const std::vector<SimSupport>& supports) {
  std::map<std::string, int> support_of;
  for (std::size_t k = 0; k < supports.size(); ++k) {
    if (!supports[k].component.empty()) support_of[supports[k].component] = static_cast<int>(k);
  }
  return support_of;
}

// A face narrower than the paper is thick is not a shell, and meshing it with the mesher's angle
// bound would take triangles as small as its width: a degenerate face, named (docs/fem.md §11).
void refuse_degenerate_faces(const model::SceneComponent& sc, double scale, double thickness_m) {
  for (model::FaceId f : sc.component.live_faces()) {
    const Polygon poly = face_polygon(sc.component, f, scale);
    double perimeter = 0.0;
    for (std::size_t k = 0; k < poly.points.size(); ++k) {
      perimeter += (poly.points[(k + 1) % poly.points.size()] - poly.points[k]).norm();
    }
    const double width = perimeter > 0.0 ? 2.0 * sc.component.face_area(f) * scale * scale / perimeter : 0.0;
    if (!(width >= thickness_m)) {
      throw InputError("component '" + sc.name + "': face " + std::to_string(f.index()),
                       "is degenerate for the shell model: " + format_double(width) +
                           " m wide (2 area / perimeter), narrower than the paper's thickness " +
                           format_double(thickness_m) + " m");
    }
  }
}

// Meshing the parts (docs/fem.md §6, §11): every component that is not part of the ground is one
// part, its live faces meshed with edges at most mesh_size_m (support tubes finer, so each panel
// is crossed by a few elements). Returns, per scene component, its index into out.parts (-1: not
// modelled).
std::vector<int> mesh_parts(const model::Scene& scene, const std::vector<SimSupport>& supports,
                            const GroundFaces& ground, const SimulateOptions& options, SimulationResult& out) {
  const double s = scene.settings.physical_scale;
  const std::map<std::string, int> support_of = supports_by_component(supports);
  std::vector<int> part_of(scene.components().size(), -1);
  std::size_t faces_meshed = 0;
  for (std::size_t ci = 0; ci < scene.components().size(); ++ci) {
    const model::SceneComponent& sc = scene.components()[ci];
    if (ground.ground_component[ci] || sc.component.live_faces().empty()) continue;
    SimPart part;
    part.component = sc.name;
    part.scene_component = static_cast<int>(ci);
    part.mesh_size_m = options.mesh_size_m;
    if (const auto it = support_of.find(sc.name); it != support_of.end()) {
      part.support = it->second;
      const double side = supports[static_cast<std::size_t>(it->second)].side_m;
      if (side > 0.0) part.mesh_size_m = std::min(options.mesh_size_m, options.support_mesh_factor * side);
    }
    // The shell model's size bounds (papercraft/common/limits.hpp): faces before meshing, nodes
    // after.
    faces_meshed += sc.component.live_face_count();
    check_size("component '" + sc.name + "'", "faces for the shell model (with the components before it)",
               faces_meshed, kMaxShellFaces,
               "meshing 80,000 faces took 8.6 GiB of memory; fewer, larger faces");
    const std::string why = "its factorization takes about 50 kB of memory a node; a larger --mesh-size or fewer faces";
    const fem::PolygonSurface surface = surface_of(sc.component, s, &part.vertices);
    refuse_degenerate_faces(sc, s, out.material.thickness_m);
    fem::MeshingOptions mo;
    mo.max_edge_length_m = part.mesh_size_m;
    try {
      part.mesh = fem::mesh_polygons(surface, mo);
      check_size("", "shell model nodes with the components before it",
                 static_cast<std::size_t>(out.model.node_count()) + part.mesh.mesh.vertices.size(), kMaxShellNodes, why);
      part.part = out.model.add_part(sc.name, static_cast<long>(ci), part.mesh.mesh, out.material);
      set_grain(out.model, part.part, sc, part.mesh, options, Eigen::Matrix3d::Identity(),
                &out.grain_from_layout_faces, &out.grain_default_faces);
    } catch (const InputError& e) {
      throw e.within("component '" + sc.name + "'");
    }
    part_of[ci] = static_cast<int>(out.parts.size());
    out.parts.push_back(std::move(part));
  }
  if (out.parts.empty()) {
    throw InputError("scene '" + scene.name + "'", "has nothing to simulate (every component lies on the ground)");
  }
  return part_of;
}

// The joints of the scene model as they are added (docs/fem.md §4, §11): the parts, the nodes
// held (fixed, as on the ground) and the glued ties, kept acyclic by the TieBook.
struct Joints {
  const model::Scene& scene;
  const std::vector<int>& part_of;  // per scene component, index into out.parts (-1: not modelled)
  SimulationResult& out;
  double scale;
  double tolerance_m;
  fem::DofMask hold;                // what a node on the ground has fixed (SimulateOptions::ground)
  TieBook book;

  Joints(const model::Scene& s, const std::vector<int>& parts, const SimulateOptions& options, fem::DofMask ground_hold,
         SimulationResult& result)
      : scene(s),
        part_of(parts),
        out(result),
        scale(s.settings.physical_scale),
        tolerance_m(options.tie_tolerance_m),
        hold(ground_hold),
        book(result.model.node_count()) {}

  SimPart& part(int index) { return out.parts[static_cast<std::size_t>(index)]; }

  // Holds the part's nodes (local indices) as a face on the ground is held; a node fixed or
  // glued already stays as it is.
  void fix_nodes(SimPart& p, const std::vector<int>& local) {
    for (int v : local) {
      const int n = out.model.node(p.part, v);
      if (book.fixed[static_cast<std::size_t>(n)] || book.slave[static_cast<std::size_t>(n)]) continue;
      out.model.fix(n, hold);
      book.fixed[static_cast<std::size_t>(n)] = 1;
      ++p.fixed_nodes;
      ++out.fixed_nodes;
    }
  }

  // The same for model node numbers of part `index`.
  void fix_model_nodes(int index, const std::vector<int>& nodes) {
    SimPart& p = part(index);
    std::vector<int> local;
    for (int n : nodes) local.push_back(n - out.model.part(p.part).first_node);
    fix_nodes(p, local);
  }

  // Glues the model nodes `nodes` of part `from` rigidly to part `onto` (tie_to_part within
  // `reach_m`), those that may still become slaves; `*any` notes whether there were nodes at all.
  // Whether the joint holds: some glued, or every node fixed already. Counts into `*counter`.
  bool glue_onto_part(const std::vector<int>& nodes, int from, int onto, double reach_m, const std::string& label,
                      int* counter, bool* any) {
    *any = *any || !nodes.empty();
    std::vector<int> slaves;
    bool all_fixed = !nodes.empty();
    for (int n : nodes) {
      all_fixed = all_fixed && book.fixed[static_cast<std::size_t>(n)];
      if (book.can_slave(n)) slaves.push_back(n);
    }
    if (slaves.empty()) return all_fixed;
    const std::size_t before = out.model.ties().size();
    out.model.tie_to_part(slaves, part(onto).part, reach_m, fem::TieKind::Rigid, label);
    note_ties(out.model, before, book);
    part(from).tied_nodes += static_cast<int>(slaves.size());
    *counter += static_cast<int>(slaves.size());
    return true;
  }

  void hold_ground_faces(const GroundFaces& ground);
  void glue_coincident_edges();
  void tie_pin(std::size_t k);
  void tie_tape(std::size_t k);
  void tie_seam(const std::string& label, int pa, const model::Component& c, model::EdgeId ea, model::EdgeId eb);
};

// Ground holds (§5.1 "any face of a model that is either pinned to or resting on the ground"):
// the nodes of faces on the ground are fixed.
void Joints::hold_ground_faces(const GroundFaces& ground) {
  for (const auto& [ci, f] : ground.on_ground) {
    if (part_of[static_cast<std::size_t>(ci)] < 0) continue;
    SimPart& p = part(part_of[static_cast<std::size_t>(ci)]);
    fix_nodes(p, face_nodes(p.mesh, f));
  }
}

// With glue_component_seams, every component's edges that meet in space (a box folded from a
// cross has its walls' corner edges side by side, unjoined) are glued. (Support tubes' seams are
// scene tapes, glued with the other tapes.)
void Joints::glue_coincident_edges() {
  for (SimPart& p : out.parts) {
    for (const auto& [a, b] : coincident_vertices(p.mesh.mesh, 1e-7 + 1e-6 * p.mesh_size_m)) {
      const int na = out.model.node(p.part, a), nb = out.model.node(p.part, b);
      if (!book.can_slave(nb)) continue;
      out.model.tie(nb, na, fem::TieKind::Rigid, "seam of '" + p.component + "'");
      note_ties(out.model, out.model.ties().size() - 1, book);
      ++out.seam_ties;
    }
  }
}

// Pin k: the nodes of face a over face b are glued to b's part (or held, if b is the ground's);
// if none of a's can be, b's over a are tried (docs/fem.md §11).
void Joints::tie_pin(std::size_t k) {
  const model::Pin& pin = scene.pins[k];
  const int ca = component_index(scene, pin.a.component), cb = component_index(scene, pin.b.component);
  if (ca < 0 || cb < 0) throw InputError("pin " + std::to_string(k), "names a component the scene does not have");
  const model::Component& A = scene.components()[static_cast<std::size_t>(ca)].component;
  const model::Component& B = scene.components()[static_cast<std::size_t>(cb)].component;
  const model::FaceId fa = model::resolve(A, pin.a.face), fb = model::resolve(B, pin.b.face);
  const std::string label = pin_label(k, pin, static_cast<long>(fa.index()), static_cast<long>(fb.index()));
  const int pa = part_of[static_cast<std::size_t>(ca)], pb = part_of[static_cast<std::size_t>(cb)];
  if (pa < 0 && pb < 0) return;  // ground on ground
  const double gap = std::abs(pin.gap_m) * scale;
  const double tol = tolerance_m;
  // Model nodes of `from_part`'s face `from_f` over `onto_c`'s face `onto_f`.
  auto overlapping = [&](int from_part, model::FaceId from_f, const model::Component& onto_c, model::FaceId onto_f) {
    const Polygon poly = face_polygon(onto_c, onto_f, scale);
    std::vector<int> nodes;
    const SimPart& p = part(from_part);
    for (int v : face_nodes(p.mesh, static_cast<long>(from_f.index()))) {
      const std::optional<double> h = over_polygon(poly, p.mesh.mesh.vertices[static_cast<std::size_t>(v)], tol);
      if (h && *h <= gap + tol) nodes.push_back(out.model.node(p.part, v));
    }
    return nodes;
  };
  if (pa < 0 || pb < 0) {
    // Glued to a ground component: held like a face on the ground.
    const std::vector<int> nodes = pa < 0 ? overlapping(pb, fb, A, fa) : overlapping(pa, fa, B, fb);
    if (nodes.empty()) throw InputError(label, "the faces do not overlap within the pin's gap + " + format_double(tol) + " m");
    fix_model_nodes(pa < 0 ? pb : pa, nodes);
    return;
  }
  bool overlap = false;
  if (!glue_onto_part(overlapping(pa, fa, B, fb), pa, pb, gap + 2.0 * tol, label, &out.pin_ties, &overlap) &&
      !glue_onto_part(overlapping(pb, fb, A, fa), pb, pa, gap + 2.0 * tol, label, &out.pin_ties, &overlap)) {
    throw InputError(label, overlap ? "every overlapping node is already glued elsewhere, so the pin cannot be tied"
                                    : "the faces do not overlap within the pin's gap + " + format_double(tol) + " m");
  }
}

// A seam (a tape between two edges of one component, as a support tube's): each node along edge
// a glued to where it lies on edge b, or b's node to a's where a's is held already (fixed, or
// glued by a pin); a node and its partner both held stay as they are. Not onto the part as a
// whole: a node's nearest point there is itself.
void Joints::tie_seam(const std::string& label, int pa, const model::Component& c, model::EdgeId ea, model::EdgeId eb) {
  SimPart& p = part(pa);
  const std::vector<SeamPoint> points =
      seam_points(p.mesh.mesh, edge_mesh_nodes(p.mesh, p.vertices, c, ea, label),
                  edge_mesh_nodes(p.mesh, p.vertices, c, eb, label), tolerance_m);
  if (points.empty()) throw InputError(label, "the taped edges do not meet within " + format_double(tolerance_m) + " m");
  for (const SeamPoint& q : points) {
    const int na = out.model.node(p.part, q.a), nb0 = out.model.node(p.part, q.b0);
    const std::size_t before = out.model.ties().size();
    if (q.b1 >= 0) {
      if (book.can_slave(na)) {
        out.model.tie_interpolated(na, {nb0, out.model.node(p.part, q.b1)}, {1.0 - q.w1, q.w1}, fem::TieKind::Rigid, label);
      }
    } else if (book.can_slave(na)) {
      out.model.tie(na, nb0, fem::TieKind::Rigid, label);
    } else if (book.can_slave(nb0)) {
      out.model.tie(nb0, na, fem::TieKind::Rigid, label);
    }
    if (out.model.ties().size() == before) continue;
    note_ties(out.model, before, book);
    ++out.seam_ties;
  }
}

// Tape k: the nodes along edge a within the tolerance of edge b glued to b's part (or held, if b
// is the ground's); if none of a's can be, b's along a are tried. A tape within one component
// is a seam.
void Joints::tie_tape(std::size_t k) {
  const model::Tape& tape = scene.tapes[k];
  const int ca = component_index(scene, tape.a.component), cb = component_index(scene, tape.b.component);
  if (ca < 0 || cb < 0) throw InputError("tape " + std::to_string(k), "names a component the scene does not have");
  const std::string label = tape_label(k, tape);
  const int pa = part_of[static_cast<std::size_t>(ca)], pb = part_of[static_cast<std::size_t>(cb)];
  if (pa < 0 && pb < 0) return;
  const model::Component& A = scene.components()[static_cast<std::size_t>(ca)].component;
  const model::Component& B = scene.components()[static_cast<std::size_t>(cb)].component;
  const model::EdgeId ea = model::resolve(A, tape.a.edge), eb = model::resolve(B, tape.b.edge);
  if (ca == cb) {
    tie_seam(label, pa, A, ea, eb);
    return;
  }
  const double tol = tolerance_m;
  auto segment = [&](const model::Component& c, model::EdgeId e) {
    return std::array<Vector3d, 2>{scale * c.position(c.edge(e).vertices[0]), scale * c.position(c.edge(e).vertices[1])};
  };
  // Model nodes of part `index` along its edge `e` within the tolerance of segment `other`.
  auto near_nodes = [&](int index, const model::Component& c, model::EdgeId e, const std::array<Vector3d, 2>& other) {
    std::vector<int> nodes;
    const SimPart& p = part(index);
    for (int v : edge_mesh_nodes(p.mesh, p.vertices, c, e, label)) {
      if (segment_distance(other[0], other[1], p.mesh.mesh.vertices[static_cast<std::size_t>(v)]) <= tol) {
        nodes.push_back(out.model.node(p.part, v));
      }
    }
    return nodes;
  };
  if (pa < 0 || pb < 0) {
    const std::vector<int> nodes = pa < 0 ? near_nodes(pb, B, eb, segment(A, ea)) : near_nodes(pa, A, ea, segment(B, eb));
    if (nodes.empty()) throw InputError(label, "the taped edges do not meet within " + format_double(tol) + " m");
    fix_model_nodes(pa < 0 ? pb : pa, nodes);
    return;
  }
  bool any = false;
  if (!glue_onto_part(near_nodes(pa, A, ea, segment(B, eb)), pa, pb, 2.0 * tol, label, &out.tape_ties, &any) &&
      !glue_onto_part(near_nodes(pb, B, eb, segment(A, ea)), pb, pa, 2.0 * tol, label, &out.tape_ties, &any)) {
    throw InputError(label, any ? "every node along the taped edges is already glued elsewhere"
                                : "the taped edges do not meet within " + format_double(tol) + " m");
  }
}

// The static solve (docs/fem.md §4-5): self-weight (Eq. 4's load, grammage × g per area,
// downwards), linear; a free component is an InputError naming it (sim/fem's rigid-body check).
void solve_statics(const model::Scene& scene, const SimulateOptions& options, SimulationResult& out) {
  out.model.set_gravity(Vector3d(0.0, 0.0, -sim::standard_gravity_m_s2));
  const auto t0 = std::chrono::steady_clock::now();
  fem::LinearStaticOptions lo;
  lo.solver.show_progress = options.show_progress;
  out.statics = fem::solve_linear_static(out.model, lo);
  out.static_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (out.statics.status != fem::AnalysisStatus::Success) {
    throw InputError("scene '" + scene.name + "'", std::string("the shell solve ended with ") +
                                                      fem::to_string(out.statics.status) + ": " + out.statics.reason);
  }
}

// Where model node `node` is: its part and a face of its triangles (-1 for no node).
SimulationResult::Extreme locate_node(const SimulationResult& out, int node, double value) {
  SimulationResult::Extreme e;
  e.value_m = value;
  e.node = node;
  if (node < 0) return e;
  e.position = out.model.position(node);
  const int mp = out.model.node_part(node);
  for (std::size_t p = 0; p < out.parts.size(); ++p) {
    if (out.parts[p].part != mp) continue;
    e.part = static_cast<int>(p);
    const int local = node - out.model.part(mp).first_node;
    const fem::SurfaceMesh& m = out.parts[p].mesh;
    for (std::size_t t = 0; t < m.mesh.triangles.size() && e.face_id < 0; ++t) {
      for (int v : m.mesh.triangles[t]) {
        if (v == local) e.face_id = m.triangle_face_id[t];
      }
    }
  }
  return e;
}

// The extremes of displacements U: the largest magnitude and the largest downward (−z) one.
void find_extremes(const SimulationResult& out, const std::vector<Vector3d>& U, SimulationResult::Extreme* largest,
                   SimulationResult::Extreme* sagging) {
  int big = -1, sag = -1;
  double big_v = 0.0, sag_v = 0.0;
  for (int n = 0; n < out.model.node_count(); ++n) {
    if (out.model.is_reference_node(n)) continue;
    const Vector3d& u = U[static_cast<std::size_t>(n)];
    if (u.norm() > big_v) big_v = u.norm(), big = n;
    if (-u.z() > sag_v) sag_v = -u.z(), sag = n;
  }
  *largest = locate_node(out, big, big_v);
  *sagging = locate_node(out, sag, sag_v);
}

// The geometrically nonlinear solution (co-rotational, docs/fem.md §2) and its extremes; its
// outcome is a status, not an error.
void solve_nonlinear(const SimulateOptions& options, SimulationResult& out) {
  const auto t0 = std::chrono::steady_clock::now();
  fem::NonlinearStaticOptions no;
  no.solver.show_progress = options.show_progress;
  out.nonlinear = fem::solve_nonlinear_static(out.model, no);
  out.has_nonlinear = true;
  if (out.nonlinear.displacements_m.size() == static_cast<std::size_t>(out.model.node_count())) {
    find_extremes(out, out.nonlinear.displacements_m, &out.nonlinear_largest_displacement, &out.nonlinear_largest_sag);
  }
  out.nonlinear_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The area of a part's mesh, m².
double mesh_area(const fem::TriangleMesh& mesh) {
  double area = 0.0;
  const auto& v = mesh.vertices;
  for (const auto& t : mesh.triangles) {
    area += 0.5 * (v[static_cast<std::size_t>(t[1])] - v[static_cast<std::size_t>(t[0])])
                      .cross(v[static_cast<std::size_t>(t[2])] - v[static_cast<std::size_t>(t[0])])
                      .norm();
  }
  return area;
}

// Congruent supports (same kind, side, length, area and end-plane angle, top tab on the same
// panel, seam taped or not: the same candidate shape placed elsewhere) share one analysis.
using BucklingKey = std::array<long long, 7>;
BucklingKey buckling_key(const model::Scene& scene, const model::SceneComponent& sc, const SimSupport& sup,
                         const Vector3d& axis, double area) {
  const double s = scene.settings.physical_scale;
  const Vector3d top_normal = sc.component.face_normal(sc.component.live_faces().front());
  long long top_panel = -1, seams = 0;
  for (const model::Pin& p : scene.pins) {
    if (p.a.component != sc.name || top_panel >= 0) continue;
    const double side = sup.side_m / s;
    top_panel = static_cast<long long>(
        std::floor(sc.component.face_material_centroid(model::resolve(sc.component, p.a.face)).x() / side));
  }
  for (const model::Tape& t : scene.tapes) seams += t.a.component == sc.name && t.b.component == sc.name;
  return {static_cast<long long>(sup.kind), std::llround(sup.side_m * 1e7), std::llround(sup.length_m * 1e7),
          std::llround(area * 1e9),         std::llround(std::abs(top_normal.dot(axis)) * 1e6), top_panel, seams};
}

// The part of support k's buckling (§5.3's column check, docs/fem.md §3 and §11) that needs no
// analysis: the load the scene's static solution puts on it (the ground's reaction on its foot
// along its axis) and its status where it has no model of its own; otherwise `*key` (congruent
// supports share one analysis) and `*component` (its scene component) are set.
SupportBuckling support_load(const model::Scene& scene, const SimulationResult& out, std::size_t k,
                             const SimulateOptions& options, std::optional<BucklingKey>* key, int* component) {
  const SimSupport& sup = out.supports[k];
  SupportBuckling b;
  b.support = static_cast<int>(k);
  const int ci = sup.component.empty() ? -1 : component_index(scene, sup.component);
  const SimPart* part = ci >= 0 ? out.part_of_component(ci) : nullptr;
  if (sup.kind == Candidate::Kind::Tab || !part) {
    b.status = sup.kind == Candidate::Kind::Tab ? BucklingStatus::Tab : BucklingStatus::NoComponent;
    return b;
  }
  const Vector3d axis = (sup.bottom - sup.top).normalized();
  Vector3d reaction = Vector3d::Zero();
  const fem::ShellModel::Part& mp = out.model.part(part->part);
  for (int n = mp.first_node; n < mp.first_node + mp.node_count; ++n) {
    reaction += out.statics.reaction_forces_n[static_cast<std::size_t>(n)];
  }
  b.axial_load_n = -reaction.dot(axis);
  const double area = mesh_area(part->mesh.mesh);
  b.self_weight_n = area * out.material.mass_per_area_kg_m2() * sim::standard_gravity_m_s2;
  // §5.3's column with the paper's one modulus (orthotropic: √(E_MD E_CD), docs/physics.md §1).
  const double e = out.material.orthotropic()
                       ? std::sqrt(out.material.young_modulus_pa * out.material.young_modulus_2_pa)
                       : out.material.young_modulus_pa;
  b.euler_paper_n = sim::check_prism_column(e, sup.side_m, out.material.thickness_m, sup.length_m).paper_euler_load_n;
  if (!options.buckling) {
    b.status = BucklingStatus::NotComputed;
    return b;
  }
  *key = buckling_key(scene, scene.components()[static_cast<std::size_t>(ci)], sup, axis, area);
  *component = ci;
  return b;
}

// Completes support b with the analysis of its own model, `iso` (or a congruent earlier
// support's, `cached`): the critical loads, and the factor under an axial load.
void apply_analysis(SupportBuckling& b, const SupportBuckling& iso, bool cached) {
  b.cached = cached;
  b.global_share = iso.global_share;
  b.status = iso.status;
  b.solver_message = iso.solver_message;
  b.critical_load_n = iso.critical_load_n;
  b.closed_critical_load_n = iso.closed_critical_load_n;
  b.open_seam_critical_load_n = iso.open_seam_critical_load_n;
  b.triangles = iso.triangles;
  b.dofs = iso.dofs;
  b.seconds = cached ? 0.0 : iso.seconds;
  if (iso.status == BucklingStatus::Ok && b.axial_load_n > 0.0) b.factor = b.critical_load_n / b.axial_load_n;
  if (iso.status == BucklingStatus::Ok && !(b.axial_load_n > 0.0)) b.status = BucklingStatus::OkBracing;
}

// Buckling of each support: its load, then one analysis per distinct shape (each on its own
// model, independent of the others, so SimulateOptions::buckling_threads may run them side by
// side: the results do not depend on the order), shared by the congruent supports.
void buckle_supports(const model::Scene& scene, const GroundFaces& ground, const SimulateOptions& options,
                     SimulationResult& out) {
  const auto t1 = std::chrono::steady_clock::now();
  const std::size_t n = out.supports.size();
  std::vector<int> component(n, -1);
  std::vector<std::size_t> tasks;                // the first support of each distinct shape
  std::vector<std::size_t> task_of(n, SIZE_MAX);  // per support, its analysis
  std::map<BucklingKey, std::size_t> first;
  for (std::size_t k = 0; k < n; ++k) {
    std::optional<BucklingKey> key;
    out.buckling.push_back(support_load(scene, out, k, options, &key, &component[k]));
    if (!key) continue;
    const auto [it, fresh] = first.emplace(*key, tasks.size());
    if (fresh) tasks.push_back(k);
    task_of[k] = it->second;
  }
  std::vector<SupportBuckling> iso(tasks.size());
  std::vector<std::exception_ptr> errors(tasks.size());
  std::atomic<std::size_t> next{0}, done{0};
  Progress progress("support buckling", tasks.size());
  auto work = [&](bool draw) {
    for (std::size_t i = next++; i < tasks.size(); i = next++) {
      const std::size_t k = tasks[i];
      try {
        iso[i] = buckle_support(scene, component[k], out.supports[k], ground, out.material, options);
      } catch (...) {
        errors[i] = std::current_exception();
      }
      ++done;
      if (draw) progress.update(done);
    }
  };
  std::vector<std::thread> helpers;
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(options.buckling_threads), tasks.size());
  for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(work, false);
  work(true);
  for (std::thread& t : helpers) t.join();
  progress.finish();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);  // the first in support order
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (task_of[k] != SIZE_MAX) apply_analysis(out.buckling[k], iso[task_of[k]], tasks[task_of[k]] != k);
  }
  out.buckling_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
}

}  // namespace

SimulationResult simulate_scene(const model::Scene& scene, const sim::PaperType& paper,
                                const std::vector<SimSupport>& supports, const SimulateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  SimulationResult out;
  out.supports = supports;
  out.material = paper_material(paper, options, &out.material_source);
  out.material_model = material_model_text(paper, options);
  const GroundFaces ground = ground_faces(scene, options.ground_options);
  const std::vector<int> part_of = mesh_parts(scene, supports, ground, options, out);
  out.mesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Ground holds, then ties for seams, pins and tapes, in that order (the TieBook keeps the tie
  // graph acyclic, so the order decides which node of a joint follows which).
  const fem::DofMask hold = fem::held_dofs(options.ground);
  Joints joints(scene, part_of, options, hold, out);
  joints.hold_ground_faces(ground);
  if (options.glue_component_seams) joints.glue_coincident_edges();
  for (std::size_t k = 0; k < scene.pins.size(); ++k) joints.tie_pin(k);
  for (std::size_t k = 0; k < scene.tapes.size(); ++k) joints.tie_tape(k);

  solve_statics(scene, options, out);
  find_extremes(out, out.statics.displacements_m, &out.largest_displacement, &out.largest_sag);
  if (options.nonlinear) solve_nonlinear(options, out);
  buckle_supports(scene, ground, options, out);
  out.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

// The comparison of the shell model with D(m) (Eqs. 5-6) and Eq. 4, per §5.3 sample.

namespace {

// The displacement of the shell model at a point of face `face_id` of a part (barycentric in the
// closest triangle of that face).
Vector3d displacement_at(const SimulationResult& sim, const std::vector<Vector3d>& U, const SimPart& part, long face_id,
                         const Vector3d& q) {
  const fem::SurfaceMesh& m = part.mesh;
  double best = INFINITY;
  Vector3d u = Vector3d::Zero();
  const int first = sim.model.part(part.part).first_node;
  for (std::size_t t = 0; t < m.mesh.triangles.size(); ++t) {
    if (m.triangle_face_id[t] != face_id) continue;
    const auto& tri = m.mesh.triangles[t];
    const Vector3d a = m.mesh.vertices[static_cast<std::size_t>(tri[0])], b = m.mesh.vertices[static_cast<std::size_t>(tri[1])],
                   c = m.mesh.vertices[static_cast<std::size_t>(tri[2])];
    // Barycentric coordinates of q's projection, clamped into the triangle.
    const Vector3d e0 = b - a, e1 = c - a, w = q - a;
    const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = w.dot(e0), d21 = w.dot(e1);
    const double det = d00 * d11 - d01 * d01;
    if (!(det > 0.0)) continue;
    double l1 = (d11 * d20 - d01 * d21) / det, l2 = (d00 * d21 - d01 * d20) / det;
    double l0 = 1.0 - l1 - l2;
    const double outside = std::max({0.0, -l0, -l1, -l2});
    l0 = std::max(l0, 0.0), l1 = std::max(l1, 0.0), l2 = std::max(l2, 0.0);
    const double sum = l0 + l1 + l2;
    l0 /= sum, l1 /= sum, l2 /= sum;
    const double miss = (l0 * a + l1 * b + l2 * c - q).norm() + outside * 1e-12;
    if (miss < best) {
      best = miss;
      u = l0 * U[static_cast<std::size_t>(first + tri[0])] + l1 * U[static_cast<std::size_t>(first + tri[1])] +
          l2 * U[static_cast<std::size_t>(first + tri[2])];
    }
  }
  return u;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return format_double(v);
}

}  // namespace

std::vector<DeformationRow> compare_deformation(const SimulationResult& sim, const FabScene& original,
                                                const SupportProblem& problem, const SupportResult& result) {
  // Eq. 4 with the simulation's own material (its paper type with any overrides), so both sides
  // see the same paper.
  // Orthotropic: Eq. 4's one modulus is the paper's conventional bending figure √(E_MD E_CD)
  // (docs/physics.md §1).
  const double e = sim.material.orthotropic()
                       ? std::sqrt(sim.material.young_modulus_pa * sim.material.young_modulus_2_pa)
                       : sim.material.young_modulus_pa;
  const sim::SheetStiffness sheet = sim::sheet_stiffness(e, sim.material.thickness_m,
                                                         sim.material.mass_per_area_kg_m2());
  std::vector<DeformationRow> rows;
  const std::vector<Candidate>& pool = problem.candidates();
  for (std::size_t m = 0; m < original.models.size(); ++m) {
    // Eq. 5's X_m: the ground pieces and the chosen supports.
    std::vector<int> contacts;
    for (const Candidate& c : pool) {
      if (c.model == static_cast<int>(m) && c.kind == Candidate::Kind::Ground) contacts.push_back(c.id);
    }
    if (m < result.models.size()) contacts.insert(contacts.end(), result.models[m].chosen.begin(), result.models[m].chosen.end());
    // The model's own held nodes: those of its components' parts.
    std::set<int> own_parts;
    for (int ci : original.models[m].components) {
      if (const SimPart* p = sim.part_of_component(ci)) own_parts.insert(p->part);
    }
    // Where the shell model holds the model: its fixed nodes, and its nodes glued to a part
    // outside the model (a support); glue between its own components is a joint, not a support.
    std::vector<Vector3d> own_held;
    for (int n = 0; n < sim.model.node_count(); ++n) {
      if (sim.model.is_reference_node(n) || !own_parts.count(sim.model.node_part(n))) continue;
      if (sim.model.fixed_dofs()[static_cast<std::size_t>(n)] != 0) own_held.push_back(sim.model.position(n));
    }
    for (const fem::Tie& t : sim.model.ties()) {
      const bool slave_own = own_parts.count(sim.model.node_part(t.slave)) > 0;
      bool master_own = false, master_other = false;
      for (int mn : t.masters) (own_parts.count(sim.model.node_part(mn)) ? master_own : master_other) = true;
      if ((slave_own && master_other) || (!slave_own && master_own)) own_held.push_back(sim.model.position(t.slave));
    }
    const std::vector<Vector3d> points = problem.sample_points(static_cast<int>(m));
    const std::vector<double> reach = problem.sample_reach_m(static_cast<int>(m));
    const std::vector<double> baseline = problem.sample_baseline(static_cast<int>(m));
    for (std::size_t i = 0; i < points.size(); ++i) {
      DeformationRow r;
      r.model = static_cast<int>(m);
      r.model_name = original.models[m].name;
      r.sample = static_cast<int>(i);
      r.position = points[i];
      r.l_m = reach[i];
      // Its face: among the model's faces containing it, the one whose l_m it was given.
      int face = -1;
      double fit = INFINITY;
      for (int fi : original.models[m].faces) {
        const FabFace& f = original.faces[static_cast<std::size_t>(fi)];
        Polygon poly;
        poly.points = f.polygon;
        poly.normal = f.normal;
        const std::optional<double> h = over_polygon(poly, points[i], 1e-7);
        if (!h || *h > 1e-7) continue;
        const double mismatch = std::abs(problem.max_unsupported_length_m(f.tilt_rad) - r.l_m) + 1e-9 * *h;
        if (mismatch < fit) fit = mismatch, face = fi;
      }
      if (face < 0) throw InvariantError("compare_deformation: sample " + std::to_string(i) + " of model '" + r.model_name + "' lies on no face");
      const FabFace& f = original.faces[static_cast<std::size_t>(face)];
      r.face_id = static_cast<long>(f.face.index());
      r.tilt_deg = f.tilt_rad * 180.0 / kPi;
      const model::Component& c = original.scene->components()[static_cast<std::size_t>(f.component)].component;
      r.component = original.scene->components()[static_cast<std::size_t>(f.component)].name;
      for (std::size_t k = 0; k < f.polygon.size(); ++k) {
        if ((f.polygon[k] - points[i]).norm() < 1e-9) r.vertex_id = static_cast<long>(c.face(f.face).vertices[k].index());
      }
      if (const SimPart* part = sim.part_of_component(f.component)) {
        const Vector3d u = displacement_at(sim, sim.statics.displacements_m, *part, r.face_id, points[i]);
        r.shell_sag_m = -u.z();
        r.shell_displacement_m = u.norm();
        if (sim.has_nonlinear && sim.nonlinear.displacements_m.size() == sim.statics.displacements_m.size()) {
          r.shell_sag_nonlinear_m = -displacement_at(sim, sim.nonlinear.displacements_m, *part, r.face_id, points[i]).z();
        }
      }
      // Eq. 5: the nearest c(m ∩ x) (both ends of a curvature support), Eq. 6 at that distance.
      r.support_distance_m = INFINITY;
      for (int id : contacts) {
        const Candidate& x = pool[static_cast<std::size_t>(id)];
        double d = (points[i] - x.top).norm();
        if (x.kind == Candidate::Kind::Curvature) d = std::min(d, (points[i] - x.bottom).norm());
        if (d < r.support_distance_m) r.support_distance_m = d, r.nearest_support = id;
      }
      r.d_d_supports = fab::deformation_term(r.support_distance_m, r.l_m);
      r.d_d_fold = baseline.at(i);
      r.d_d = std::min(r.d_d_supports, r.d_d_fold);
      r.eq4_sag_m = std::isfinite(r.support_distance_m) ? sim::linear_tip_deflection_m(r.support_distance_m, sheet, f.tilt_rad) : INFINITY;
      r.clamp_distance_m = INFINITY;
      for (const Vector3d& p : own_held) r.clamp_distance_m = std::min(r.clamp_distance_m, (p - points[i]).norm());
      r.eq4_clamp_sag_m = std::isfinite(r.clamp_distance_m) ? sim::linear_tip_deflection_m(r.clamp_distance_m, sheet, f.tilt_rad) : INFINITY;
      rows.push_back(r);
    }
  }
  return rows;
}

std::string deformation_csv(const std::vector<DeformationRow>& rows) {
  std::ostringstream out;
  out << "model,component,sample,vertex_id,face_id,x_m,y_m,z_m,tilt_deg,shell_sag_m,shell_displacement_m,"
         "support_distance_m,nearest_support,l_m,eq4_sag_m,d_d_supports,d_d_fold,d_d,clamp_distance_m,eq4_clamp_sag_m,shell_sag_nonlinear_m\n";
  for (const DeformationRow& r : rows) {
    out << csv_text(r.model_name) << ',' << csv_text(r.component) << ',' << r.sample << ',' << r.vertex_id << ',' << r.face_id
        << ',' << number(r.position.x()) << ',' << number(r.position.y()) << ',' << number(r.position.z()) << ','
        << number(r.tilt_deg) << ',' << number(r.shell_sag_m) << ',' << number(r.shell_displacement_m) << ','
        << number(r.support_distance_m) << ',' << r.nearest_support << ',' << number(r.l_m) << ',' << number(r.eq4_sag_m)
        << ',' << number(r.d_d_supports) << ',' << number(r.d_d_fold) << ',' << number(r.d_d) << ',' << number(r.clamp_distance_m) << ',' << number(r.eq4_clamp_sag_m) << ',' << number(r.shell_sag_nonlinear_m) << '\n';
  }
  return out.str();
}

}  // namespace papercraft::check
