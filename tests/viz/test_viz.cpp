// viz/: .vtp files read back by VTK, and real offscreen renders (run under xvfb-run).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/viz/field_render.hpp"
#include "papercraft/viz/render.hpp"
#include "papercraft/viz/vtk_export.hpp"

namespace papercraft::viz {
namespace {

namespace fs = std::filesystem;
using model::Scene;

Scene default_scene() { return model::load_scene(fs::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes/planar_demo.json"); }

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("papercraft_viz_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// One red square sheet seen from straight above (front) or below (back).
Scene red_square() {
  return model::parse_scene(R"({"format": "papercraft3d-scene", "version": 1,
    "views": [{"name": "above", "eye": [0.05, 0.05, 0.5], "target": [0.05, 0.05, 0], "up": [0, 1, 0],
               "fov_deg": 30, "width_px": 64, "height_px": 48},
              {"name": "below", "eye": [0.05, 0.05, -0.5], "target": [0.05, 0.05, 0], "up": [0, 1, 0],
               "fov_deg": 30, "width_px": 64, "height_px": 48}],
    "components": [{"name": "sq", "color": [0.9, 0.1, 0.1], "back_color": [0.1, 0.1, 0.9], "log": [
      {"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.1}]}]})",
                            "red.json");
}

TEST(Vtp, FacesAndEdgesReadBackWithTheirCounts) {
  const Scene scene = default_scene();
  std::size_t faces = 0, vertices = 0, edges = 0;
  for (const auto& sc : scene.components()) {
    faces += sc.component.live_face_count();
    vertices += sc.component.live_vertices().size();
    edges += sc.component.live_edges().size();
  }
  const fs::path dir = scratch("vtp");
  write_faces_vtp(scene, dir / "scene.vtp");
  write_edges_vtp(scene, dir / "edges.vtp");
  const VtpCounts f = read_vtp_counts(dir / "scene.vtp");
  EXPECT_EQ(f.polygons, static_cast<long long>(faces));
  EXPECT_EQ(f.points, static_cast<long long>(vertices));
  EXPECT_EQ(f.lines, 0);
  const VtpCounts e = read_vtp_counts(dir / "edges.vtp");
  EXPECT_EQ(e.lines, static_cast<long long>(edges));
  EXPECT_EQ(e.polygons, 0);
  // Deterministic bytes.
  write_faces_vtp(scene, dir / "again.vtp");
  EXPECT_EQ(read_text_file(dir / "scene.vtp"), read_text_file(dir / "again.vtp"));
}

TEST(Vtp, FieldMeshesWithAndWithoutTrianglesReadBack) {
  FieldMesh cloud;
  cloud.points = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0.05)};
  cloud.point_scalars.push_back({"distance_mm", {0.5, 2.5, 1.0}});
  const fs::path dir = scratch("field_vtp");
  write_field_vtp(cloud, dir / "cloud.vtp");
  const VtuSummary c = read_vtp_summary(dir / "cloud.vtp");
  EXPECT_EQ(c.points, 3);
  EXPECT_EQ(c.cells, 3) << "one vertex cell a point";
  EXPECT_DOUBLE_EQ(c.max_point_magnitude("distance_mm"), 2.5);
  EXPECT_EQ(read_vtp_counts(dir / "cloud.vtp").polygons, 0);
  FieldMesh mesh = cloud;
  mesh.triangles = {{0, 1, 2}};
  write_field_vtp(mesh, dir / "mesh.vtp");
  EXPECT_EQ(read_vtp_counts(dir / "mesh.vtp").polygons, 1);
  write_field_vtp(mesh, dir / "again.vtp");
  EXPECT_EQ(read_text_file(dir / "mesh.vtp"), read_text_file(dir / "again.vtp"));
}

TEST(Render, FrontAndBackOfTheSheetShowTheirColours) {
  ASSERT_TRUE(display_available()) << "run under xvfb-run -a";
  const Scene scene = red_square();
  RenderOptions options;
  options.show_ground = false;
  options.show_edges = false;
  const Image above = render(scene, scene.view("above"), options);
  ASSERT_EQ(above.width, 64);
  ASSERT_EQ(above.height, 48);
  const int cx = 32, cy = 24;
  EXPECT_GT(above.at(cx, cy, 0), 150);  // red front
  EXPECT_LT(above.at(cx, cy, 2), 80);
  EXPECT_EQ(above.at(0, 0, 0), 255);  // white background in the corner
  const Image below = render(scene, scene.view("below"), options);
  EXPECT_GT(below.at(cx, cy, 2), 150);  // blue back side
  EXPECT_LT(below.at(cx, cy, 0), 80);
}

TEST(Render, TexturedFrontAndPlainBack) {
  ASSERT_TRUE(display_available()) << "run under xvfb-run -a";
  const fs::path dir = scratch("texture");
  // A 2 x 2 checker (red, blue / blue, red) written with OpenImageIO through write_png.
  Image checker;
  checker.width = checker.height = 2;
  checker.rgb = {255, 0, 0, 0, 0, 255, 0, 0, 255, 255, 0, 0};
  write_png(checker, dir / "checker.png");
  const Scene scene = model::parse_scene(R"({"format": "papercraft3d-scene", "version": 1,
    "views": [{"name": "above", "eye": [0.05, 0.05, 0.5], "target": [0.05, 0.05, 0], "up": [0, 1, 0],
               "fov_deg": 12, "width_px": 96, "height_px": 96},
              {"name": "below", "eye": [0.05, 0.05, -0.5], "target": [0.05, 0.05, 0], "up": [0, 1, 0],
               "fov_deg": 12, "width_px": 96, "height_px": 96}],
    "appearances": [{"name": "checker", "color": [1, 1, 1], "texture": "checker.png", "texture_size_m": 0.1}],
    "components": [{"name": "sq", "back_color": [0.1, 0.8, 0.1], "log": [
      {"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.1},
      {"op": "paint", "appearance": "checker"}]}]})",
                                         "textured.json", dir.string());
  RenderOptions options;
  options.show_ground = false;
  options.show_edges = false;
  const Image above = render(scene, scene.view("above"), options);
  // Quarter points of the sheet show the checker's colours: red-ish at (1/4, 1/4), blue-ish at
  // (3/4, 1/4) of the sheet (texture rows run from the bottom).
  auto redder = [&](const Image& im, int x, int y) { return im.at(x, y, 0) > im.at(x, y, 2) + 60; };
  auto bluer = [&](const Image& im, int x, int y) { return im.at(x, y, 2) > im.at(x, y, 0) + 60; };
  const int lo = 48 - 18, hi = 48 + 18;  // sheet spans about 48 +- 35 px at this field of view
  EXPECT_TRUE(bluer(above, lo, lo) || redder(above, lo, lo));
  EXPECT_NE(redder(above, lo, hi), redder(above, hi, hi)) << "neighbouring checker cells differ";
  EXPECT_EQ(redder(above, lo, hi), redder(above, hi, lo)) << "diagonal checker cells agree";
  const Image below = render(scene, scene.view("below"), options);
  for (int x : {lo, hi}) {
    for (int y : {lo, hi}) EXPECT_GT(below.at(x, y, 1), below.at(x, y, 0) + 60) << "the plain green back";
  }
}

TEST(Render, DefaultSceneViewsDifferAndRepeatExactly) {
  ASSERT_TRUE(display_available()) << "run under xvfb-run -a";
  const Scene scene = default_scene();
  RenderOptions options;
  options.width_px = 320;
  options.height_px = 240;
  const Image front = render(scene, scene.view("front"), options);
  const Image top = render(scene, scene.view("top"), options);
  EXPECT_NE(front.rgb, top.rgb);
  // Renders one after another (each its own window, all on the process's one X connection, so
  // none meets Xvfb resetting itself) repeat byte for byte: no multisampling, and llvmpipe's
  // result does not depend on how its threads are scheduled (docs/reliability-faults.md).
  for (int i = 0; i < 6; ++i) {
    const bool again_front = i % 2 == 0;
    const Image again = render(scene, scene.view(again_front ? "front" : "top"), options);
    EXPECT_EQ(again.rgb, again_front ? front.rgb : top.rgb) << "render " << i;
  }
  // The backdrop (sky blue, [0.55, 0.72, 0.9]) fills the upper middle of the front view.
  const int x = 160, y = 90;
  EXPECT_GT(front.at(x, y, 2), front.at(x, y, 0) + 30) << "expected the blue backdrop";
  std::size_t non_white = 0;
  for (std::size_t i = 0; i < front.rgb.size(); i += 3) non_white += front.rgb[i] < 250 || front.rgb[i + 2] < 250;
  EXPECT_GT(non_white, front.rgb.size() / 3 / 3);
}

TEST(Render, PngRoundTripsThroughOpenImageIO) {
  ASSERT_TRUE(display_available()) << "run under xvfb-run -a";
  const Scene scene = red_square();
  const Image image = render(scene, scene.view("above"));
  const fs::path dir = scratch("png");
  write_png(image, dir / "above.png");
  const Image back = read_image(dir / "above.png");
  EXPECT_EQ(back.width, image.width);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_THROW(write_png(image, dir / "missing" / "x.png"), InputError);
}

TEST(Render, WithoutADisplayTheErrorSaysHowToRun) {
  const char* saved = std::getenv("DISPLAY");
  const std::string display = saved ? saved : "";
  ::unsetenv("DISPLAY");
  const Scene scene = red_square();
  try {
    render(scene, scene.view("above"));
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("xvfb-run -a"), std::string::npos) << e.what();
  }
  if (!display.empty()) ::setenv("DISPLAY", display.c_str(), 1);
  RenderOptions bad;
  bad.width_px = 10;
  EXPECT_THROW(bad.validate(), InputError);
}

}  // namespace
}  // namespace papercraft::viz
