// Verification of a supported scene as built (check/include/papercraft/check/verify.hpp,
// docs/verify.md): the shell model of simulate.cpp with the printout's joints, its linear and,
// where it matters, nonlinear solution, and a verdict per model.

#include "papercraft/check/verify.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/sim/constants.hpp"

namespace papercraft::check {

using Eigen::Vector2d;
using Eigen::Vector3d;
namespace fem = sim::fem;

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::Verified:
      return "verified";
    case Verdict::Mechanism:
      return "mechanism";
    case Verdict::Unstable:
      return "unstable";
    case Verdict::SupportBuckles:
      return "support_buckles";
    case Verdict::Sags:
      return "sags";
  }
  return "";
}

NonlinearMode parse_nonlinear_mode(const std::string& text) {
  if (text == "auto") return NonlinearMode::Auto;
  if (text == "always") return NonlinearMode::Always;
  if (text == "never") return NonlinearMode::Never;
  throw InputError("nonlinear mode '" + text + "'", "must be auto, always or never");
}

std::string to_string(NonlinearMode mode) {
  switch (mode) {
    case NonlinearMode::Auto:
      return "auto";
    case NonlinearMode::Always:
      return "always";
    case NonlinearMode::Never:
      return "never";
  }
  return "";
}

void VerifyOptions::validate() const {
  shell.validate();
  if (!(nonlinear_share_of_d_m > 0.0) || !std::isfinite(nonlinear_share_of_d_m)) {
    throw InputError("nonlinear share of d_m",
                     "must be positive, not " + format_double(nonlinear_share_of_d_m));
  }
  if (nonlinear_max_load_steps < 1 || nonlinear_max_newton_iterations < 1) {
    throw InputError("nonlinear load steps and Newton iterations",
                     "must be at least 1, not " + std::to_string(nonlinear_max_load_steps) +
                         " and " + std::to_string(nonlinear_max_newton_iterations));
  }
  if (!(min_buckling_factor > 0.0) || !std::isfinite(min_buckling_factor)) {
    throw InputError("minimum buckling factor",
                     "must be positive, not " + format_double(min_buckling_factor));
  }
  if (!(mechanism_rigid_share > 0.0 && mechanism_rigid_share < 1.0)) {
    throw InputError("mechanism rigid share",
                     "must lie in (0, 1), not " + format_double(mechanism_rigid_share));
  }
}

bool Verification::all_verified() const {
  return std::all_of(models.begin(), models.end(),
                     [](const ModelCheck& m) { return m.verdict == Verdict::Verified; });
}

namespace {

constexpr const char* kSupportPrefix = "support_";

// The world end points of a set of edges that lie on one line (a crease split into pieces),
// ordered along `direction` (model units).
std::pair<Vector3d, Vector3d> line_ends(const model::Component& c,
                                        const std::vector<model::EdgeId>& edges) {
  std::vector<Vector3d> points;
  for (model::EdgeId e : edges) {
    for (model::VertexId v : c.edge(e).vertices) points.push_back(c.position(v));
  }
  std::pair<Vector3d, Vector3d> ends{points.front(), points.front()};
  double far = -1.0;
  for (const Vector3d& p : points) {
    for (const Vector3d& q : points) {
      if ((p - q).norm() > far) far = (p - q).norm(), ends = {p, q};
    }
  }
  return ends;
}

// One prism support component read back (support_components.hpp: three panels side wide across
// the sheet's x, creased at x = side and 2 side, the seam taped from x = 3 side to x = 0; the top
// tab pinned first). Returns false if `sc` is not such a component.
bool read_prism(const model::Scene& scene, const model::SceneComponent& sc, SimSupport* out) {
  const model::Component& c = sc.component;
  const double s = scene.settings.physical_scale;
  const model::Pin* top_pin = nullptr;
  const model::Pin* foot_pin = nullptr;
  for (const model::Pin& p : scene.pins) {
    if (p.a.component != sc.name) continue;
    if (!top_pin) {
      top_pin = &p;
    } else if (!foot_pin) {
      foot_pin = &p;
    }
  }
  const model::Tape* seam = nullptr;
  for (const model::Tape& t : scene.tapes) {
    if (t.a.component == sc.name && t.b.component == sc.name) seam = &t;
  }
  if (!top_pin || !seam) return false;
  // The creases: folds whose ends share their material x (the sheet's long lines).
  std::map<long long, std::vector<model::EdgeId>> creases;
  double unit = 0.0;
  for (model::EdgeId e : c.live_edges()) {
    const model::Edge& ed = c.edge(e);
    if (!ed.is_interior() || ed.fold_angle_rad == 0.0) continue;
    const Vector2d a = c.material(ed.vertices[0]), b = c.material(ed.vertices[1]);
    unit = std::max(unit, (a - b).norm());
    if (std::abs(a.x() - b.x()) > 1e-9 * std::max(1.0, (a - b).norm())) continue;
    creases[std::llround(a.x() * 1e9)].push_back(e);
  }
  if (creases.size() != 2) return false;
  const std::pair<Vector3d, Vector3d> b_line = line_ends(c, creases.begin()->second);
  const std::pair<Vector3d, Vector3d> c_line = line_ends(c, creases.rbegin()->second);
  const std::pair<Vector3d, Vector3d> a_line = line_ends(c, {model::resolve(c, seam->a.edge)});
  const double side = std::abs(creases.rbegin()->first - creases.begin()->first) * 1e-9;
  // The top end: the one nearer the top tab's face.
  const Vector3d top_tab = c.face_centroid(model::resolve(c, top_pin->a.face));
  Vector3d top = Vector3d::Zero(), bottom = Vector3d::Zero();
  for (const auto* line : {&a_line, &b_line, &c_line}) {
    const bool first_on_top = (line->first - top_tab).norm() <= (line->second - top_tab).norm();
    top += (first_on_top ? line->first : line->second) / 3.0;
    bottom += (first_on_top ? line->second : line->first) / 3.0;
  }
  out->component = sc.name;
  out->attached_to = top_pin->b.component;
  out->side_m = side * s;
  out->top = s * top;
  out->bottom = s * bottom;
  out->length_m = (out->bottom - out->top).norm();
  const Vector3d axis = (out->bottom - out->top).normalized();
  // A foot tab off the ground (fab_scene.hpp's 2 mm) is glued to a model: a curvature strut.
  const bool foot_on_model =
      foot_pin &&
      std::abs(s * (c.face_centroid(model::resolve(c, foot_pin->a.face)).z() -
                    scene.settings.ground.height_m)) > GroundOptions{}.height_tolerance_m;
  out->kind = foot_on_model                      ? Candidate::Kind::Curvature
              : std::abs(axis.z()) >= 1.0 - 1e-9 ? Candidate::Kind::Vertical
                                                 : Candidate::Kind::Angled;
  return unit > 0.0 && side > 0.0;
}

}  // namespace

