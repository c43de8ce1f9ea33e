// The main job (scripts/demo) end to end: build a scene and render every key view
// (runs under xvfb-run).
#include <gtest/gtest.h>

#include "cli_helpers.hpp"
#include "papercraft/viz/render.hpp"

namespace papercraft::cli::testing {
namespace {

namespace fs = std::filesystem;

TEST(CliRender, BuildRendersEveryKeyView) {
  const fs::path dir = scratch("render") / "out";
  const CommandResult r = run("build " + planar_demo_scene() + " --render --width 256 --height 192 -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* view : {"front", "top", "corner"}) {
    const fs::path png = dir / ("planar_demo_" + std::string(view) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    const viz::Image image = viz::read_image(png);
    EXPECT_EQ(image.width, 256);
    EXPECT_EQ(image.height, 192);
  }
}

TEST(CliRender, EveryExampleSceneBuildsAndRenders) {
  for (const char* name : {"stage_set", "jungle", "media_centre"}) {
    const fs::path dir = scratch(std::string("example_") + name);
    const std::string scene = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/" + name + ".json";
    const CommandResult r = run("build " + scene + " --render --width 160 --height 120 -o " + (dir / "out").string());
    ASSERT_EQ(r.status, 0) << r.output;
    std::size_t pngs = 0;
    for (const auto& entry : fs::directory_iterator(dir / "out")) pngs += entry.path().extension() == ".png";
    EXPECT_GE(pngs, 2u) << name;
    EXPECT_TRUE(fs::exists(dir / "out" / "textures")) << name << ": textures copied beside the OBJ";
  }
}

TEST(CliRender, RenderWritesOnePng) {
  const fs::path dir = scratch("render_one");
  const CommandResult r = run("render " + planar_demo_scene() + " --view corner --width 200 --height 150 -o " +
                    (dir / "corner.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const viz::Image image = viz::read_image(dir / "corner.png");
  EXPECT_EQ(image.width, 200);
  std::size_t coloured = 0;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    coloured += image.rgb[i] != image.rgb[i + 1] || image.rgb[i + 1] != image.rgb[i + 2];
  }
  EXPECT_GT(coloured, image.rgb.size() / 3 / 10) << "the paper's colours should show";
}

}  // namespace
}  // namespace papercraft::cli::testing
