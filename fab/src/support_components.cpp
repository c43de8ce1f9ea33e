#include "papercraft/fab/support_components.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

#include "papercraft/common/errors.hpp"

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

}  // namespace

std::vector<AddedSupport> add_supports_to_scene(model::Scene& scene, const FabScene& fab, const SupportResult& result,
                                                double paper_thickness_m) {
  if (!(paper_thickness_m >= 0.0) || !std::isfinite(paper_thickness_m)) {
    throw InputError("paper thickness", "must be a non-negative length, not " + std::to_string(paper_thickness_m));
  }
  std::vector<AddedSupport> added;
  const double s = fab.physical_scale;
  int number = 0;
  for (const ModelSupports& m : result.models) {
    for (int id : m.chosen) {
      const Candidate& c = result.candidates.at(static_cast<std::size_t>(id));
      const FabFace& face = fab.faces.at(static_cast<std::size_t>(c.face));
      const std::string owner = scene.components()[static_cast<std::size_t>(face.component)].name;
      AddedSupport out;
      out.candidate = id;
      out.attached_to = owner;
      if (c.kind == Candidate::Kind::Tab) {
        // §5.1: the face's lower boundary edge extended down to the ground, ending in a tab.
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
        added.push_back(out);
        continue;
      }
      // A triangular prism folded from a sheet of three panels, with glue tabs at both ends. The
      // tube's ends lie in the glued face's plane and in the ground's (or the end strip's), so
      // each panel is a trapezoid: its two long edges run from one plane to the other.
      const double side = c.side_m / s, tab = std::max(side, 0.01 / s);
      const Vector3d d = (c.bottom - c.top).normalized();
      const Vector3d top_plane = c.attach_normal;
      const Vector3d bottom_plane = c.kind == Candidate::Kind::Curvature
                                        ? Vector3d(-fab.faces[static_cast<std::size_t>(c.face_end)].normal)
                                        : Vector3d::UnitZ();
      // Panel 0's edge direction: horizontal and in the glued face's plane where possible.
      Vector3d u = top_plane.cross(Vector3d::UnitZ());
      if (u.norm() < 1e-6) u = d.cross(Vector3d::UnitX()).norm() > 1e-6 ? Vector3d(d.cross(Vector3d::UnitX())) : Vector3d::UnitY();
      u = (u - u.dot(d) * d).normalized();
      // The tube lies on panel 0's front (n); its tabs turn out of panel 0's back, so panel 0 is
      // the one facing away from the glued face: then the foot tab points away from the model.
      if (u.cross(d).dot(top_plane) > 1e-9) u = -u;
      const Vector3d n = u.cross(d);
      Eigen::Matrix3d R;
      R << u, d, n;  // component x, y, z -> world u, d, n
      // The tube's three edges around its axis (the section's centroid): A at material u = 0 and
      // 3 side, B at side, C at 2 side; their axial positions where they meet the end planes.
      const Vector3d top = c.top / s, bottom = c.bottom / s;
      // The tabs lie a paper thickness off the surfaces they are glued to (as pins keep glued
      // sheets apart), on the support's side.
      const double gap = paper_thickness_m / s;
      const Vector3d bottom_side = (top - bottom).dot(bottom_plane) >= 0.0 ? bottom_plane : Vector3d(-bottom_plane);
      const double h = side * std::sqrt(3.0) / 6.0;
      const std::array<Vector3d, 3> offset{Vector3d(-0.5 * side * u - h * n), Vector3d(0.5 * side * u - h * n),
                                           Vector3d(2.0 * h * n)};
      std::array<double, 3> t_top{}, t_bottom{};
      for (std::size_t k = 0; k < 3; ++k) {
        t_top[k] = (gap - offset[k].dot(top_plane)) / d.dot(top_plane);
        t_bottom[k] = (bottom + gap * bottom_side - top - offset[k]).dot(bottom_plane) / d.dot(bottom_plane);
      }
      const std::array<std::size_t, 4> edge_of_u{0, 1, 2, 0};
      auto corner_top = [&](int k) { return Vector2d(k * side, t_top[edge_of_u[static_cast<std::size_t>(k)]]); };
      auto corner_bottom = [&](int k) { return Vector2d(k * side, t_bottom[edge_of_u[static_cast<std::size_t>(k)]]); };
      std::vector<Operation> log;
      model::CreateSheet sheet;
      sheet.shape = model::CreateSheet::Shape::Outline;
      sheet.outline = {corner_top(0), corner_top(1), corner_bottom(1), corner_bottom(0)};
      log.push_back(sheet);
      for (int k = 1; k <= 2; ++k) {
        // The next panel on the previous one's far edge.
        const Vector2d mid = 0.5 * (corner_top(k) + corner_bottom(k));
        model::Extend panel;
        panel.edge = model::EdgeSelector::near_material(mid.x(), mid.y());
        panel.p0 = PointSpec::material(corner_top(k + 1).x(), corner_top(k + 1).y());
        panel.p1 = PointSpec::material(corner_bottom(k + 1).x(), corner_bottom(k + 1).y());
        log.push_back(panel);
      }
      // Tabs on panel 0's two ends, `tab` deep, perpendicular to the end edges, outwards.
      const Vector2d top_edge = corner_top(1) - corner_top(0), bottom_edge = corner_bottom(1) - corner_bottom(0);
      const Vector2d top_out = Vector2d(top_edge.y(), -top_edge.x()).normalized();
      const Vector2d bottom_out = Vector2d(-bottom_edge.y(), bottom_edge.x()).normalized();
      const Vector2d top_mid = 0.5 * (corner_top(0) + corner_top(1)), bottom_mid = 0.5 * (corner_bottom(0) + corner_bottom(1));
      const Vector3d top_start = top_out.x() * u + top_out.y() * d, bottom_start = bottom_out.x() * u + bottom_out.y() * d;
      const double top_turn = flap_angle(top_start, n, top_plane);
      // The top tab lies on the face; on a steep face low down it may point at the ground, so it
      // is shortened to end 0.5 mm above it (not below 3 mm: then it is as it is).
      double top_tab = tab;
      {
        const Vector3d along = std::cos(top_turn) * top_start + std::sin(top_turn) * n;
        const double ground = fab.ground_height_m / s;
        const double lowest = std::min((top + offset[0] + t_top[0] * d).z(), (top + offset[1] + t_top[1] * d).z());
        if (along.z() < -1e-9) {
          const double room = (lowest - ground - gap - 0.0005 / s) / -along.z();
          top_tab = std::clamp(room, std::min(tab, 0.003 / s), tab);
        }
      }
      const Vector2d top_tab_centre = top_mid + 0.5 * top_tab * top_out, bottom_tab_centre = bottom_mid + 0.5 * tab * bottom_out;
      log.push_back(extend_at(top_mid.x(), top_mid.y(), corner_top(0) + top_tab * top_out, corner_top(1) + top_tab * top_out));
      log.push_back(extend_at(bottom_mid.x(), bottom_mid.y(), corner_bottom(0) + tab * bottom_out,
                              corner_bottom(1) + tab * bottom_out));
      // Two valley folds of 120° close the three panels into an equilateral tube.
      for (int k = 1; k <= 2; ++k) {
        const Vector2d hinge = 0.5 * (corner_top(k) + corner_bottom(k));
        const Vector2d next = 0.25 * (corner_top(k) + corner_bottom(k) + corner_top(k + 1) + corner_bottom(k + 1));
        log.push_back(fold_at(hinge.x(), hinge.y(), 2 * kPi / 3, next.x(), next.y()));
      }
      // The tabs turn onto the end planes (the world images of their outward directions: panel
      // 0 lies along u and d, its front facing n).
      log.push_back(fold_at(top_mid.x(), top_mid.y(), top_turn, top_tab_centre.x(), top_tab_centre.y()));
      log.push_back(fold_at(bottom_mid.x(), bottom_mid.y(), flap_angle(bottom_start, n, bottom_plane), bottom_tab_centre.x(),
                            bottom_tab_centre.y()));
      // Material (0.5 side, 0) and the section's centroid at t = 0 lie on the axis through `top`.
      const Vector3d centroid(0.5 * side, 0.0, h);
      log.push_back(motion(R, centroid, top));
      out.component = "support_" + std::to_string(++number);
      while (scene.has_component(out.component)) out.component += "_";
      model::SceneComponent& sc = scene.add_component(out.component);
      sc.color = sc.back_color = Vector3d(1.0, 1.0, 1.0);
      for (const Operation& op : log) scene.apply(out.component, op);
      // Glued: its top tab on the model's face, its foot tab on the ground component under it
      // (or the end strip it braces); the pins name where each tab's centre lands.
      const model::Component& made = scene.component(out.component).component;
      auto tab_world = [&](const Vector2d& at) {
        return made.face_frame(model::resolve(made, model::FaceSelector::containing_material(at.x(), at.y()))).to_world(at);
      };
      // Which sides touch (Pin::flip, Pin::front_down), from where the tube lies and how the tab
      // faces, so later steps (guides, §6.2) glue the right sides.
      auto set_sides = [&](model::Pin& pin, const Vector3d& tab_normal, const Vector3d& b_normal, const Vector3d& b_point) {
        const Vector3d tube_middle = 0.5 * (top + bottom);
        const double side_of_b = (tube_middle - b_point).dot(b_normal) >= 0.0 ? 1.0 : -1.0;
        pin.flip = side_of_b < 0.0;
        // a's normal is (front_down ? -side : side) b's normal.
        pin.front_down = tab_normal.dot(b_normal) * side_of_b < 0.0;
      };
      auto tab_normal = [&](const Vector2d& at) {
        return made.face_frame(model::resolve(made, model::FaceSelector::containing_material(at.x(), at.y()))).normal;
      };
      model::Pin top_pin;
      top_pin.a = {out.component, model::FaceSelector::containing_material(top_tab_centre.x(), top_tab_centre.y()), top_tab_centre};
      top_pin.b = {owner, model::FaceSelector::by_id(face.face), material_at(scene, fab, c.face, s * tab_world(top_tab_centre))};
      top_pin.gap_m = gap;
      set_sides(top_pin, tab_normal(top_tab_centre), face.normal, scene.anchor_point(top_pin.b));
      scene.pin(top_pin, false);
      model::Pin bottom_pin;
      bottom_pin.a = {out.component, model::FaceSelector::containing_material(bottom_tab_centre.x(), bottom_tab_centre.y()),
                      bottom_tab_centre};
      bottom_pin.gap_m = gap;
      const Vector3d foot = s * tab_world(bottom_tab_centre);
      int under = -1;
      if (c.kind == Candidate::Kind::Curvature) {
        const FabFace& end = fab.faces[static_cast<std::size_t>(c.face_end)];
        bottom_pin.b = {scene.components()[static_cast<std::size_t>(end.component)].name, model::FaceSelector::by_id(end.face),
                        material_at(scene, fab, c.face_end, foot)};
        set_sides(bottom_pin, tab_normal(bottom_tab_centre), end.normal, scene.anchor_point(bottom_pin.b));
        scene.pin(bottom_pin, false);
      } else if (ground_under(scene, fab, foot, &under)) {
        const FabFace& g = fab.faces[static_cast<std::size_t>(under)];
        out.stands_on = scene.components()[static_cast<std::size_t>(g.component)].name;
        bottom_pin.b = {out.stands_on, model::FaceSelector::by_id(g.face), material_at(scene, fab, under, foot)};
        set_sides(bottom_pin, tab_normal(bottom_tab_centre), g.normal, scene.anchor_point(bottom_pin.b));
        scene.pin(bottom_pin, false);
      }
      added.push_back(out);
    }
  }
  return added;
}

}  // namespace papercraft::fab
