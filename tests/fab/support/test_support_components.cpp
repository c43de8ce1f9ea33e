// Prism supports as they are folded (support_components.cpp, §5.1): the candidate pool keeps only
// tubes whose three edges all run from the glued face's plane down to the ground, so every
// chosen support can be built from its operation log. The planar demo at scales 0.4-0.6 has
// short supports under faces tilted just under the steep angle (60°), which the pool once kept.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>

#include "../../../fab/src/support/candidates.hpp"
#include "../../cli/cli_helpers.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/fab/support/support_components.hpp"
#include "papercraft/fab/support/supports.hpp"
#include "papercraft/model/operations.hpp"

namespace {

using namespace papercraft;
using fab::Candidate;
using Eigen::Vector3d;
namespace cli = papercraft::cli::testing;

const std::string kPlanarDemo = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/planar_demo.json";

// A vertical support under a face tilted `tilt_deg` (falling towards -y, glued on its lower side),
// its top `height` above the ground.
Candidate vertical_under_tilted_face(double tilt_deg, double height, double side) {
  const double t = tilt_deg * std::numbers::pi / 180.0;
  Candidate c;
  c.kind = Candidate::Kind::Vertical;
  c.attach_normal = Vector3d(0.0, std::sin(t), -std::cos(t));
  c.side_m = side;
  c.top = Vector3d(0.1, 0.1, height);
  c.bottom = Vector3d(0.1, 0.1, 0.0);
  c.length_m = height;
  return c;
}

TEST(SupportComponents, TheShortestTubeEdgeIsTheDownhillOneByHand) {
  // The tube's edges A and B lie h = side √3 / 6 uphill of the axis (panel 0, horizontal in the
  // face's plane), C 2h downhill: the face meets them h tan θ higher and 2h tan θ lower.
  for (double tilt : {0.0, 30.0, 50.0, 59.9}) {
    for (double side : {0.008, 0.016}) {
      const Candidate c = vertical_under_tilted_face(tilt, 0.02, side);
      const double h = side * std::sqrt(3.0) / 6.0;
      const double expected = 0.02 - 2.0 * h * std::tan(tilt * std::numbers::pi / 180.0);
      EXPECT_NEAR(fab::detail::shortest_tube_edge_m(c), expected, 1e-12) << tilt << "° " << side;
    }
  }
  // The planar demo's failing support at scale 0.4: 8 mm under a 60° face, its top 5.28 mm up:
  // its downhill edge would end 2.7 mm below the ground.
  const Candidate bad = vertical_under_tilted_face(59.9999, 0.0131896 * 0.4, 0.008);
  EXPECT_LT(fab::detail::shortest_tube_edge_m(bad), -0.0027);
}

// Every ground-standing prism in the pool folds: the planar demo at the scales that once failed.
class PlanarDemoAtScale : public ::testing::TestWithParam<double> {};

TEST_P(PlanarDemoAtScale, EveryPrismInThePoolFoldsAndTheChosenOnesAreBuilt) {
  const double scale = GetParam();
  const auto loaded = std::unique_ptr<fab::LoadedScene>(
      new fab::LoadedScene(fab::load_for_fabrication(kPlanarDemo, {}, scale)));
  fab::SupportOptions options = fab::apply_scene_settings(loaded->scene.settings.supports);
  options.resolution_px = 128;
  fab::PlacedSupports placed;
  ASSERT_NO_THROW(placed = fab::place_supports(*loaded, options));
  int vertical_or_angled = 0;
  for (const Candidate& c : placed.result.candidates) {
    if (c.kind != Candidate::Kind::Vertical && c.kind != Candidate::Kind::Angled) continue;
    ++vertical_or_angled;
    EXPECT_GE(fab::detail::shortest_tube_edge_m(c), 0.001) << "candidate " << c.id;
  }
  EXPECT_GT(vertical_or_angled, 0);
  int prisms = 0;
  for (const fab::AddedSupport& a : placed.added) {
    if (a.component.empty()) continue;
    ++prisms;
    const model::Component& made = placed.supported.component(a.component).component;
    EXPECT_NO_THROW(made.check_invariants()) << a.component;
    // Three panels and two tabs; the tube reaches from the glued face to a paper thickness
    // off the ground (the foot tab), its top tab glued to the model it was placed for.
    EXPECT_EQ(made.live_face_count(), 5u) << a.component;
    const Candidate& c = placed.result.candidates.at(static_cast<std::size_t>(a.candidate));
    double z_min = INFINITY;
    for (model::VertexId v : made.live_vertices()) z_min = std::min(z_min, made.position(v).z());
    EXPECT_NEAR(z_min * loaded->fab.physical_scale, loaded->fab.ground_height_m + 1e-4, 1e-9) << a.component;
    bool pinned_top = false;
    for (const model::Pin& p : placed.supported.pins) {
      if (p.a.component != a.component || p.b.component != a.attached_to) continue;
      pinned_top = true;
      const Vector3d at = placed.supported.anchor_point(p.b) * loaded->fab.physical_scale;
      EXPECT_NEAR((at - c.top).dot(c.attach_normal), 0.0, 1e-9) << a.component;
    }
    EXPECT_TRUE(pinned_top) << a.component;
  }
  EXPECT_GT(prisms, 0);
  for (const fab::ModelSupports& m : placed.result.models) {
    if (m.status != fab::ModelSupports::Status::Stable) {
      EXPECT_FALSE(m.reason.empty());
    }
  }
}

TEST_P(PlanarDemoAtScale, FabricateExitsWithAStatusNotAnError) {
  const double scale = GetParam();
  const std::filesystem::path out = cli::scratch("planar_demo_fabricate_" + std::to_string(scale));
  const cli::CommandResult r =
      cli::run("fabricate " + kPlanarDemo + " -o " + out.string() + " --scale " + std::to_string(scale) + " --no-render --no-times");
  // 3: done, a model short of stable (named in the output); never 1 or 2 on this valid scene.
  EXPECT_TRUE(r.status == 0 || r.status == 3) << r.output;
  EXPECT_EQ(r.output.find("papercraft: error"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "fabricate.json"));
  if (r.status == 3) {
    EXPECT_TRUE(r.output.find("pool_exhausted") != std::string::npos || r.output.find("limit_reached") != std::string::npos ||
                r.output.find("no_support_possible") != std::string::npos)
        << r.output;
  }
  std::filesystem::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(SupportComponents, PlanarDemoAtScale, ::testing::Values(0.4, 0.45, 0.5, 0.55, 0.6));

}  // namespace
