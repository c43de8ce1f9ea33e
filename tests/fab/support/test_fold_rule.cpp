// D(m)'s folds as line supports (PaperCraft3D §5.3, Eqs. 4-6; docs/supports.md): the paper's rule
// (every fold of the model holds every sample) against ours (a fold holds the samples on one side
// only when its far side is held), on scenes whose values follow from their geometry by hand
// (tests/fab/scenes/generate_test_scenes.py), and the option's settings and errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "papercraft/common/errors.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/fab/support/supports.hpp"
#include "papercraft/model/scene_io.hpp"

namespace {

using namespace papercraft;
using fab::SupportOptions;
using Eigen::Vector3d;
using Rule = SupportOptions::FoldRule;

const std::string kScenes = std::string(PAPERCRAFT_SOURCE_DIR) + "/tests/fab/scenes/";

std::unique_ptr<fab::LoadedScene> load(const std::string& name) {
  return std::unique_ptr<fab::LoadedScene>(new fab::LoadedScene(fab::load_for_fabrication(kScenes + name)));
}

// Eq. 6.
double d_d(double l, double l_m) { return l <= 2.0 * l_m ? l / l_m - 1.0 : 1.0; }

double to_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + t * (b - a) - p).norm();
}

SupportOptions with_rule(Rule rule) {
  SupportOptions o;
  o.fold_rule = rule;
  return o;
}

// leaf_on_stalk.json: fold 1 along y = 0.06, z = 0 (flap to stalk, 60°), fold 2 along y = 0.075,
// z = 0.03 sin 60° (stalk to leaf, 50° back), both for x in [0, 0.02].
const double kRise = 60.0 * std::numbers::pi / 180.0;
const Vector3d kFold1a(0.0, 0.06, 0.0), kFold1b(0.02, 0.06, 0.0);
const Vector3d kFold2a(0.0, 0.06 + 0.03 * std::cos(kRise), 0.03 * std::sin(kRise));
const Vector3d kFold2b(0.02, 0.06 + 0.03 * std::cos(kRise), 0.03 * std::sin(kRise));

enum class Part { Flap, Stalk, Leaf };
Part part_of(const Vector3d& p) {
  if (p.z() < 1e-9) return Part::Flap;
  const bool in_stalk_plane = std::abs(p.z() - (p.y() - 0.06) * std::tan(kRise)) < 1e-7;
  return in_stalk_plane && p.z() <= kFold2a.z() + 1e-9 ? Part::Stalk : Part::Leaf;
}

