#include "papercraft/sim/column.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "ode.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"

namespace papercraft::sim {
namespace {

const double kSqrt3 = std::sqrt(3.0);

void require_positive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(what, "must be positive and finite, got " + format_double(value));
}

// First positive root of tan x = x (in (π, 3π/2)), by Newton on f(x) = sin x − x cos x, whose
// derivative is x sin x.
double first_root_tan_x_equals_x() {
  double x = 4.49;
  for (int it = 0; it < 50; ++it) {
    const double f = std::sin(x) - x * std::cos(x);
    const double df = x * std::sin(x);
    const double step = f / df;
    x -= step;
    if (std::abs(step) < 1e-15 * x) break;
  }
  return x;
}

}  // namespace

const char* to_string(EndCondition ends) {
  switch (ends) {
    case EndCondition::FixedFixed:
      return "fixed-fixed";
    case EndCondition::FixedPinned:
      return "fixed-pinned";
    case EndCondition::PinnedPinned:
      return "pinned-pinned";
    case EndCondition::FixedFree:
      return "fixed-free";
  }
  return "unknown";
}

double effective_length_factor(EndCondition ends) {
  switch (ends) {
    case EndCondition::FixedFixed:
      return 0.5;
    case EndCondition::FixedPinned: {
      // Fixed–pinned column: the critical kL solves tan(kL) = kL (Timoshenko & Gere §2.4), and
      // K = π / (kL).
      static const double k = pi / first_root_tan_x_equals_x();
      return k;
    }
    case EndCondition::PinnedPinned:
      return 1.0;
    case EndCondition::FixedFree:
      return 2.0;
  }
  return 1.0;
}

double euler_critical_load_n(double young_modulus_pa, double second_moment_m4, double length_m,
                             double effective_length_factor_k) {
  require_positive("young_modulus_pa", young_modulus_pa);
  require_positive("second_moment_m4", second_moment_m4);
  require_positive("column length_m", length_m);
  require_positive("effective length factor K", effective_length_factor_k);
  const double kl = effective_length_factor_k * length_m;
  return pi * pi * young_modulus_pa * second_moment_m4 / (kl * kl);
}

double euler_critical_load_n(double young_modulus_pa, double second_moment_m4, double length_m,
                             EndCondition ends) {
  return euler_critical_load_n(young_modulus_pa, second_moment_m4, length_m,
                               effective_length_factor(ends));
}

double equilateral_triangle_area_m2(double side_m) {
  if (!(side_m >= 0.0) || !std::isfinite(side_m))
    throw InputError("triangle side", "must be finite and >= 0, got " + format_double(side_m));
  return kSqrt3 / 4.0 * side_m * side_m;
}

double equilateral_triangle_second_moment_m4(double side_m) {
  if (!(side_m >= 0.0) || !std::isfinite(side_m))
    throw InputError("triangle side", "must be finite and >= 0, got " + format_double(side_m));
  const double s2 = side_m * side_m;
  return kSqrt3 / 96.0 * s2 * s2;
}

void TriangularPrismSection::validate() const {
  if (!(outer_side_m > 0.0) || !std::isfinite(outer_side_m))
    throw InputError("prism outer side", "must be positive and finite, got " +
                                             format_double(outer_side_m));
  if (!(inner_side_m >= 0.0) || !(inner_side_m < outer_side_m))
    throw InputError("prism inner side",
                     "must satisfy 0 <= inner < outer (" + format_double(outer_side_m) +
                         " m), got " + format_double(inner_side_m) +
                         " m: the wall is too thick for the side");
}

double TriangularPrismSection::area_m2() const {
  validate();
  return equilateral_triangle_area_m2(outer_side_m) - equilateral_triangle_area_m2(inner_side_m);
}

double TriangularPrismSection::second_moment_m4() const {
  validate();
  // Both triangles share the centroid, so the hollow section is the difference.
  return equilateral_triangle_second_moment_m4(outer_side_m) -
         equilateral_triangle_second_moment_m4(inner_side_m);
}

double TriangularPrismSection::paper_second_moment_m4() const {
  validate();
  const double o2 = outer_side_m * outer_side_m;
  const double i2 = inner_side_m * inner_side_m;
  return kSqrt3 / 32.0 * (o2 * o2 - i2 * i2);  // §5.3 as printed
}

double TriangularPrismSection::wall_thickness_m() const {
  validate();
  return (outer_side_m - inner_side_m) / (2.0 * kSqrt3);
}

double TriangularPrismSection::wall_width_m() const {
  validate();
  return 0.5 * (outer_side_m + inner_side_m);
}

