// Placement that passes verification (check/physics.hpp): the cantilevered strip, given no
// support by the paper's search (a limit of none), sags; the loop adds one support from the pool
// under it and the shell model then verifies it. A paper type without a Poisson ratio is refused
// naming it.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "papercraft/check/physics.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace {

using namespace papercraft;

const std::string kScenes = std::string(PAPERCRAFT_SOURCE_DIR) + "/tests/fab/scenes/";

check::PhysicsOptions quiet() {
  check::PhysicsOptions o;
  o.verify.shell.show_progress = false;
  return o;
}

TEST(Physics, StripWithoutSupportsGetsOneUnderItAndIsThenVerified) {
  const fab::LoadedScene loaded = fab::load_for_fabrication(kScenes + "cantilever_strip.json");
  fab::SupportOptions options = fab::resolve_support_options(loaded.scene, {});
  options.max_supports_per_model = 0;  // the paper's search places none
  const check::PhysicsPlacement p = check::place_verified_supports(loaded, options, quiet());
  ASSERT_EQ(p.models.size(), 1u);
  const check::PhysicsModel& m = p.models.front();
  EXPECT_EQ(m.name, "strip");
  // The paper's placement: nothing under the strip, which the shell model sags past d_m
  // (about 4.5 mm at the default mesh, 1.5 d_m; test_verify has the Eq. 4 comparison).
  EXPECT_EQ(p.paper.support_count(), 0u);
  EXPECT_EQ(m.paper_verdict, check::Verdict::Sags);
  EXPECT_GT(m.paper_largest_sag_m, p.check.d_m_m);
  EXPECT_GT(m.paper_samples_over_d_m, 0);
  // One support added, from the pool, a prism under the rising face; then verified.
  ASSERT_EQ(m.added.size(), 1u);
  EXPECT_EQ(p.added(), 1);
  EXPECT_EQ(p.placed.support_count(), 1u);
  const fab::Candidate& c =
      p.placed.result.candidates.at(static_cast<std::size_t>(m.added.front()));
  EXPECT_NE(c.kind, fab::Candidate::Kind::Ground);
  EXPECT_GT(c.top.z(), 0.0);
  EXPECT_EQ(m.verdict, check::Verdict::Verified) << m.reason;
  EXPECT_TRUE(m.stop.empty()) << m.stop;
  EXPECT_TRUE(p.all_verified());
  EXPECT_LT(m.largest_sag_m, 0.1 * p.check.d_m_m);
  EXPECT_EQ(m.samples_over_d_m, 0);
  // Two verifications: the paper's placement, then the extended one.
  ASSERT_EQ(p.rounds.size(), 2u);
  EXPECT_EQ(p.rounds[0].failing_models, 1);
  EXPECT_EQ(p.rounds[1].added, 1);
  EXPECT_EQ(p.rounds[1].failing_models, 0);
  // I rises from none to what the support shows, from the one key view.
  ASSERT_EQ(p.views.size(), 1u);
  EXPECT_EQ(m.paper_view_visibility.at(0), 0.0);
  EXPECT_GT(m.view_visibility.at(0), 0.0);
  EXPECT_LT(m.view_visibility.at(0), 0.05);
  // The supported scene holds the support as a component, and verifying it again agrees.
  EXPECT_EQ(p.placed.supported.components().size(), loaded.scene.components().size() + 1);
  const auto problem = fab::make_support_problem(loaded, options);
  const check::Verification again =
      check::verify_placement(loaded, *problem, p.placed, quiet().verify);
  EXPECT_TRUE(again.all_verified());
  EXPECT_DOUBLE_EQ(again.models.front().largest_sag_m, m.largest_sag_m);
  // The record of it.
  const fab::Json j = check::physics_json(loaded, p, false);
  EXPECT_EQ(j["supports_added"], 1);
  EXPECT_EQ(j["models"][0]["paper_verdict"], "sags");
  EXPECT_EQ(j["models"][0]["verdict"], "verified");
  EXPECT_FALSE(j.contains("seconds"));
}

TEST(Physics, PaperPlacementAlreadyVerifiedAddsNothing) {
  const fab::LoadedScene loaded = fab::load_for_fabrication(kScenes + "cantilever_strip.json");
  const fab::SupportOptions options = fab::resolve_support_options(loaded.scene, {});
  const check::PhysicsPlacement p = check::place_verified_supports(loaded, options, quiet());
  EXPECT_EQ(p.paper.support_count(), 1u);
  EXPECT_EQ(p.added(), 0);
  EXPECT_EQ(p.rounds.size(), 1u);
  EXPECT_TRUE(p.all_verified());
  EXPECT_EQ(p.placed.result.models.front().chosen, p.paper.result.models.front().chosen);
}

TEST(Physics, PaperTypeWithoutPoissonRatioIsNamed) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "papercraft_test_physics";
  std::filesystem::create_directories(dir);
  std::ifstream in(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/papers/printer-80gsm.json");
  nlohmann::ordered_json paper = nlohmann::ordered_json::parse(in);
  paper.erase("poisson_ratio");
  paper["name"] = "no-poisson";
  const std::filesystem::path file = dir / "no-poisson.json";
  std::ofstream(file) << paper.dump(2);
  fab::SupportOverrides overrides;
  overrides.paper_type = file.string();
  const fab::LoadedScene loaded =
      fab::load_for_fabrication(kScenes + "cantilever_strip.json", overrides);
  try {
    (void)check::place_verified_supports(loaded, fab::resolve_support_options(loaded.scene, {}),
                                         quiet());
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("paper type 'no-poisson'"), std::string::npos) << what;
    EXPECT_NE(what.find("Poisson ratio"), std::string::npos) << what;
  }
}

}  // namespace
