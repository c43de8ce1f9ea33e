// The §4.1 tools (corner, edge and angled folds, bends, symmetric folds and bends, moving the peak,
// bridges, multi-face extensions) and §4.2 scale and paint, against hand-computed geometry. Every
// result passes the kernel invariants and keeps zero angle defect; every tool undoes exactly.
#include "fixtures.hpp"
#include "papercraft/model/analysis.hpp"

namespace papercraft::model::testing {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double deg(double rad) { return rad * 180.0 / kPi; }

void expect_at(const Component& c, double u, double v, const Vector3d& world, double tol = 1e-12) {
  const Vector3d p = c.position(vertex_at(c, u, v, 1e-9));
  EXPECT_LE((p - world).norm(), tol) << "material (" << u << ", " << v << ") is at (" << p.transpose()
                                     << "), expected (" << world.transpose() << ")";
}

// Applies, checks invariants and zero angle defect, checks undo/redo exactness, keeps the result.
ApplyResult tool(Component& c, const Operation& op) {
  const Component before = c;
  ApplyResult r = checked(c, op);
  EXPECT_LE(angle_defects(c).max_abs_rad, 1e-9) << operation_name(op);
  const Component after = c;
  std::string difference;
  checked(c, Undo{});
  EXPECT_TRUE(Component::same_state(before, c, &difference)) << operation_name(op) << " undo: " << difference;
  checked(c, Redo{});
  EXPECT_TRUE(Component::same_state(after, c, &difference)) << operation_name(op) << " redo: " << difference;
  return r;
}

Component sheet(double w, double h) {
  Component c;
  checked(c, rectangle(w, h));
  return c;
}

TEST(Tools, CornerFoldPutsTheCornerOnTheEndPoint) {
  Component c = sheet(0.2, 0.3);
  CornerFold f;
  f.p_start = PointSpec::material(0.2, 0.0);
  f.p_end = PointSpec::material(0.1, 0.05);
  tool(c, f);
  // The corner turned 180° about the perpendicular bisector: it lies on p_end, on the front.
  expect_at(c, 0.2, 0.0, Vector3d(0.1, 0.05, 0.0));
  const EdgeId line = c.records().back().line_edges.at(0);
  EXPECT_DOUBLE_EQ(c.edge(line).fold_angle_rad, kPi);
  EXPECT_EQ(c.records().back().chain->kind, StripChain::Kind::Single);
  expect_at(c, 0.0, 0.3, Vector3d(0.0, 0.3, 0.0));  // the far corner stays
}

TEST(Tools, EdgeFoldTurnsTheGrabbedStripAboutTheFingersMidpoints) {
  Component c = sheet(0.2, 0.3);
  EdgeFold f;
  f.p0_start = PointSpec::material(0.05, 0.0);
  f.p0_end = PointSpec::material(0.05, 0.1);
  f.p1_start = PointSpec::material(0.15, 0.0);
  f.p1_end = PointSpec::material(0.15, 0.1);
  f.turn = Turn::Mountain;
  tool(c, f);
  // l_fold is y = 0.05; the bottom strip folds under the sheet (mountain), flat.
  expect_at(c, 0.0, 0.0, Vector3d(0.0, 0.1, 0.0));
  expect_at(c, 0.2, 0.0, Vector3d(0.2, 0.1, 0.0));
  EXPECT_DOUBLE_EQ(c.edge(c.records().back().line_edges.at(0)).fold_angle_rad, -kPi);
}

TEST(Tools, AngledFoldFromAnAngleAndFromAProjectedPoint) {
  for (int variant = 0; variant < 2; ++variant) {
    Component c = sheet(0.2, 0.3);
    AngledFold f;
    f.p0_start = PointSpec::material(0.2, 0.15);
    f.p1_end = PointSpec::material(0.15, 0.15);  // l_fold: x = 0.15
    if (variant == 0) {
      f.angle_deg = 90.0;
    } else {
      // Off the plane through p0_start normal to l_fold: projection removes the y offset.
      f.p0_end = Vector3d(0.15, 0.31, 0.05);
    }
    tool(c, f);
    expect_at(c, 0.2, 0.0, Vector3d(0.15, 0.0, 0.05));
    EXPECT_NEAR(deg(c.edge(c.records().back().line_edges.at(0)).fold_angle_rad), 90.0, 1e-12);
  }
}

Bend right_edge_bend(int strips, Bend::Mode mode) {
  Bend b;
  b.p0_start = PointSpec::material(0.2, 0.05);
  b.p1_end = PointSpec::material(0.1, 0.05);  // l_fold: x = 0.1, D = 0.1
  b.target_m = Vector2d(0.05, 0.05);
  b.strips = strips;
  b.mode = mode;
  return b;
}

TEST(Tools, EnergyBendReachesItsTargetWithStripsThatKeepTheirTotalWidth) {
  Component c = sheet(0.2, 0.1);
  tool(c, right_edge_bend(8, Bend::Mode::Energy));
  // The grabbed edge (u = 0.2) is at s = 0.05, h = 0.05 from l_fold.
  expect_at(c, 0.2, 0.0, Vector3d(0.15, 0.0, 0.05), 1e-9);
  expect_at(c, 0.2, 0.1, Vector3d(0.15, 0.1, 0.05), 1e-9);
  const StripChain& chain = *c.records().back().chain;
  ASSERT_EQ(chain.lines.size(), 8u);
  EXPECT_EQ(chain.kind, StripChain::Kind::Bend);
  EXPECT_DOUBLE_EQ(chain.offsets_m.front(), 0.0);
  EXPECT_NEAR(chain.total_width_m, 0.1, 1e-15);
  for (std::size_t k = 1; k < chain.offsets_m.size(); ++k) EXPECT_GT(chain.offsets_m[k], chain.offsets_m[k - 1]);
  EXPECT_LT(chain.offsets_m.back(), 0.1);
  EXPECT_EQ(c.live_face_count(), 9u);
  // The flat part before l_fold stays.
  expect_at(c, 0.0, 0.0, Vector3d::Zero());
}

TEST(Tools, CylinderBendHasEqualStripsAndEqualTurns) {
  Component c = sheet(0.2, 0.1);
  tool(c, right_edge_bend(6, Bend::Mode::Cylinder));
  expect_at(c, 0.2, 0.0, Vector3d(0.15, 0.0, 0.05), 1e-12);
  const StripChain& chain = *c.records().back().chain;
  for (std::size_t k = 1; k < chain.offsets_m.size(); ++k) {
    EXPECT_NEAR(chain.offsets_m[k] - chain.offsets_m[k - 1], 0.1 / 6, 1e-15);
  }
  for (std::size_t k = 2; k < chain.angles_rad.size(); ++k) {
    EXPECT_NEAR(chain.angles_rad[k], chain.angles_rad[1], 1e-15);
  }
}

SymmetricFold pinch(bool curved) {
  SymmetricFold f;
  f.p0_start = PointSpec::material(0.1, 0.05);
  f.p1_start = PointSpec::material(0.2, 0.05);  // w_orig = 0.05
  f.p0_end = PointSpec::material(0.12, 0.05);
  f.p1_end = PointSpec::material(0.18, 0.05);   // w_bend = 0.03
  f.curved = curved;
  return f;
}

TEST(Tools, SymmetricFoldRaisesAPeakAndMovesTheOuterPartsInwards) {
  Component c = sheet(0.3, 0.1);
  tool(c, pinch(false));
  // θ = acos(0.03 / 0.05), h_bend = 0.05 sin θ = 0.04; the bases land on the end points.
  expect_at(c, 0.15, 0.0, Vector3d(0.15, 0.0, 0.04));
  expect_at(c, 0.10, 0.0, Vector3d(0.12, 0.0, 0.0));
  expect_at(c, 0.20, 0.1, Vector3d(0.18, 0.1, 0.0));
  expect_at(c, 0.0, 0.0, Vector3d(0.02, 0.0, 0.0));
  expect_at(c, 0.3, 0.1, Vector3d(0.28, 0.1, 0.0));
  const auto& angles = c.records().back().chain->angles_rad;
  EXPECT_NEAR(angles[0], std::acos(0.6), 1e-15);
  EXPECT_NEAR(angles[1], -2 * std::acos(0.6), 1e-15);
}

TEST(Tools, SymmetricBendCurvesBothHalvesAndKeepsTheOuterPartsFlat) {
  Component c = sheet(0.3, 0.1);
  tool(c, pinch(true));
  expect_at(c, 0.10, 0.0, Vector3d(0.12, 0.0, 0.0), 1e-9);
  expect_at(c, 0.20, 0.0, Vector3d(0.18, 0.0, 0.0), 1e-9);
  expect_at(c, 0.3, 0.1, Vector3d(0.28, 0.1, 0.0), 1e-9);
  const Vector3d peak = c.position(vertex_at(c, 0.15, 0.0, 1e-9));
  EXPECT_NEAR(peak.x(), 0.15, 1e-9);  // symmetric
  EXPECT_GT(peak.z(), 0.03);
  // Smoothly out of the outer parts: the first turn is about one interior turn, not a crease.
  const StripChain& chain = *c.records().back().chain;
  EXPECT_EQ(chain.lines.size(), 9u);  // 4 strips a half: base, 3, peak, 3, base
  EXPECT_LT(std::abs(chain.angles_rad[0] - chain.angles_rad[1]), 0.2);
  // The right outer part lies flat on the ground, facing up.
  const FaceId right = resolve(c, FaceSelector::containing_material(0.25, 0.05));
  EXPECT_LE((c.face_normal(right) - Vector3d::UnitZ()).norm(), 1e-9);
}

TEST(Tools, MovePeakAdjustsTheBendAfterwards) {
  Component c = sheet(0.3, 0.1);
  tool(c, pinch(true));
  const std::uint32_t record = static_cast<std::uint32_t>(c.applied_count() - 1);
  const Vector3d peak = c.position(vertex_at(c, 0.15, 0.0, 1e-9));
  MovePeak move;
  move.operation = record;
  move.offset_m = Vector2d(0.006, -0.004);
  tool(c, move);
  const Vector3d moved = c.position(vertex_at(c, 0.15, 0.0, 1e-9));
  EXPECT_LE((moved - (peak + Vector3d(0.006, 0.0, -0.004))).norm(), 1e-9);
  const FaceId right = resolve(c, FaceSelector::containing_material(0.25, 0.05));
  EXPECT_LE((c.face_normal(right) - Vector3d::UnitZ()).norm(), 1e-9);
  EXPECT_NEAR(c.position(vertex_at(c, 0.3, 0.0)).z(), 0.0, 1e-9);

  Component flat = sheet(0.3, 0.1);
  tool(flat, pinch(false));
  MovePeak up;
  up.operation = 1;
  up.offset_m = Vector2d(0.0, 0.005);
  tool(flat, up);
  EXPECT_NEAR(flat.position(vertex_at(flat, 0.15, 0.0)).z(), 0.045, 1e-12);
  up.offset_m = Vector2d(0.01, 0.0);
  EXPECT_INPUT_ERROR(apply(flat, up), "only vertically");
}

TEST(Tools, BridgeSpansTwoParallelWalls) {
  Component c = sheet(0.3, 0.1);
  checked(c, crease_m(0.1, 0.0, 0.1, 0.1));
  checked(c, crease_m(0.2, 0.0, 0.2, 0.1));
  checked(c, fold_m(0.1, 0.05, 90.0, 0.05, 0.05));   // left wall up at x = 0.1
  checked(c, fold_m(0.2, 0.05, 90.0, 0.25, 0.05));   // right wall up at x = 0.2
  Bridge b;
  b.edge = EdgeSelector::near_material(0.0, 0.05);  // the left wall's top edge
  b.to_a = Vector3d(0.2, 0.0, 0.1);
  b.to_b = Vector3d(0.2, 0.1, 0.1);
  Bridge skew = b;
  skew.to_b = Vector3d(0.2, 0.1, 0.15);
  EXPECT_INPUT_ERROR(apply(c, skew), "is not flat");
  tool(c, b);
  const FaceId roof = c.records().back().created.faces.at(0);
  EXPECT_NEAR(c.face_area(roof), 0.01, 1e-15);
  EXPECT_LE((c.face_normal(roof) - Vector3d::UnitZ()).cross(Vector3d::UnitZ()).norm(), 1e-12);
  // The far corners land on the right wall's top edge.
  expect_at(c, -0.1, 0.0, Vector3d(0.2, 0.0, 0.1));
  expect_at(c, -0.1, 0.1, Vector3d(0.2, 0.1, 0.1));
}

// Top corners of walls (vertices not on the base face) that coincide in pairs.
void expect_walls_meet(const Component& c, std::size_t expected_pairs) {
  const auto created = c.records().back().created.vertices;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < created.size(); ++i) {
    for (std::size_t j = i + 1; j < created.size(); ++j) {
      pairs += (c.position(created[i]) - c.position(created[j])).norm() < 1e-12;
    }
  }
  EXPECT_EQ(pairs, expected_pairs);
}