TriangularPrismSection triangular_prism_section(double outer_side_m, double wall_thickness_m,
                                                InnerSideRule rule) {
  require_positive("prism outer side", outer_side_m);
  require_positive("prism wall thickness", wall_thickness_m);
  TriangularPrismSection s;
  s.outer_side_m = outer_side_m;
  s.inner_side_m = rule == InnerSideRule::Exact ? outer_side_m - 2.0 * kSqrt3 * wall_thickness_m
                                                 : outer_side_m - 2.0 * wall_thickness_m;
  s.validate();
  return s;
}

double plate_buckling_stress_pa(double young_modulus_pa, double poisson_ratio, double thickness_m,
                                double width_m, double coefficient_k) {
  require_positive("young_modulus_pa", young_modulus_pa);
  require_positive("plate thickness", thickness_m);
  require_positive("plate width", width_m);
  require_positive("plate buckling coefficient k", coefficient_k);
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    throw InputError("poisson_ratio", "must lie in (-1, 0.5), got " + format_double(poisson_ratio));
  const double ratio = thickness_m / width_m;
  return coefficient_k * pi * pi * young_modulus_pa * ratio * ratio /
         (12.0 * (1.0 - poisson_ratio * poisson_ratio));
}

void PrismColumnOptions::validate() const {
  if (!(wall_buckling_coefficient > 0.0) || !std::isfinite(wall_buckling_coefficient))
    throw InputError("PrismColumnOptions.wall_buckling_coefficient",
                     "must be positive, got " + format_double(wall_buckling_coefficient));
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    throw InputError("PrismColumnOptions.poisson_ratio",
                     "must lie in (-1, 0.5), got " + format_double(poisson_ratio));
}

const char* to_string(ColumnFailureMode mode) {
  return mode == ColumnFailureMode::EulerBuckling ? "euler_buckling" : "local_wall_buckling";
}

PrismColumnCheck check_prism_column(double young_modulus_pa, double outer_side_m,
                                    double wall_thickness_m, double length_m,
                                    const PrismColumnOptions& options) {
  options.validate();
  PrismColumnCheck check;
  check.section = triangular_prism_section(outer_side_m, wall_thickness_m, options.inner_side);
  check.euler_load_n = euler_critical_load_n(young_modulus_pa, check.section.second_moment_m4(),
                                             length_m, options.ends);
  const TriangularPrismSection paper = triangular_prism_section(
      outer_side_m, wall_thickness_m, InnerSideRule::PaperApproximation);
  check.paper_euler_load_n = 4.0 * pi * pi * young_modulus_pa * paper.paper_second_moment_m4() /
                             (length_m * length_m);
  check.wall_buckling_stress_pa =
      plate_buckling_stress_pa(young_modulus_pa, options.poisson_ratio, wall_thickness_m,
                               check.section.wall_width_m(), options.wall_buckling_coefficient);
  check.wall_buckling_load_n = check.wall_buckling_stress_pa * check.section.area_m2();
  if (check.wall_buckling_load_n < check.euler_load_n) {
    check.governing = ColumnFailureMode::LocalWallBuckling;
    check.critical_load_n = check.wall_buckling_load_n;
  } else {
    check.governing = ColumnFailureMode::EulerBuckling;
    check.critical_load_n = check.euler_load_n;
  }
  return check;
}

namespace {

// φ'(1) of φ'' = −κ(1 − s)φ with φ(0) = 0, φ'(0) = 1.
double greenhill_end_slope(double kappa) {
  Eigen::Vector2d u(0.0, 1.0);
  detail::OdeStats stats;
  auto rhs = [kappa](double s, const Eigen::Vector2d& v) {
    return Eigen::Vector2d(v(1), -kappa * (1.0 - s) * v(0));
  };
  const bool ok = detail::integrate_dopri5<2>(rhs, 0.0, 1.0, u, 1e-14, stats);
  PAPERCRAFT_ASSERT(ok, "Greenhill integration failed");
  return u(1);
}

double compute_greenhill_constant() {
  // φ'(1) = 1 at κ = 0 and changes sign at the first eigenvalue; scan, then bisect.
  double lo = 0.0;
  double hi = 0.25;
  while (greenhill_end_slope(hi) > 0.0) {
    lo = hi;
    hi += 0.25;
    PAPERCRAFT_ASSERT(hi < 100.0, "Greenhill scan found no eigenvalue");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (greenhill_end_slope(mid) > 0.0) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double greenhill_self_weight_constant() {
  static const double value = compute_greenhill_constant();
  return value;
}

double self_weight_buckling_length_m(const SheetStiffness& sheet) {
  return sheet.bending_length_m() * std::cbrt(greenhill_self_weight_constant());
}

}  // namespace papercraft::sim
