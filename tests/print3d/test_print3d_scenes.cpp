// The example scenes' printable solids: closed and manifold by an independent count of edge uses
// (not only CGAL's own checks), free of self-intersections, and the jungle at §7.3's 1:6.

#include <gtest/gtest.h>

#include <algorithm>

#include "papercraft/fab/fabricate.hpp"
#include "papercraft/print3d/mesh_files.hpp"
#include "papercraft/print3d/print3d.hpp"

namespace papercraft::print3d {
namespace {

Print3dReport solid_of(const std::string& scene, std::optional<double> scale) {
  const fab::LoadedScene loaded =
      fab::load_for_fabrication(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/" + scene + ".json");
  Print3dOptions o;
  o.scale = scale;
  o.slice = false;
  o.paper_time = false;
  o.stiffness.print = o.stiffness.paper = false;  // test_print3d_stiffness and the study measure them
  return make_print3d(loaded, o);
}

void expect_closed_solid(const Print3dReport& r) {
  const EdgeUseCount c = count_edge_uses(r.solid.solid);
  EXPECT_EQ(c.boundary_edges, 0);
  EXPECT_EQ(c.nonmanifold_edges, 0);
  EXPECT_EQ(c.misoriented_edges, 0);
  EXPECT_EQ(c.degenerate_triangles, 0);
  EXPECT_GT(c.edges, 1000);
  EXPECT_TRUE(r.solid.closed);
  EXPECT_TRUE(r.solid.outward);
  EXPECT_FALSE(r.solid.self_intersecting);
  EXPECT_GT(r.solid.solid.volume_m3(), 0.0);
  // The STL holds every triangle.
  const SolidMesh back = read_binary_stl(stl_bytes(r.solid.solid, "t"), "t.stl");
  EXPECT_EQ(back.triangles.size(), r.solid.solid.triangles.size());
  for (const ComponentPrint& p : r.components) EXPECT_GE(p.island, 0) << p.name;
}

TEST(ExampleScenes, JungleAtOneToSixIsClosedAndAboutThePapersSize) {
  const Print3dReport r = solid_of("jungle", 1.0 / 6.0);
  expect_closed_solid(r);
  // §7.3: "a 1:6 scale, or an approximate size of 12.1 × 13.6 × 6.3 cm"; our jungle is made after
  // Fig. 11a, so its size agrees to within 25 % (ours is lower).
  std::array<double, 3> ours = {r.extent_m.x(), r.extent_m.y(), r.extent_m.z()};
  std::array<double, 3> paper = {0.121, 0.136, 0.063};
  std::sort(ours.begin(), ours.end());
  std::sort(paper.begin(), paper.end());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(ours[static_cast<std::size_t>(k)], paper[static_cast<std::size_t>(k)], 0.25 * paper[static_cast<std::size_t>(k)]);
  EXPECT_TRUE(r.fits_printer);
  EXPECT_GT(r.overhang_area_m2, 0.0);
}

TEST(ExampleScenes, StageSetIsClosedAtTheLargestScaleThatFits) {
  const Print3dReport r = solid_of("stage_set", std::nullopt);
  expect_closed_solid(r);
  EXPECT_TRUE(r.fits_printer);
  EXPECT_LE(r.scale, r.largest_scale_that_fits);
}

TEST(ExampleScenes, MediaCentreIsClosedAtTheLargestScaleThatFits) {
  const Print3dReport r = solid_of("media_centre", std::nullopt);
  expect_closed_solid(r);
  EXPECT_TRUE(r.fits_printer);
}

}  // namespace
}  // namespace papercraft::print3d