TEST(FoldRule, ALeafCantileveredFromAFoldDoesNotHoldTheStalkUnderOursButDoesUnderThePapers) {
  const auto s = load("leaf_on_stalk.json");
  ASSERT_EQ(s->fab.models.size(), 1u);
  const fab::SupportProblem paper(s->fab, s->paper, with_rule(Rule::Paper));
  const fab::SupportProblem ours(s->fab, s->paper, with_rule(Rule::SupportedFarSide));
  const std::vector<Vector3d> points = paper.sample_points(0);
  const std::vector<double> reach = paper.sample_reach_m(0);
  ASSERT_EQ(points, ours.sample_points(0));  // the rule changes the terms, not the samples
  const std::vector<double> base_paper = paper.sample_baseline(0), base_ours = ours.sample_baseline(0);
  // Each problem gives the other rule's terms as a problem built with it does.
  EXPECT_EQ(paper.sample_baseline(0, Rule::SupportedFarSide), base_ours);
  EXPECT_EQ(ours.sample_baseline(0, Rule::Paper), base_paper);
  int stalk = 0, stalk_differs = 0, leaf = 0, flap = 0;
  double stalk_top_paper = 0.0, stalk_top_ours = 0.0, stalk_top_l = -1.0;
  double sum_paper = 0.0, sum_ours = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vector3d& p = points[k];
    const double l1 = to_segment(p, kFold1a, kFold1b), l2 = to_segment(p, kFold2a, kFold2b);
    sum_paper += base_paper[k];
    sum_ours += base_ours[k];
    if (l1 < 1e-9 || l2 < 1e-9) continue;  // a corner on a fold line: either face's sample
    // The paper's rule: both folds, for every sample.
    EXPECT_NEAR(base_paper[k], d_d(std::min(l1, l2), reach[k]), 1e-12) << k;
    switch (part_of(p)) {
      case Part::Flap:  // both folds' far sides are the free stalk and leaf
        ++flap;
        EXPECT_EQ(base_ours[k], 1.0) << k;
        break;
      case Part::Stalk:  // fold 1 holds it (the flap rests on the ground), fold 2 does not
        ++stalk;
        EXPECT_NEAR(base_ours[k], d_d(l1, reach[k]), 1e-12) << k;
        stalk_differs += base_ours[k] != base_paper[k];
        if (l1 > stalk_top_l) stalk_top_l = l1, stalk_top_paper = base_paper[k], stalk_top_ours = base_ours[k];
        break;
      case Part::Leaf:  // fold 2's far side, the stalk, is held: both folds hold it
        ++leaf;
        EXPECT_NEAR(base_ours[k], d_d(std::min(l1, l2), reach[k]), 1e-12) << k;
        EXPECT_EQ(base_ours[k], base_paper[k]) << k;
        break;
    }
  }
  EXPECT_GE(stalk, 4);
  EXPECT_GE(leaf, 4);
  EXPECT_GE(flap, 4);
  EXPECT_GT(stalk_differs, 0);
  // The stalk's sample nearest its top: under the paper's rule fold 2 clamps it (a few mm away);
  // under ours it is a cantilever of about 27 mm from fold 1 (Eq. 4's setting, Eq. 6's term).
  const double l_m60 = paper.max_unsupported_length_m(kRise);
  EXPECT_GT(stalk_top_l, 0.02);
  EXPECT_NEAR(stalk_top_ours, stalk_top_l / l_m60 - 1.0, 1e-12);
  EXPECT_LT(stalk_top_paper, stalk_top_ours - 0.2);
  // D(m) with no support (Eq. 5 over the baseline): the paper's rule calls the model better held.
  const double n = static_cast<double>(points.size());
  EXPECT_NEAR(paper.deformation(0, {}), sum_paper / n, 1e-12);
  EXPECT_NEAR(ours.deformation(0, {}), sum_ours / n, 1e-12);
  EXPECT_LT(paper.deformation(0, {}), ours.deformation(0, {}) - 0.05);
}

// floating_lid.json's box (box_out, generate_examples.py): the top square at z = 0.1 with the
// front (y = -0.1), left (x = 0), right (x = 0.2) and back (y = 0.1) walls folded down from it and
// the bottom, resting on the ground, folded from the back wall. The front, left and right walls
// hang from the top, which is held through the back wall by the bottom: both rules give each of
// their samples Eq. 6 at its distance below the top (or to the bottom's fold, where nearer).
TEST(FoldRule, TheWallsABoxHangsFromItsHeldTopAgreeUnderBothRules) {
  const auto s = load("floating_lid.json");
  const auto it = std::find_if(s->fab.models.begin(), s->fab.models.end(), [](const fab::FabModel& m) { return m.name == "box"; });
  ASSERT_NE(it, s->fab.models.end());
  const int box = static_cast<int>(it - s->fab.models.begin());
  const fab::SupportProblem paper(s->fab, s->paper, with_rule(Rule::Paper));
  const fab::SupportProblem ours(s->fab, s->paper, with_rule(Rule::SupportedFarSide));
  const std::vector<Vector3d> points = paper.sample_points(box);
  const std::vector<double> reach = paper.sample_reach_m(box);
  const std::vector<double> base_paper = paper.sample_baseline(box), base_ours = ours.sample_baseline(box);
  int walls = 0, back_differs = 0, nearer_bottom = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vector3d& p = points[k];
    const bool front = std::abs(p.y() + 0.1) < 1e-9, left = std::abs(p.x()) < 1e-9, right = std::abs(p.x() - 0.2) < 1e-9;
    const bool back = std::abs(p.y() - 0.1) < 1e-9;
    const bool inside_z = p.z() > 1e-9 && p.z() < 0.1 - 1e-9;
    if (!inside_z) continue;  // on the top's or the bottom's fold lines
    if ((front || left || right) && !(front && (left || right))) {
      ++walls;
      // Straight distances, as Eq. 5's: near the back the bottom's fold (along y = 0.1, z = 0;
      // its far side, the bottom, rests on the ground) is nearer than the top, under both rules,
      // though the corner between the side wall and the back is open.
      const double to_bottom_fold = to_segment(p, Vector3d(0.0, 0.1, 0.0), Vector3d(0.2, 0.1, 0.0));
      const double expected = d_d(std::min(0.1 - p.z(), to_bottom_fold), reach[k]);
      nearer_bottom += to_bottom_fold < 0.1 - p.z();
      EXPECT_NEAR(base_paper[k], expected, 1e-12) << k << " at " << p.transpose();
      EXPECT_NEAR(base_ours[k], expected, 1e-12) << k;
    }
    // The back wall: the top's fold holds it under the paper's rule; under ours its far side
    // (the top and the three hanging walls) touches nothing, so the bottom's fold holds it.
    if (back && !left && !right) {
      EXPECT_NEAR(base_ours[k], d_d(p.z(), reach[k]), 1e-12) << k;
      EXPECT_NEAR(base_paper[k], d_d(std::min(p.z(), 0.1 - p.z()), reach[k]), 1e-12) << k;
      back_differs += p.z() > 0.05 + 1e-9;
    }
  }
  EXPECT_GE(walls, 12);
  EXPECT_GT(nearer_bottom, 0);
  EXPECT_GT(back_differs, 0);
}

