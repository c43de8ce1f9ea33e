// §4.2 assembly: pins, tapes, groups, moves, scale, duplicates, colours and textures, and their
// scene-file form (replayed bit for bit; saving writes the moves into the logs).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fixtures.hpp"
#include "papercraft/model/scene.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::model::testing {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Two sheets: "a" (0.1 square at the origin, flat) and "b" (0.2 x 0.1, stood up in the plane
// x = 1, facing +x).
Scene two_sheets() {
  Scene s;
  s.add_component("a");
  s.apply("a", rectangle(0.1, 0.1));
  s.add_component("b");
  s.apply("b", rectangle(0.2, 0.1));
  s.apply("b", Transform{Vector3d::UnitY(), 90.0, Vector3d::Zero(), Vector3d(1.0, 0.0, 0.0)});
  return s;
}

FaceAnchor anchor(const std::string& component, double u, double v) {
  return {component, FaceSelector::containing_material(u, v), Vector2d(u, v)};
}

Vector3d world(const Scene& s, const std::string& name, double u, double v) {
  const Component& c = s.component(name).component;
  return c.position(vertex_at(c, u, v, 1e-9));
}

TEST(Assembly, PinPutsOneFaceOnAnotherNormalsAligned) {
  Scene s = two_sheets();
  Pin p;
  p.a = anchor("a", 0.05, 0.05);
  p.b = anchor("b", 0.15, 0.05);
  s.pin(p, true);
  s.check_invariants();
  const Vector3d nb = s.anchor_normal(p.b);
  EXPECT_LE((s.anchor_normal(p.a) - nb).norm(), 1e-12);
  EXPECT_LE((s.anchor_point(p.a) - (s.anchor_point(p.b) + 1e-4 * nb)).norm(), 1e-12);
  ASSERT_EQ(s.pins.size(), 1u);
  EXPECT_EQ(s.attached("a"), (std::vector<std::string>{"a", "b"}));
  // The motion is in a's log, b has not moved.
  EXPECT_TRUE(std::holds_alternative<Transform>(s.component("a").component.log().back()));
  EXPECT_EQ(s.component("b").component.log().size(), 2u);
  // Once attached, moving a onto b again would tear the assembly.
  EXPECT_INPUT_ERROR(s.pin(p, true), "is already attached to 'b'");
}

TEST(Assembly, PinFlipRotateAndOffset) {
  Scene s = two_sheets();
  Pin p;
  p.a = anchor("a", 0.05, 0.05);
  p.b = anchor("b", 0.15, 0.05);
  p.flip = true;
  p.rotate_deg = 90.0;
  p.offset_m = Vector2d(0.01, 0.02);
  p.gap_m = 0.0;
  s.pin(p, true);
  const Vector3d nb = s.anchor_normal(p.b);
  EXPECT_LE((s.anchor_normal(p.a) + nb).norm(), 1e-12);  // on b's back side
  const Component& b = s.component("b").component;
  const FaceFrame frame = b.face_frame(resolve(b, p.b.face));
  EXPECT_LE((s.anchor_point(p.a) - frame.to_world(Vector2d(0.16, 0.07))).norm(), 1e-12);
  // Glued front down on b's front instead: normals opposite, a above b.
  Scene t = two_sheets();
  Pin q = p;
  q.flip = false;
  q.front_down = true;
  q.gap_m = 1e-3;
  t.pin(q, true);
  EXPECT_LE((t.anchor_normal(q.a) + nb).norm(), 1e-12);
  EXPECT_GT((t.anchor_point(q.a) - t.anchor_point(q.b)).dot(nb), 0.0);
  // Turned 90° about the pin axis: a's edge directions swapped within b's plane.
  const Vector3d a_edge = world(s, "a", 0.1, 0.0) - world(s, "a", 0.0, 0.0);
  EXPECT_NEAR(std::abs(a_edge.dot(nb)), 0.0, 1e-12);
}

