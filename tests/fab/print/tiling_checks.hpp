#pragma once
// Checks of a fabrication with tiled faces (fab/print/tiling.hpp), shared by the tiling tests:
// every face on a sheet, the tiled scene folded back from the sheets (fold_back.hpp), the tape
// tabs on their strips (guide_checks.hpp), every seam one cut pair.

#include <gtest/gtest.h>

#include <map>

#include "fold_back.hpp"
#include "guide_checks.hpp"
#include "papercraft/fab/print/fabrication.hpp"

namespace papercraft::fab::testing {

// Every live face of every component in exactly one piece, and every piece on a sheet.
inline void expect_every_face_on_a_sheet(const model::Scene& scene, const Fabrication& f) {
  std::map<std::pair<int, std::uint32_t>, int> seen;
  for (const Piece& p : f.unfolding.pieces) {
    for (const PieceFace& face : p.faces) ++seen[{p.component, face.source.value}];
    const Placement& place = f.layout.placements[static_cast<std::size_t>(p.id)];
    EXPECT_GE(place.sheet, 0);
    EXPECT_LT(place.sheet, f.layout.sheet_count);
  }
  std::size_t faces = 0;
  for (std::size_t i = 0; i < scene.components().size(); ++i) {
    for (model::FaceId face : scene.components()[i].component.live_faces()) {
      ++faces;
      EXPECT_EQ((seen[{static_cast<int>(i), face.value}]), 1) << scene.components()[i].name << " " << model::to_string(face);
    }
  }
  EXPECT_EQ(seen.size(), faces);
}

// The tiled scene folds back from the sheets, its tape tabs land on their strips, and every tile
// seam is one cut pair (no tile joined to its neighbour, which would not fit).
inline void expect_folds_back_with_tape_pairs(const Fabrication& f) {
  const model::Scene& scene = f.tiling.scene;
  EXPECT_EQ(check_layout(f.unfolding, f.layout), "");
  expect_pairs_and_cut_edges(f.unfolding, f.guides);
  const auto points = sheet_points(f.unfolding, f.layout);
  for (std::size_t i = 0; i < scene.components().size(); ++i) {
    const model::Component& c = scene.components()[i].component;
    if (c.empty()) continue;
    EXPECT_EQ(check_pairs(f.unfolding, static_cast<int>(i), c), "") << scene.components()[i].name;
    const FoldBack fb = fold_back(f.unfolding, points, static_cast<int>(i), c, f.unfolding.scale);
    EXPECT_EQ(fb.faces, c.live_face_count()) << scene.components()[i].name;
    EXPECT_LE(fb.relative(), 1e-9) << scene.components()[i].name << ": folded back within " << fb.max_error_mm << " mm";
  }
  std::size_t tabs = 0;
  EXPECT_LE(tape_fold_error_m(scene, f.unfolding, f.guides, &tabs), 1e-9);
  EXPECT_EQ(tabs, f.guides.stats.tabs);
  EXPECT_EQ(f.tile_seams, f.tiling.seam_edge_count());
}

}  // namespace papercraft::fab::testing
