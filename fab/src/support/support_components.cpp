#include "papercraft/fab/support/support_components.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "geometry/flat_geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"

namespace papercraft::fab {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using model::Operation;
using model::PointSpec;
constexpr double kPi = std::numbers::pi;

// The fold angle (kernel convention, + valley) that turns a flap hinged on an edge so that it lies
// in the plane with normal `plane`: the flap starts along `start` (unit, perpendicular to the
// edge, pointing out of the fixed face), the fixed face's front normal is `front`; of the two
// solutions the one turning towards the back (the tube's outside) is taken.
double flap_angle(const Vector3d& start, const Vector3d& front, const Vector3d& plane) {
  // After a turn ρ the flap runs along cos ρ start + sin ρ front; that must be ⟂ plane.
  double rho = std::atan2(-start.dot(plane), front.dot(plane));
  if (std::sin(rho) > 1e-12) rho -= kPi;
  if (rho < -kPi) rho += 2 * kPi;
  return rho;
}

model::Fold fold_at(double u, double v, double angle_rad, double side_u, double side_v) {
  model::Fold f;
  f.edge = model::EdgeSelector::near_material(u, v);
  f.angle_deg = angle_rad * 180.0 / kPi;
  f.moving_side = model::FaceSelector::containing_material(side_u, side_v);
  return f;
}

model::Extend extend_at(double u, double v, Vector2d p0, Vector2d p1) {
  model::Extend e;
  e.edge = model::EdgeSelector::near_material(u, v);
  e.p0 = PointSpec::material(p0.x(), p0.y());
  e.p1 = PointSpec::material(p1.x(), p1.y());
  return e;
}

// A rigid motion as a kernel transform: p -> R (p - pivot) + target.
model::Transform motion(const Eigen::Matrix3d& R, const Vector3d& pivot, const Vector3d& target) {
  const Eigen::AngleAxisd aa(R);
  model::Transform t;
  t.angle_deg = aa.angle() * 180.0 / kPi;
  t.axis = t.angle_deg == 0.0 ? Vector3d::UnitZ() : aa.axis();
  t.pivot = pivot;
  t.translation = target - pivot;
  return t;
}

// The material point of face `fi` (FabScene index) at a physical world point.
Vector2d material_at(const model::Scene& scene, const FabScene& fab, int fi, const Vector3d& world_physical) {
  const FabFace& f = fab.faces[static_cast<std::size_t>(fi)];
  const model::Component& c = scene.components()[static_cast<std::size_t>(f.component)].component;
  return c.face_frame(f.face).to_material(world_physical / fab.physical_scale);
}

// The ground component face under a physical point, as (component, material point), if any.
bool ground_under(const model::Scene& scene, const FabScene& fab, const Vector3d& foot, int* face_index) {
  for (std::size_t fi = 0; fi < fab.faces.size(); ++fi) {
    const FabFace& f = fab.faces[fi];
    if (!fab.ground_component[static_cast<std::size_t>(f.component)]) continue;
    bool inside = true;
    for (std::size_t k = 0; k < f.polygon.size() && inside; ++k) {
      const Vector3d a = f.polygon[k], b = f.polygon[(k + 1) % f.polygon.size()];
      const double side = (b - a).x() * (foot - a).y() - (b - a).y() * (foot - a).x();
      inside = f.normal.z() > 0 ? side >= -1e-9 : side <= 1e-9;
    }
    if (inside) {
      *face_index = static_cast<int>(fi);
      return true;
    }
  }
  (void)scene;
  return false;
}

// A glue tab at one end of a prism support (support_components.hpp): on which panel, its outline
// on the sheet (hinge corners first), where it lands in the world (model units) and how it is
// turned.
struct EndTab {
  int panel = 0;
  Vector2d out = Vector2d::Zero(), mid = Vector2d::Zero(), centre = Vector2d::Zero();
  std::array<Vector2d, 4> material{};
  std::array<Vector3d, 4> world{};
  std::array<Vector3d, 2> hinge{};
  Vector3d along = Vector3d::Zero();
  double turn = 0.0, depth = 0.0;
};

// Where a tab lands on a component: the face under most of it, the glued area (in the face's
// plane, model units²) and its centroid; `whole` if the tab lies wholly on that face.
struct Landing {
  model::FaceId face;
  double area = 0.0;
  Vector3d centre = Vector3d::Zero();
  bool whole = false;
};

using detail::clip_convex;
using detail::signed_area;

// The face of `onto` a tab (world corners, model units) lies on: of the faces in the plane of
// `named` (same front, within 1e-9), the one the tab covers most, seen along the plane's normal
// (the tab lies a paper thickness off it). The named face if the tab covers none.
Landing landing(const model::Component& onto, model::FaceId named, const std::array<Vector3d, 4>& tab) {
  const Vector3d n = onto.face_normal(named);
  const Vector3d origin = onto.position(onto.face(named).vertices.front());
  const Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  auto flat = [&](const Vector3d& p) { return Vector2d((p - origin).dot(e1), (p - origin).dot(e2)); };
  std::vector<Vector2d> tab_flat;
  for (const Vector3d& p : tab) tab_flat.push_back(flat(p));
  if (signed_area(tab_flat) < 0.0) std::reverse(tab_flat.begin(), tab_flat.end());
  const double tab_area = signed_area(tab_flat);
  Landing best;
  best.face = named;
  Vector3d tab_centre = Vector3d::Zero();
  for (const Vector3d& p : tab) tab_centre += 0.25 * p;
  best.centre = tab_centre - (tab_centre - origin).dot(n) * n;
  for (model::FaceId f : onto.live_faces()) {
    const model::Face& face = onto.face(f);
    if (onto.face_normal(f).dot(n) < 1.0 - 1e-9) continue;
    bool in_plane = true;
    std::vector<Vector2d> poly;
    for (model::VertexId v : face.vertices) {
      in_plane = in_plane && std::abs((onto.position(v) - origin).dot(n)) <= 1e-9;
      poly.push_back(flat(onto.position(v)));
    }
    if (!in_plane) continue;
    if (signed_area(poly) < 0.0) std::reverse(poly.begin(), poly.end());
    const std::vector<Vector2d> common = clip_convex(tab_flat, poly);
    const double area = common.size() < 3 ? 0.0 : signed_area(common);
    if (!(area > best.area)) continue;
    Vector2d c = Vector2d::Zero();
    for (std::size_t i = 0; i < common.size(); ++i) {
      const Vector2d& a = common[i];
      const Vector2d& b = common[(i + 1) % common.size()];
      c += (a.x() * b.y() - a.y() * b.x()) * (a + b);
    }
    c /= 6.0 * area;
    best.face = f;
    best.area = area;
    best.centre = origin + c.x() * e1 + c.y() * e2;
    best.whole = area >= (1.0 - 1e-9) * tab_area;
  }
  return best;
}

// §5.1: a tab support, the face's lower boundary edge extended down to the ground and ending in
// a tab turned onto it.
void add_tab_support(model::Scene& scene, const FabScene& fab, const Candidate& c, const FabFace& face,
                     const std::string& owner) {
  const double s = fab.physical_scale;
  const model::Component& comp = scene.component(owner).component;
  const model::Face& data = comp.face(face.face);
  const model::EdgeId edge = data.edges.at(static_cast<std::size_t>(c.edge_slot));
  const Vector3d a = fab.faces[static_cast<std::size_t>(c.face)].polygon[static_cast<std::size_t>(c.edge_slot)];
  const Vector3d b = fab.faces[static_cast<std::size_t>(c.face)].polygon[(static_cast<std::size_t>(c.edge_slot) + 1) % data.vertices.size()];
  const Vector3d down = (c.bottom - c.top).normalized();
  const double reach_a = (a.z() - fab.ground_height_m) / -down.z();
  const double reach_b = (b.z() - fab.ground_height_m) / -down.z();
  const double tab = (c.footprint_area_m2 / c.side_m);
  model::Extend wall;
  wall.edge = model::EdgeSelector::by_id(edge);
  wall.p0 = PointSpec::world((a + reach_a * down) / s);
  wall.p1 = PointSpec::world((b + reach_b * down) / s);
  scene.apply(owner, wall);
  model::Extend flap;
  const Vector3d foot_mid = 0.5 * (a + reach_a * down + b + reach_b * down);
  flap.edge = model::EdgeSelector::near(foot_mid / s);
  flap.p0 = PointSpec::world((a + (reach_a + tab) * down) / s);
  flap.p1 = PointSpec::world((b + (reach_b + tab) * down) / s);
  scene.apply(owner, flap);
  const Vector3d out_dir = Vector3d(face.normal.x(), face.normal.y(), 0.0).normalized();
  // Turn the flap to lie on the ground, towards the face's front.
  double rho = std::atan2(-down.z(), face.normal.z());
  if (std::cos(rho) * down.dot(out_dir) + std::sin(rho) * face.normal.dot(out_dir) < 0.0) rho -= kPi;
  if (rho < -kPi) rho += 2 * kPi;
  model::Fold turn;
  turn.edge = model::EdgeSelector::near(foot_mid / s);
  turn.angle_deg = rho * 180.0 / kPi;
  turn.moving_side = model::FaceSelector::containing((foot_mid + 0.5 * tab * down) / s);
  scene.apply(owner, turn);
}

// The geometry of a prism support (support_components.hpp): a triangular tube folded from a
// sheet of three panels, with glue tabs at both ends. The tube's ends lie in the glued face's
// plane and in the ground's (or the end strip's), so each panel is a trapezoid: its two long
// edges run from one plane to the other. Lengths in model units.
struct Prism {
  double side = 0.0, tab = 0.0;
  Vector3d d, top_plane, bottom_plane, u, n;
  Eigen::Matrix3d R;  // component x, y, z -> world u, d, n
  Vector3d top, bottom;
  double gap = 0.0;   // the tabs' offset from what they are glued to: one paper thickness
  double h = 0.0;     // the section's inradius
  double ground = 0.0;  // the ground's height
  double scale = 0.0;   // FabScene::physical_scale
  std::array<Vector3d, 3> offset;  // the tube's edges A, B, C around its axis
  std::array<double, 3> t_top{}, t_bottom{};  // their axial positions at the end planes
  static constexpr std::array<std::size_t, 4> edge_of_u{0, 1, 2, 0};

