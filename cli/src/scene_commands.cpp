#include "scene_commands.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/model/gestures.hpp"
#include "papercraft/model/mesh_export.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/sim/paper_type.hpp"
#include "papercraft/viz/render.hpp"
#include "papercraft/viz/vtk_export.hpp"

namespace papercraft::cli {
namespace {

using json = nlohmann::ordered_json;
using model::EdgeKind;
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

// `build` accepts a recorded gesture session (docs/gestures.md) as well as a scene file:
// a session, told by its "format" field, is replayed into its scene.
Scene load_scene_or_session(const std::filesystem::path& path) {
  if (model::is_gesture_session(read_text_file(path))) return model::load_session(path).scene;
  return model::load_scene(path);
}

std::string stem_of(const std::filesystem::path& scene) {
  std::string stem = scene.stem().string();
  return stem.empty() ? "scene" : stem;
}

}  // namespace

int run_build(const BuildOptions& options) {
  const Scene scene = load_scene_or_session(options.scene);
  const std::string stem = stem_of(options.scene);
  std::vector<const model::Camera*> views;
  if (options.render) {
    if (options.views.empty()) {
      for (const model::Camera& v : scene.views) views.push_back(&v);
      if (views.empty()) {
        throw InputError(options.scene.string(), "--render was given but the scene has no key views");
      }
    } else {
      for (const std::string& name : options.views) {
        try {
          views.push_back(&scene.view(name));
        } catch (const InputError& e) {
          throw e.within(options.scene.string());
        }
      }
    }
    viz::require_display("build without --render");
  }
  OutputSet out(options.output_dir);
  const model::ObjText obj = model::scene_to_obj(scene, stem + ".mtl");
  out.add_text(stem + ".obj", obj.obj);
  out.add_text(stem + ".mtl", obj.mtl);
  for (const auto& texture : obj.textures) {
    const auto& source = texture.first;  // a named copy: lambdas capture no structured bindings before clang 16
    out.add_file(texture.second, [&](const std::filesystem::path& p) { std::filesystem::copy_file(source, p); });
  }
  out.add_file(stem + ".vtp", [&](const std::filesystem::path& p) { viz::write_faces_vtp(scene, p); });
  out.add_file(stem + "_edges.vtp", [&](const std::filesystem::path& p) { viz::write_edges_vtp(scene, p); });
  json summary = scene_summary(scene, options.scene);
  json files = json::array({stem + ".obj", stem + ".mtl", stem + ".vtp", stem + "_edges.vtp"});
  for (const auto& texture : obj.textures) files.push_back(texture.second);
  Progress progress("rendering key views", views.size());
  viz::RenderOptions render_options;
  render_options.width_px = options.width_px;
  render_options.height_px = options.height_px;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const viz::Image image = viz::render(scene, *views[i], render_options);
    const std::string name = stem + "_" + views[i]->name + ".png";
    out.add_file(name, [&](const std::filesystem::path& p) { viz::write_png(image, p); });
    files.push_back(name);
    progress.update(i + 1);
  }
  progress.finish();
  summary["files"] = files;
  out.add_text(stem + "_summary.json", summary.dump(2) + "\n");
  out.commit();
  std::printf("built '%s': %zu components, %zu faces -> %s\n", scene.name.c_str(),
              scene.components().size(), summary["totals"]["faces"].get<std::size_t>(),
              options.output_dir.string().c_str());
  return 0;
}

int run_render(const RenderCommandOptions& options) {
  const Scene scene = model::load_scene(options.scene);
  const model::Camera* view = nullptr;
  try {
    view = &scene.view(options.view);
  } catch (const InputError& e) {
    throw e.within(options.scene.string());
  }
  viz::RenderOptions render_options;
  render_options.width_px = options.width_px;
  render_options.height_px = options.height_px;
  render_options.show_edges = options.edges;
  render_options.show_ground = options.ground;
  const viz::Image image = viz::render(scene, *view, render_options);
  viz::write_png(image, options.output_png);
  std::printf("rendered view '%s' (%d x %d) -> %s\n", view->name.c_str(), image.width, image.height,
              options.output_png.string().c_str());
  return 0;
}

int run_info(const InfoOptions& options) {
  const Scene scene = model::load_scene(options.scene);
  const json summary = scene_summary(scene, options.scene);
  if (options.json) {
    std::printf("%s\n", summary.dump(2).c_str());
    return 0;
  }
  const json& paper = summary["paper"];
  std::printf("scene '%s' (%s): physical scale %g\n", scene.name.c_str(),
              options.scene.string().c_str(), scene.settings.physical_scale);
  std::printf("  paper '%s': %.0f g/m2, %.0f um, E = %.2f GPa (%s)\n",
              paper["name"].get<std::string>().c_str(), paper["grammage_g_m2"].get<double>(),
              paper["thickness_m"].get<double>() * 1e6,
              paper["young_modulus_bending_pa"].get<double>() * 1e-9,
              paper["young_modulus_source"].get<std::string>().c_str());
  for (const json& c : summary["components"]) {
    std::printf("  %-16s %4zu faces  %4d boundary %4d crease %4d fold edges  %.4f m2  %zu ops\n",
                c["name"].get<std::string>().c_str(), c["faces"].get<std::size_t>(),
                c["edges"]["boundary"].get<int>(), c["edges"]["crease"].get<int>(),
                c["edges"]["fold"].get<int>(), c["area_m2"].get<double>(),
                c["operations"].get<std::size_t>());
  }
  std::printf("  views:");
  for (const model::Camera& v : scene.views) std::printf(" %s", v.name.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace papercraft::cli
