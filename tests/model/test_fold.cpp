// fold = ROTATE about a crease or fold (§4.1): hand-computed positions and fold angles.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fixtures.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::model::testing {
namespace {

using Eigen::Vector3d;

void expect_near(const Vector3d& a, const Vector3d& b, double tol = 1e-15) {
  EXPECT_LE((a - b).norm(), tol) << "got (" << a.transpose() << "), expected (" << b.transpose() << ")";
}

Component creased_sheet() {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  return c;
}

TEST(Fold, ValleyMountainAndFlatFoldsTurnTheMovingSide) {
  Component c = creased_sheet();
  const VertexId corner = vertex_at(c, 0.2, 0.0);
  const VertexId fixed_corner = vertex_at(c, 0.0, 0.0);
  checked(c, fold_m(0.1, 0.15, 90.0, 0.15, 0.15));
  // Valley: the moving side rises towards the fixed face's front (+z).
  expect_near(c.position(corner), Vector3d(0.1, 0.0, 0.1));
  EXPECT_EQ(c.position(fixed_corner), Vector3d(0.0, 0.0, 0.0));
  const EdgeId hinge = c.records().back().line_edges.at(0);
  EXPECT_EQ(c.edge(hinge).kind, EdgeKind::Fold);
  EXPECT_DOUBLE_EQ(c.edge(hinge).fold_angle_rad, kPi / 2);
  EXPECT_NEAR(c.measured_fold_angle(hinge), kPi / 2, 1e-15);

  checked(c, fold_m(0.1, 0.15, -90.0, 0.15, 0.15));  // mountain: below the sheet
  expect_near(c.position(corner), Vector3d(0.1, 0.0, -0.1));
  checked(c, fold_m(0.1, 0.15, 180.0, 0.15, 0.15));  // folded flat over the front
  expect_near(c.position(corner), Vector3d(0.0, 0.0, 0.0));
  EXPECT_TRUE(Component::is_folded_flat(c.edge(hinge)));
  checked(c, fold_m(0.1, 0.15, 45.0, 0.15, 0.15));  // an existing fold is re-angled
  const double h = 0.1 * std::sqrt(0.5);
  expect_near(c.position(corner), Vector3d(0.1 + h, 0.0, h));
  checked(c, fold_m(0.1, 0.15, 0.0, 0.15, 0.15));  // unfolded: a crease again
  expect_near(c.position(corner), Vector3d(0.2, 0.0, 0.0));
  EXPECT_EQ(c.edge(hinge).kind, EdgeKind::Crease);
  EXPECT_EQ(c.edge(hinge).fold_angle_rad, 0.0);
}

TEST(Fold, WithoutAMovingSideTheSmallerSideTurns) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.05, 0.0, 0.05, 0.3));
  const VertexId left = vertex_at(c, 0.0, 0.0);
  const VertexId right = vertex_at(c, 0.2, 0.0);
  checked(c, fold_m(0.05, 0.1, 90.0));
  expect_near(c.position(left), Vector3d(0.05, 0.0, 0.05));
  EXPECT_EQ(c.position(right), Vector3d(0.2, 0.0, 0.0));
}

TEST(Fold, TheWholeLineOfCollinearEdgesIsTheHinge) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.0, 0.15, 0.2, 0.15));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));  // two edges on x = 0.1
  checked(c, fold_m(0.1, 0.05, 90.0, 0.15, 0.25));
  EXPECT_EQ(c.records().back().line_edges.size(), 2u);
  for (EdgeId e : c.records().back().line_edges) EXPECT_DOUBLE_EQ(c.edge(e).fold_angle_rad, kPi / 2);
  expect_near(c.position(vertex_at(c, 0.2, 0.3)), Vector3d(0.1, 0.3, 0.1));
  expect_near(c.position(vertex_at(c, 0.2, 0.15)), Vector3d(0.1, 0.15, 0.1));
}

TEST(Fold, FoldingAFoldedSheetTurnsBothLayersWithOppositeSenses) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.0, 0.15, 0.2, 0.15));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  checked(c, fold_m(0.1, 0.05, 180.0, 0.15, 0.05));  // right half flat over the left
  // Fold the bottom of both layers up along y = 0.15.
  checked(c, fold_m(0.05, 0.15, 90.0, 0.05, 0.05));
  const auto& hinges = c.records().back().line_edges;
  ASSERT_EQ(hinges.size(), 2u);
  const EdgeId left = resolve(c, EdgeSelector::near_material(0.05, 0.15));
  const EdgeId right = resolve(c, EdgeSelector::near_material(0.15, 0.15));
  EXPECT_DOUBLE_EQ(c.edge(left).fold_angle_rad, kPi / 2);    // valley for the lower layer
  EXPECT_DOUBLE_EQ(c.edge(right).fold_angle_rad, -kPi / 2);  // mountain for the flipped layer
  // The right bottom corner went over to x = 0, then up to z = 0.15.
  expect_near(c.position(vertex_at(c, 0.2, 0.0)), Vector3d(0.0, 0.15, 0.15));
  expect_near(c.position(vertex_at(c, 0.0, 0.0)), Vector3d(0.0, 0.15, 0.15));
}

