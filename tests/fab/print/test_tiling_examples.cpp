// The three example scenes (stage set, jungle, media centre) fabricated at their own scale (1) on
// Letter and A4 with their supports: faces larger than the sheet tiled (fab/print/tiling.hpp), every face
// on a sheet, folded back with the tape pairs matched, seams in fabricate.json and fewer on A3.
// About half a minute on this machine (the supports are placed once per scene): labelled slow.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "papercraft/fab/fabricate.hpp"
#include "papercraft/fab/print/fabrication.hpp"
#include "tiling_checks.hpp"

namespace papercraft::fab::testing {
namespace {

// The three example scenes at their own scale on Letter (their floors are 55-82 cm, one face each).
void example_scene_at_full_size(const char* file) {
  SCOPED_TRACE(file);
  const std::string path = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/" + file;
  const LoadedScene loaded = load_for_fabrication(path);
  ASSERT_EQ(loaded.scene.settings.physical_scale, 1.0);
  SupportOptions so = resolve_support_options(loaded.scene, {});
  so.resolution_px = 128;  // coarse visibility: the sheets need some supports only
  const PlacedSupports placed = place_supports(loaded, so);
  std::map<std::string, std::size_t> seams;
  for (const char* paper : {"letter", "a4", "a3"}) {
    FabricationSettings settings;
    settings.sheet.paper = parse_paper(paper);
    const Fabrication f = print_supported_scene(loaded, placed, settings);
    EXPECT_EQ(f.unfolding.scale, 1.0);
    EXPECT_FALSE(f.tiling.faces.empty());
    expect_every_face_on_a_sheet(f.tiling.scene, f);
    expect_folds_back_with_tape_pairs(f);
    const Json j = fabrication_json(loaded, placed, f, settings);
    EXPECT_EQ(j["tiling"]["seams"].get<std::size_t>(), f.tile_seams);
    EXPECT_EQ(j["tiling"]["tiles"].get<std::size_t>(), f.tiling.tile_count());
    seams[paper] = f.tile_seams;
    std::printf("%s at scale 1 on %s: %zu faces tiled into %zu tiles, %zu seams, %zu pieces on %d sheets\n", file, paper,
                f.tiling.faces.size(), f.tiling.tile_count(), f.tile_seams, f.unfolding.pieces.size(),
                f.layout.sheet_count);
  }
  EXPECT_LT(seams["a3"], seams["letter"]);
  EXPECT_LT(seams["a3"], seams["a4"]);
}

TEST(TilingExamples, TheThreeScenesFabricateAtScaleOneOnLetter) {
  example_scene_at_full_size("stage_set.json");
  example_scene_at_full_size("jungle.json");
  example_scene_at_full_size("media_centre.json");
}

}  // namespace
}  // namespace papercraft::fab::testing
