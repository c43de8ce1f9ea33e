// The paper's qualitative results on support placement, checked on the example scenes:
//  - Fig. 10: stability-only weights (kI = 0) place supports where a visibility-weighted run does
//    not, and a run weighted for one key view (or two) hides its supports better from that view;
//  - §5.4: "accounting for more than 3-4 views did not yield significantly different results than
//    support visibility been ignored", because "each support is more likely to be seen from at
//    least one of them".
// The figures each test measures are recorded as test properties (ctest --output-junit, or the
// gtest XML output) so the study can be read without re-running it; docs/supports.md §7 quotes them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <set>

#include "papercraft/fab/fabricate.hpp"
#include "papercraft/fab/support/fab_scene.hpp"
#include "papercraft/fab/support/supports.hpp"
#include "papercraft/fab/support/visibility.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace {

using namespace papercraft;
using fab::Candidate;
using fab::SupportOptions;

// An example scene loaded as `fabricate` loads it. Built in place (new, not make_unique, which
// would move it): its FabScene points at the scene beside it.
using Example = fab::LoadedScene;
std::unique_ptr<Example> load_example(const std::string& name) {
  return std::unique_ptr<Example>(
      new Example(fab::load_for_fabrication(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/" + name + ".json")));
}

SupportOptions weights(double k_visibility, std::vector<std::string> views = {}) {
  SupportOptions o;
  o.k_visibility = k_visibility;
  o.k_deformation = 1.0 - k_visibility;
  o.views = std::move(views);
  return o;
}

// The added supports of every model (ground contacts are pre-selected, not chosen), sorted.
std::vector<int> added_supports(const fab::SupportResult& r) {
  std::vector<int> ids;
  for (const fab::ModelSupports& m : r.models) {
    for (int c : m.chosen) {
      if (r.candidates[static_cast<std::size_t>(c)].kind != Candidate::Kind::Ground) ids.push_back(c);
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

// Σ_m I(m) (Eq. 7) of a result's supports, seen from the views of `judge`.
double total_visibility(const fab::SupportProblem& judge, const fab::SupportResult& r) {
  double sum = 0.0;
  for (std::size_t m = 0; m < r.models.size(); ++m) sum += judge.visibility(static_cast<int>(m), r.models[m].chosen);
  return sum;
}

double jaccard(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> both;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  std::set<int> either(a.begin(), a.end());
  either.insert(b.begin(), b.end());
  return either.empty() ? 1.0 : static_cast<double>(both.size()) / static_cast<double>(either.size());
}

// --- Fig. 10 -------------------------------------------------------------------------------------

struct Fig10Case {
  const char* scene;
  const char* view_1;
  const char* view_2;
};

class Fig10 : public ::testing::TestWithParam<Fig10Case> {};

// Fig. 10 (a) stability only, (b) and (c) visibility minimised for view 1 and for view 2, (d) for
// both, each with the default kD = 0.7, kI = 0.3 of §6.1.
TEST_P(Fig10, VisibilityWeightsMoveTheSupportsOutOfTheWeightedViews) {
  const Fig10Case param = GetParam();
  const auto e = load_example(param.scene);
  const fab::SupportProblem all(e->fab, e->paper, weights(0.3));
  const fab::SupportProblem only_1(e->fab, e->paper, weights(0.3, {param.view_1}));
  const fab::SupportProblem only_2(e->fab, e->paper, weights(0.3, {param.view_2}));
  const fab::SupportProblem both(e->fab, e->paper, weights(0.3, {param.view_1, param.view_2}));
  // The pool does not depend on the views, so candidate ids compare across the problems.
  ASSERT_EQ(all.candidates().size(), only_1.candidates().size());
  ASSERT_EQ(all.candidates().size(), both.candidates().size());

  const fab::SupportResult a = all.solve(weights(0.0));  // (a): kI = 0, the views play no part
  const fab::SupportResult b = only_1.solve();
  const fab::SupportResult c = only_2.solve();
  const fab::SupportResult d = both.solve();
  const std::vector<int> ids_a = added_supports(a), ids_b = added_supports(b), ids_c = added_supports(c),
                         ids_d = added_supports(d);
  ASSERT_FALSE(ids_a.empty());

  // Stability-only weights place supports where the visibility-weighted runs do not.
  for (const auto* other : {&ids_b, &ids_c, &ids_d}) {
    EXPECT_LT(jaccard(ids_a, *other), 0.8);
    std::vector<int> only_in_a;
    std::set_difference(ids_a.begin(), ids_a.end(), other->begin(), other->end(), std::back_inserter(only_in_a));
    EXPECT_GE(only_in_a.size(), ids_a.size() / 4) << "most of (a)'s supports reappear";
  }
  // Each weighted run's supports are less visible from the views it was weighted for than the
  // stability-only supports are: in total, and per added support.
  const double a_from_1 = total_visibility(only_1, a), b_from_1 = total_visibility(only_1, b);
  const double a_from_2 = total_visibility(only_2, a), c_from_2 = total_visibility(only_2, c);
  const double a_from_both = total_visibility(both, a), d_from_both = total_visibility(both, d);
  EXPECT_LT(b_from_1, a_from_1);
  EXPECT_LT(c_from_2, a_from_2);
  EXPECT_LT(d_from_both, a_from_both);
  auto per_support = [](double total, const std::vector<int>& ids) { return total / static_cast<double>(ids.size()); };
  EXPECT_LT(per_support(b_from_1, ids_b), per_support(a_from_1, ids_a));
  EXPECT_LT(per_support(c_from_2, ids_c), per_support(a_from_2, ids_a));
  EXPECT_LT(per_support(d_from_both, ids_d), per_support(a_from_both, ids_a));

  RecordProperty("supports_a_b_c_d", std::to_string(ids_a.size()) + " " + std::to_string(ids_b.size()) + " " +
                                         std::to_string(ids_c.size()) + " " + std::to_string(ids_d.size()));
  RecordProperty("I_view1_a_vs_b", std::to_string(a_from_1) + " " + std::to_string(b_from_1));
  RecordProperty("I_view2_a_vs_c", std::to_string(a_from_2) + " " + std::to_string(c_from_2));
  RecordProperty("I_both_a_vs_d", std::to_string(a_from_both) + " " + std::to_string(d_from_both));
  RecordProperty("jaccard_a_b_c_d", std::to_string(jaccard(ids_a, ids_b)) + " " + std::to_string(jaccard(ids_a, ids_c)) +
                                        " " + std::to_string(jaccard(ids_a, ids_d)));
}

// The stage set's corner and top views, as the paper's Fig. 10 uses two views of one scene; and the
// jungle's front and top.
INSTANTIATE_TEST_SUITE_P(ExampleScenes, Fig10,
                         ::testing::Values(Fig10Case{"stage_set", "corner", "top"}, Fig10Case{"jungle", "front", "top"}),
                         [](const ::testing::TestParamInfo<Fig10Case>& param_info) { return std::string(param_info.param.scene); });

// Over every key view of every example scene, one at a time: the weighted run's supports are, per
// support, less visible from its view than the stability-only ones. (In total they are not always:
// less visible supports are often weaker ones, and the greedy search then needs more of them;
// docs/supports.md §7 has the figures.)
TEST(Fig10, EveryKeyViewAloneGetsLessVisibleSupportsPerSupport) {
  for (const char* name : {"stage_set", "jungle", "media_centre"}) {
    const auto e = load_example(name);
    const fab::SupportProblem all(e->fab, e->paper, weights(0.3));
    const fab::SupportResult a = all.solve(weights(0.0));
    const std::vector<int> ids_a = added_supports(a);
    ASSERT_FALSE(ids_a.empty()) << name;
    for (const fab::ViewCamera& view : e->fab.views) {
      const fab::SupportProblem one(e->fab, e->paper, weights(0.3, {view.name}));
      const fab::SupportResult r = one.solve();
      const std::vector<int> ids = added_supports(r);
      ASSERT_FALSE(ids.empty()) << name << " " << view.name;
      const double weighted = total_visibility(one, r) / static_cast<double>(ids.size());
      const double stability_only = total_visibility(one, a) / static_cast<double>(ids_a.size());
      EXPECT_LT(weighted, stability_only) << name << " view " << view.name;
    }
  }
}

// --- §5.4: many views ----------------------------------------------------------------------------

// The mechanism the paper gives: with more views each candidate is more likely to be seen from one
// of them, so hiding a support from every view stops being possible. Measured over the stage set's
// whole pool with nested rings of views (ring_views(1) ⊂ (2) ⊂ (4) ⊂ (8)): the share of candidates
// hidden from every view falls to about a tenth of its one-view value by four views (0.32, 0.09,
// 0.034, 0.030). (The spread of the candidates' ΔI relative to its mean is recorded too; it does
// not flatten: 1.45, 1.49, 1.48, 1.44. Nor do the chosen sets approach the kI = 0 ones in our greedy search; docs/supports.md §7.)
TEST(ManyViews, FromFourViewsOnAlmostEveryCandidateIsSeenFromSomeView) {
  const auto e = load_example("stage_set");
  const fab::SupportProblem problem(e->fab, e->paper, weights(0.0));
  std::vector<double> hidden_share, relative_spread;
  for (int count : {1, 2, 4, 8}) {
    const std::vector<fab::ViewCamera> views = fab::ring_views(e->fab, count);
    const fab::VisibilityEngine engine(e->fab.triangles, e->fab.triangle_owner, static_cast<int>(e->fab.models.size()),
                                       views);
    std::size_t hidden = 0, counted = 0;
    std::vector<double> delta;
    for (const Candidate& c : problem.candidates()) {
      if (c.kind == Candidate::Kind::Ground || c.triangles.empty()) continue;
      const fab::Coverage cov = engine.coverage(c.triangles);
      std::size_t pixels = 0;
      for (const auto& v : cov.views) pixels += v.pixels.size();
      ++counted;
      if (pixels == 0) ++hidden;
      delta.push_back(engine.visibility_with(c.model, cov) - engine.visibility(c.model));
    }
    ASSERT_GT(counted, 500u);
    const double mean = std::accumulate(delta.begin(), delta.end(), 0.0) / static_cast<double>(delta.size());
    double var = 0.0;
    for (double x : delta) var += (x - mean) * (x - mean);
    const double sd = std::sqrt(var / static_cast<double>(delta.size()));
    hidden_share.push_back(static_cast<double>(hidden) / static_cast<double>(counted));
    relative_spread.push_back(sd / mean);
    RecordProperty("views_" + std::to_string(count),
                   "hidden_share " + std::to_string(hidden_share.back()) + " dI_cv " + std::to_string(relative_spread.back()));
  }
  for (std::size_t i = 1; i < hidden_share.size(); ++i) {
    EXPECT_LE(hidden_share[i], hidden_share[i - 1]) << "nested view sets cannot hide more";
  }
  EXPECT_GT(hidden_share.front(), 0.2) << "one view should hide a good part of the pool";
  EXPECT_LT(hidden_share[2], 0.15 * hidden_share.front()) << "four views";
}

}  // namespace
