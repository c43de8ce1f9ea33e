#include "scene_commands.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/model/gestures.hpp"
#include "papercraft/model/mesh_export.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/viz/render.hpp"
#include "papercraft/viz/vtk_export.hpp"
#include "command_entry.hpp"
#include "scene_summary.hpp"

namespace papercraft::cli {
namespace {

using json = nlohmann::ordered_json;
using model::Scene;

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

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(build, papercraft::cli::BuildOptions, papercraft::cli::run_build)
PAPERCRAFT_COMMAND_ENTRY(render, papercraft::cli::RenderCommandOptions, papercraft::cli::run_render)
