// The shell model on the three example scenes with the supports the search places: the
// comparison with D(m) is complete (a row per §5.3 sample of every model), its d_D terms average
// to the search's own final D(m), Eq. 4 and 6 recomputed, the ground carries the weight. Slow
// (a 100k-340k DOF solve per scene): label `slow`.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "papercraft/fab/support/fab_scene.hpp"
#include "papercraft/check/simulate.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/fab/support/support_components.hpp"
#include "papercraft/fab/support/supports.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/sim/cantilever.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace {

using namespace papercraft;

class SimulateExampleScene : public ::testing::TestWithParam<std::string> {};

TEST_P(SimulateExampleScene, ComparisonWithDmIsCompleteAndConsistent) {
  const std::string path = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/" + GetParam() + ".json";
  // Supports placed as fabricate places them, with the problem kept for its samples and l_m.
  const fab::LoadedScene loaded = fab::load_for_fabrication(path);
  const fab::FabScene& fab = loaded.fab;
  const sim::PaperType& paper = loaded.paper;
  const fab::SupportOptions options = fab::resolve_support_options(loaded.scene, {});
  const fab::SupportProblem problem(fab, paper, options);
  const fab::PlacedSupports placed = fab::place_supports(loaded, problem, options);
  const fab::SupportResult& result = placed.result;
  const model::Scene& supported = placed.supported;
  check::SimulateOptions so;
  so.buckling = false;
  so.show_progress = false;
  const check::SimulationResult sim = check::simulate_scene(supported, paper, check::sim_supports(result, placed.added), so);
  // Equilibrium of the whole scene.
  const double weight = -sim.statics.total_load_n.z();
  EXPECT_GT(weight, 0.0);
  EXPECT_NEAR(sim.statics.total_reaction_n.z(), weight, 1e-6 * weight);
  EXPECT_LT(sim.statics.stats.relative_residual, 1e-6);
  // One part per component not on the ground.
  std::size_t on_ground = 0;
  for (bool g : fab.ground_component) on_ground += g;
  EXPECT_EQ(sim.parts.size(), supported.components().size() - on_ground);

  const std::vector<check::DeformationRow> rows = check::compare_deformation(sim, fab, problem, result);
  const sim::SheetStiffness sheet = sim::sheet_stiffness(sim.material.young_modulus_pa, sim.material.thickness_m,
                                                         sim.material.mass_per_area_kg_m2());
  std::map<int, std::set<int>> samples;
  std::map<int, double> d_sum;
  for (const check::DeformationRow& r : rows) {
    samples[r.model].insert(r.sample);
    d_sum[r.model] += r.d_d;
    ASSERT_TRUE(std::isfinite(r.shell_sag_m)) << r.component << " sample " << r.sample;
    const double eq6 = r.support_distance_m <= 2.0 * r.l_m ? r.support_distance_m / r.l_m - 1.0 : 1.0;
    EXPECT_DOUBLE_EQ(r.d_d_supports, eq6);
    EXPECT_EQ(r.d_d, std::min(r.d_d_supports, r.d_d_fold));
    if (std::isfinite(r.support_distance_m)) {
      // (the tilt goes through degrees in the row: equal to round-off)
      const double eq4 = sim::linear_tip_deflection_m(r.support_distance_m, sheet, r.tilt_deg * std::numbers::pi / 180.0);
      EXPECT_NEAR(r.eq4_sag_m, eq4, 1e-12 * eq4 + 1e-18);  // vertical faces: cos² 90° is round-off
    }
  }
  ASSERT_EQ(samples.size(), fab.models.size());
  for (std::size_t m = 0; m < fab.models.size(); ++m) {
    const int mi = static_cast<int>(m);
    EXPECT_EQ(samples[mi].size(), problem.sample_count(mi)) << fab.models[m].name;
    EXPECT_EQ(*samples[mi].rbegin() + 1, static_cast<int>(problem.sample_count(mi)));
    // Eq. 5: the rows' mean is the search's final D(m).
    EXPECT_NEAR(d_sum[mi] / static_cast<double>(samples[mi].size()), result.models[m].deformation, 1e-9) << fab.models[m].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, SimulateExampleScene, ::testing::Values("stage_set", "jungle", "media_centre"));

}  // namespace