TEST(Assembly, TapeJoinsTwoEdgesAtAnAngle) {
  for (double angle : {0.0, 90.0, -45.0}) {
    Scene s = two_sheets();
    Tape t;
    t.a = {"a", EdgeSelector::near_material(0.05, 0.0)};   // a's bottom edge
    t.b = {"b", EdgeSelector::near_material(0.1, 0.1)};    // b's top edge
    t.angle_deg = angle;
    t.slide_m = 0.02;
    s.tape(t, true);
    s.check_invariants();
    // a's edge lies on b's edge, midpoints slid apart by 0.02 along it.
    const Vector3d b0 = world(s, "b", 0.0, 0.1), b1 = world(s, "b", 0.2, 0.1);
    const Vector3d a0 = world(s, "a", 0.0, 0.0), a1 = world(s, "a", 0.1, 0.0);
    const Vector3d d = (b1 - b0).normalized();
    EXPECT_LE(((a0 - b0) - (a0 - b0).dot(d) * d).norm(), 1e-12);
    EXPECT_LE(((a1 - b0) - (a1 - b0).dot(d) * d).norm(), 1e-12);
    // b traverses its top edge from (0.2, 0.1) to (0, 0.1): the slide runs that way, and a's edge
    // the other way, as the two faces of one sheet's interior edge do.
    const Vector3d b_traversal = -d;
    EXPECT_NEAR((0.5 * (a0 + a1) - 0.5 * (b0 + b1)).dot(b_traversal), 0.02, 1e-12);
    EXPECT_LE(((a1 - a0).normalized() + b_traversal).norm(), 1e-12);
    // The dihedral between the faces is the tape angle: a's centre seen from b's edge.
    const Component& b = s.component("b").component;
    const Component& a = s.component("a").component;
    const Vector3d nb = b.face_normal(FaceId(0));
    const Vector3d ub = nb.cross(b_traversal);
    const Vector3d ua = a.face_centroid(FaceId(0)) - 0.5 * (a0 + a1);
    const double measured = std::atan2(ua.dot(nb), -ua.dot(ub)) * 180.0 / kPi;
    EXPECT_NEAR(measured, angle, 1e-9);
  }
}

TEST(Assembly, GroupsMoveScaleAndPaintTogether) {
  Scene s = two_sheets();
  s.add_component("c");
  s.apply("c", rectangle(0.05, 0.05));
  s.define_group("pair", {"a", "c"});
  const Vector3d a0 = world(s, "a", 0.1, 0.0), c0 = world(s, "c", 0.05, 0.0);
  s.move("pair", Transform{Vector3d::UnitZ(), 90.0, Vector3d::Zero(), Vector3d(0, 0, 0.5)});
  EXPECT_LE((world(s, "a", 0.1, 0.0) - Vector3d(0, 0.1, 0.5)).norm(), 1e-12);
  EXPECT_LE((world(s, "c", 0.05, 0.0) - Vector3d(0, 0.05, 0.5)).norm(), 1e-12);
  (void)a0;
  (void)c0;
  s.scale("pair", 2.0, Vector3d(0, 0, 0.5));
  EXPECT_LE((world(s, "a", 0.2, 0.0) - Vector3d(0, 0.2, 0.5)).norm(), 1e-12);
  Appearance red;
  red.name = "red";
  red.color = Vector3d(1, 0, 0);
  s.add_appearance(red);
  s.paint("pair", std::nullopt, "red");
  for (const char* name : {"a", "c"}) {
    const Component& c = s.component(name).component;
    for (FaceId f : c.live_faces()) EXPECT_EQ(c.face(f).appearance, 0);
  }
  EXPECT_INPUT_ERROR(s.paint("pair", std::nullopt, "blue"), "appearance 'blue': no such appearance (the scene has 'red')");
  EXPECT_INPUT_ERROR(s.move("nobody", Transform{}), "'nobody': is neither a component nor a group");
  EXPECT_INPUT_ERROR(s.define_group("pair", {"b"}), "the name is used twice");
  EXPECT_EQ(s.attached("c"), (std::vector<std::string>{"c", "a"}));
}