TEST(Tools, ExtendFaceBuildsMitredWallsThatMeet) {
  for (double angle : {90.0, 60.0}) {
    Component c = sheet(0.1, 0.1);
    ExtendFace e;
    e.face = FaceSelector::by_id(FaceId(0));
    e.width_m = 0.03;
    e.angle_deg = angle;
    tool(c, e);
    EXPECT_EQ(c.live_face_count(), 5u);
    expect_walls_meet(c, 4);  // each corner: the two walls' side edges end together
    const double h = 0.03 * std::sin(angle * kPi / 180.0);
    for (VertexId v : c.records().back().created.vertices) EXPECT_NEAR(c.position(v).z(), h, 1e-12);
  }
  Component flat = sheet(0.1, 0.1);
  ExtendFace e;
  e.face = FaceSelector::by_id(FaceId(0));
  e.width_m = 0.02;
  tool(flat, e);  // angle 0: flat rectangles around the face
  EXPECT_NEAR(total_live_area(flat), 0.01 + 4 * 0.002, 1e-15);
  e.width_m = -0.01;
  EXPECT_INPUT_ERROR(apply(flat, e), "must be positive");
}

TEST(Tools, ExtendComponentAddsThicknessAlongTheOriginalNormal) {
  Component c = sheet(0.2, 0.1);
  ExtendComponent e;
  e.thickness_m = 0.01;
  tool(c, e);
  expect_walls_meet(c, 4);
  for (VertexId v : c.records().back().created.vertices) EXPECT_NEAR(c.position(v).z(), 0.01, 1e-15);
  // On a bend, every strip's wall rises along the flat part's normal (§4.1: "extended along its
  // original normal prior to the added curvature").
  Component bent = sheet(0.2, 0.1);
  checked(bent, right_edge_bend(4, Bend::Mode::Cylinder));
  e.thickness_m = -0.005;
  tool(bent, e);
  for (VertexId v : bent.records().back().created.vertices) {
    // Each new vertex is an old boundary vertex moved by -0.005 z.
    bool found = false;
    for (VertexId w : bent.live_vertices()) {
      found = found || (bent.position(w) - (bent.position(v) + Vector3d(0, 0, 0.005))).norm() < 1e-12;
    }
    EXPECT_TRUE(found) << to_string(v);
  }
}