TEST(Fold, BadFoldsAreRefusedAndChangeNothing) {
  Component c = creased_sheet();
  Crease partial = crease_m(0.0, 0.15, 0.2, 0.15, Crease::Scope::Face);
  partial.face = FaceSelector::containing_material(0.05, 0.05);
  checked(c, partial);  // y = 0.15 only on the left half: a partial crease
  const Component before = c;
  EXPECT_INPUT_ERROR(apply(c, fold_m(0.0, 0.1, 90.0)), "is a boundary edge; fold needs a crease or fold edge");
  EXPECT_INPUT_ERROR(apply(c, fold_m(0.1, 0.1, 200.0)), "outside [-180, 180]");
  EXPECT_INPUT_ERROR(apply(c, fold_m(0.05, 0.15, 90.0, 0.05, 0.05)), "does not separate the paper");
  EXPECT_INPUT_ERROR(apply(c, fold_m(0.1, 0.1, std::nan(""))), "must be a finite number");
  EXPECT_INPUT_ERROR(apply(c, fold_m(0.7, 0.7, 90.0)), "no edge passes through material point (0.7, 0.7)");
  std::string difference;
  EXPECT_TRUE(Component::same_state(before, c, &difference)) << difference;
}

TEST(Fold, TearingAroundADegreeFourVertexIsRefused) {
  Component c;
  checked(c, rectangle(0.2, 0.3));
  checked(c, crease_m(0.0, 0.15, 0.2, 0.15));
  checked(c, crease_m(0.1, 0.0, 0.1, 0.3));
  checked(c, fold_m(0.05, 0.15, 30.0, 0.05, 0.05));  // the bottom half tilts
  // Now the x = 0.1 line is broken at the centre: folding its top part alone would tear.
  EXPECT_INPUT_ERROR(apply(c, fold_m(0.1, 0.25, 90.0, 0.15, 0.25)), "does not separate the paper");
}

TEST(Fold, AFoldWithinTheAxisToleranceOfFlatIsMadeFlat) {
  // The moving side reaches 0.1 m from the hinge and the axis tolerance is 1e-9 of the 0.3 m
  // length scale: a fold short of flat by 1e-9 rad leaves its far edge 1e-10 m from flat, within
  // the tolerance, so it is flat; by 1e-7 rad, 1e-8 m, beyond it, so it is kept as asked.
  Component c = creased_sheet();
  const VertexId corner = vertex_at(c, 0.2, 0.0);
  checked(c, fold_m(0.1, 0.15, 180.0 - 1e-9 * 180.0 / kPi, 0.15, 0.15));
  const EdgeId hinge = c.records().back().line_edges.at(0);
  EXPECT_EQ(c.edge(hinge).fold_angle_rad, kPi);
  EXPECT_TRUE(Component::is_folded_flat(c.edge(hinge)));
  expect_near(c.position(corner), Vector3d(0.0, 0.0, 0.0));

  Component d = creased_sheet();
  checked(d, fold_m(0.1, 0.15, -(180.0 - 1e-7 * 180.0 / kPi), 0.15, 0.15));
  EXPECT_DOUBLE_EQ(d.edge(hinge).fold_angle_rad, -(kPi - 1e-7));
  EXPECT_FALSE(Component::is_folded_flat(d.edge(hinge)));
  EXPECT_NEAR(d.position(vertex_at(d, 0.2, 0.0)).z(), -0.1 * std::sin(1e-7), 1e-16);
}

// A finding of fuzz_kernel on an example scene's component (tests/data/kernel): a fold 1.5e-9 rad
// short of flat left an edge of the stack within the axis tolerance of a later fold's line.
TEST(Fold, TheFuzzedNearFlatStackFoldsWithoutStretchingAFace) {
  const std::filesystem::path dir = std::filesystem::path(PAPERCRAFT_SOURCE_DIR);
  std::ifstream in(dir / "tests/data/kernel/near-flat-fold-stack.json");
  const nlohmann::json finding = nlohmann::json::parse(in);
  const Scene scene = load_scene((dir / "data/scenes" / (finding.at("scene").get<std::string>() + ".json")).string());
  Component c = scene.component(finding.at("component").get<std::string>()).component;
  for (const auto& step : finding.at("steps")) {
    ASSERT_FALSE(step.at("refused").get<bool>());
    checked(c, operation_from_json(step.at("operation").dump()));
  }
  // The stack is flat, and the last fold turned the stack's edge on its line with it.
  EXPECT_EQ(c.edge(EdgeId(18)).fold_angle_rad, kPi);
  const std::vector<EdgeId>& hinges = c.records().back().line_edges;
  EXPECT_EQ(hinges, (std::vector<EdgeId>{EdgeId(13), EdgeId(23)}));
}

// The second such finding: the first fold stops short of flat by more than the tolerance at its
// far edge, so it stays as asked, but leaves an edge of the stack within the tolerance of a later
// fold's line; that fold is refused, naming the vertex and its distance from the line.
TEST(Fold, AHingeWithinTheToleranceOfTheLineButNotOnItIsRefused) {
  const std::filesystem::path dir = std::filesystem::path(PAPERCRAFT_SOURCE_DIR);
  std::ifstream in(dir / "tests/data/kernel/near-flat-fold-hinge.json");
  const nlohmann::json finding = nlohmann::json::parse(in);
  const Scene scene = load_scene((dir / "data/scenes" / (finding.at("scene").get<std::string>() + ".json")).string());
  Component c = scene.component(finding.at("component").get<std::string>()).component;
  const auto& steps = finding.at("steps");
  for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
    ASSERT_FALSE(steps[k].at("refused").get<bool>());
    checked(c, operation_from_json(steps[k].at("operation").dump()));
  }
  EXPECT_FALSE(Component::is_folded_flat(c.edge(EdgeId(13))));
  ASSERT_TRUE(steps.back().at("refused").get<bool>());
  const Component before = c;
  EXPECT_INPUT_ERROR(model::apply(c, operation_from_json(steps.back().at("operation").dump())),
                     "within the kernel's tolerance of the line but not on it");
  std::string difference;
  EXPECT_TRUE(Component::same_state(before, c, &difference)) << difference;
}

}  // namespace
}  // namespace papercraft::model::testing