  Prism(const Candidate& c, const FabScene& fab, double paper_thickness_m);
  Vector2d corner_top(int k) const { return Vector2d(k * side, t_top[edge_of_u[static_cast<std::size_t>(k)]]); }
  Vector2d corner_bottom(int k) const { return Vector2d(k * side, t_bottom[edge_of_u[static_cast<std::size_t>(k)]]); }
  EndTab make_tab(bool at_top, int k, double depth) const;
  bool clear_on_sheet(const EndTab& t, const EndTab& other) const;
  std::pair<EndTab, Landing> best_tab(bool at_top, double depth, const model::Component& onto, model::FaceId named,
                                      const EndTab& other) const;
};

Prism::Prism(const Candidate& c, const FabScene& fab, double paper_thickness_m) {
  const double s = fab.physical_scale;
  scale = s;
  side = c.side_m / s;
  tab = std::max(side, 0.01 / s);
  d = (c.bottom - c.top).normalized();
  top_plane = c.attach_normal;
  bottom_plane = c.kind == Candidate::Kind::Curvature ? Vector3d(-fab.faces[static_cast<std::size_t>(c.face_end)].normal)
                                                      : Vector3d::UnitZ();
  // Panel 0's edge direction: horizontal and in the glued face's plane where possible.
  u = top_plane.cross(Vector3d::UnitZ());
  if (u.norm() < 1e-6) u = d.cross(Vector3d::UnitX()).norm() > 1e-6 ? Vector3d(d.cross(Vector3d::UnitX())) : Vector3d::UnitY();
  u = (u - u.dot(d) * d).normalized();
  // The tube lies on panel 0's front (n); its tabs turn out of panel 0's back, so panel 0 is
  // the one facing away from the glued face: then the foot tab points away from the model.
  if (u.cross(d).dot(top_plane) > 1e-9) u = -u;
  n = u.cross(d);
  R << u, d, n;
  // The tube's three edges around its axis (the section's centroid): A at material u = 0 and
  // 3 side, B at side, C at 2 side; their axial positions where they meet the end planes.
  top = c.top / s;
  bottom = c.bottom / s;
  // The tabs lie a paper thickness off the surfaces they are glued to (as pins keep glued
  // sheets apart), on the support's side.
  gap = paper_thickness_m / s;
  ground = fab.ground_height_m / s;
  const Vector3d bottom_side = (top - bottom).dot(bottom_plane) >= 0.0 ? bottom_plane : Vector3d(-bottom_plane);
  h = side * std::sqrt(3.0) / 6.0;
  offset = {Vector3d(-0.5 * side * u - h * n), Vector3d(0.5 * side * u - h * n), Vector3d(2.0 * h * n)};
  for (std::size_t k = 0; k < 3; ++k) {
    t_top[k] = (gap - offset[k].dot(top_plane)) / d.dot(top_plane);
    t_bottom[k] = (bottom + gap * bottom_side - top - offset[k]).dot(bottom_plane) / d.dot(bottom_plane);
  }
}

// A glue tab on one end of panel k (0, 1 or 2), turned onto the end plane. Panel 0's end
// edges are square to the axis where its edge direction u lies in the end plane (the usual
// case): its tab is a rectangle `depth` deep, square to the edge, outwards. Panels 1 and 2
// have end edges that slant where the end plane is tilted; their tabs' sides run along the
// panel's (the sheet's y), so a tab stays over its own panel's width on the sheet and
// clear of the next panel: a parallelogram, `depth` along the axis (the same glue area).
// The panel's world frame: along u_k from edge k to edge k + 1, the axis d, its front
// n_k = u_k × d facing the tube's inside.
EndTab Prism::make_tab(bool at_top, int k, double depth) const {
  EndTab t;
  t.panel = k;
  const auto e0 = edge_of_u[static_cast<std::size_t>(k)], e1 = edge_of_u[static_cast<std::size_t>(k + 1)];
  const Vector2d c0 = at_top ? corner_top(k) : corner_bottom(k), c1 = at_top ? corner_top(k + 1) : corner_bottom(k + 1);
  const Vector2d along_edge = (c1 - c0).normalized();
  const Vector2d square = at_top ? Vector2d(along_edge.y(), -along_edge.x()) : Vector2d(-along_edge.y(), along_edge.x());
  t.out = k == 0 ? square : Vector2d(0.0, at_top ? -1.0 : 1.0);
  const Vector3d u_k = (offset[e1] - offset[e0]).normalized(), n_k = u_k.cross(d);
  const Vector3d start = square.x() * u_k + square.y() * d;
  t.turn = flap_angle(start, n_k, at_top ? top_plane : bottom_plane);
  const std::array<double, 3>& at = at_top ? t_top : t_bottom;
  t.hinge = {top + offset[e0] + at[e0] * d, top + offset[e1] + at[e1] * d};
  // The world image of `out` once turned: its part along the hinge stays, its part square
  // to it turns with the tab.
  t.along = t.out.dot(along_edge) * (t.hinge[1] - t.hinge[0]).normalized() +
            t.out.dot(square) * (std::cos(t.turn) * start + std::sin(t.turn) * n_k);
  if (at_top) {
    // The top tab lies on the face; on a steep face low down it may point at the ground,
    // so it is shortened to end 0.5 mm above it (not below 3 mm: then it is as it is).
    const double lowest = std::min(t.hinge[0].z(), t.hinge[1].z());
    if (t.along.z() < -1e-9) {
      const double room = (lowest - ground - gap - 0.0005 / scale) / -t.along.z();
      depth = std::clamp(room, std::min(depth, 0.003 / scale), depth);
    }
  }
  t.depth = depth;
  t.mid = 0.5 * (c0 + c1);
  t.centre = t.mid + 0.5 * depth * t.out;
  t.material = {c0, c1, c1 + depth * t.out, c0 + depth * t.out};
  t.world = {t.hinge[0], t.hinge[1], t.hinge[1] + depth * t.along, t.hinge[0] + depth * t.along};
  return t;
}

// The overlap of two polygons on the sheet (either orientation).
double flat_overlap(std::array<Vector2d, 4> a, std::vector<Vector2d> b) {
  std::vector<Vector2d> p(a.begin(), a.end());
  if (signed_area(p) < 0.0) std::reverse(p.begin(), p.end());
  if (signed_area(b) < 0.0) std::reverse(b.begin(), b.end());
  const std::vector<Vector2d> common = clip_convex(p, b);
  return common.size() < 3 ? 0.0 : signed_area(common);
}

// Whether a tab stays clear of the other panels and of the other end's tab on the sheet.
bool Prism::clear_on_sheet(const EndTab& t, const EndTab& other) const {
  const double tiny = 1e-9 * side * side;
  for (int j = 0; j < 3; ++j) {
    if (j == t.panel) continue;
    if (flat_overlap(t.material, {corner_top(j), corner_top(j + 1), corner_bottom(j + 1), corner_bottom(j)}) > tiny) return false;
  }
  return flat_overlap(t.material, {other.material.begin(), other.material.end()}) <= tiny;
}

// Each glued tab goes on the panel whose tab lands most on the face it is glued to (ties:
// the lowest panel, so panel 0 wherever its tab lies wholly on the face): on a narrow
// face (a bend's strip, a few millimetres wide at a small scale) panel 0's tab may lie
// beside it, off the paper it is pinned to. Panels 1 and 2 only where their tab stays clear
// of the other panels and tab on the sheet (their end edges slant where the end plane is
// tilted, and a tab square to a steep edge swings over the next panel). The foot tab on
// the ground stays on panel 0.
std::pair<EndTab, Landing> Prism::best_tab(bool at_top, double depth, const model::Component& onto, model::FaceId named,
                                           const EndTab& other) const {
  std::pair<EndTab, Landing> best{make_tab(at_top, 0, depth), {}};
  best.second = landing(onto, named, best.first.world);
  for (int k = 1; k < 3; ++k) {
    EndTab t = make_tab(at_top, k, depth);
    if (!clear_on_sheet(t, other)) continue;
    Landing l = landing(onto, named, t.world);
    if (l.area > best.second.area + 1e-9 * depth * side) best = {std::move(t), std::move(l)};
  }
  return best;
}

// The operations that make the prism's sheet: three panels, the end tabs, the two valley folds
// of 120° that close the panels into an equilateral tube, the tabs turned onto the end planes and
// the motion onto the candidate's axis.
std::vector<Operation> prism_operations(const Prism& p, const EndTab& top_tab, const EndTab& bottom_tab) {
  std::vector<Operation> log;
  model::CreateSheet sheet;
  sheet.shape = model::CreateSheet::Shape::Outline;
  sheet.outline = {p.corner_top(0), p.corner_top(1), p.corner_bottom(1), p.corner_bottom(0)};
  log.push_back(sheet);
  for (int k = 1; k <= 2; ++k) {
    // The next panel on the previous one's far edge.
    const Vector2d mid = 0.5 * (p.corner_top(k) + p.corner_bottom(k));
    model::Extend panel;
    panel.edge = model::EdgeSelector::near_material(mid.x(), mid.y());
    panel.p0 = PointSpec::material(p.corner_top(k + 1).x(), p.corner_top(k + 1).y());
    panel.p1 = PointSpec::material(p.corner_bottom(k + 1).x(), p.corner_bottom(k + 1).y());
    log.push_back(panel);
  }
  for (const EndTab* t : {&top_tab, &bottom_tab}) log.push_back(extend_at(t->mid.x(), t->mid.y(), t->material[3], t->material[2]));
  // Two valley folds of 120° close the three panels into an equilateral tube.
  for (int k = 1; k <= 2; ++k) {
    const Vector2d hinge = 0.5 * (p.corner_top(k) + p.corner_bottom(k));
    const Vector2d next = 0.25 * (p.corner_top(k) + p.corner_bottom(k) + p.corner_top(k + 1) + p.corner_bottom(k + 1));
    log.push_back(fold_at(hinge.x(), hinge.y(), 2 * kPi / 3, next.x(), next.y()));
  }
  // The tabs turn onto the end planes.
  for (const EndTab* t : {&top_tab, &bottom_tab}) log.push_back(fold_at(t->mid.x(), t->mid.y(), t->turn, t->centre.x(), t->centre.y()));
  // Material (0.5 side, 0) and the section's centroid at t = 0 lie on the axis through `top`.
  const Vector3d centroid(0.5 * p.side, 0.0, p.h);
  log.push_back(motion(p.R, centroid, p.top));
  return log;
}

// The seam: panel 2's free edge (material u = 3 side) meets panel 0's (u = 0) along the
// tube's edge A. A tape joins them (§4.2 tape; guides turn it into a strip and a glue flap,
// the assembly order closes the tube with it, simulate glues it like any tape).
void tape_seam(model::Scene& scene, const std::string& name, const Prism& p) {
  const model::Component& made = scene.component(name).component;
  const double mid_t = 0.5 * (p.t_top[0] + p.t_bottom[0]);
  model::Tape seam;
  seam.a = {name, model::EdgeSelector::near_material(3 * p.side, mid_t)};
  seam.b = {name, model::EdgeSelector::near_material(0.0, mid_t)};
  const model::EdgeId ea = model::resolve(made, seam.a.edge), eb = model::resolve(made, seam.b.edge);
  const model::Edge& xa = made.edge(ea);
  const model::Edge& xb = made.edge(eb);
  const model::FaceId fa = xa.faces[0], fb = xb.faces[0];
  // The kernel's convention across the tape: + when a's face lies on b's front side.
  const Vector3d nb = made.face_normal(fb);
  const double angle = std::acos(std::clamp(nb.dot(made.face_normal(fa)), -1.0, 1.0));
  seam.angle_deg = ((made.face_centroid(fa) - made.face_centroid(fb)).dot(nb) >= 0.0 ? angle : -angle) * 180.0 / kPi;
  seam.reversed = (made.position(xa.vertices[1]) - made.position(xa.vertices[0]))
                      .dot(made.position(xb.vertices[1]) - made.position(xb.vertices[0])) > 0.0;
  scene.tape(seam, false);
}

// Glued: a prism's top tab on the model's face, its foot tab on the ground component under it
// (or the end strip it braces); each pin names the face its tab lands on and the point where the
// glue is (see landing()).
class PrismPins {
 public:
  PrismPins(model::Scene& scene, const std::string& name, const Prism& p)
      : scene_(scene), name_(name), made_(scene.component(name).component), p_(p) {}