TEST(Tools, ScaleGrowsTheSheetWithTheModel) {
  Component c = sheet(0.2, 0.3);
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  checked(c, fold_m(0.1, 0.15, 90.0, 0.15, 0.15));
  Scale s;
  s.factor = 2.0;
  s.center = Vector3d(0.1, 0.0, 0.0);
  tool(c, s);
  expect_at(c, 0.4, 0.0, Vector3d(0.1, 0.0, 0.2));  // the moving corner (0.2, 0) scaled
  EXPECT_DOUBLE_EQ(c.length_scale(), 0.6);
  s.factor = 0.0;
  EXPECT_INPUT_ERROR(apply(c, s), "must be positive");
}

TEST(Tools, PaintIsInheritedBySplitFaces) {
  Component c = sheet(0.2, 0.3);
  Paint p;
  p.appearance = "red";
  p.appearance_index = 3;
  tool(c, p);
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  for (FaceId f : c.live_faces()) EXPECT_EQ(c.face(f).appearance, 3);
  p.face = FaceSelector::containing_material(0.05, 0.1);
  p.appearance_index = -1;
  tool(c, p);
  EXPECT_EQ(c.face(resolve(c, FaceSelector::containing_material(0.05, 0.1))).appearance, -1);
  EXPECT_EQ(c.face(resolve(c, FaceSelector::containing_material(0.15, 0.1))).appearance, 3);
}

