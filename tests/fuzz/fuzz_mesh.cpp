// Fuzz target: one mesh reader (model::parse_mesh, text and binary), chosen at compile time by
// PAPERCRAFT_FUZZ_MESH_FORMAT, then the import of what it read (prepare_mesh_import: welding,
// orientation, developability and the sheet) when the soup is small enough to keep runs fast.
#include "fuzz_harness.hpp"
#include "papercraft/model/mesh_io.hpp"

namespace {

// Larger soups spend the run in the development's solver, not in the reader.
constexpr std::size_t kMaxImportedPolygons = 64;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace papercraft;
  constexpr model::MeshFormat format = model::MeshFormat::PAPERCRAFT_FUZZ_MESH_FORMAT;
  fuzz::expect_input_error_only([&] {
    const model::PolygonSoup soup = model::parse_mesh(fuzz::as_text(data, size), format, "fuzz");
    if (soup.polygons.size() > kMaxImportedPolygons) return;
    model::prepare_mesh_import(soup, format, model::MeshImportOptions{}, "fuzz");
  });
  return 0;
}
