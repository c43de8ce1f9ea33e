#include "mesh_commands.hpp"

#include "command_entry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/model/fold_format.hpp"
#include "papercraft/model/mesh_export.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::cli {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string names_of(const model::Scene& scene) {
  std::string s;
  for (const model::SceneComponent& c : scene.components()) s += (s.empty() ? "" : ", ") + c.name;
  return s.empty() ? "none" : s;
}

}  // namespace

int run_import(const ImportCommandOptions& o) {
  if (o.name.empty()) throw InputError("--name", "the component needs a name");
  if (!o.translate_m.empty() && o.translate_m.size() != 3) throw InputError("--translate", "needs X Y Z");
  if (!o.color.empty()) {
    if (o.color.size() != 3) throw InputError("--color", "needs R G B");
    for (double c : o.color) {
      if (!(c >= 0.0 && c <= 1.0)) throw InputError("--color", "values must lie in [0, 1]");
    }
  }
  model::MeshImportOptions mesh;
  mesh.placement.scale = o.scale;
  if (!o.translate_m.empty()) mesh.placement.translation_m = Eigen::Vector3d(o.translate_m[0], o.translate_m[1], o.translate_m[2]);
  mesh.placement.up_axis = o.y_up ? model::Placement::UpAxis::Y : model::Placement::UpAxis::Z;
  if (o.merge == "auto") mesh.merge_vertices = model::MeshImportOptions::Merge::Auto;
  else if (o.merge == "always") mesh.merge_vertices = model::MeshImportOptions::Merge::Always;
  else if (o.merge == "never") mesh.merge_vertices = model::MeshImportOptions::Merge::Never;
  else throw InputError("--merge", "must be auto, always or never, not '" + o.merge + "'");
  mesh.drop_degenerate_faces = o.drop_degenerate;
  mesh.cut_to_develop = o.cut_to_develop;
  mesh.develop = !o.no_sheet;
  mesh.validate();

  // The scene first: a missing scene or a taken name fails before any reading.
  model::Scene scene;
  std::error_code ec;
  if (std::filesystem::exists(o.scene, ec)) {
    scene = model::load_scene(o.scene);
  } else if (o.create) {
    scene.name = o.scene.stem().string().empty() ? "scene" : o.scene.stem().string();
  } else {
    throw InputError(o.scene.string(), "no such scene file (add --create to start a new scene)");
  }
  if (scene.has_component(o.name)) {
    throw InputError(o.scene.string(), "the scene already has a component named '" + o.name + "' (components: " +
                                           names_of(scene) + ")");
  }

  model::ImportMesh entry;
  std::string report;
  bool sheet = false;
  if (lower_extension(o.input) == ".fold") {
    model::FoldImportOptions fold;
    fold.mesh = mesh;
    fold.fold_fraction = o.fold_fraction;
    fold.frame = o.frame;
    model::FoldImport f = model::read_fold_file(o.input, fold);
    if (o.no_sheet && !f.mesh.material.empty()) {
      f.mesh.material.clear();
      f.report.surface.has_sheet = false;
      f.report.surface.no_sheet_reason = "--no-sheet: the crease pattern is not kept";
    }
    entry = std::move(f.mesh);
    report = f.report.to_text();
    sheet = !entry.material.empty();
  } else {
    if (o.fold_fraction != 1.0 || o.frame != -1) {
      throw InputError(o.input.string(), "--fold-fraction and --frame apply to FOLD files only");
    }
    model::MeshImport m = model::import_mesh_file(o.input, mesh);
    entry = std::move(m.mesh);
    report = m.report.to_text();
    sheet = m.report.has_sheet;
  }
  entry.source = o.input.string();

  model::SceneComponent& added = scene.add_component(o.name);
  if (!o.color.empty()) added.color = added.back_color = Eigen::Vector3d(o.color[0], o.color[1], o.color[2]);
  try {
    scene.apply(o.name, entry);
  } catch (const InputError& e) {
    throw e.within(o.input.string());
  }
  model::save_scene(scene, o.scene);
  const model::Component& c = scene.component(o.name).component;
  std::printf("%s", report.c_str());
  std::printf("added component '%s' to %s: %zu faces, %zu vertices, %s\n", o.name.c_str(), o.scene.string().c_str(),
              c.live_face_count(), c.live_vertices().size(), sheet ? "with a flat sheet" : "without a sheet");
  return 0;
}

int run_export(const ExportCommandOptions& o) {
  const std::string ext = lower_extension(o.output);
  if (ext != ".obj" && ext != ".ply" && ext != ".stl" && ext != ".fold") {
    throw InputError(o.output.string(), "unknown output format '" + ext + "' (known: .obj, .ply, .stl, .fold)");
  }
  model::MeshExportOptions mesh;
  mesh.scale = o.scale;
  mesh.encoding = o.binary ? model::MeshExportOptions::Encoding::Binary : model::MeshExportOptions::Encoding::Ascii;
  mesh.validate();
  if ((ext == ".obj" || ext == ".fold") && o.scale != 1.0) {
    throw InputError("--scale", "applies to PLY and STL; OBJ and FOLD are written in metres");
  }
  if ((ext == ".obj" || ext == ".fold") && o.binary) throw InputError("--binary", "applies to PLY and STL only");

  const model::Scene loaded = model::load_scene(o.scene);
  model::Scene scene;
  try {
    scene = o.component.empty() ? loaded : model::scene_with_only(loaded, o.component);
  } catch (const InputError& e) {
    throw e.within(o.scene.string());
  }
  std::size_t faces = 0;
  for (const model::SceneComponent& c : scene.components()) faces += c.component.live_face_count();

  if (ext == ".obj") {
    const std::string stem = o.output.stem().string();
    const model::ObjText obj = model::scene_to_obj(scene, stem + ".mtl");
    const std::filesystem::path dir = std::filesystem::absolute(o.output).parent_path();
    OutputSet out(dir);  // the OBJ and its MTL appear together or not at all
    out.add_text(o.output.filename().string(), obj.obj);
    out.add_text(stem + ".mtl", obj.mtl);
    for (const auto& texture : obj.textures) {  // the images the MTL names, beside the OBJ
      const auto& image = texture.first;  // lambdas capture no structured bindings before clang 16
      out.add_file(texture.second, [&](const std::filesystem::path& p) { std::filesystem::copy_file(image, p); });
    }
    out.commit();
  } else if (ext == ".ply") {
    write_file_atomically(o.output, model::scene_to_ply(scene, mesh));
  } else if (ext == ".stl") {
    write_file_atomically(o.output, model::scene_to_stl(scene, mesh));
  } else {
    if (scene.components().size() != 1) {
      throw InputError(o.scene.string(), "a FOLD file holds one component, and the scene has " +
                                             std::to_string(scene.components().size()) + " (" + names_of(scene) +
                                             "); choose one with --component");
    }
    const model::SceneComponent& c = scene.components().front();
    write_file_atomically(o.output, model::component_to_fold(c.component, c.name));
  }
  std::printf("wrote %s: %zu components, %zu faces\n", o.output.string().c_str(), scene.components().size(), faces);
  return 0;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(import, papercraft::cli::ImportCommandOptions, papercraft::cli::run_import)
PAPERCRAFT_COMMAND_ENTRY(export, papercraft::cli::ExportCommandOptions, papercraft::cli::run_export)