TEST(Tools, BadGesturesAreRefusedAndChangeNothing) {
  Component c = sheet(0.2, 0.1);
  const Component before = c;
  Bend b = right_edge_bend(0, Bend::Mode::Energy);
  EXPECT_INPUT_ERROR(apply(c, b), "1 to 256 strips");
  b = right_edge_bend(8, Bend::Mode::Energy);
  b.target_m = Vector2d(0.2, 0.0);
  EXPECT_INPUT_ERROR(apply(c, b), "only 0.1 m long");
  SymmetricFold apart = pinch(false);
  apart.p1_end = PointSpec::material(0.25, 0.05);
  EXPECT_INPUT_ERROR(apply(c, apart), "must bring the fingers together");
  MovePeak m;
  m.operation = 0;
  EXPECT_INPUT_ERROR(apply(c, m), "is not a symmetric fold or bend");
  CornerFold still;
  still.p_start = PointSpec::material(0.2, 0.0);
  still.p_end = PointSpec::material(0.2, 0.0);
  EXPECT_INPUT_ERROR(apply(c, still), "coincide");
  AngledFold both;
  both.p0_start = PointSpec::material(0.2, 0.05);
  both.p1_end = PointSpec::material(0.1, 0.05);
  EXPECT_INPUT_ERROR(apply(c, both), "exactly one of p0_end");
  // A bend of zero width (l_fold undefined), a symmetric bend of one strip per half, fingers
  // that end on one point.
  Bend flat = right_edge_bend(8, Bend::Mode::Energy);
  flat.p1_end = flat.p0_start;
  EXPECT_INPUT_ERROR(apply(c, flat), "coincide");
  SymmetricFold one_strip = pinch(true);
  one_strip.strips = 1;
  EXPECT_INPUT_ERROR(apply(c, one_strip), "2 to 128 strips per half, not 1");
  SymmetricFold together = pinch(false);
  together.p1_end = together.p0_end;
  EXPECT_INPUT_ERROR(apply(c, together), "end on one point");
  EXPECT_TRUE(Component::same_state(before, c));
}

}  // namespace
}  // namespace papercraft::model::testing
