// The example scenes (after PaperCraft3D §7.1): each loads, keeps every invariant and a
// zero angle defect, has at least 8 components, pins, tapes, bends, colours or textures and 2-4 key
// views, has the paper's size, and saves and loads back to the same components.
#include <filesystem>

#include "fixtures.hpp"
#include "papercraft/model/analysis.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::model::testing {
namespace {

struct Expected {
  const char* file;
  Eigen::Vector3d size_m;  // the paper's dimensions (§7.1); zero: not given
};

class ExampleScene : public ::testing::TestWithParam<Expected> {};

Eigen::Vector3d extent(const Scene& s) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const SceneComponent& sc : s.components()) {
    for (VertexId v : sc.component.live_vertices()) {
      lo = lo.cwiseMin(sc.component.position(v));
      hi = hi.cwiseMax(sc.component.position(v));
    }
  }
  return hi - lo;
}

TEST_P(ExampleScene, IsMadeOfPaperOperationsAndHasEverythingFabricationNeeds) {
  const std::filesystem::path path = std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes" / GetParam().file;
  const Scene s = load_scene(path);
  EXPECT_GE(s.components().size(), 8u);
  EXPECT_GE(s.pins.size(), 1u);
  EXPECT_GE(s.tapes.size(), 1u);
  EXPECT_GE(s.views.size(), 2u);
  EXPECT_LE(s.views.size(), 4u);
  EXPECT_FALSE(s.appearances.empty());
  int bends = 0, painted = 0;
  for (const SceneComponent& sc : s.components()) {
    const Component& c = sc.component;
    EXPECT_TRUE(c.has_sheet()) << sc.name;
    EXPECT_LE(angle_defects(c).max_abs_rad, 1e-9) << sc.name;
    for (std::size_t r = 0; r < c.applied_count(); ++r) {
      const auto& chain = c.records()[r].chain;
      bends += chain && (chain->kind == StripChain::Kind::Bend || chain->kind == StripChain::Kind::SymmetricBend);
    }
    for (FaceId f : c.live_faces()) painted += c.face(f).appearance >= 0;
  }
  EXPECT_GE(bends, 1);
  EXPECT_GT(painted, 0);
  // Nothing below the ground.
  for (const SceneComponent& sc : s.components()) {
    for (VertexId v : sc.component.live_vertices()) EXPECT_GE(sc.component.position(v).z(), -1e-9) << sc.name;
  }
  if (GetParam().size_m.norm() > 0) {
    const Eigen::Vector3d size = extent(s);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(size[i], GetParam().size_m[i], 0.15 * GetParam().size_m[i]) << "axis " << i;
    }
  }
  // Saved and loaded again: the same components.
  const Scene again = parse_scene(serialize_scene(s), "saved.json", path.parent_path().string());
  ASSERT_EQ(again.components().size(), s.components().size());
  for (std::size_t i = 0; i < s.components().size(); ++i) {
    std::string difference;
    EXPECT_TRUE(Component::same_state(s.components()[i].component, again.components()[i].component, &difference))
        << s.components()[i].name << ": " << difference;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ExampleScene,
                         ::testing::Values(Expected{"stage_set.json", {0.55, 0.43, 0.26}},
                                           Expected{"jungle.json", {0.82, 0.73, 0.34}},
                                           Expected{"media_centre.json", {0.0, 0.0, 0.0}}),
                         [](const auto& param_info) {
                           std::string name = param_info.param.file;
                           return name.substr(0, name.find('.'));
                         });

}  // namespace
}  // namespace papercraft::model::testing