  // A tab pinned where it lands on `onto`'s face: both points at the glue's centre (the tab's
  // centre where it lies wholly on the face).
  void pin_tab(const EndTab& t, const Landing& l, const std::string& onto_name, const model::Component& onto) {
    model::Pin pin;
    const model::FaceSelector tab_face = model::FaceSelector::containing_material(t.centre.x(), t.centre.y());
    const model::FaceFrame tab_frame = made_.face_frame(model::resolve(made_, tab_face));
    pin.a = {name_, tab_face, l.whole ? t.centre : Vector2d(tab_frame.to_material(l.centre))};
    pin.b = {onto_name, model::FaceSelector::by_id(l.face), onto.face_frame(l.face).to_material(l.whole ? tab_world(t.centre) : l.centre)};
    pin.gap_m = p_.gap;
    set_sides(pin, tab_normal(t.centre), onto.face_normal(l.face), scene_.anchor_point(pin.b));
    scene_.pin(pin, false);
  }

  // The foot tab pinned to the ground component under it, if any; its name, or "".
  std::string pin_foot(const FabScene& fab, const EndTab& bottom_tab) {
    model::Pin bottom_pin;
    bottom_pin.a = {name_, model::FaceSelector::containing_material(bottom_tab.centre.x(), bottom_tab.centre.y()),
                    bottom_tab.centre};
    bottom_pin.gap_m = p_.gap;
    const Vector3d foot = fab.physical_scale * tab_world(bottom_tab.centre);
    int under = -1;
    if (!ground_under(scene_, fab, foot, &under)) return "";
    const FabFace& g = fab.faces[static_cast<std::size_t>(under)];
    const std::string stands_on = scene_.components()[static_cast<std::size_t>(g.component)].name;
    bottom_pin.b = {stands_on, model::FaceSelector::by_id(g.face), material_at(scene_, fab, under, foot)};
    set_sides(bottom_pin, tab_normal(bottom_tab.centre), g.normal, scene_.anchor_point(bottom_pin.b));
    scene_.pin(bottom_pin, false);
    return stands_on;
  }

