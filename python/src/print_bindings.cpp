// Unfolding and layout from Python (fab/print, §6.2-6.4): a scene or a mesh unfolded through its
// material coordinates (or face by face), its pieces with their guides packed on sheets
// (fab::unfold_and_pack, as `papercraft unfold` does), and the supported scene printed as
// `fabricate` prints it (fab::print_supported_scene). Pieces come back with NumPy arrays in mm.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/fab/print/fabrication.hpp"
#include "papercraft/fab/print/guides.hpp"
#include "papercraft/fab/print/layout.hpp"
#include "papercraft/fab/print/unfold.hpp"
#include "support_bindings.hpp"

namespace papercraft::python {

namespace {

// An unfolding laid out on sheets, with its guides (none without tabs).
struct LayoutResult {
  fab::Unfolding unfolding;
  fab::SheetLayout layout;
  fab::Guides guides;
  bool with_guides = true;
  std::string source;
  int assembly_steps = -1;  ///< print_supported_scene's assembly order; -1 for a bare unfolding
};

py::dict piece_dict(const LayoutResult& r, const fab::Piece& piece) {
  std::vector<Eigen::Vector2d> frame;
  for (const fab::PieceVertex& v : piece.vertices) frame.push_back(v.position_mm);
  py::list faces, outline;
  std::vector<int> face_ids;
  for (const fab::PieceFace& f : piece.faces) {
    faces.append(ints(f.corners));
    face_ids.push_back(static_cast<int>(f.source.index()));
  }
  for (const std::vector<int>& loop : piece.outline) outline.append(ints(loop));
  const fab::Placement& placement = r.layout.placements.at(static_cast<std::size_t>(piece.id));
  py::dict d;
  d["id"] = piece.id;
  d["source"] = piece.source;
  d["component"] = piece.component;
  d["vertices_mm"] = points2(frame);
  d["faces"] = faces;
  d["face_ids"] = ints(face_ids);
  d["outline"] = outline;
  d["folds"] = piece.folds.size();
  d["cut_edges"] = piece.cut_edges.size();
  d["area_mm2"] = piece.area_mm2;
  d["sheet"] = placement.sheet;
  d["rotation_rad"] = placement.rotation_rad;
  d["translation_mm"] = placement.translation_mm;
  d["sheet_vertices_mm"] = points2(r.layout.placed_vertices(piece));
  return d;
}

fab::FabricationSettings sheet_settings(const std::string& paper, double margin_mm, double spacing_mm) {
  fab::FabricationSettings settings;
  settings.sheet.paper = fab::parse_paper(paper);
  settings.sheet.margin_mm = margin_mm;
  settings.sheet.spacing_mm = spacing_mm;
  (void)settings.sheet.printable();  // validates the paper and margins
  return settings;
}

LayoutResult unfold(const model::Scene& scene, std::optional<double> scale, std::optional<double> size_mm,
                    const std::string& paper, double margin_mm, double spacing_mm, bool tabs,
                    const std::vector<std::string>& components) {
  const fab::FabricationSettings settings = sheet_settings(paper, margin_mm, spacing_mm);
  if (scale && size_mm) throw InputError("scale, size_mm", "give at most one of them");
  if (scale && !(*scale > 0.0)) throw InputError("scale " + std::to_string(*scale), "must be a positive number");
  fab::UnfoldOptions options;
  options.scale = scale.value_or(scene.settings.physical_scale);
  py::gil_scoped_release release;
  if (size_mm) options.scale = fab::scale_for_size(scene, *size_mm, components, "size_mm");
  fab::PackedPieces packed = fab::unfold_and_pack(
      [&](const fab::PrintableArea& area) {
        fab::UnfoldOptions limited = options;
        limited.printable = area;
        return fab::unfold_scene(scene, limited, components);
      },
      scene, settings, tabs);
  LayoutResult r;
  r.unfolding = std::move(packed.unfolding);
  r.layout = std::move(packed.layout);
  r.guides = std::move(packed.guides);
  r.with_guides = tabs;
  r.source = scene.name;
  return r;
}

LayoutResult print_supported(const Placement& p, const std::string& paper, double margin_mm, double spacing_mm) {
  const fab::FabricationSettings settings = sheet_settings(paper, margin_mm, spacing_mm);
  py::gil_scoped_release release;
  fab::Fabrication f = fab::print_supported_scene(*p.loaded, p.placed, settings);
  LayoutResult r;
  r.unfolding = std::move(f.unfolding);
  r.layout = std::move(f.layout);
  r.guides = std::move(f.guides);
  r.source = p.loaded->path.filename().string();
  r.assembly_steps = static_cast<int>(f.order.steps.size());
  return r;
}

}  // namespace

void bind_print(py::module_& m) {
  py::class_<LayoutResult>(m, "Layout", "Pieces unfolded (§6.3) and packed on sheets (§6.4), with their guides.")
      .def_property_readonly("scale", [](const LayoutResult& r) { return r.unfolding.scale; })
      .def_property_readonly("sheet_count", [](const LayoutResult& r) { return r.layout.sheet_count; })
      .def_property_readonly("paper_use", [](const LayoutResult& r) { return r.layout.paper_use(r.unfolding); })
      .def_property_readonly("face_count", [](const LayoutResult& r) { return r.unfolding.stats.faces; })
      .def_property_readonly("piece_count", [](const LayoutResult& r) { return r.unfolding.pieces.size(); })
      .def_property_readonly("guide_pairs", [](const LayoutResult& r) { return r.guides.pair_count(); })
      .def_property_readonly("assembly_steps", [](const LayoutResult& r) { return r.assembly_steps; })
      .def_property_readonly("total_area_mm2", [](const LayoutResult& r) { return r.unfolding.total_area_mm2(); })
      .def_property_readonly("pieces",
                             [](const LayoutResult& r) {
                               py::list out;
                               for (const fab::Piece& piece : r.unfolding.pieces) out.append(piece_dict(r, piece));
                               return out;
                             })
      .def(
          "check",
          [](const LayoutResult& r) {
            const std::string problem = fab::check_unfolding(r.unfolding);
            return problem.empty() ? fab::check_layout(r.unfolding, r.layout) : problem;
          },
          "'' or the first problem of the unfolding and the layout (exact predicates).")
      .def("to_json", [](const LayoutResult& r) { return json_text_to_python(fab::layout_to_json(r.unfolding, r.layout, r.source)); },
           "layout.json as a dict.")
      .def("guides_json", [](const LayoutResult& r) { return json_text_to_python(fab::guides_to_json(r.unfolding, r.guides)); },
           "guides.json as a dict.");
  m.def("unfold", &unfold, py::arg("scene"), py::kw_only(), py::arg("scale") = py::none(),
        py::arg("size_mm") = py::none(), py::arg("paper") = "letter", py::arg("margin_mm") = 10.0,
        py::arg("spacing_mm") = 2.0, py::arg("tabs") = true, py::arg("components") = std::vector<std::string>{},
        "Unfolds a scene (or the components named), adds glue tabs and packs the pieces, as `papercraft unfold`.");
  m.def("print_supported_scene", &print_supported, py::arg("placement"), py::kw_only(), py::arg("paper") = "letter",
        py::arg("margin_mm") = 10.0, py::arg("spacing_mm") = 2.0,
        "§6.2-6.4 on a placement's supported scene, as `fabricate` prints it.");
}

}  // namespace papercraft::python