TEST(Assembly, DuplicatesCopyGeometryAndInternalRelations) {
  Scene s = two_sheets();
  s.apply("a", crease_m(0.05, 0.0, 0.05, 0.1));
  s.apply("a", fold_m(0.05, 0.05, 90.0, 0.075, 0.05));
  Pin p;
  p.a = anchor("a", 0.025, 0.05);
  p.b = anchor("b", 0.15, 0.05);
  s.pin(p, true);
  s.define_group("set", {"a", "b"});
  const std::vector<std::string> copies = s.duplicate("set", "_2");
  EXPECT_EQ(copies, (std::vector<std::string>{"a_2", "b_2"}));
  ASSERT_EQ(s.pins.size(), 2u);
  EXPECT_EQ(s.pins[1].a.component, "a_2");
  s.check_invariants();
  const Component& a = s.component("a").component;
  const Component& a2 = s.component("a_2").component;
  for (VertexId v : a.live_vertices()) EXPECT_EQ(a.position(v), a2.position(v));
  EXPECT_TRUE(a2.log().empty());
  EXPECT_EQ(s.component("a_2").origin->kind, ComponentOrigin::Kind::Duplicate);
  // The copy is independent.
  s.move("set_2", Transform{Vector3d::UnitZ(), 0.0, Vector3d::Zero(), Vector3d(0, 1, 0)});
  EXPECT_EQ(s.component("a").component.position(VertexId(0)), a.position(VertexId(0)));
  EXPECT_INPUT_ERROR(s.duplicate("a", "b"), "a component named 'b' exists");
}

std::filesystem::path write_ppm(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const auto path = dir / "checker.ppm";
  std::ofstream out(path);
  out << "P3\n4 2\n255\n";  // 4 x 2 pixels: twice as wide as high
  for (int i = 0; i < 8; ++i) out << (i % 2 ? "255 255 255\n" : "0 0 0\n");
  return path;
}

TEST(Assembly, TexturesAreReadAndMappedThroughTheSheet) {
  const auto dir = std::filesystem::temp_directory_path() / "papercraft_textures";
  write_ppm(dir);
  Scene s;
  s.base_directory = dir.string();
  Appearance a;
  a.name = "checker";
  a.texture = "checker.ppm";
  a.texture_size_m = 0.2;
  a.texture_offset_m = Vector2d(0.1, 0.0);
  s.add_appearance(a);
  const Appearance& added = s.appearances.at(0);
  EXPECT_EQ(added.texture_width_px, 4);
  EXPECT_EQ(added.texture_height_px, 2);
  EXPECT_LE((added.texture_coordinates(Vector2d(0.3, 0.1)) - Vector2d(1.0, 1.0)).norm(), 1e-15);
  Appearance turned = added;
  turned.name = "turned";
  turned.texture_rotate_deg = 90.0;
  s.add_appearance(turned);
  EXPECT_LE((s.appearances[1].texture_coordinates(Vector2d(0.1, 0.2)) - Vector2d(1.0, 0.0)).norm(), 1e-15);
  Appearance missing;
  missing.name = "missing";
  missing.texture = "nowhere.png";
  EXPECT_INPUT_ERROR(s.add_appearance(missing), "nowhere.png: no such texture image");
}

const char* kAssembled = R"({
  "format": "papercraft3d-scene", "version": 1,
  "appearances": [{"name": "sky", "color": [0.5, 0.7, 0.9]},
                  {"name": "checker", "color": [1, 1, 1], "texture": "checker.ppm", "texture_size_m": 0.05}],
  "components": [
    {"name": "wall", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.3, "height_m": 0.2},
                             {"op": "transform", "rotate_deg": 90, "axis": [1, 0, 0], "translate": [0, 0.3, 0]}]},
    {"name": "sign", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.05},
                             {"op": "paint", "appearance": "checker"}]},
    {"name": "flap", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.3, "height_m": 0.04}]},
    {"name": "sign_copy", "origin": {"duplicate_of": "sign", "operation": 2},
     "log": [{"op": "transform", "translate": [0, 0, 0.3]}]}
  ],
  "assembly": [
    {"op": "pin", "a": {"component": "sign", "point": [0.05, 0.025]}, "b": {"component": "wall", "point": [0.15, 0.1]}},
    {"op": "tape", "a": {"component": "flap", "edge": [0.15, 0.04]}, "b": {"component": "wall", "edge": [0.15, 0.0]},
     "angle_deg": 90, "direction": "mountain"},
    {"op": "group", "name": "backdrop", "members": ["wall", "sign", "flap"]},
    {"op": "rotate", "target": "backdrop", "about_pin": {"component": "wall", "point": [0.0, 0.0]}, "angle_deg": 10},
    {"op": "paint", "target": "wall", "appearance": "sky"},
    {"op": "texture_mapping", "appearance": "checker", "size_m": 0.025, "rotate_deg": 30},
    {"op": "duplicate", "source": "flap", "as": "flap_copy"}
  ]
})";

