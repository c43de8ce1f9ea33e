// Scenes from Python: loading and parsing scene files (model/scene_io.hpp), building them
// operation by operation (the log entries of docs/scene-format.md, Scene::apply), importing meshes
// (model/mesh_io.hpp), and each component's live geometry as NumPy arrays.

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "bindings.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/model/scene.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::python {

namespace {

using model::Component;
using model::Scene;

const char* edge_kind_name(model::EdgeKind kind) {
  switch (kind) {
    case model::EdgeKind::Boundary: return "boundary";
    case model::EdgeKind::Crease: return "crease";
    case model::EdgeKind::Fold: return "fold";
  }
  return "boundary";
}

// A component's live geometry, copied out (the scene may change after): vertices (n, 3) in
// metres and their material (sheet) coordinates (n, 2); faces as rows of indices into them
// (counter-clockwise in material coordinates), edges as index pairs with their kind and signed
// fold angle (+ valley, - mountain), and each row's element id in the component.
py::dict component_dict(const model::SceneComponent& sc) {
  const Component& c = sc.component;
  std::unordered_map<std::size_t, int> index;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector2d> material;
  std::vector<int> vertex_ids;
  for (const model::VertexId v : c.live_vertices()) {
    index.emplace(v.index(), static_cast<int>(positions.size()));
    positions.push_back(c.position(v));
    material.push_back(c.material(v));
    vertex_ids.push_back(static_cast<int>(v.index()));
  }
  py::list faces;
  std::vector<int> face_ids;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> triangle_face;
  for (const model::FaceId f : c.live_faces()) {
    std::vector<int> corners;
    for (const model::VertexId v : c.face(f).vertices) corners.push_back(index.at(v.index()));
    // Faces are convex (docs/architecture.md, "Data model"): a fan triangulates them.
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      triangles.push_back({corners[0], corners[k], corners[k + 1]});
      triangle_face.push_back(static_cast<int>(face_ids.size()));
    }
    faces.append(ints(corners));
    face_ids.push_back(static_cast<int>(f.index()));
  }
  std::vector<int> edge_ends;
  std::vector<double> fold_angles;
  py::list edge_kinds;
  for (const model::EdgeId e : c.live_edges()) {
    const model::Edge& edge = c.edge(e);
    edge_ends.push_back(index.at(edge.vertices[0].index()));
    edge_ends.push_back(index.at(edge.vertices[1].index()));
    fold_angles.push_back(edge.fold_angle_rad);
    edge_kinds.append(edge_kind_name(edge.kind));
  }
  py::array_t<int> edges({static_cast<py::ssize_t>(fold_angles.size()), static_cast<py::ssize_t>(2)});
  std::copy(edge_ends.begin(), edge_ends.end(), edges.mutable_data());
  py::array_t<int> tri({static_cast<py::ssize_t>(triangles.size()), static_cast<py::ssize_t>(3)});
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) tri.mutable_at(static_cast<py::ssize_t>(t), k) = triangles[t][static_cast<std::size_t>(k)];
  }
  py::dict d;
  d["name"] = sc.name;
  d["vertices"] = points3(positions);
  d["material"] = points2(material);
  d["vertex_ids"] = ints(vertex_ids);
  d["faces"] = faces;
  d["face_ids"] = ints(face_ids);
  d["triangles"] = tri;
  d["triangle_face"] = ints(triangle_face);
  d["edges"] = edges;
  d["edge_kinds"] = edge_kinds;
  d["fold_angles_rad"] = doubles(fold_angles);
  d["has_sheet"] = c.has_sheet();
  d["color"] = sc.color;
  return d;
}

py::dict view_dict(const model::Camera& v) {
  py::dict d;
  d["name"] = v.name;
  d["eye"] = v.eye;
  d["target"] = v.target;
  d["up"] = v.up;
  d["vertical_fov_deg"] = v.vertical_fov_deg;
  d["width_px"] = v.width_px;
  d["height_px"] = v.height_px;
  return d;
}

// A mesh given as arrays (vertices (n, 3), faces as rows or lists of indices) made a
// one-component scene, repaired and checked as `papercraft import` does.
Scene mesh_scene(const model::PolygonSoup& soup, const std::string& source, const std::string& name,
                 const model::MeshImportOptions& options) {
  model::MeshImport imported;
  {
    py::gil_scoped_release release;
    imported = model::prepare_mesh_import(soup, model::MeshFormat::Obj, options, source);
  }
  Scene scene;
  scene.name = name;
  model::SceneComponent& sc = scene.add_component(name);
  try {
    model::apply(sc.component, imported.mesh);
  } catch (const InputError& e) {
    throw e.within(source);
  }
  return scene;
}

model::MeshImportOptions import_options(double scale, const std::string& up, bool develop) {
  model::MeshImportOptions options;
  options.placement.scale = scale;
  if (up == "y" || up == "Y") {
    options.placement.up_axis = model::Placement::UpAxis::Y;
  } else if (up != "z" && up != "Z") {
    throw InputError("up '" + up + "'", "must be 'z' or 'y'");
  }
  options.develop = develop;
  options.validate();
  return options;
}

