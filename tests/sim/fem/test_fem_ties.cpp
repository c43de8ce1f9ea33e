// Ties between meshes: a tape between two halves of a strip meshed independently (non-matching
// nodes along the seam, tied to the other half's surface by interpolation), a glued overlap (a
// pin between stacked faces), rigid links with offsets, and hinge ties.

#include <gtest/gtest.h>

#include <cmath>

#include "fem_test_util.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/sim/constants.hpp"

namespace papercraft::sim::fem {
namespace {

TriangleMesh strip_piece(double x0, double x1, double width, int nx, int ny, double z = 0.0) {
  return test::mapped_grid(nx, ny, [&](double u, double v) {
    return Eigen::Vector3d(x0 + (x1 - x0) * u, width * v, z);
  });
}

double mean_tip_z(const ShellModel& model, const ShellStaticResult& r, int part, double x_tip) {
  const auto tip = select_nodes(
      model, part, [&](const Eigen::Vector3d& x) { return std::abs(x.x() - x_tip) < 1e-12; });
  double z = 0;
  for (int n : tip)
    z += r.displacements_m[static_cast<size_t>(n)].z() / static_cast<double>(tip.size());
  return z;
}

// One 60 mm strip against two 30 mm halves with different meshes (4 and 7 cells across), the
// second half's seam nodes tied to the first half by tie_to_part: the tip sag agrees within
// 0.5 % (the interpolated tie is a little stiffer than a continuous mesh), the tie holds
// (seam nodes follow the surface they are tied to).
TEST(FemTies, TapeBetweenNonMatchingMeshes) {
  const double len = 0.06, w = 0.02;
  ShellModel whole;
  const int p = whole.add_part("strip", 1, strip_piece(0, len, w, 24, 6), test::printer_paper());
  whole.fix(select_nodes(whole, p, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  whole.set_gravity(Eigen::Vector3d(0, 0, -standard_gravity_m_s2));
  const double reference = mean_tip_z(whole, solve_linear_static(whole), p, len);

  ShellModel taped;
  const int a =
      taped.add_part("root half", 1, strip_piece(0, len / 2, w, 12, 4), test::printer_paper());
  const int b =
      taped.add_part("tip half", 2, strip_piece(len / 2, len, w, 12, 7), test::printer_paper());
  taped.fix(select_nodes(taped, a, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  const auto seam = select_nodes(
      taped, b, [&](const Eigen::Vector3d& x) { return std::abs(x.x() - len / 2) < 1e-12; });
  taped.tie_to_part(seam, a, 1e-9, TieKind::Rigid, "tape");
  taped.set_gravity(Eigen::Vector3d(0, 0, -standard_gravity_m_s2));
  const ShellStaticResult r = solve_linear_static(taped);
  const double tip = mean_tip_z(taped, r, b, len);
  EXPECT_NEAR(tip / reference, 1.0, 5e-3);
  EXPECT_LT((r.total_load_n + r.total_reaction_n).norm(), 1e-9 * r.total_load_n.norm());
  // Every tie holds exactly: u_s = Σ w (u_m + θ_m × (x_s − x_m)), θ_s = Σ w θ_m.
  for (const Tie& tie : taped.ties()) {
    Eigen::Vector3d u = Eigen::Vector3d::Zero(), th = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < tie.masters.size(); ++k) {
      const size_t m = static_cast<size_t>(tie.masters[k]);
      u += tie.weights[k] *
           (r.displacements_m[m] +
            r.rotations_rad[m].cross(taped.position(tie.slave) - taped.position(tie.masters[k])));
      th += tie.weights[k] * r.rotations_rad[m];
    }
    EXPECT_LT((r.displacements_m[static_cast<size_t>(tie.slave)] - u).norm(),
              1e-12 * std::abs(tip));
    EXPECT_LT((r.rotations_rad[static_cast<size_t>(tie.slave)] - th).norm(),
              1e-9 * th.norm() + 1e-15);
  }
  // The seam node at y = w/7 lies between root nodes at 0 and w/4: it is tied to those two.
  const Tie& t1 = taped.ties()[1];
  EXPECT_EQ(t1.slave, taped.node(b, grid_vertex(12, 0, 1)));
  EXPECT_EQ(t1.masters.size(), 2u);
}

// A pin (glued overlap): the tip half lies on top of the root half over 10 mm, 0.1 mm above it
// (one sheet thickness), every node of the overlap tied to the face below with a rigid offset
// link. Under a tip line load (not gravity: the overlap would weigh double) the joint is rigid
// and two sheets thick: bonded 0.1 mm apart they bend like one sheet of twice the thickness,
// 8 × E I. Beam estimate of the tip sag over the continuous strip's: 1 − (7/8) ∫₂₅³⁵ (L − x)² dx
// / ∫₀ᴸ (L − x)² dx = 0.890; measured 0.876 (within 2 %).
TEST(FemTies, GluedOverlapWithOffsetLinks) {
  const double len = 0.06, w = 0.02, t = 1e-4;
  const Eigen::Vector3d line_load(0, 0, -0.01);  // N/m along the tip edge
  ShellModel whole;
  const int p = whole.add_part("strip", 1, strip_piece(0, len, w, 24, 6), test::printer_paper());
  whole.fix(select_nodes(whole, p, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  whole.add_line_load(
      select_nodes(whole, p,
                   [&](const Eigen::Vector3d& x) { return std::abs(x.x() - len) < 1e-12; }),
      line_load);
  const double reference = mean_tip_z(whole, solve_linear_static(whole), p, len);

  ShellModel glued;
  const int a = glued.add_part("root", 1, strip_piece(0, 0.035, w, 14, 6), test::printer_paper());
  const int b =
      glued.add_part("tip", 2, strip_piece(0.025, len, w, 14, 5, t), test::printer_paper());
  glued.fix(select_nodes(glued, a, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  const auto overlap =
      select_nodes(glued, b, [](const Eigen::Vector3d& x) { return x.x() <= 0.035 + 1e-12; });
  glued.tie_to_part(overlap, a, 1.5 * t, TieKind::Rigid, "pin");
  glued.add_line_load(
      select_nodes(glued, b,
                   [&](const Eigen::Vector3d& x) { return std::abs(x.x() - len) < 1e-12; }),
      line_load);
  const ShellStaticResult r = solve_linear_static(glued);
  const double ratio = mean_tip_z(glued, r, b, len) / reference;
  EXPECT_NEAR(ratio, 0.890, 0.02);
}

// A row of hinge ties across the whole seam is a hinge line: the tip half swings (a mechanism
// here, named); held up at its tip by a pin support it carries load again, and the hinge lets the
// seam kink (the two halves' rotations differ there).
TEST(FemTies, HingeLine) {
  const double len = 0.06, w = 0.02;
  ShellModel hinged;
  const int a =
      hinged.add_part("root half", 1, strip_piece(0, len / 2, w, 12, 4), test::printer_paper());
  const int b =
      hinged.add_part("tip half", 2, strip_piece(len / 2, len, w, 12, 4), test::printer_paper());
  hinged.fix(select_nodes(hinged, a, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
             kAllDofs);
  EXPECT_EQ(hinged.tie_coincident_nodes(1e-9, TieKind::Hinge, "hinge"), 5);
  hinged.set_gravity(Eigen::Vector3d(0, 0, -standard_gravity_m_s2));
  try {
    solve_linear_static(hinged);
    FAIL() << "a hinged flap solved";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mechanism"), std::string::npos) << e.what();
  }
  hinged.fix(select_nodes(hinged, b,
                          [&](const Eigen::Vector3d& x) { return std::abs(x.x() - len) < 1e-12; }),
             kUz);
  const ShellStaticResult r = solve_linear_static(hinged);
  const int sa = hinged.node(a, grid_vertex(12, 12, 2)), sb = hinged.node(b, grid_vertex(12, 0, 2));
  EXPECT_EQ(r.displacements_m[static_cast<size_t>(sa)], r.displacements_m[static_cast<size_t>(sb)]);
  EXPECT_GT(std::abs(r.rotations_rad[static_cast<size_t>(sa)].y() -
                     r.rotations_rad[static_cast<size_t>(sb)].y()),
            1e-3);
}

}  // namespace
}  // namespace papercraft::sim::fem
