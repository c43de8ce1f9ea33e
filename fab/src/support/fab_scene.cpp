#include "papercraft/fab/support/fab_scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "papercraft/common/errors.hpp"

namespace papercraft::fab {

void GroundOptions::validate() const {
  if (!(height_tolerance_m >= 0.0) || !std::isfinite(height_tolerance_m)) {
    throw InputError("ground height tolerance", "must be a non-negative length");
  }
  if (!(tilt_tolerance_deg >= 0.0 && tilt_tolerance_deg < 90.0)) {
    throw InputError("ground tilt tolerance", "must be in [0, 90) degrees");
  }
}

FabScene build_fab_scene(const model::Scene& scene, double grammage_kg_m2, const GroundOptions& options) {
  options.validate();
  if (!(grammage_kg_m2 > 0.0)) throw InputError("paper", "grammage must be positive");
  FabScene out;
  out.scene = &scene;
  out.physical_scale = scene.settings.physical_scale;
  out.ground_height_m = scene.settings.ground.height_m * out.physical_scale;
  out.grammage_kg_m2 = grammage_kg_m2;
  const double s = out.physical_scale;
  const double cos_tilt = std::cos(options.tilt_tolerance_deg * std::numbers::pi / 180.0);
  const std::size_t n = scene.components().size();
  out.ground_component.assign(n, true);
  out.component_model.assign(n, -1);
  std::vector<std::vector<int>> faces_of(n);
  for (std::size_t ci = 0; ci < n; ++ci) {
    const model::Component& c = scene.components()[ci].component;
    bool any = false;
    for (model::FaceId f : c.live_faces()) {
      FabFace face;
      face.component = static_cast<int>(ci);
      face.face = f;
      for (model::VertexId v : c.face(f).vertices) {
        face.polygon.push_back(s * c.position(v));
        if (c.has_sheet()) face.material.push_back(s * c.material(v));
        face.vertex_average += face.polygon.back();
      }
      face.vertex_average /= static_cast<double>(face.polygon.size());
      face.normal = c.face_normal(f);
      face.area_m2 = c.face_area(f) * s * s;
      face.tilt_rad = std::acos(std::clamp(std::abs(face.normal.z()), 0.0, 1.0));
      bool low = true;
      for (const auto& p : face.polygon) low = low && std::abs(p.z() - out.ground_height_m) <= options.height_tolerance_m;
      face.on_ground = low && std::abs(face.normal.z()) >= cos_tilt;
      out.ground_component[ci] = out.ground_component[ci] && face.on_ground;
      any = true;
      faces_of[ci].push_back(static_cast<int>(out.faces.size()));
      out.faces.push_back(std::move(face));
    }
    if (!any) out.ground_component[ci] = false;
  }
  // Models: components joined by pins and tapes, apart from those that are part of the ground.
  std::vector<int> root(n);
  for (std::size_t i = 0; i < n; ++i) root[i] = static_cast<int>(i);
  auto find = [&](int i) {
    while (root[static_cast<std::size_t>(i)] != i) i = root[static_cast<std::size_t>(i)] = root[static_cast<std::size_t>(root[static_cast<std::size_t>(i)])];
    return i;
  };
  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < n; ++i) {
      if (scene.components()[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  auto join = [&](const std::string& a, const std::string& b) {
    const int ia = index_of(a), ib = index_of(b);
    if (ia < 0 || ib < 0 || out.ground_component[static_cast<std::size_t>(ia)] ||
        out.ground_component[static_cast<std::size_t>(ib)]) {
      return;
    }
    root[static_cast<std::size_t>(find(ia))] = find(ib);
  };
  for (const model::Pin& p : scene.pins) join(p.a.component, p.b.component);
  for (const model::Tape& t : scene.tapes) join(t.a.component, t.b.component);
  std::vector<int> model_of_root(n, -1);
  for (std::size_t ci = 0; ci < n; ++ci) {
    if (out.ground_component[ci] || faces_of[ci].empty()) continue;
    const int r = find(static_cast<int>(ci));
    if (model_of_root[static_cast<std::size_t>(r)] < 0) {
      model_of_root[static_cast<std::size_t>(r)] = static_cast<int>(out.models.size());
      out.models.emplace_back();
    }
    const int m = model_of_root[static_cast<std::size_t>(r)];
    FabModel& model = out.models[static_cast<std::size_t>(m)];
    model.components.push_back(static_cast<int>(ci));
    model.name += (model.name.empty() ? "" : "+") + scene.components()[ci].name;
    out.component_model[ci] = m;
    for (int f : faces_of[ci]) {
      model.faces.push_back(f);
      out.faces[static_cast<std::size_t>(f)].model = m;
      model.area_m2 += out.faces[static_cast<std::size_t>(f)].area_m2;
    }
  }
  if (out.models.empty()) {
    throw InputError("scene '" + scene.name + "'", "has no models to fabricate (every component lies on the ground)");
  }
  for (FabModel& m : out.models) m.mass_kg = m.area_m2 * grammage_kg_m2;
  for (std::size_t fi = 0; fi < out.faces.size(); ++fi) {
    const FabFace& f = out.faces[fi];
    for (std::size_t k = 1; k + 1 < f.polygon.size(); ++k) {
      out.triangles.push_back({f.polygon[0], f.polygon[k], f.polygon[k + 1]});
      // Ground components are g (owner -1); a model's faces count as the model even where they
      // rest on the ground (a glue flap is part of what the viewer sees of the model).
      out.triangle_owner.push_back(f.model);
      out.triangle_face.push_back(static_cast<int>(fi));
    }
  }
  for (const model::Camera& v : scene.views) {
    v.validate();
    out.views.push_back({v.name, s * v.eye, s * v.target, v.up, v.vertical_fov_deg, v.width_px, v.height_px});
  }
  return out;
}

}  // namespace papercraft::fab
