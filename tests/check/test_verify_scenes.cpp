// Verification as built on the example scenes (slow): the stage set at the scale the demo prints
// it (0.4) with the supports the paper's search places, and with the exact stability condition
// asked of the search too; the media centre, whose annex walls are unjoined at the corners.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "papercraft/check/verify.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace {

using namespace papercraft;

const std::filesystem::path kExamples =
    std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes";

check::VerifyOptions quiet() {
  check::VerifyOptions o;
  o.shell.show_progress = false;
  return o;
}

const check::ModelCheck* model_named(const check::Verification& v, const std::string& name) {
  for (const check::ModelCheck& m : v.models) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

TEST(VerifyScenes, StageSetPrintedAtFortyPercentHasItsStepsJustOffBalance) {
  // fab::SupportOptions::min_margin_m's note: the paper's S <= S_min passes the steps with their
  // centre of mass 1 mm outside the support polygon. Verification tests the exact condition on the
  // deformed shape: the steps are unstable, every other model verified (largest sag 0.8 mm on the
  // box, within d_m), nothing sags over d_m, no support buckles.
  fab::SupportOverrides flags;
  const fab::LoadedScene loaded =
      fab::load_for_fabrication(kExamples / "stage_set.json", flags, 0.4);
  const check::Verification v = check::run_verification(
      loaded, fab::resolve_support_options(loaded.scene, flags), true, quiet());
  ASSERT_EQ(v.models.size(), 10u);
  const check::ModelCheck* steps = model_named(v, "steps");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(steps->verdict, check::Verdict::Unstable) << steps->reason;
  EXPECT_NEAR(steps->support_polygon_margin_m, -1.05e-3, 0.1e-3);
  for (const check::ModelCheck& m : v.models) {
    if (&m != steps) {
      EXPECT_EQ(m.verdict, check::Verdict::Verified) << m.name << ": " << m.reason;
    }
  }
  EXPECT_EQ(v.samples_over_d_m, 0);
  EXPECT_FALSE(v.nonlinear);
  for (const check::SupportCheck& s : v.supports) {
    if (std::isfinite(s.buckling_factor)) {
      EXPECT_GT(s.buckling_factor, 100.0) << s.name;
    }
  }
}

TEST(VerifyScenes, StageSetWithTheExactStabilityConditionIsVerifiedEndToEnd) {
  // --min-margin 0 (the search also asks for the centre of mass over the support polygon): one
  // support more, and every model verified.
  fab::SupportOverrides flags;
  flags.min_margin_m = 0.0;
  const fab::LoadedScene loaded =
      fab::load_for_fabrication(kExamples / "stage_set.json", flags, 0.4);
  const check::Verification v = check::run_verification(
      loaded, fab::resolve_support_options(loaded.scene, flags), true, quiet());
  for (const check::ModelCheck& m : v.models)
    EXPECT_EQ(m.verdict, check::Verdict::Verified) << m.name << ": " << m.reason;
  EXPECT_TRUE(v.all_verified());
  EXPECT_GT(model_named(v, "steps")->support_polygon_margin_m, 0.0);
  EXPECT_EQ(v.supports.size(), 16u);
}

TEST(VerifyScenes, MediaCentreAnnexIsAMechanismAndItsVaultSags) {
  // The annex is a box whose walls are unjoined at the corners (docs/fem.md §11: 1.08 m linear
  // sway, its roof 1.24 m): as built, its roof rides on the walls as a rigid body, a mechanism.
  // The vault, an arch pinned at one end, sags more than d_m (nonlinear, stopped once it does).
  const fab::LoadedScene loaded = fab::load_for_fabrication(kExamples / "media_centre.json");
  const check::Verification v = check::run_verification(
      loaded, fab::resolve_support_options(loaded.scene, {}), true, quiet());
  const check::ModelCheck* annex = model_named(v, "annex+annex_roof");
  ASSERT_NE(annex, nullptr);
  EXPECT_EQ(annex->verdict, check::Verdict::Mechanism) << annex->reason;
  ASSERT_FALSE(annex->mechanism.empty());
  EXPECT_EQ(annex->mechanism.front().component, "annex_roof");
  EXPECT_GT(annex->mechanism.front().displacement_m, 1.0);
  const check::ModelCheck* block = model_named(v, "block+vault+canopy+bridge");
  ASSERT_NE(block, nullptr);
  EXPECT_EQ(block->verdict, check::Verdict::Sags) << block->reason;
  EXPECT_TRUE(block->sag_nonlinear);
  EXPECT_GT(block->largest_sag_m, v.d_m_m);
  EXPECT_GT(v.samples_over_d_m, 0);
  EXPECT_TRUE(v.nonlinear);
}

}  // namespace