 private:
  Vector3d tab_world(const Vector2d& at) const {
    return made_.face_frame(model::resolve(made_, model::FaceSelector::containing_material(at.x(), at.y()))).to_world(at);
  }
  Vector3d tab_normal(const Vector2d& at) const {
    return made_.face_frame(model::resolve(made_, model::FaceSelector::containing_material(at.x(), at.y()))).normal;
  }
  // Which sides touch (Pin::flip, Pin::front_down), from where the tube lies and how the tab
  // faces, so later steps (guides, §6.2) glue the right sides.
  void set_sides(model::Pin& pin, const Vector3d& tab_normal, const Vector3d& b_normal, const Vector3d& b_point) const {
    const Vector3d tube_middle = 0.5 * (p_.top + p_.bottom);
    const double side_of_b = (tube_middle - b_point).dot(b_normal) >= 0.0 ? 1.0 : -1.0;
    pin.flip = side_of_b < 0.0;
    // a's normal is (front_down ? -side : side) b's normal.
    pin.front_down = tab_normal.dot(b_normal) * side_of_b < 0.0;
  }

  model::Scene& scene_;
  const std::string& name_;
  const model::Component& made_;
  const Prism& p_;
};

// A prism support as a component of its own, taped shut and pinned to the model and to what it
// stands on; `number` counts the supports added so far.
void add_prism_support(model::Scene& scene, const FabScene& fab, const Candidate& c, const FabFace& face,
                       double paper_thickness_m, int* number, AddedSupport& out) {
  const std::string& owner = out.attached_to;
  const Prism p(c, fab, paper_thickness_m);
  const model::Component& owner_component = scene.component(owner).component;
  const FabFace* end_face = c.kind == Candidate::Kind::Curvature ? &fab.faces[static_cast<std::size_t>(c.face_end)] : nullptr;
  const model::Component* end_component =
      end_face ? &scene.components()[static_cast<std::size_t>(end_face->component)].component : nullptr;
  const EndTab foot_tab = p.make_tab(false, 0, p.tab);
  const auto [top_tab, top_landing] = p.best_tab(true, p.tab, owner_component, face.face, foot_tab);
  const auto [bottom_tab, bottom_landing] =
      end_face ? p.best_tab(false, p.tab, *end_component, end_face->face, top_tab) : std::pair<EndTab, Landing>{foot_tab, {}};
  const std::vector<Operation> log = prism_operations(p, top_tab, bottom_tab);
  out.component = "support_" + std::to_string(++*number);
  while (scene.has_component(out.component)) out.component += "_";
  model::SceneComponent& sc = scene.add_component(out.component);
  sc.color = sc.back_color = Vector3d(1.0, 1.0, 1.0);
  for (const Operation& op : log) scene.apply(out.component, op);
  tape_seam(scene, out.component, p);
  PrismPins pins(scene, out.component, p);
  // (Looked up again: adding the support's component moved the components.)
  pins.pin_tab(top_tab, top_landing, owner, scene.component(owner).component);
  if (end_face) {
    const model::SceneComponent& end = scene.components()[static_cast<std::size_t>(end_face->component)];
    pins.pin_tab(bottom_tab, bottom_landing, end.name, end.component);
  } else {
    out.stands_on = pins.pin_foot(fab, bottom_tab);
  }
}

}  // namespace

std::vector<AddedSupport> add_supports_to_scene(model::Scene& scene, const FabScene& fab, const SupportResult& result,
                                                double paper_thickness_m) {
  if (!(paper_thickness_m >= 0.0) || !std::isfinite(paper_thickness_m)) {
    throw InputError("paper thickness", "must be a non-negative length, not " + format_double(paper_thickness_m));
  }
  std::vector<AddedSupport> added;
  int number = 0;
  for (const ModelSupports& m : result.models) {
    for (int id : m.chosen) {
      const Candidate& c = result.candidates.at(static_cast<std::size_t>(id));
      const FabFace& face = fab.faces.at(static_cast<std::size_t>(c.face));
      AddedSupport out;
      out.candidate = id;
      out.attached_to = scene.components()[static_cast<std::size_t>(face.component)].name;
      if (c.kind == Candidate::Kind::Tab) {
        add_tab_support(scene, fab, c, face, out.attached_to);
      } else {
        add_prism_support(scene, fab, c, face, paper_thickness_m, &number, out);
      }
      added.push_back(out);
    }
  }
  return added;
}

}  // namespace papercraft::fab