std::vector<SimSupport> supports_in_scene(const model::Scene& scene) {
  std::vector<SimSupport> out;
  for (const model::SceneComponent& sc : scene.components()) {
    if (sc.name.rfind(kSupportPrefix, 0) != 0) continue;
    SimSupport s;
    if (read_prism(scene, sc, &s)) out.push_back(s);
  }
  return out;
}

namespace {

int component_index(const model::Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.components().size(); ++i) {
    if (scene.components()[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// Bad input before any meshing: a model of the supported scene that nothing holds (no face on
// the ground, none pinned or taped to a ground component) cannot stand, named with its components.
void refuse_models_without_ground_contact(const model::Scene& supported,
                                          const sim::PaperType& paper,
                                          const GroundOptions& ground) {
  const FabScene fab = fab::build_fab_scene(supported, paper.grammage_kg_m2.value, ground);
  std::vector<bool> held(fab.models.size(), false);
  for (const FabFace& f : fab.faces) {
    if (f.on_ground && f.model >= 0) held[static_cast<std::size_t>(f.model)] = true;
  }
  auto join = [&](const std::string& a, const std::string& b) {
    const int ca = component_index(supported, a), cb = component_index(supported, b);
    if (ca < 0 || cb < 0) return;
    const int ma = fab.component_model[static_cast<std::size_t>(ca)],
              mb = fab.component_model[static_cast<std::size_t>(cb)];
    if (ma >= 0 && mb < 0) held[static_cast<std::size_t>(ma)] = true;
    if (mb >= 0 && ma < 0) held[static_cast<std::size_t>(mb)] = true;
  };
  for (const model::Pin& p : supported.pins) join(p.a.component, p.b.component);
  for (const model::Tape& t : supported.tapes) join(t.a.component, t.b.component);
  for (std::size_t m = 0; m < fab.models.size(); ++m) {
    if (held[m]) continue;
    throw InputError(
        "model '" + fab.models[m].name + "'",
        "cannot be verified: it has no ground contact (no face rests on the ground, none is pinned "
        "or "
        "taped to a ground component, and no support stands under it), so it is free to fall");
  }
}

// The nodes of the model's parts (global numbers).
std::vector<int> part_nodes(const SimulationResult& sim, const std::vector<int>& parts) {
  std::vector<int> nodes;
  for (int p : parts) {
    const fem::ShellModel::Part& mp = sim.model.part(sim.parts[static_cast<std::size_t>(p)].part);
    for (int n = mp.first_node; n < mp.first_node + mp.node_count; ++n) nodes.push_back(n);
  }
  return nodes;
}

// The face a node of part p lies on (the first triangle that has it).
long face_of_node(const SimulationResult& sim, int p, int node) {
  const SimPart& part = sim.parts[static_cast<std::size_t>(p)];
  const int local = node - sim.model.part(part.part).first_node;
  for (std::size_t t = 0; t < part.mesh.mesh.triangles.size(); ++t) {
    for (int v : part.mesh.mesh.triangles[t]) {
      if (v == local) return part.mesh.triangle_face_id[t];
    }
  }
  return -1;
}

// The largest downward deflection −u_z over the parts: its value, part and node.
struct Sag {
  double value_m = 0.0;
  int part = -1, node = -1;
};
Sag largest_sag(const SimulationResult& sim, const std::vector<int>& parts,
                const std::vector<Vector3d>& u) {
  Sag out;
  for (int p : parts) {
    const fem::ShellModel::Part& mp = sim.model.part(sim.parts[static_cast<std::size_t>(p)].part);
    for (int n = mp.first_node; n < mp.first_node + mp.node_count; ++n) {
      const double sag = -u[static_cast<std::size_t>(n)].z();
      if (sag > out.value_m) out = {sag, p, n};
    }
  }
  return out;
}

// The share of the displacement's squared norm over `nodes` that the best rigid-body motion
// u = a + θ × (x − c) carries (least squares in the six unknowns).
double rigid_share(const fem::ShellModel& model, const std::vector<int>& nodes,
                   const std::vector<Vector3d>& u) {
  Vector3d centre = Vector3d::Zero();
  for (int n : nodes) centre += model.position(n);
  centre /= static_cast<double>(nodes.size());
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  double total = 0.0;
  for (int n : nodes) {
    const Vector3d r = model.position(n) - centre;
    Eigen::Matrix<double, 3, 6> a;
    // θ × r = −[r]× θ
    a << Eigen::Matrix3d::Identity(),
        (Eigen::Matrix3d() << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0).finished();
    normal += a.transpose() * a;
    rhs += a.transpose() * u[static_cast<std::size_t>(n)];
    total += u[static_cast<std::size_t>(n)].squaredNorm();
  }
  if (!(total > 0.0)) return 0.0;
  const Eigen::Matrix<double, 6, 1> x = normal.completeOrthogonalDecomposition().solve(rhs);
  double residual = 0.0;
  for (int n : nodes) {
    const Vector3d r = model.position(n) - centre;
    const Vector3d fit = x.head<3>() + x.tail<3>().cross(r);
    residual += (u[static_cast<std::size_t>(n)] - fit).squaredNorm();
  }
  return std::clamp(1.0 - residual / total, 0.0, 1.0);
}

// Signed distance of q inside the convex hull of `points` (x, y): positive inside, the distance
// to the nearest hull edge; for fewer than three non-collinear points, minus the distance to them.
double hull_margin(std::vector<Vector2d> points, const Vector2d& q) {
  if (points.empty()) return -INFINITY;
  std::sort(points.begin(), points.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {  // Andrew's monotone chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0.0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k > 1 ? k - 1 : k);
  double margin = INFINITY, nearest = INFINITY;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2d a = hull[i], b = hull[(i + 1) % hull.size()], d = b - a;
    const double len = d.norm();
    const double t = len > 0.0 ? std::clamp((q - a).dot(d) / (len * len), 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, (a + t * d - q).norm());
    if (len > 0.0) margin = std::min(margin, cross(a, b, q) / len);
  }
  if (hull.size() < 3) return -nearest;
  return margin >= 0.0 ? margin : -nearest;
}

// Lumped nodal masses of the parts (a third of each triangle's mass to each corner).
void add_masses(const SimulationResult& sim, int p, std::map<int, double>& mass) {
  const SimPart& part = sim.parts[static_cast<std::size_t>(p)];
  const int first = sim.model.part(part.part).first_node;
  const auto& v = part.mesh.mesh.vertices;
  for (const auto& t : part.mesh.mesh.triangles) {
    const auto at = [&](int i) {
      return v[static_cast<std::size_t>(t[static_cast<std::size_t>(i)])];
    };
    const double m =
        0.5 * (at(1) - at(0)).cross(at(2) - at(0)).norm() * sim.material.mass_per_area_kg_m2();
    for (int i = 0; i < 3; ++i) mass[first + t[static_cast<std::size_t>(i)]] += m / 3.0;
  }
}

std::string mm(double metres) { return format_fixed(metres * 1e3, 3) + " mm"; }

}  // namespace

namespace {

// The supports, per model, as the report lists them (the supports' buckling from simulate.cpp).
std::vector<SupportCheck> support_checks(const fab::LoadedScene& loaded,
                                         const SimulationResult& sim) {
  std::vector<SupportCheck> out;
  for (std::size_t k = 0; k < sim.supports.size(); ++k) {
    const SimSupport& s = sim.supports[k];
    const SupportBuckling& b = sim.buckling[k];
    SupportCheck c;
    c.name = s.component;
    const int owner = component_index(loaded.scene, s.attached_to);
    c.model = owner >= 0 ? loaded.fab.component_model[static_cast<std::size_t>(owner)] : -1;
    c.kind = fab::to_string(s.kind);
    c.load_n = b.axial_load_n;
    c.critical_load_n = b.critical_load_n;
    c.buckling_factor = b.factor;
    c.mode = b.mode_kind();
    c.global_share = b.global_share;
    c.status = b.status_text();
    c.shared = b.cached;
    out.push_back(c);
  }
  return out;
}

// The models of the scene (supports left out of their components and names), with their parts.
std::vector<ModelCheck> model_checks(const fab::LoadedScene& loaded, const SimulationResult& sim,
                                     const std::vector<SupportCheck>& supports) {
  std::set<std::string> support_names;
  for (const SupportCheck& s : supports) support_names.insert(s.name);
  std::vector<ModelCheck> out;
  for (std::size_t m = 0; m < loaded.fab.models.size(); ++m) {
    ModelCheck mc;
    for (int ci : loaded.fab.models[m].components) {
      const std::string& name = loaded.scene.components()[static_cast<std::size_t>(ci)].name;
      if (support_names.count(name)) continue;
      mc.name += (mc.name.empty() ? "" : "+") + name;
      for (std::size_t p = 0; p < sim.parts.size(); ++p) {
        if (sim.parts[p].component == name) mc.parts.push_back(static_cast<int>(p));
      }
    }
    for (std::size_t k = 0; k < supports.size(); ++k) {
      if (supports[k].model == static_cast<int>(m)) mc.supports.push_back(static_cast<int>(k));
    }
    out.push_back(mc);
  }
  return out;
}

// The parts of model mc's supports.
std::vector<int> support_parts(const SimulationResult& sim, const ModelCheck& mc) {
  std::vector<int> parts;
  for (std::size_t p = 0; p < sim.parts.size(); ++p) {
    const int k = sim.parts[p].support;
    if (k >= 0 && std::find(mc.supports.begin(), mc.supports.end(), k) != mc.supports.end())
      parts.push_back(static_cast<int>(p));
  }
  return parts;
}

// Whether the nonlinear solution is needed, and why (for the report). `asked`: the models whose
// verdict it could change.
bool needs_nonlinear(const Verification& v, const VerifyOptions& options, std::vector<int>* asked,
                     std::string* why) {
  const double d_m = v.d_m_m, t = v.result.material.thickness_m;
  double worst = 0.0;
  int mechanisms = 0;
  std::string worst_name;
  for (std::size_t m = 0; m < v.models.size(); ++m) {
    const double sag = v.models[m].linear_largest_sag_m;
    // A mechanism is one whatever the nonlinear solution says (a stiffness property).
    if (!v.models[m].mechanism.empty()) {
      ++mechanisms;
      continue;
    }
    if (sag > worst) worst = sag, worst_name = v.models[m].name;
    if (sag > options.nonlinear_share_of_d_m * d_m && sag > t)
      asked->push_back(static_cast<int>(m));
  }
  const std::string largest = "the largest linear sag " +
                              std::string(mechanisms ? "(mechanisms aside) " : "") + "is " +
                              mm(worst) + (worst_name.empty() ? "" : " on '" + worst_name + "'");
  if (options.nonlinear == NonlinearMode::Never) {
    *why = "linear only (--nonlinear never); " + largest;
    return false;
  }
  if (options.nonlinear == NonlinearMode::Always) {
    asked->clear();
    for (std::size_t m = 0; m < v.models.size(); ++m) {
      if (!v.models[m].parts.empty()) asked->push_back(static_cast<int>(m));
    }
    *why = "linear and nonlinear, every model to full load (--nonlinear always); " + largest;
    return !asked->empty();
  }
  if (asked->empty()) {
    *why = "linear only: " + largest + ", within " +
           format_trimmed(options.nonlinear_share_of_d_m, 3) +
           " d_m = " + mm(options.nonlinear_share_of_d_m * d_m) +
           ", where a nonlinear solution changes no verdict";
    return false;
  }
  *why = "linear and nonlinear (co-rotational, docs/fem.md §2): " + largest + ", " +
         format_significant(worst / t, 3) + " times the paper's thickness " + mm(t) + " and over " +
         format_trimmed(options.nonlinear_share_of_d_m, 3) +
         " d_m; linear theory holds for deflections small against the thickness (Timoshenko & "
         "Woinowsky-Krieger, "
         "ch. 13), so the verdicts of the " +
         std::to_string(asked->size()) +
         " model(s) sagging that much use the "
         "nonlinear solution";
  return true;
}

// The supported scene with only the components named and the ground's (the components the
// shell model leaves out), and the pins and tapes among them.
model::Scene sub_scene(const model::Scene& scene, const SimulationResult& sim,
                       const std::set<std::string>& keep) {
  model::Scene out = scene;
  std::vector<model::SceneComponent>& components = out.components();
  std::set<std::string> kept;
  for (std::size_t ci = 0; ci < scene.components().size(); ++ci) {
    const std::string& name = scene.components()[ci].name;
    if (keep.count(name) || !sim.part_of_component(static_cast<int>(ci))) kept.insert(name);
  }
  std::erase_if(components, [&](const model::SceneComponent& c) { return !kept.count(c.name); });
  std::erase_if(out.pins, [&](const model::Pin& p) {
    return !kept.count(p.a.component) || !kept.count(p.b.component);
  });
  std::erase_if(out.tapes, [&](const model::Tape& t) {
    return !kept.count(t.a.component) || !kept.count(t.b.component);
  });
  return out;
}

// The nonlinear solution of model mc alone (its components, its supports, the ground), stopped
// with `stop_early` once it sags more than d_m (on a stable path the sag grows with the load
// factor, so the verdict `sags` is then certain), and bounded in steps and Newton iterations; its
// displacements copied into `merged` (the whole scene's nodes).
void solve_model_nonlinear(Verification& v, const VerifyOptions& options,
                           const SimulateOptions& shell, const sim::PaperType& paper,
                           bool stop_early, ModelCheck& mc, std::vector<Vector3d>& merged) {
  const SimulationResult& sim = v.result;
  std::set<std::string> keep;
  for (int p : mc.parts) keep.insert(sim.parts[static_cast<std::size_t>(p)].component);
  std::vector<SimSupport> supports;
  for (int k : mc.supports) {
    keep.insert(sim.supports[static_cast<std::size_t>(k)].component);
    supports.push_back(sim.supports[static_cast<std::size_t>(k)]);
  }
  SimulateOptions so = shell;
  so.buckling = false;
  so.show_progress = false;
  const SimulationResult alone =
      simulate_scene(sub_scene(v.placement.supported, sim, keep), paper, supports, so);
  std::vector<int> own;
  for (std::size_t p = 0; p < alone.parts.size(); ++p) {
    if (alone.parts[p].support < 0) own.push_back(static_cast<int>(p));
  }
  fem::NonlinearStaticOptions no;
  no.solver.show_progress = options.shell.show_progress;
  if (stop_early) {
    no.max_load_steps = options.nonlinear_max_load_steps;
    no.max_total_newton_iterations = options.nonlinear_max_newton_iterations;
    // The first load step where linear theory puts the model 20 % past d_m: if the nonlinear
    // solution agrees there, one step decides (docs/verify.md).
    if (mc.linear_largest_sag_m > 0.0) {
      no.initial_load_step =
          std::clamp(1.2 * v.d_m_m / mc.linear_largest_sag_m, no.min_load_step, 1.0);
      no.max_load_step = std::max(no.max_load_step, no.initial_load_step);
    }
    no.stop_after_step = [&](double, const std::vector<Vector3d>& u) {
      return largest_sag(alone, own, u).value_m > v.d_m_m;
    };
  }
  const fem::NonlinearStaticResult r = fem::solve_nonlinear_static(alone.model, no);
  mc.nonlinear_solved =
      r.displacements_m.size() == static_cast<std::size_t>(alone.model.node_count());
  mc.nonlinear_status =
      std::string(fem::to_string(r.status)) + (r.reason.empty() ? "" : ": " + r.reason);
  mc.nonlinear_load_factor = r.load_factor;
  mc.nonlinear_stopped = r.stopped;
  mc.nonlinear_load_steps = static_cast<int>(r.steps.size());
  mc.nonlinear_newton_iterations = r.total_newton_iterations;
  mc.nonlinear_dofs = alone.statics.stats.dofs;
  if (!mc.nonlinear_solved) return;
  // The same components meshed the same way: part by part, node for node.
  for (const SimPart& p : alone.parts) {
    const SimPart* full =
        sim.part_of_component(component_index(v.placement.supported, p.component));
    const fem::ShellModel::Part& a = alone.model.part(p.part);
    PAPERCRAFT_ASSERT(full && sim.model.part(full->part).node_count == a.node_count,
                      "the model of '" + p.component + "' alone is meshed as in the scene");
    const int first = sim.model.part(full->part).first_node;
    for (int n = 0; n < a.node_count; ++n) {
      merged[static_cast<std::size_t>(first + n)] =
          r.displacements_m[static_cast<std::size_t>(a.first_node + n)];
    }
  }
}

// The nonlinear solutions of the models asked for, each alone (so a floppy model elsewhere does not
// slow Newton down for all), into the result's nonlinear displacements (the linear ones elsewhere).
void solve_nonlinear(Verification& v, const VerifyOptions& options, const SimulateOptions& shell,
                     const sim::PaperType& paper, const std::vector<int>& asked, bool stop_early) {
  SimulationResult& sim = v.result;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vector3d> merged = sim.statics.displacements_m;
  Progress progress("verify: nonlinear models", asked.size());
  for (std::size_t k = 0; k < asked.size(); ++k) {
    ModelCheck& mc = v.models[static_cast<std::size_t>(asked[k])];
    solve_model_nonlinear(v, options, shell, paper, stop_early, mc, merged);
    progress.update(k + 1);
    v.analysis += std::string(k ? "; '" : ". Nonlinear, each model alone: '") + mc.name +
                  "' to load factor " + format_trimmed(mc.nonlinear_load_factor, 4) + " (" +
                  std::to_string(mc.nonlinear_newton_iterations) + " Newton iterations" +
                  (mc.nonlinear_stopped ? ", stopped: it sags more than d_m there"
                   : mc.nonlinear_load_factor >= 1.0
                       ? ""
                       : "; " + mc.nonlinear_status + "; the linear figures decide") +
                  ")";
  }
  progress.finish();
  sim.nonlinear = {};
  sim.nonlinear.displacements_m = std::move(merged);
  sim.has_nonlinear = true;
  sim.nonlinear_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  v.nonlinear = true;
}

// The sag figures of a model: linear, then nonlinear where it was solved (at full load, or at a
// lower load factor once it already sags more than d_m: a lower bound).
void sag_figures(const Verification& v, ModelCheck& mc, bool use_nonlinear) {
  const SimulationResult& sim = v.result;
  const Sag linear = largest_sag(sim, mc.parts, sim.statics.displacements_m);
  mc.linear_largest_sag_m = linear.value_m;
  Sag chosen = linear;
  if (use_nonlinear && mc.nonlinear_solved) {
    const Sag nl = largest_sag(sim, mc.parts, sim.nonlinear.displacements_m);
    const bool full = mc.nonlinear_load_factor >= 1.0;
    if (full || nl.value_m > v.d_m_m) {
      chosen = nl;
      mc.sag_nonlinear = true;
      mc.lower_bound = !full;
    }
  }
  mc.largest_sag_m = chosen.value_m;
  if (chosen.node >= 0) {
    mc.sag_component = sim.parts[static_cast<std::size_t>(chosen.part)].component;
    mc.sag_face = face_of_node(sim, chosen.part, chosen.node);
    mc.sag_position = sim.model.position(chosen.node);
  }
  mc.samples = 0;
  mc.samples_over_d_m = 0;
  const std::set<int> parts(mc.parts.begin(), mc.parts.end());
  for (const DeformationRow& r : v.rows) {
    bool mine = false;
    for (int p : parts)
      mine = mine || sim.parts[static_cast<std::size_t>(p)].component == r.component;
    if (!mine) continue;
    ++mc.samples;
    const double sag = mc.sag_nonlinear ? r.shell_sag_nonlinear_m : r.shell_sag_m;
    mc.samples_over_d_m += sag > v.d_m_m;
  }
}

// Mechanism: the components of the model whose linear displacement is nearly a rigid-body motion
// (the share passes the bound) and that move more than d_m.
void mechanism_figures(const Verification& v, const VerifyOptions& options, ModelCheck& mc) {
  const SimulationResult& sim = v.result;
  for (int p : mc.parts) {
    const std::vector<int> nodes = part_nodes(sim, {p});
    double largest = 0.0;
    for (int n : nodes)
      largest = std::max(largest, sim.statics.displacements_m[static_cast<std::size_t>(n)].norm());
    if (!(largest > v.d_m_m)) continue;
    const double share = rigid_share(sim.model, nodes, sim.statics.displacements_m);
    mc.moving.push_back({sim.parts[static_cast<std::size_t>(p)].component, share, largest});
    if (share >= options.mechanism_rigid_share)
      mc.mechanism.push_back({sim.parts[static_cast<std::size_t>(p)].component, share, largest});
  }
  std::stable_sort(mc.mechanism.begin(), mc.mechanism.end(),
                   [](const ModelCheck::RigidComponent& a, const ModelCheck::RigidComponent& b) {
                     return a.rigid_share > b.rigid_share;
                   });
}

// Stability (Eqs. 2-3 on the deformed shape): the centre of mass of the model and its supports,
// displaced, against the convex hull of the nodes the ground holds.
void stability_figures(const Verification& v, ModelCheck& mc) {
  const SimulationResult& sim = v.result;
  const bool nonlinear = mc.sag_nonlinear && !mc.lower_bound;
  const std::vector<Vector3d>& u =
      nonlinear ? sim.nonlinear.displacements_m : sim.statics.displacements_m;
  std::vector<int> parts = mc.parts;
  const std::vector<int> extra = support_parts(sim, mc);
  parts.insert(parts.end(), extra.begin(), extra.end());
  std::map<int, double> mass;
  for (int p : parts) add_masses(sim, p, mass);
  double total = 0.0;
  Vector3d centre = Vector3d::Zero();
  for (const auto& [n, m] : mass) {
    centre += m * (sim.model.position(n) + u[static_cast<std::size_t>(n)]);
    total += m;
  }
  mc.centre_of_mass = total > 0.0 ? Vector3d(centre / total) : centre;
  std::vector<Vector2d> held;
  for (int n : part_nodes(sim, parts)) {
    if (sim.model.fixed_dofs()[static_cast<std::size_t>(n)] != 0)
      held.emplace_back(sim.model.position(n).head<2>());
  }
  mc.support_polygon_margin_m = hull_margin(held, mc.centre_of_mass.head<2>());
}

// The verdict: every failure that applies, the most severe first, and its figures in one line.
void decide(const Verification& v, const VerifyOptions& options, ModelCheck& mc) {
  for (int k : mc.supports) {
    const SupportCheck& s = v.supports[static_cast<std::size_t>(k)];
    if (s.buckling_factor < mc.lowest_buckling_factor)
      mc.lowest_buckling_factor = s.buckling_factor, mc.weakest_support = k;
  }
  if (!mc.mechanism.empty()) mc.failures.push_back(Verdict::Mechanism);
  if (mc.support_polygon_margin_m < 0.0) mc.failures.push_back(Verdict::Unstable);
  if (mc.lowest_buckling_factor < options.min_buckling_factor)
    mc.failures.push_back(Verdict::SupportBuckles);
  if (mc.largest_sag_m > v.d_m_m) mc.failures.push_back(Verdict::Sags);
  mc.verdict = mc.failures.empty() ? Verdict::Verified : mc.failures.front();
  const std::string sag = (mc.lower_bound ? "at least " : "") + mm(mc.largest_sag_m) +
                          (mc.sag_nonlinear ? " (nonlinear)" : " (linear)");
  std::ostringstream r;
  switch (mc.verdict) {
    case Verdict::Verified:
      r << "largest sag " << sag << " within d_m = " << mm(v.d_m_m) << ", lowest buckling factor "
        << (std::isfinite(mc.lowest_buckling_factor)
                ? format_significant(mc.lowest_buckling_factor, 4)
                : std::string("none"))
        << ", centre of mass " << mm(mc.support_polygon_margin_m) << " inside the support polygon";
      break;
    case Verdict::Mechanism:
      for (std::size_t k = 0; k < mc.mechanism.size(); ++k) {
        const ModelCheck::RigidComponent& m = mc.mechanism[k];
        r << (k ? "; " : "") << "'" << m.component << "' moves as a rigid body ("
          << format_fixed(100.0 * m.rigid_share, 2) << " % of its displacement, largest "
          << mm(m.displacement_m) << " linear)";
      }
      r << ": what joins " << (mc.mechanism.size() > 1 ? "them" : "it") << " does not hold "
        << (mc.mechanism.size() > 1 ? "them" : "it");
      break;
    case Verdict::Unstable:
      r << "the deformed centre of mass (" << format_fixed(mc.centre_of_mass.x(), 4) << ", "
        << format_fixed(mc.centre_of_mass.y(), 4) << ") m is " << mm(-mc.support_polygon_margin_m)
        << " outside the support polygon";
      break;
    case Verdict::SupportBuckles: {
      const SupportCheck& s = v.supports[static_cast<std::size_t>(mc.weakest_support)];
      r << "support '" << s.name << "' buckles (" << (s.mode.empty() ? "?" : s.mode)
        << " mode): buckling factor " << format_significant(s.buckling_factor, 4) << " (critical "
        << format_significant(s.critical_load_n, 4) << " N, load "
        << format_significant(s.load_n, 4) << " N)";
      break;
    }
    case Verdict::Sags:
      r << "largest sag " << sag << " on '" << mc.sag_component << "' face " << mc.sag_face
        << " at (" << format_fixed(mc.sag_position.x(), 4) << ", "
        << format_fixed(mc.sag_position.y(), 4) << ", " << format_fixed(mc.sag_position.z(), 4)
        << ") m; " << mc.samples_over_d_m << " of " << mc.samples
        << " samples sag more than d_m = " << mm(v.d_m_m);
      break;
  }
  mc.reason = r.str();
}

// Per node, the failure there (Verification::failing).
std::vector<double> failing_nodes(const Verification& v, double min_factor) {
  const SimulationResult& sim = v.result;
  std::vector<double> failing(static_cast<std::size_t>(sim.model.node_count()), 0.0);
  for (const ModelCheck& mc : v.models) {
    for (Verdict f : mc.failures) {
      const double code = static_cast<double>(static_cast<int>(f));
      std::vector<int> nodes;
      if (f == Verdict::Unstable) {
        std::vector<int> parts = mc.parts;
        const std::vector<int> extra = support_parts(sim, mc);
        parts.insert(parts.end(), extra.begin(), extra.end());
        nodes = part_nodes(sim, parts);
      } else if (f == Verdict::Mechanism) {
        for (std::size_t p = 0; p < sim.parts.size(); ++p) {
          for (const ModelCheck::RigidComponent& m : mc.mechanism) {
            if (sim.parts[p].component != m.component) continue;
            const std::vector<int> more = part_nodes(sim, {static_cast<int>(p)});
            nodes.insert(nodes.end(), more.begin(), more.end());
          }
        }
      } else if (f == Verdict::SupportBuckles) {
        for (std::size_t p = 0; p < sim.parts.size(); ++p) {
          const int k = sim.parts[p].support;
          if (k >= 0 && std::find(mc.supports.begin(), mc.supports.end(), k) != mc.supports.end() &&
              v.supports[static_cast<std::size_t>(k)].buckling_factor < min_factor) {
            const std::vector<int> more = part_nodes(sim, {static_cast<int>(p)});
            nodes.insert(nodes.end(), more.begin(), more.end());
          }
        }
      } else if (f == Verdict::Sags) {
        const std::vector<Vector3d>& u =
            mc.sag_nonlinear ? sim.nonlinear.displacements_m : sim.statics.displacements_m;
        for (int n : part_nodes(sim, mc.parts)) {
          if (-u[static_cast<std::size_t>(n)].z() > v.d_m_m) nodes.push_back(n);
        }
      }
      for (int n : nodes) {
        double& at = failing[static_cast<std::size_t>(n)];
        if (at == 0.0) at = code;
      }
    }
  }
  return failing;
}

}  // namespace

namespace {
void check_placement(const fab::LoadedScene& loaded, const fab::SupportProblem& problem,
                     const std::vector<SimSupport>& supports, const VerifyOptions& options,
                     Verification& v);
}  // namespace

Verification run_verification(const fab::LoadedScene& loaded, const fab::SupportOptions& placement,
                              bool place, const VerifyOptions& options) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  Verification v;
  v.placed = place;
  fab::SupportOptions search = placement;
  if (!place) {
    // Only the samples and l_m are needed (no search): no visibility weight.
    search.k_visibility = 0.0;
    search.k_deformation = 1.0;
  }
  const std::unique_ptr<fab::SupportProblem> problem = fab::make_support_problem(loaded, search);
  std::vector<SimSupport> supports;
  if (place) {
    v.placement = fab::place_supports(loaded, *problem, search);
    supports = sim_supports(v.placement.result, v.placement.added);
  } else {
    v.placement.options = search;
    v.placement.result.candidates = problem->candidates();
    v.placement.result.models.resize(loaded.fab.models.size());
    v.placement.supported = loaded.scene;
    supports = supports_in_scene(loaded.scene);
  }
  v.placement_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  check_placement(loaded, *problem, supports, options, v);
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

Verification verify_placement(const fab::LoadedScene& loaded, const fab::SupportProblem& problem,
                              const fab::PlacedSupports& placed, const VerifyOptions& options) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  Verification v;
  v.placed = true;
  v.placement = placed;
  check_placement(loaded, problem, sim_supports(placed.result, placed.added), options, v);
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

namespace {

// The shell model of v.placement as built, its solutions and the verdicts (run_verification).
void check_placement(const fab::LoadedScene& loaded, const fab::SupportProblem& problem,
                     const std::vector<SimSupport>& supports, const VerifyOptions& options,
                     Verification& v) {
  v.d_m_m = v.placement.options.d_m_m;
  // As built (verify.hpp): no coincident edges glued, the as-built buckling variant alone, the
  // nonlinear solution decided below.
  SimulateOptions shell = options.shell;
  shell.glue_component_seams = false;
  shell.buckling_variants = false;
  shell.nonlinear = false;
  try {
    refuse_models_without_ground_contact(v.placement.supported, loaded.paper, shell.ground_options);
    v.result = simulate_scene(v.placement.supported, loaded.paper, supports, shell);
  } catch (const InputError& e) {
    throw e.within(loaded.path.string());
  }
  v.supports = support_checks(loaded, v.result);
  v.models = model_checks(loaded, v.result, v.supports);
  for (ModelCheck& mc : v.models) {
    sag_figures(v, mc, false);
    mechanism_figures(v, options, mc);
  }
  std::vector<int> asked;
  const bool nonlinear = needs_nonlinear(v, options, &asked, &v.analysis);
  if (nonlinear) {
    try {
      solve_nonlinear(v, options, shell, loaded.paper, asked,
                      options.nonlinear == NonlinearMode::Auto);
    } catch (const InputError& e) {
      throw e.within(loaded.path.string());
    }
  }
  v.rows = compare_deformation(v.result, loaded.fab, problem, v.placement.result);
  std::set<std::string> support_names;
  for (const SupportCheck& s : v.supports) support_names.insert(s.name);
  std::erase_if(v.rows,
                [&](const DeformationRow& r) { return support_names.count(r.component) > 0; });
  v.samples_over_d_m = 0;
  for (std::size_t m = 0; m < v.models.size(); ++m) {
    ModelCheck& mc = v.models[m];
    sag_figures(
        v, mc,
        nonlinear && std::find(asked.begin(), asked.end(), static_cast<int>(m)) != asked.end());
    stability_figures(v, mc);
    decide(v, options, mc);
    v.samples_over_d_m += mc.samples_over_d_m;
  }
  v.failing = failing_nodes(v, options.min_buckling_factor);
}

}  // namespace

namespace {

fab::Json vec(const Vector3d& p) { return fab::Json::array({p.x(), p.y(), p.z()}); }
fab::Json finite_or_null(double x) { return std::isfinite(x) ? fab::Json(x) : fab::Json(nullptr); }

fab::Json model_json(const Verification& v, const ModelCheck& mc) {
  fab::Json failures = fab::Json::array();
  for (Verdict f : mc.failures) failures.push_back(to_string(f));
  fab::Json supports = fab::Json::array();
  for (int k : mc.supports) supports.push_back(v.supports[static_cast<std::size_t>(k)].name);
  fab::Json mechanism = fab::Json::array();
  for (const ModelCheck::RigidComponent& m : mc.mechanism) {
    mechanism.push_back({{"component", m.component},
                         {"rigid_share", m.rigid_share},
                         {"largest_displacement_m", m.displacement_m}});
  }
  fab::Json moving = fab::Json::array();
  for (const ModelCheck::RigidComponent& m : mc.moving) {
    moving.push_back({{"component", m.component},
                      {"rigid_share", m.rigid_share},
                      {"largest_displacement_m", m.displacement_m}});
  }
  return {{"name", mc.name},
          {"verdict", to_string(mc.verdict)},
          {"reason", mc.reason},
          {"failures", failures},
          {"largest_sag_m", mc.largest_sag_m},
          {"largest_sag_is_nonlinear", mc.sag_nonlinear},
          {"largest_sag_is_lower_bound", mc.lower_bound},
          {"linear_largest_sag_m", mc.linear_largest_sag_m},
          {"largest_sag_at",
           {{"component", mc.sag_component},
            {"face_id", mc.sag_face},
            {"position_m", vec(mc.sag_position)}}},
          {"samples", mc.samples},
          {"samples_over_d_m", mc.samples_over_d_m},
          {"supports", supports},
          {"lowest_buckling_factor", finite_or_null(mc.lowest_buckling_factor)},
          {"weakest_support",
           mc.weakest_support >= 0
               ? fab::Json(v.supports[static_cast<std::size_t>(mc.weakest_support)].name)
               : fab::Json(nullptr)},
          {"centre_of_mass_m", vec(mc.centre_of_mass)},
          {"support_polygon_margin_m", finite_or_null(mc.support_polygon_margin_m)},
          {"mechanism", mechanism},
          {"components_moving_over_d_m", moving},
          {"material_model", v.result.material.orthotropic() ? "orthotropic" : "isotropic"}};
}

}  // namespace

fab::Json verification_json(const fab::LoadedScene& loaded, const Verification& v,
                            const VerifyOptions& options) {
  const SimulationResult& sim = v.result;
  fab::Json models = fab::Json::array();
  for (const ModelCheck& mc : v.models) models.push_back(model_json(v, mc));
  fab::Json supports = fab::Json::array();
  for (const SupportCheck& s : v.supports) {
    supports.push_back(
        {{"name", s.name},
         {"model", s.model >= 0 ? fab::Json(v.models[static_cast<std::size_t>(s.model)].name)
                                : fab::Json(nullptr)},
         {"kind", s.kind},
         {"load_n", s.load_n},
         {"critical_load_n", finite_or_null(s.critical_load_n)},
         {"buckling_factor", finite_or_null(s.buckling_factor)},
         {"mode", s.mode.empty() ? fab::Json(nullptr) : fab::Json(s.mode)},
         {"mode_global_share", finite_or_null(s.global_share)},
         {"status", s.status},
         {"buckling_shared_with_earlier_support", s.shared}});
  }
  fab::Json analysis = {{"linear", true}, {"nonlinear", v.nonlinear}, {"why", v.analysis}};
  if (v.nonlinear) {
    analysis["nonlinear_status"] = fem::to_string(sim.nonlinear.status);
    analysis["nonlinear_load_factor"] = sim.nonlinear.load_factor;
    analysis["nonlinear_stopped_early"] = sim.nonlinear.stopped;
    analysis["nonlinear_load_steps"] = sim.nonlinear.steps.size();
  }
  return {{"format", "papercraft3d-verification"},
          {"version", 1},
          {"scene", loaded.scene.name},
          {"all_verified", v.all_verified()},
          {"samples_over_d_m", v.samples_over_d_m},
          {"d_m_m", v.d_m_m},
          {"paper",
           {{"name", loaded.paper.name},
            {"young_modulus_pa", sim.material.young_modulus_pa},
            {"poisson_ratio", sim.material.poisson_ratio},
            {"thickness_m", sim.material.thickness_m},
            {"sources", sim.material_source},
            {"material_model", sim.material_model},
            {"young_modulus_cd_pa",
             sim.material.orthotropic() ? fab::Json(sim.material.young_modulus_2_pa) : fab::Json(nullptr)},
            {"shear_modulus_pa",
             sim.material.orthotropic() ? fab::Json(sim.material.shear_modulus()) : fab::Json(nullptr)},
            {"grain",
             {{"faces_md_from_layout", sim.grain_from_layout_faces},
              {"faces_md_by_default", sim.grain_default_faces},
              {"default", to_string(options.shell.grain_default)}}}}},
          {"options",
           {{"supports_placed", v.placed},
            {"mesh_size_m", options.shell.mesh_size_m},
            {"ground", to_string(options.shell.ground)},
            {"nonlinear", to_string(options.nonlinear)},
            {"min_buckling_factor", options.min_buckling_factor},
            {"mechanism_rigid_share", options.mechanism_rigid_share},
            {"gravity_m_s2", sim::standard_gravity_m_s2}}},
          {"analysis", analysis},
          {"mesh",
           {{"parts", sim.parts.size()},
            {"nodes", sim.model.node_count()},
            {"dofs", sim.statics.stats.dofs},
            {"pin_tied_nodes", sim.pin_ties},
            {"tape_tied_nodes", sim.tape_ties},
            {"seam_tied_nodes", sim.seam_ties},
            {"fixed_nodes", sim.fixed_nodes},
            {"relative_residual", sim.statics.stats.relative_residual}}},
          {"models", models},
          {"supports", supports}};
}

std::string verification_markdown(const fab::LoadedScene& loaded, const Verification& v) {
  std::ostringstream md;
  std::size_t verified = 0;
  for (const ModelCheck& mc : v.models) verified += mc.verdict == Verdict::Verified;
  md << "# Verification of '" << loaded.scene.name << "' as built\n\n"
     << verified << " of " << v.models.size() << " models verified; " << v.samples_over_d_m
     << " samples sag more than d_m = " << mm(v.d_m_m) << ". Supports "
     << (v.placed ? "placed by the paper's search (§6.1)" : "as the scene holds them") << ", "
     << v.supports.size() << " in all.\n\n"
     << "Analysis: " << v.analysis << ".\n\n"
     << "Paper: " << v.result.material_model
     << (v.result.material.orthotropic()
             ? "; MD of " + std::to_string(v.result.grain_from_layout_faces) +
                   " faces from the layout, " + std::to_string(v.result.grain_default_faces) +
                   " by the default"
             : std::string())
     << ".\n\n"
     << "## Models\n\n| model | verdict | largest sag | samples over d_m | lowest buckling factor "
        "| why |\n"
     << "|---|---|---|---|---|---|\n";
  for (const ModelCheck& mc : v.models) {
    md << "| " << mc.name << " | " << to_string(mc.verdict) << " | " << (mc.lower_bound ? "≥ " : "")
       << mm(mc.largest_sag_m) << (mc.sag_nonlinear ? " (nonlinear)" : "") << " | "
       << mc.samples_over_d_m << " of " << mc.samples << " | "
       << (std::isfinite(mc.lowest_buckling_factor)
               ? format_significant(mc.lowest_buckling_factor, 4)
               : std::string("-"))
       << " | " << mc.reason << " |\n";
  }
  md << "\n## Supports\n\n| support | model | kind | load (N) | critical load (N) | buckling "
        "factor | mode | status |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const SupportCheck& s : v.supports) {
    md << "| " << (s.name.empty() ? std::string("(tab)") : s.name) << " | "
       << (s.model >= 0 ? v.models[static_cast<std::size_t>(s.model)].name : std::string("-"))
       << " | " << s.kind << " | " << format_significant(s.load_n, 4) << " | "
       << (std::isfinite(s.critical_load_n) ? format_significant(s.critical_load_n, 4)
                                            : std::string("-"))
       << " | "
       << (std::isfinite(s.buckling_factor) ? format_significant(s.buckling_factor, 4)
                                            : std::string("-"))
       << " | " << (s.mode.empty() ? std::string("-") : s.mode) << " | " << s.status << " |\n";
  }
  return md.str();
}

}  // namespace papercraft::check
