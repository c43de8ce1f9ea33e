#pragma once
// Checks of guides shared by the guide and tiling tests (fab/print/guides.hpp): the structural
// rules counted independently of check_guides, and every tape tab folded about its hinge onto its
// strip in 3D. Written apart from fab/src so that it checks it.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "papercraft/fab/print/guides.hpp"
#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/component.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::fab::testing {

// The world position of a piece-frame point of piece face k (its plane), from the face's first two
// corners and the component's geometry.
struct Frame {
  Eigen::Vector3d x0, e1, e2, n;
  Eigen::Vector2d p0, d;
  double s;
  Eigen::Vector3d world(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d r = p - p0;
    const Eigen::Vector2d q(-d.y(), d.x());
    return x0 + (r.dot(d) * e1 + r.dot(q) * e2) / s;
  }
};
inline Frame frame(const model::Component& c, const Piece& piece, int k, double scale) {
  const PieceFace& pf = piece.faces[static_cast<std::size_t>(k)];
  const model::Face& f = c.face(pf.source);
  Frame fr;
  fr.x0 = c.position(f.vertices[0]);
  fr.n = c.face_normal(pf.source);
  fr.e1 = (c.position(f.vertices[1]) - fr.x0).normalized();
  fr.e2 = fr.n.cross(fr.e1);
  fr.p0 = piece.vertices[static_cast<std::size_t>(pf.corners[0])].position_mm;
  fr.d = (piece.vertices[static_cast<std::size_t>(pf.corners[1])].position_mm - fr.p0).normalized();
  fr.s = scale * 1000.0;
  return fr;
}

// Folds a point of an Outward guide about its hinge by its hinge angle (+ valley: towards the
// front normal of the face it is hinged on).
inline Eigen::Vector3d fold_about_hinge(const Frame& fr, const Guide& g, const Eigen::Vector2d& p) {
  const Eigen::Vector3d h0 = fr.world(g.hinge_from), h1 = fr.world(g.hinge_to);
  const Eigen::Vector3d u = (h1 - h0).normalized();
  const Eigen::Vector3d q = fr.world(p) - h0;
  const Eigen::Vector3d along = q.dot(u) * u;
  const Eigen::Vector3d r = q - along;
  const double dist = r.norm();
  if (dist < 1e-15) return h0 + along;
  const Eigen::Vector3d o = r / dist;
  return h0 + along + dist * (std::cos(g.hinge_angle_rad) * o + std::sin(g.hinge_angle_rad) * fr.n);
}

inline const model::Component& component_of(const model::Scene& scene, const Piece& p) {
  return scene.components()[static_cast<std::size_t>(p.component)].component;
}

// The structural rules, counted here independently of check_guides.
inline void expect_pairs_and_cut_edges(const Unfolding& u, const Guides& g) {
  EXPECT_EQ(check_guides(u, g), "");
  std::map<int, int> per_number;
  for (const Guide& x : g.guides) ++per_number[x.number];
  for (const auto& [number, count] : per_number) EXPECT_EQ(count, 2) << "number " << number;
  EXPECT_EQ(per_number.size() * 2, g.guides.size());
  for (const Guide& x : g.guides) {
    ASSERT_GE(x.pair, 0);
    EXPECT_EQ(g.guides[static_cast<std::size_t>(x.pair)].pair, x.id);
    EXPECT_NE(x.pair, x.id);
  }
  // Every cut edge side: one tape guide, and its pair on the partner side, one strip, one tab.
  for (const Piece& p : u.pieces) {
    for (const CutEdge& cut : p.cut_edges) {
      int found = 0;
      for (const Guide& x : g.guides) {
        if (x.kind == GuideKind::Tape && x.scene_tape < 0 && x.piece == p.id && x.face == cut.face && x.edge == cut.source) {
          ++found;
          const Guide& y = g.guides[static_cast<std::size_t>(x.pair)];
          EXPECT_EQ(y.piece, cut.partner_piece);
          EXPECT_NE(x.role, y.role);
        }
      }
      EXPECT_EQ(found, 1) << "cut edge " << model::to_string(cut.source) << " of piece " << p.id;
    }
  }
}

// Every tape tab folded about its hinge lands on its strip (the same points, 3D).
inline double tape_fold_error_m(const model::Scene& scene, const Unfolding& u, const Guides& g, std::size_t* checked) {
  double worst = 0.0;
  for (const Guide& tab : g.guides) {
    if (tab.kind != GuideKind::Tape || tab.role != GuideRole::Outward) continue;
    const Guide& strip = g.guides[static_cast<std::size_t>(tab.pair)];
    const Piece& tp = u.pieces[static_cast<std::size_t>(tab.piece)];
    const Piece& sp = u.pieces[static_cast<std::size_t>(strip.piece)];
    const Frame ft = frame(component_of(scene, tp), tp, tab.face, u.scale);
    const Frame fs = frame(component_of(scene, sp), sp, strip.face, u.scale);
    for (const Eigen::Vector2d& p : tab.outline_mm) {
      const Eigen::Vector3d x = fold_about_hinge(ft, tab, p);
      double nearest = INFINITY;
      for (const Eigen::Vector2d& q : strip.outline_mm) nearest = std::min(nearest, (fs.world(q) - x).norm());
      worst = std::max(worst, nearest);
    }
    ++*checked;
  }
  return worst;
}

}  // namespace papercraft::fab::testing
