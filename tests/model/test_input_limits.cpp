// The readers' and the kernel's limits: JSON nested deeper than kMaxJsonDepth is refused where
// the text passes the limit, by every reader of the model (scenes, sessions, FOLD, single
// operations), and every operation that moves geometry refuses to leave the kernel's range
// (kGeometryRange), naming the operation, its index, the value and the bound, and leaving the
// component as it was.
#include <cmath>
#include <string>

#include "fixtures.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/json_reader.hpp"
#include "papercraft/common/limits.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/model/fold_format.hpp"
#include "papercraft/model/gestures.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::model::testing {
namespace {

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

// "source:1:C: arrays and objects nested more than 1000 deep", C being the column of the bracket
// that opens level 1001 of a one-line text whose first deep bracket, inside `enclosing` levels,
// is at column `first`.
std::string too_deep_at(const std::string& source, std::size_t first, std::size_t enclosing) {
  return source + ":1:" + std::to_string(first + kMaxJsonDepth - enclosing) +
         ": arrays and objects nested more than 1000 deep";
}

// The deep value sits where another type is expected, with keys after it, as the crash needed.
TEST(InputLimits, EveryReaderRefusesJsonNestedTooDeepWhereTheLimitIsPassed) {
  for (std::size_t depth : {std::size_t{100000}, std::size_t{1000000}}) {
    SCOPED_TRACE(depth);
    const std::string deep = nested(depth);
    const std::string scene_head = R"({"format":"papercraft3d-scene","version":1,"views":[{"name":"front","up":)";
    EXPECT_INPUT_ERROR(parse_scene(scene_head + deep + R"(,"eye":[0,0,1],"target":[0,0,0]}]})", "s.json"),
                       too_deep_at("s.json", scene_head.size() + 1, 3));
    const std::string session_head =
        R"({"format":"papercraft3d-gestures","version":1,"scene":{"format":"papercraft3d-scene","version":1,"name":)";
    const std::string session = session_head + deep + R"(,"description":"x"}})";
    EXPECT_FALSE(is_gesture_session(session));
    EXPECT_INPUT_ERROR(replay_session(session, "g.json"), too_deep_at("g.json", session_head.size() + 1, 2));
    const std::string fold_head = R"({"file_spec":1,"file_frames":[{"frame_inherit":true,"frame_parent":0}],"vertices_coords":)";
    EXPECT_INPUT_ERROR(parse_fold(fold_head + deep + R"(,"faces_vertices":[]})", "f.fold", {}),
                       too_deep_at("f.fold", fold_head.size() + 1, 1));
    const std::string op_head = R"({"op":"create_sheet","width_m":)";
    EXPECT_INPUT_ERROR(operation_from_json(op_head + deep + R"(,"height_m":1})", "op"), too_deep_at("op", op_head.size() + 1, 1));
  }
  // At the limit the value is read, and quoted briefly as the wrong type.
  EXPECT_INPUT_ERROR(parse_scene(R"({"format":"papercraft3d-scene","version":1,"name":)" + nested(kMaxJsonDepth - 1) + "}", "s.json"),
                     "s.json: field 'name' must be a string, not [[[[");
}

TEST(InputLimits, BracketsInStringsDoNotCountTowardsTheDepth) {
  const std::string text = R"({"format":"papercraft3d-scene","version":1,"name":"[[{\"[","x":)" + nested(2000) + "}";
  const std::size_t first = text.find("\"x\":") + 5;
  EXPECT_INPUT_ERROR(parse_scene(text, "s.json"), too_deep_at("s.json", first, 1));
}

Component sheet_of(double width_m, double height_m) {
  Component c;
  CreateSheet s;
  s.width_m = width_m;
  s.height_m = height_m;
  apply(c, s);
  return c;
}

// Applies `op` to `c`, expects the refusal `message`, and checks that `c` did not change.
void expect_refused(Component& c, const Operation& op, const std::string& message) {
  const Component before = c;
  EXPECT_INPUT_ERROR(apply(c, op), message);
  std::string difference;
  EXPECT_TRUE(Component::same_state(before, c, &difference)) << difference;
  EXPECT_EQ(c.log().size(), before.log().size());
}

constexpr const char* kSheetRange = "sheets must be 0.0001 m to 10000 m across (the kernel's range";

TEST(InputLimits, EveryOperationThatMovesGeometryStaysInTheKernelsRange) {
  Component empty;
  CreateSheet huge;
  huge.width_m = 2e4;
  huge.height_m = 1.0;
  expect_refused(empty, huge, std::string("operation 0 (create_sheet): makes the sheet 20000 m across; ") + kSheetRange);
  CreateSheet tiny;
  tiny.width_m = 5e-5;
  tiny.height_m = 5e-5;
  expect_refused(empty, tiny, std::string("operation 0 (create_sheet): makes the sheet 5e-05 m across; ") + kSheetRange);

  // A 0.1 m sheet may reach 1000 m from the origin.
  Component c = sheet_of(0.1, 0.1);
  for (double factor : {1e100, 1e300, 1e-100, 1e6}) {
    Scale s;
    s.factor = factor;
    expect_refused(c, s, "operation 1 (scale): scale factor " + format_significant(factor, 6) + " makes the sheet " +
                             format_significant(0.1 * factor, 6) + " m across; " + kSheetRange);
  }
  Transform far;
  far.translation = {1e9, 0.0, 0.0};
  expect_refused(c, far,
                 "operation 1 (transform): puts vertex v0 1e+09 m from the origin in the world, beyond the kernel's "
                 "range of 10000 sheet extents (1000 m for this 0.1 m sheet;");
  Transform turn_far;  // a rotation about a far pivot moves the sheet as far
  turn_far.angle_deg = 180.0;
  turn_far.pivot = {600.0, 0.0, 0.0};
  expect_refused(c, turn_far, "operation 1 (transform): puts vertex v0 1200 m from the origin in the world");
  Extend extend;
  extend.edge = EdgeSelector::near_material(0.1, 0.05);
  extend.p0 = PointSpec::material(std::ldexp(1.0, 31), 0.0);
  extend.p1 = PointSpec::material(std::ldexp(1.0, 31), 0.1);
  expect_refused(c, extend, "operation 1 (extend): puts vertex v4 2.14748e+09 m from the origin in the world");
  ExtendFace wall;
  wall.face = FaceSelector::containing_material(0.05, 0.05);
  wall.width_m = 5000.0;
  expect_refused(c, wall, "operation 1 (extend_face): puts vertex");
  ExtendComponent thick;
  thick.thickness_m = 5000.0;
  expect_refused(c, thick, "operation 1 (extend_component): puts vertex");

  // Inside the range everything still applies: 999 m away, scaled by 1000.
  Transform near;
  near.translation = {999.0, 0.0, 0.0};
  apply(c, near);
  Scale grow;
  grow.factor = 1000.0;
  grow.center = {999.0, 0.0, 0.0};
  apply(c, grow);
  c.check_invariants();
  EXPECT_DOUBLE_EQ(c.length_scale(), 100.0);

  ImportMesh mesh;
  mesh.positions = {{1e7, 0, 0}, {1e7 + 1, 0, 0}, {1e7, 1, 0}};
  mesh.faces = {{0, 1, 2}};
  Component imported;
  expect_refused(imported, mesh, "operation 0 (import_mesh): puts vertex v0 1e+07 m from the origin in the world");
}

// The mesh size bound (kMaxMeshPolygons, three vertices a polygon): a header that announces more
// is refused before anything is read; a file that has more is refused where it passes the bound.
TEST(InputLimits, MeshReadersRefuseMorePolygonsThanTheBoundBeforeHoldingThem) {
  const std::string why = " papercraft handles (about 1.5 kB of memory a face in import; simplify the mesh or split it into parts)";
  std::string off = "OFF\n3 5000001 0\n0 0 0\n1 0 0\n0 1 0\n";
  off.resize(off.size() + 8 * 5'000'001, ' ');
  EXPECT_INPUT_ERROR(parse_mesh(off, MeshFormat::Off, "big.off"), "big.off: 5000001 polygons: more than the 5000000" + why);
  // Counts the rest of the file could hold, at a byte an entry (PLY) or a shortest line (OFF).
  const std::string ply_body(5'000'004, '\0');
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                                "property float y\nproperty float z\nelement face 5000001\n"
                                "property list uchar int vertex_indices\nend_header\n" + ply_body,
                                MeshFormat::Ply, "big.ply"),
                     "big.ply: 5000001 polygons: more than the 5000000" + why);
  // Counts it could not hold: the file is cut short, and says so where it ends.
  EXPECT_INPUT_ERROR(parse_mesh("OFF\n3 5000001 0\n0 0 0\n1 0 0\n0 1 0\n", MeshFormat::Off, "short.off"),
                     "short.off: the header announces 5000001 faces, but the file ends after 0");
  // (A binary STL's count is checked against its size first; tests/extreme has one of the bound's
  // size.)
  // An OBJ says nothing ahead: the reader stops at the polygon past the bound.
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  obj.reserve(obj.size() + 8 * (kMaxMeshPolygons + 1));
  for (std::size_t k = 0; k <= kMaxMeshPolygons; ++k) obj += "f 1 2 3\n";
  EXPECT_INPUT_ERROR(parse_mesh(obj, MeshFormat::Obj, "big.obj"), "big.obj: 5000001 polygons: more than the 5000000" + why);
}

}  // namespace
}  // namespace papercraft::model::testing
