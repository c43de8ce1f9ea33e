#include "scene_summary.hpp"

#include <cmath>

#include "papercraft/common/errors.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace papercraft::cli {
namespace {

using json = nlohmann::ordered_json;
using model::Scene;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// The scene's paper type (settings.paper_type): a name in data/papers, or a file path taken
// relative to the scene file.
sim::PaperType scene_paper(const Scene& scene, const std::filesystem::path& scene_path) {
  std::string spec = scene.settings.paper_type;
  const bool is_path = spec.find('/') != std::string::npos ||
                       (spec.size() > 5 && spec.substr(spec.size() - 5) == ".json");
  if (is_path && std::filesystem::path(spec).is_relative()) {
    spec = (scene_path.parent_path() / spec).string();
  }
  try {
    return sim::resolve_paper_type(spec);
  } catch (const InputError& e) {
    throw e.within(scene_path.string() + ": settings.paper_type");
  }
}

json paper_summary(const sim::PaperType& paper) {
  return {{"name", paper.name},
          {"grammage_g_m2", paper.grammage_kg_m2.value * 1000.0},
          {"thickness_m", paper.thickness_m.value},
          {"density_kg_m3", paper.density_or_derived_kg_m3()},
          {"young_modulus_bending_pa", paper.young_modulus_bending_pa.value},
          {"young_modulus_source", paper.young_modulus_bending_pa.source}};
}

}  // namespace

json scene_summary(const Scene& scene, const std::filesystem::path& source) {
  json comps = json::array();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  std::size_t faces_total = 0;
  double area_total = 0.0;
  for (const model::SceneComponent& sc : scene.components()) {
    const model::Component& c = sc.component;
    int kinds[3] = {0, 0, 0};
    for (model::EdgeId e : c.live_edges()) ++kinds[static_cast<int>(c.edge(e).kind)];
    double area = 0.0;
    for (model::FaceId f : c.live_faces()) area += c.face_area(f);
    Eigen::Vector3d clo = Eigen::Vector3d::Constant(INFINITY), chi = -clo;
    for (model::VertexId v : c.live_vertices()) {
      clo = clo.cwiseMin(c.position(v));
      chi = chi.cwiseMax(c.position(v));
    }
    if (c.live_face_count() > 0) {
      lo = lo.cwiseMin(clo);
      hi = hi.cwiseMax(chi);
    }
    faces_total += c.live_face_count();
    area_total += area;
    json entry{{"name", sc.name},
               {"faces", c.live_face_count()},
               {"vertices", c.live_vertices().size()},
               {"edges", {{"boundary", kinds[0]}, {"crease", kinds[1]}, {"fold", kinds[2]}}},
               {"area_m2", area},
               {"operations", c.log().size()},
               {"history_records", c.applied_count()}};
    if (c.live_face_count() > 0) entry["bounds_m"] = {{"min", vec(clo)}, {"max", vec(chi)}};
    if (sc.origin) entry["origin"] = {{"component", sc.origin->component}, {"operation", sc.origin->operation}};
    comps.push_back(entry);
  }
  json views = json::array();
  for (const model::Camera& v : scene.views) views.push_back(v.name);
  json out{{"scene", scene.name},
           {"source", source.string()},
           {"physical_scale", scene.settings.physical_scale},
           {"paper_type", scene.settings.paper_type},
           {"paper", paper_summary(scene_paper(scene, source))},
           {"components", comps},
           {"totals", {{"components", scene.components().size()}, {"faces", faces_total}, {"area_m2", area_total}}},
           {"views", views}};
  if (faces_total > 0) {
    out["bounds_m"] = {{"min", vec(lo)}, {"max", vec(hi)}, {"size", vec(hi - lo)}};
  }
  return out;
}

}  // namespace papercraft::cli