// §4.2's temporary pins and tapes as pivots, and translations within a face's plane or along an
// edge, as scene-file assembly entries; positions worked out by hand.
TEST(Assembly, TemporaryPivotsRotateAndTranslateAsWorkedOutByHand) {
  const std::string head = R"({"format": "papercraft3d-scene", "version": 1, "components": [
    {"name": "a", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.2, "height_m": 0.1}]},
    {"name": "b", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.1},
                          {"op": "transform", "translate": [0.3, 0.0, 0.0]}]}],
    "assembly": [)";
  auto b_point = [&](const std::string& entry, double u, double v) {
    const Scene s = parse_scene(head + entry + "]}", "pivots.json");
    return world(s, "b", u, v);
  };
  // A temporary tape: b turns 90 degrees about its own right edge (x = 0.4, along y). Its left
  // edge, 0.1 from that line, ends 0.1 above or below it.
  const Vector3d turned = b_point(R"({"op": "rotate", "target": "b", "about_edge": {"component": "b", "edge": [0.1, 0.05]},
                                      "angle_deg": 90})", 0.0, 0.0);
  EXPECT_NEAR(turned.x(), 0.4, 1e-12);
  EXPECT_NEAR(turned.y(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(turned.z()), 0.1, 1e-12);
  EXPECT_NEAR(world(parse_scene(head + R"({"op": "rotate", "target": "b", "about_edge": {"component": "b", "edge": [0.1, 0.05]},
                                           "angle_deg": 90}]})", "pivots.json"), "b", 0.1, 0.0).x(), 0.4, 1e-12)
      << "the hinge stays put";
  // A temporary pin on a's face at (0.1, 0.05): the axis is a's normal through that point, so b's
  // corner (0.3, 0, 0) turns 90 degrees in the ground plane about (0.1, 0.05), staying at distance
  // sqrt(0.2^2 + 0.05^2) and at z = 0.
  const Vector3d pinned = b_point(R"({"op": "rotate", "target": "b", "about_pin": {"component": "a", "point": [0.1, 0.05]},
                                      "angle_deg": 90})", 0.0, 0.0);
  EXPECT_NEAR(pinned.z(), 0.0, 1e-12);
  const Vector3d r = pinned - Vector3d(0.1, 0.05, 0.0);
  EXPECT_NEAR(r.norm(), std::hypot(0.2, 0.05), 1e-12);
  EXPECT_NEAR(r.dot(Vector3d(0.2, -0.05, 0.0)), 0.0, 1e-12) << "a quarter turn";
  // Within a's plane by (0.01, 0.02) in its face frame: b moves 0.0224 without leaving z = 0.
  const Vector3d slid = b_point(R"({"op": "translate", "target": "b", "in_face": {"component": "a", "point": [0.1, 0.05]},
                                    "offset_m": [0.01, 0.02]})", 0.0, 0.0);
  EXPECT_NEAR(slid.z(), 0.0, 1e-12);
  EXPECT_NEAR((slid - Vector3d(0.3, 0.0, 0.0)).norm(), std::hypot(0.01, 0.02), 1e-12);
  // Along a's lower edge (y = 0, along x) by 0.03.
  const Vector3d along = b_point(R"({"op": "translate", "target": "b", "along_edge": {"component": "a", "edge": [0.1, 0.0]},
                                     "distance_m": 0.03})", 0.0, 0.0);
  EXPECT_NEAR(std::abs(along.x() - 0.3), 0.03, 1e-12);
  EXPECT_NEAR(along.y(), 0.0, 1e-12);
  EXPECT_NEAR(along.z(), 0.0, 1e-12);
}

