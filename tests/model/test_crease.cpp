// crease = SPLIT (§4.1, §4.4 and Fig. 5): hand-computed results.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fixtures.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::model::testing {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

TEST(Crease, SplitsARectangleAsInFigure5) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  // v0..v3 corners, e0 bottom, e1 right, e2 top, e3 left, f0 the sheet.
  ASSERT_EQ(c.live_faces().size(), 2u);
  const OperationRecord& r = c.records()[1];
  EXPECT_EQ(r.created.vertices, (std::vector<VertexId>{VertexId(4), VertexId(5)}));
  EXPECT_EQ(r.created.edges.size(), 5u);
  EXPECT_EQ(r.created.faces, (std::vector<FaceId>{FaceId(1), FaceId(2)}));
  EXPECT_EQ(r.hidden.faces, (std::vector<FaceId>{FaceId(0)}));
  EXPECT_EQ(r.hidden.edges, (std::vector<EdgeId>{EdgeId(0), EdgeId(2)}));
  EXPECT_EQ(r.changed.edges, (std::vector<EdgeId>{EdgeId(1), EdgeId(3)}));
  EXPECT_TRUE(r.changed.faces.empty());
  ASSERT_EQ(r.line_edges.size(), 1u);
  // New vertices on the bottom and top edges, in 3D and on the sheet.
  EXPECT_EQ(c.position(VertexId(4)), Vector3d(0.1, 0.0, 0.0));
  EXPECT_EQ(c.position(VertexId(5)), Vector3d(0.1, 0.3, 0.0));
  EXPECT_EQ(c.material(VertexId(5)), Vector2d(0.1, 0.3));
  // History (§4.4): the parent is hidden, children link back; children[0] is left of p0 -> p1.
  const Face& parent = c.face(FaceId(0));
  EXPECT_EQ(parent.state, ElementState::Hidden);
  EXPECT_EQ(parent.hidden_by, 1u);
  EXPECT_EQ(c.face(parent.children[0]).parent, FaceId(0));
  EXPECT_LT(c.face_material_centroid(parent.children[0]).x(), 0.1);
  EXPECT_GT(c.face_material_centroid(parent.children[1]).x(), 0.1);
  const Edge& bottom = c.edge(EdgeId(0));
  EXPECT_EQ(bottom.state, ElementState::Hidden);
  EXPECT_EQ(c.edge(bottom.children[0]).vertices, (std::array<VertexId, 2>{VertexId(0), VertexId(4)}));
  const Edge& line = c.edge(r.line_edges[0]);
  EXPECT_EQ(line.kind, EdgeKind::Crease);
  EXPECT_EQ(line.fold_angle_rad, 0.0);
  EXPECT_NEAR(c.face_area(FaceId(1)), 0.03, 1e-16);
  EXPECT_NEAR(c.face_area(FaceId(2)), 0.03, 1e-16);
}

TEST(Crease, RunsThroughTheWholeFlatRegion) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  checked(c, crease_m(0.0, 0.15, 0.2, 0.15));
  EXPECT_EQ(c.live_faces().size(), 4u);
  // The crossing of the two lines is one shared vertex.
  const VertexId centre = vertex_at(c, 0.1, 0.15);
  int faces_at_centre = 0;
  for (FaceId f : c.live_faces()) {
    for (VertexId v : c.face(f).vertices) faces_at_centre += v == centre;
    EXPECT_NEAR(c.face_area(f), 0.1 * 0.15, 1e-16);
  }
  EXPECT_EQ(faces_at_centre, 4);
  EXPECT_EQ(c.records()[2].line_edges.size(), 2u);
}

TEST(Crease, FaceScopeLeavesANeighbourWithAStraightAngleVertex) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  Crease only = crease_m(0.0, 0.15, 0.2, 0.15, Crease::Scope::Face);
  only.face = FaceSelector::containing_material(0.05, 0.05);
  checked(c, only);
  EXPECT_EQ(c.live_faces().size(), 3u);
  const FaceId right = resolve(c, FaceSelector::containing_material(0.15, 0.15));
  EXPECT_EQ(c.face(right).vertices.size(), 5u);  // gained (0.1, 0.15) on the shared crease
  EXPECT_EQ(c.records()[2].changed.faces, (std::vector<FaceId>{right}));
}

TEST(Crease, ThroughCornersMakesNoNewVertex) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.0, 0.0, 0.2, 0.3));
  EXPECT_EQ(c.live_faces().size(), 2u);
  EXPECT_TRUE(c.records()[1].created.vertices.empty());
  for (FaceId f : c.live_faces()) EXPECT_EQ(c.face(f).vertices.size(), 3u);
}