TEST(FoldRule, IsASceneSettingAFlagAndAnOptionWithItsErrorsNamed) {
  EXPECT_EQ(SupportOptions{}.fold_rule, Rule::Paper);  // the paper's rule by default
  EXPECT_EQ(fab::parse_fold_rule("paper"), Rule::Paper);
  EXPECT_EQ(fab::parse_fold_rule("supported_far_side"), Rule::SupportedFarSide);
  EXPECT_STREQ(fab::to_string(Rule::SupportedFarSide), "supported_far_side");
  EXPECT_STREQ(fab::to_string(Rule::Paper), "paper");
  try {
    fab::parse_fold_rule("clamp");
    FAIL() << "'clamp' accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fold rule 'clamp'"), std::string::npos) << e.what();
  }
  SupportOptions o;
  o.fold_rule = static_cast<Rule>(7);
  try {
    o.validate();
    FAIL() << "fold rule 7 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fold rule"), std::string::npos) << e.what();
  }
  // The scene file: read, applied, written back as read; a bad value named where it is written.
  const std::string head =
      R"({"format": "papercraft3d-scene", "version": 1, "name": "x", "units": "m", "settings": {"supports": )";
  const std::string tail =
      R"(}, "components": [{"name": "a", "log": [{"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.1}]}]})";
  const model::Scene ok = model::parse_scene(head + R"({"fold_rule": "supported_far_side"})" + tail, "s.json");
  ASSERT_TRUE(ok.settings.supports.fold_rule);
  EXPECT_EQ(*ok.settings.supports.fold_rule, "supported_far_side");
  EXPECT_EQ(fab::apply_scene_settings(ok.settings.supports).fold_rule, Rule::SupportedFarSide);
  const std::string written = model::serialize_scene(ok);
  EXPECT_NE(written.find("supported_far_side"), std::string::npos);
  EXPECT_EQ(model::parse_scene(written, "again").settings.supports, ok.settings.supports);
  // The caller's override wins over the file, and the file over the default.
  EXPECT_EQ(fab::resolve_support_options(ok, {}).fold_rule, Rule::SupportedFarSide);
  fab::SupportOverrides flags;
  flags.fold_rule = "paper";
  EXPECT_EQ(fab::resolve_support_options(ok, flags).fold_rule, Rule::Paper);
  flags.fold_rule = "nearest";
  EXPECT_THROW(fab::resolve_support_options(ok, flags), InputError);
  try {
    model::parse_scene(head + R"({"fold_rule": "clamp"})" + tail, "s.json");
    FAIL() << "fold_rule 'clamp' accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: settings.supports"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fold_rule"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("clamp"), std::string::npos) << e.what();
  }
  // A problem built with one rule does not solve with the other (the terms are the problem's).
  const auto s = load("shelf.json");
  const fab::SupportProblem problem(s->fab, s->paper, SupportOptions{});
  EXPECT_THROW(problem.solve(with_rule(Rule::SupportedFarSide)), InputError);
}

}  // namespace