Scene import_mesh_arrays(const py::array_t<double>& vertices, const py::object& faces, const std::string& name,
                         double scale, const std::string& up, bool develop) {
  if (vertices.ndim() != 2 || vertices.shape(1) != 3) {
    throw InputError("vertices", "must be an array of shape (n, 3)");
  }
  model::PolygonSoup soup;
  const auto v = vertices.unchecked<2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i) soup.positions.emplace_back(v(i, 0), v(i, 1), v(i, 2));
  std::uint32_t row = 0;
  for (const py::handle face : faces) {
    std::vector<std::uint32_t> polygon;
    for (const py::handle corner : face) {
      const long index = corner.cast<long>();
      // prepare_mesh_import takes a soup as the readers give it, indices in range.
      if (index < 0 || index >= static_cast<long>(soup.positions.size())) {
        throw InputError("faces[" + std::to_string(row) + "]", "vertex index " + std::to_string(index) +
                                                                 " is out of range (" +
                                                                 std::to_string(soup.positions.size()) + " vertices)");
      }
      polygon.push_back(static_cast<std::uint32_t>(index));
    }
    soup.polygons.push_back(std::move(polygon));
    soup.polygon_lines.push_back(row++);
  }
  soup.polygon_lines_are_lines = false;
  return mesh_scene(soup, name, name, import_options(scale, up, develop));
}

Scene import_mesh_file(const std::filesystem::path& path, double scale, const std::string& up, bool develop) {
  const model::MeshImportOptions options = import_options(scale, up, develop);
  model::PolygonSoup soup;
  {
    py::gil_scoped_release release;
    soup = model::read_mesh_file(path);
  }
  return mesh_scene(soup, path.string(), path.filename().string(), options);
}

void bind_scene_class(py::module_& m) {
  py::class_<Scene>(m, "Scene", "A scene (model/scene.hpp): components, views, settings; build it by operations.")
      .def(py::init([](const std::string& name) {
             Scene s;
             s.name = name;
             return s;
           }),
           py::arg("name") = "scene")
      .def_readwrite("name", &Scene::name)
      .def_readwrite("description", &Scene::description)
      .def_property_readonly("component_names",
                             [](const Scene& s) {
                               std::vector<std::string> names;
                               for (const auto& c : s.components()) names.push_back(c.name);
                               return names;
                             })
      .def_property_readonly("components",
                             [](const Scene& s) {
                               py::list out;
                               for (const auto& c : s.components()) out.append(component_dict(c));
                               return out;
                             })
      .def("component", [](const Scene& s, const std::string& name) { return component_dict(s.component(name)); },
           py::arg("name"))
      .def_property_readonly("views",
                             [](const Scene& s) {
                               py::list out;
                               for (const auto& v : s.views) out.append(view_dict(v));
                               return out;
                             })
      .def_property("physical_scale", [](const Scene& s) { return s.settings.physical_scale; },
                    [](Scene& s, double scale) { s.settings.physical_scale = scale; })
      .def_property("paper_type", [](const Scene& s) { return s.settings.paper_type; },
                    [](Scene& s, const std::string& paper) { s.settings.paper_type = paper; })
      .def_property_readonly("face_count",
                             [](const Scene& s) {
                               std::size_t n = 0;
                               for (const auto& c : s.components()) n += c.component.live_face_count();
                               return n;
                             })
      .def(
          "add_component", [](Scene& s, const std::string& name) { s.add_component(name); }, py::arg("name"),
          "Adds an empty component (its first operation makes its sheet).")
      .def(
          "apply",
          [](Scene& s, const std::string& component, const py::object& operation) {
            const model::Operation op =
                model::operation_from_json(to_json_text(operation), "operation on '" + component + "'");
            return s.apply(component, op).record_index;
          },
          py::arg("component"), py::arg("operation"),
          "Applies one log entry (a dict or JSON text, as a scene file's log holds it); returns its record index.")
      .def("check_invariants", &Scene::check_invariants)
      .def("to_json", [](const Scene& s) { return model::serialize_scene(s); }, "The scene file's text.")
      .def("save", [](const Scene& s, const std::filesystem::path& path) { model::save_scene(s, path); },
           py::arg("path"), "Writes the scene file atomically.")
      .def("__copy__", [](const Scene& s) { return Scene(s); })
      .def("__repr__", [](const Scene& s) {
        return "<papercraft.Scene '" + s.name + "': " + std::to_string(s.components().size()) + " components>";
      });
}

}  // namespace

void bind_scene(py::module_& m) {
  bind_scene_class(m);
  m.def(
      "load_scene",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return model::load_scene(path);
      },
      py::arg("path"), "Reads a scene file and replays its logs (InputError naming the file, line and reason).");
  m.def("parse_scene", &model::parse_scene, py::arg("text"), py::arg("source") = "scene",
        py::arg("base_directory") = ".", "Parses a scene file's text; `source` names it in messages.");
  m.def("import_mesh", &import_mesh_file, py::arg("path"), py::kw_only(), py::arg("scale") = 1.0,
        py::arg("up") = "z", py::arg("develop") = true,
        "A mesh file (OBJ, OFF, PLY, STL) as a one-component scene, as `papercraft import` reads it.");
  m.def("mesh_scene", &import_mesh_arrays, py::arg("vertices"), py::arg("faces"), py::kw_only(),
        py::arg("name") = "mesh", py::arg("scale") = 1.0, py::arg("up") = "z", py::arg("develop") = true,
        "A mesh given as arrays (vertices (n, 3) in file units, faces as index lists) as a one-component scene.");
}

}  // namespace papercraft::python