TEST(Crease, WorldPointsOnATiltedSheetGiveTheSameSplitAsMaterialPoints) {
  Component a, b;
  for (Component* c : {&a, &b}) {
    checked(*c, rectangle(0.2, 0.3));
    Transform t;
    t.axis = Vector3d(1, 0, 0);
    t.angle_deg = 30.0;
    t.translation = Vector3d(0.5, -0.2, 0.1);
    checked(*c, t);
  }
  checked(a, crease_m(0.05, 0.0, 0.15, 0.3));
  // The same line as world points on the tilted sheet.
  const FaceFrame frame = b.face_frame(b.live_faces()[0]);
  Crease world;
  world.p0 = PointSpec::world(frame.to_world(Vector2d(0.05, 0.0)));
  world.p1 = PointSpec::world(frame.to_world(Vector2d(0.15, 0.3)));
  checked(b, world);
  ASSERT_EQ(a.live_faces().size(), b.live_faces().size());
  for (VertexId v : a.live_vertices()) {
    EXPECT_NEAR((a.material(v) - b.material(v)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((a.position(v) - b.position(v)).norm(), 0.0, 1e-15);
  }
}

TEST(Crease, BadLinesAreRefusedAndChangeNothing) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  const Component before = c;
  Crease miss = crease_m(0.5, 0.0, 0.5, 0.3);
  miss.face = FaceSelector::by_id(FaceId(1));
  EXPECT_INPUT_ERROR(apply(c, miss), "operation 2 (crease): the crease line through (0.5, 0) and (0.5, 0.3) misses face f1");
  EXPECT_INPUT_ERROR(apply(c, crease_m(0.0, 0.0, 0.0, 0.3)), "runs along existing edges");
  EXPECT_INPUT_ERROR(apply(c, crease_m(0.05, 0.1, 0.05, 0.1)), "coincide");
  EXPECT_INPUT_ERROR(apply(c, crease_m(0.1 + 1e-8, 0.0, 0.1 + 1e-8, 0.3)), "sliver");
  Crease hidden = crease_m(0.0, 0.1, 0.2, 0.1);
  hidden.face = FaceSelector::by_id(FaceId(0));
  EXPECT_INPUT_ERROR(apply(c, hidden), "face f0 was split by operation 1 into f2 and f1");
  Crease unknown = hidden;
  unknown.face = FaceSelector::by_id(FaceId(40));
  EXPECT_INPUT_ERROR(apply(c, unknown), "f40: no such face");
  Crease off_plane;
  off_plane.p0 = PointSpec::world(Vector3d(0.05, 0.0, 0.01));
  off_plane.p1 = PointSpec::world(Vector3d(0.05, 0.3, 0.01));
  off_plane.face = FaceSelector::by_id(FaceId(2));
  EXPECT_INPUT_ERROR(apply(c, off_plane), "0.01 m from the plane of face f2");
  Crease nan = crease_m(std::nan(""), 0.0, 0.1, 0.3);
  EXPECT_INPUT_ERROR(apply(c, nan), "non-finite");
  std::string difference;
  EXPECT_TRUE(Component::same_state(before, c, &difference)) << difference;
  EXPECT_EQ(c.log().size(), before.log().size());
}

TEST(Crease, ACrossingWithinTheFeatureToleranceOfAVertexIsRefused) {
  // The line runs along the square's diagonal, 7e-13 m to the side of it: beyond the snap
  // tolerance (the corners are not on the line) but it would cut edges 7e-13 m from a corner.
  Component c;
  checked(c, rectangle(0.025, 0.025));
  const Component before = c;
  const double off = 7e-13;
  EXPECT_INPUT_ERROR(apply(c, crease_m(off, 0.0, 0.025, 0.025 - off)),
                     "which would leave an edge shorter than 2.5e-08 m");
  std::string difference;
  EXPECT_TRUE(Component::same_state(before, c, &difference)) << difference;
  // At the tolerance the crossing is accepted.
  checked(c, crease_m(3e-8, 0.0, 0.025, 0.025 - 3e-8));
  EXPECT_EQ(c.live_face_count(), 2u);
}

// fuzz_kernel's findings (tests/data/kernel): a crease on an example scene's component crossing
// an edge within 1e-11 m of its vertex was accepted and left an edge too short for its direction,
// so the stored fold angle of that edge no longer matched the one its faces make.
class FuzzFinding : public ::testing::TestWithParam<const char*> {};

TEST_P(FuzzFinding, EveryStepKeepsTheInvariantsAndTheLastCreaseIsRefused) {
  const std::filesystem::path dir = std::filesystem::path(PAPERCRAFT_SOURCE_DIR);
  std::ifstream in(dir / "tests/data/kernel" / GetParam());
  const nlohmann::json finding = nlohmann::json::parse(in);
  const Scene scene = load_scene((dir / "data/scenes" / (finding.at("scene").get<std::string>() + ".json")).string());
  Component c = scene.component(finding.at("component").get<std::string>()).component;
  const auto& steps = finding.at("steps");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const Operation op = operation_from_json(steps[k].at("operation").dump());
    if (!steps[k].at("refused").get<bool>()) {
      checked(c, op);
      continue;
    }
    const Component before = c;
    EXPECT_THROW(model::apply(c, op), InputError);
    std::string difference;
    EXPECT_TRUE(Component::same_state(before, c, &difference)) << difference;
  }
  EXPECT_INPUT_ERROR(model::apply(c, operation_from_json(steps.back().at("operation").dump())),
                     "which would leave an edge shorter than");
}

INSTANTIATE_TEST_SUITE_P(Kernel, FuzzFinding,
                         ::testing::Values("fold-angle-drift-1.json", "fold-angle-drift-2.json",
                                           "fold-angle-drift-3.json"));

}  // namespace
}  // namespace papercraft::model::testing
