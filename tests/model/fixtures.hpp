#pragma once
// Fixtures built in code (docs/architecture.md, "Tests"): sheets, creased strips, and helpers
// that run the invariant check after every operation.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "papercraft/common/errors.hpp"
#include "papercraft/model/component.hpp"
#include "papercraft/model/operations.hpp"

namespace papercraft::model::testing {

inline constexpr double kPi = std::numbers::pi;

/// Applies an operation and checks every invariant afterwards.
inline ApplyResult checked(Component& c, const Operation& op) {
  ApplyResult r = apply(c, op);
  c.check_invariants();
  return r;
}

inline CreateSheet rectangle(double w, double h) {
  CreateSheet s;
  s.shape = CreateSheet::Shape::Rectangle;
  s.width_m = w;
  s.height_m = h;
  return s;
}

inline CreateSheet outline(std::vector<Eigen::Vector2d> points) {
  CreateSheet s;
  s.shape = CreateSheet::Shape::Outline;
  s.outline = std::move(points);
  return s;
}

/// A crease through two material points.
inline Crease crease_m(double u0, double v0, double u1, double v1,
                       Crease::Scope scope = Crease::Scope::Region) {
  Crease c;
  c.p0 = PointSpec::material(u0, v0);
  c.p1 = PointSpec::material(u1, v1);
  c.scope = scope;
  return c;
}

/// A fold of the edge through a material point.
inline Fold fold_m(double u, double v, double angle_deg) {
  Fold f;
  f.edge = EdgeSelector::near_material(u, v);
  f.angle_deg = angle_deg;
  return f;
}

inline Fold fold_m(double u, double v, double angle_deg, double side_u, double side_v) {
  Fold f = fold_m(u, v, angle_deg);
  f.moving_side = FaceSelector::containing_material(side_u, side_v);
  return f;
}

/// The live vertex at a material point (exactly one expected).
inline VertexId vertex_at(const Component& c, double u, double v, double tol = 1e-12) {
  VertexId found;
  for (VertexId id : c.live_vertices()) {
    if ((c.material(id) - Eigen::Vector2d(u, v)).norm() <= tol) {
      EXPECT_FALSE(found.valid()) << "two vertices at (" << u << ", " << v << ")";
      found = id;
    }
  }
  EXPECT_TRUE(found.valid()) << "no vertex at (" << u << ", " << v << ")";
  return found;
}

inline double total_live_area(const Component& c) {
  double a = 0.0;
  for (FaceId f : c.live_faces()) a += c.face_area(f);
  return a;
}

/// Expects an InputError whose message contains `fragment`.
#define EXPECT_INPUT_ERROR(statement, fragment)                                        \
  do {                                                                                 \
    try {                                                                              \
      statement;                                                                       \
      ADD_FAILURE() << "expected InputError containing '" << (fragment) << "'";        \
    } catch (const ::papercraft::InputError& input_error_) {                           \
      EXPECT_NE(std::string(input_error_.what()).find(fragment), std::string::npos)     \
          << "message was: " << input_error_.what();                                    \
    }                                                                                  \
  } while (false)

}  // namespace papercraft::model::testing
