// Scene files: replay gives the same model bit for bit; save/load round trips exactly; every bad
// input gets an error naming the file, the component, the operation's index and the reason.
#include <filesystem>
#include <fstream>

#include "fixtures.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::model::testing {
namespace {

const char* kScene = R"({
  "format": "papercraft3d-scene", "version": 1, "name": "test", "units": "m",
  "settings": {"physical_scale": 0.5, "paper_type": "photo-paper",
               "ground": {"height_m": 0, "center_m": [0.1, 0.1], "size_m": [0.6, 0.5], "color": [0.8, 0.8, 0.8]}},
  "views": [{"name": "front", "eye": [0.1, -0.6, 0.4], "target": [0.1, 0.1, 0.05], "fov_deg": 35,
             "width_px": 320, "height_px": 240}],
  "components": [
    {"name": "wall", "color": [0.9, 0.2, 0.2], "back_color": [1, 1, 1], "log": [
      {"op": "create_sheet", "shape": "rectangle", "width_m": 0.2, "height_m": 0.3},
      {"op": "crease", "p0": [0.1, 0.0], "p1": [0.1, 0.3]},
      {"op": "crease", "p0": [0.0, 0.1], "p1": [0.2, 0.1]},
      {"op": "cut", "edge": [0.15, 0.1], "side": [0.15, 0.05], "mode": "new_component", "into": "tab"},
      {"op": "fold", "edge": {"material": [0.1, 0.2]}, "angle_deg": 90, "moving": [0.15, 0.2]},
      {"op": "extend", "edge": [0.0, 0.2], "p0": [-0.05, 0.1], "p1": [-0.05, 0.3]},
      {"op": "transform", "rotate_deg": 15, "axis": [0, 0, 1], "pivot": [0, 0, 0], "translate": [0.01, 0, 0]},
      {"op": "undo"}, {"op": "redo"}
    ]},
    {"name": "tab", "origin": {"component": "wall", "operation": 3}, "log": [
      {"op": "crease", "p0": [0.15, 0.0], "p1": [0.15, 0.1]},
      {"op": "fold", "edge": {"created_by": 0}, "angle_deg": 45, "direction": "mountain"}
    ]},
    {"name": "hex", "log": [{"op": "create_sheet", "shape": "polygon", "sides": 6, "radius_m": 0.05}]}
  ]
})";

TEST(SceneIO, ParsesSettingsViewsAndReplaysEveryLog) {
  const Scene s = parse_scene(kScene, "test.json");
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.settings.physical_scale, 0.5);
  EXPECT_EQ(s.settings.paper_type, "photo-paper");
  EXPECT_EQ(s.settings.ground.size_m, Eigen::Vector2d(0.6, 0.5));
  ASSERT_EQ(s.views.size(), 1u);
  EXPECT_EQ(s.view("front").width_px, 320);
  ASSERT_EQ(s.components().size(), 3u);
  EXPECT_EQ(s.components()[1].name, "tab");  // file order, though made by the cut
  const SceneComponent& tab = s.component("tab");
  ASSERT_TRUE(tab.origin.has_value());
  EXPECT_EQ(tab.origin->operation, 3u);
  EXPECT_EQ(tab.color, Eigen::Vector3d(0.9, 0.2, 0.2));  // inherited from its source
  EXPECT_EQ(tab.component.live_face_count(), 3u);
  EXPECT_EQ(s.component("wall").component.live_face_count(), 3u);
  EXPECT_EQ(s.component("wall").back_color, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(s.component("wall").component.log().size(), 9u);
}

TEST(SceneIO, SameFileGivesTheSameModelBitForBitAndRoundTrips) {
  const Scene a = parse_scene(kScene, "a.json");
  const Scene b = parse_scene(kScene, "b.json");
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    std::string difference;
    EXPECT_TRUE(Component::same_state(a.components()[i].component, b.components()[i].component, &difference))
        << difference;
  }
  const std::string text = serialize_scene(a);
  const Scene c = parse_scene(text, "saved.json");
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    std::string difference;
    EXPECT_TRUE(Component::same_state(a.components()[i].component, c.components()[i].component, &difference))
        << a.components()[i].name << ": " << difference;
  }
  EXPECT_EQ(serialize_scene(c), text);  // deterministic, and stable under save/load
}

TEST(SceneIO, OperationJsonRoundTrips) {
  Fold f;
  f.edge = EdgeSelector::created_by(3);
  f.angle_deg = -12.345678901234567;
  f.moving_side = FaceSelector::containing(Eigen::Vector3d(0.1, 0.2, 0.3));
  const Operation back = operation_from_json(operation_to_json(f));
  EXPECT_TRUE(back == Operation(f));
}

TEST(SceneIO, SavesAtomically) {
  const Scene s = parse_scene(kScene, "test.json");
  const auto dir = std::filesystem::temp_directory_path() / "papercraft_scene_io_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  save_scene(s, dir / "saved.json");
  EXPECT_EQ(read_text_file(dir / "saved.json"), serialize_scene(s));
  EXPECT_THROW(save_scene(s, dir / "missing" / "x.json"), InputError);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
  std::filesystem::remove_all(dir);
}