TEST(Assembly, SceneFilesReplayAssemblyAndSaveItIntoTheLogs) {
  const auto dir = std::filesystem::temp_directory_path() / "papercraft_assembly_scene";
  write_ppm(dir);
  const Scene first = parse_scene(kAssembled, "assembled.json", dir.string());
  EXPECT_EQ(first.components().size(), 5u);
  EXPECT_EQ(first.pins.size(), 1u);
  EXPECT_EQ(first.tapes.size(), 1u);
  EXPECT_EQ(first.groups.size(), 1u);
  EXPECT_DOUBLE_EQ(first.appearances[1].texture_size_m, 0.025);
  EXPECT_EQ(first.component("sign_copy").component.face(FaceId(0)).appearance, 1);
  EXPECT_EQ(first.component("wall").component.face(FaceId(0)).appearance, 0);
  // Saved, the moves and paint are log entries and the relations stay; loading that file gives
  // the same components, and saving it again the same bytes.
  const std::string saved = serialize_scene(first);
  const Scene second = parse_scene(saved, "saved.json", dir.string());
  ASSERT_EQ(second.components().size(), first.components().size());
  for (std::size_t i = 0; i < first.components().size(); ++i) {
    std::string difference;
    EXPECT_EQ(second.components()[i].name, first.components()[i].name);
    EXPECT_TRUE(Component::same_state(first.components()[i].component, second.components()[i].component, &difference))
        << first.components()[i].name << ": " << difference;
  }
  EXPECT_EQ(second.pins, first.pins);
  EXPECT_EQ(second.tapes, first.tapes);
  EXPECT_EQ(serialize_scene(second), saved);
}

TEST(Assembly, BadAssemblyEntriesNameTheEntry) {
  auto with = [](const std::string& entry) {
    return std::string(R"({"format": "papercraft3d-scene", "version": 1, "components": [
      {"name": "a", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.1}]},
      {"name": "b", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.1}]}],
      "assembly": [)") + entry + "]}";
  };
  EXPECT_INPUT_ERROR(parse_scene(with(R"({"op": "glue"})"), "s.json"), "s.json: assembly[0]: field 'op' names an unknown assembly operation 'glue'");
  EXPECT_INPUT_ERROR(parse_scene(with(R"({"op": "pin", "a": {"component": "a", "point": [0.05, 0.05]}, "b": {"component": "zz", "point": [0, 0]}})"), "s.json"),
                     "assembly[0] (pin): component 'zz': no such component");
  EXPECT_INPUT_ERROR(parse_scene(with(R"({"op": "pin", "a": {"component": "a", "point": [0.05, 0.05]}, "b": {"component": "b", "point": [0.5, 0.5]}})"), "s.json"),
                     "no face contains material point (0.5, 0.5)");
  EXPECT_INPUT_ERROR(parse_scene(with(R"({"op": "paint", "target": "a", "appearance": "gold"})"), "s.json"),
                     "assembly[0] (paint): appearance 'gold': no such appearance");
  EXPECT_INPUT_ERROR(parse_scene(with(R"({"op": "duplicate", "source": "a", "as": "b"})"), "s.json"),
                     "a component named 'b' exists");
  // A member listed twice would be duplicated twice under one name (fuzz_scene's finding: the
  // scene was accepted and its written form refused).
  EXPECT_INPUT_ERROR(parse_scene(with(R"({"op": "group", "name": "g", "members": ["a", "b", "a"]})"), "s.json"),
                     "s.json: assembly[0] (group): group 'g': member 'a' is listed twice");
  EXPECT_INPUT_ERROR(parse_scene(R"({"format": "papercraft3d-scene", "version": 1,
      "appearances": [{"name": "t", "texture": "missing.png"}], "components": []})", "s.json"),
                     "s.json: appearances[0]: appearance 't': missing.png: no such texture image");
}

// fuzz_scene's finding as it was found: the jungle, mutated so that the palm's group lists
// palm_leaf_5 twice before the group is duplicated with the suffix "_b" (and, earlier, the
// tiger's group tiger_leg_2 twice, which is where the reader now stops).
TEST(Assembly, TheFuzzedSceneWhoseGroupListsAMemberTwiceIsRefused) {
  const std::string source = std::string(PAPERCRAFT_SOURCE_DIR);
  std::ifstream in(source + "/tests/data/scenes_fuzzed/group-member-twice.json", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 40000u);
  // Its textures are the example scenes' (the fuzzer read it beside data/scenes).
  EXPECT_INPUT_ERROR(parse_scene(text, "fuzzed.json", source + "/data/scenes"),
                     "fuzzed.json: assembly[20] (group): group 'tiger': member 'tiger_leg_2' is listed twice");
}

}  // namespace
}  // namespace papercraft::model::testing
