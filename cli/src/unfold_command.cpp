#include "unfold_command.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/fab/layout.hpp"
#include "papercraft/fab/unfold.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::cli {

int run_unfold(const UnfoldCommandOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  fab::SheetSpec spec;
  spec.paper = fab::parse_paper(o.paper);
  spec.margin_mm = o.margin_mm;
  spec.spacing_mm = o.spacing_mm;
  const fab::PrintableArea printable = spec.printable();  // validates
  if (o.scale < 0.0 || !std::isfinite(o.scale)) throw InputError("--scale", "must be positive");

  std::string ext = o.input.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.input, ec))
    throw InputError(o.input.string(), "no such file");

  fab::UnfoldOptions uo;
  uo.printable = printable;
  fab::Unfolding unfolding;
  if (ext == ".json") {
    const model::Scene scene = model::load_scene(o.input);
    uo.scale = o.scale > 0.0 ? o.scale : scene.settings.physical_scale;
    try {
      unfolding = fab::unfold_scene(scene, uo, o.components);
    } catch (const InputError& e) {
      throw e.within(o.input.string());
    }
  } else {
    if (!o.components.empty()) throw InputError("--component", "applies to scene files only");
    uo.scale = o.scale > 0.0 ? o.scale : 1.0;
    // The mesh's own checks name the file and the first bad polygon, edge or vertex.
    model::MeshImportOptions mo;
    const model::MeshImport m = model::import_mesh_file(o.input, mo);
    model::Component c;
    try {
      model::apply(c, m.mesh);
    } catch (const InputError& e) {
      throw e.within(o.input.string());
    }
    try {
      unfolding = fab::unfold_component(c, o.input.filename().string(), -1, uo);
    } catch (const InputError& e) {
      throw e.within(o.input.string());
    }
  }
  const fab::SheetLayout layout = fab::layout_pieces(unfolding, spec);
  if (const std::string problem = fab::check_layout(unfolding, layout); !problem.empty()) {
    throw InvariantError("layout check failed: " + problem);
  }
  if (const std::string problem = fab::check_unfolding(unfolding); !problem.empty()) {
    throw InvariantError("unfolding check failed: " + problem);
  }

  OutputSet out(o.output_dir);
  out.add_text("layout.json", fab::layout_to_json(unfolding, layout, o.input.filename().string()));
  for (int s = 0; s < layout.sheet_count; ++s) {
    out.add_text("sheet-" + std::to_string(s + 1) + ".svg",
                 fab::sheet_to_svg(unfolding, layout, s));
  }
  out.commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    std::size_t cuts = 0;
    for (const fab::Piece& p : unfolding.pieces) cuts += p.cut_edges.size();
    std::printf(
        "unfolded %s at scale %g: %zu faces -> %zu pieces (%zu cut edges: %zu overlap, %zu size, "
        "%zu development)\n",
        o.input.string().c_str(), unfolding.scale, unfolding.stats.faces, unfolding.pieces.size(),
        cuts / 2, unfolding.stats.cuts_overlap, unfolding.stats.cuts_size,
        unfolding.stats.cuts_development);
    std::printf("%d sheets of %s, paper use %.1f %% (%s), %.3f s\n", layout.sheet_count,
                printable.description.c_str(), 100.0 * layout.paper_use(unfolding),
                layout.heuristic.c_str(), seconds);
    std::printf("wrote %s/layout.json and %d SVG sheets\n", o.output_dir.string().c_str(),
                layout.sheet_count);
  }
  return 0;
}

}  // namespace papercraft::cli