std::string with_log(const std::string& ops) {
  return R"({"format": "papercraft3d-scene", "version": 1, "components": [
  {"name": "sheet", "log": [
    {"op": "create_sheet", "shape": "rectangle", "width_m": 0.2, "height_m": 0.3},
    {"op": "crease", "p0": [0.1, 0.0], "p1": [0.1, 0.3]})" +
         ops + "]}]}";
}

TEST(SceneIO, BadInputNamesTheFileOperationAndReason) {
  EXPECT_INPUT_ERROR(parse_scene("{\n  \"format\": \"papercraft3d-scene\",\n  \"version\": 1,,\n}", "bad.json"),
                     "bad.json:3:16: malformed JSON");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "twist", "angle_deg": 3})"), "s.json"),
                     "s.json: components[0] ('sheet'): operation 2: field 'op' names an unknown operation 'twist'");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "crease", "face": 1, "p0": [0.5, 0], "p1": [0.5, 0.3]})"), "s.json"),
                     "s.json: components[0] ('sheet'): operation 2 (crease): the crease line through (0.5, 0) and (0.5, 0.3) misses face f1");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "fold", "edge": [0.0, 0.1], "angle_deg": 90})"), "s.json"),
                     "operation 2 (fold): edge e3 is a boundary edge; fold needs a crease or fold edge");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "fold", "edge": [0.1, 0.1], "angle_deg": 1e999})"), "s.json"),
                     "s.json: malformed JSON: number overflow parsing '1e999'");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "fold", "edge": [0.1, 0.1], "angle_deg": NaN})"), "s.json"),
                     "malformed JSON");
  EXPECT_INPUT_ERROR(parse_scene(R"({"format": "papercraft3d-scene", "version": 1, "components": [
      {"name": "flat", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.2, "height_m": 0}]}]})", "z.json"),
                     "z.json: components[0] ('flat'): operation 0 (create_sheet): sheet height is 0 m; a sheet needs positive size (zero-area sheet)");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "fold", "edge": [0.1, 0.1], "angel_deg": 90})"), "s.json"),
                     "needs the field 'angle_deg'");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "fold", "edge": [0.1, 0.1], "angle_deg": 9, "angel": 1})"), "s.json"),
                     "has an unknown field 'angel'");
  EXPECT_INPUT_ERROR(parse_scene(R"({"format": "papercraft3d-scene", "version": 7, "components": []})", "v.json"),
                     "v.json: field 'version' is 7; this program reads version 1");
  EXPECT_INPUT_ERROR(parse_scene(R"({"format": "other", "version": 1, "components": []})", "f.json"),
                     "field 'format' must be 'papercraft3d-scene'");
  EXPECT_INPUT_ERROR(parse_scene(R"({"format": "papercraft3d-scene", "version": 1, "components": [],
      "views": [{"name": "v", "eye": [0, 0, 1], "target": [0, 0, 0]}]})", "w.json"),
                     "w.json: views[0]: view 'v': up is zero or parallel to the viewing direction");
  EXPECT_INPUT_ERROR(parse_scene(R"({"format": "papercraft3d-scene", "version": 1, "components": [],
      "views": [{"name": "v", "eye": [0, -1, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov_deg": 400.5}]})", "w.json"),
                     "w.json: views[0]: view 'v': fov_deg must be in (0, 180), not 400.5");
  EXPECT_INPUT_ERROR(parse_scene(R"({"format": "papercraft3d-scene", "version": 1, "components": [
      {"name": "a", "log": []}, {"name": "a", "log": []}]})", "d.json"), "'a' is used by two components");
  EXPECT_INPUT_ERROR(load_scene("/nonexistent/scene.json"), "/nonexistent/scene.json: no such file");
}

// A message quotes the start of an offending value; a value nested 900 deep (under the readers'
// limit, tests/model/test_input_limits.cpp) is quoted by its first characters without being
// serialised whole.
TEST(SceneIO, DeeplyNestedValueIsQuotedByItsPrefix) {
  const std::string deep = std::string(900, '[') + std::string(900, ']');
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "fold", "edge": [0.1, 0.1], "angle_deg": )" + deep + "}"), "s.json"),
                     "operation 2: field 'angle_deg' must be a number, not " + std::string(57, '[') + "...");
  EXPECT_INPUT_ERROR(parse_scene(with_log(R"(, {"op": "fold", "edge": [0.1, 0.1], "angle_deg": [1, {"a": "b"}, true]})"), "s.json"),
                     R"(field 'angle_deg' must be a number, not [1,{"a":"b"},true])");
}

TEST(SceneIO, UndoingACutThatMadeAComponentWithOperationsIsRefused) {
  Scene s = parse_scene(kScene, "test.json");
  // Undo the transform, the extension and the fold; the next undo is the cut that made "tab".
  for (int i = 0; i < 3; ++i) s.apply("wall", Undo{});
  EXPECT_INPUT_ERROR(s.apply("wall", Undo{}), "would discard component 'tab' and its 2 applied operations");
  s.apply("tab", Undo{});
  s.apply("tab", Undo{});
  s.apply("wall", Undo{});  // now allowed: tab had no operations left applied
  EXPECT_FALSE(s.has_component("tab"));
  s.apply("wall", Redo{});
  EXPECT_TRUE(s.has_component("tab"));
}

}  // namespace
}  // namespace papercraft::model::testing
