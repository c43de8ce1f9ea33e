// Eq. 4 and l_m(d_m), Euler columns, the triangular prism section, plate buckling and Greenhill,
// against docs/references.md and independent geometry.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "papercraft/common/errors.hpp"
#include "papercraft/sim/cantilever.hpp"
#include "papercraft/sim/column.hpp"
#include "papercraft/sim/elastica.hpp"

namespace papercraft::sim {
namespace {

// printer-80gsm as docs/references.md uses it: 80 g/m², 100 µm, E = 2.3 GPa (PaperCraft3D §5.3).
SheetStiffness printer_paper() { return sheet_stiffness(2.3e9, 100e-6, 0.080); }

TEST(Cantilever, BothFormsOfEq4Agree) {
  // Eq. 4: μGL³/(8EI) with μ = ρ w h L and I = w h³/12 equals 3ρGL⁴/(2Eh²).
  const double rho = 800.0, h = 100e-6, e = 2.3e9;
  const SheetStiffness sheet = sheet_stiffness(e, h, rho * h);
  for (double length : {0.01, 0.05, 0.12}) {
    const double a = eq4_tip_deflection_m(rho, h, e, length);
    const double b = linear_tip_deflection_m(length, sheet);
    EXPECT_NEAR(a, b, 1e-15 + 1e-13 * a);
    // And as a cantilever formula: q L⁴ / (8 EI) per width, by hand.
    const double q = rho * h * standard_gravity_m_s2;
    EXPECT_NEAR(a, q * std::pow(length, 4) / (8.0 * e * h * h * h / 12.0), 1e-13 * a);
  }
}

TEST(Cantilever, BendingLengthAndKappa) {
  const SheetStiffness s = printer_paper();
  const double c = s.bending_length_m();
  EXPECT_NEAR(load_parameter(c, s), 1.0, 1e-12);
  EXPECT_NEAR(load_parameter(2.0 * c, s), 8.0, 1e-11);
  // κ = 12 ρ g L³ / (E h²) (docs/references.md).
  const double length = 0.07;
  EXPECT_NEAR(load_parameter(length, s),
              12.0 * 800.0 * standard_gravity_m_s2 * std::pow(length, 3) / (2.3e9 * 1e-8), 1e-12);
}

// docs/references.md: for 80 g/m² printer paper the linear formula's 1/5/10 % overestimates are
// "around L = 60, 79 and 90 mm".
TEST(Cantilever, LinearValidityLengthsForPrinterPaper) {
  const double c = printer_paper().bending_length_m();
  EXPECT_NEAR(c * std::cbrt(kappa_at_linear_overestimate(0.01)), 0.060, 0.001);
  EXPECT_NEAR(c * std::cbrt(kappa_at_linear_overestimate(0.05)), 0.079, 0.001);
  EXPECT_NEAR(c * std::cbrt(kappa_at_linear_overestimate(0.10)), 0.090, 0.001);
}

TEST(Cantilever, MaxUnsupportedLengthInvertsEq4) {
  const SheetStiffness s = printer_paper();
  for (double tilt_deg : {0.0, 30.0, 60.0}) {
    const double tilt = degrees_to_radians(tilt_deg);
    for (auto measure : {DeflectionMeasure::Vertical, DeflectionMeasure::Normal}) {
      const double lm = linear_max_unsupported_length_m(2e-3, s, tilt, measure);
      EXPECT_NEAR(linear_tip_deflection_m(lm, s, tilt, measure), 2e-3, 1e-15);
    }
  }
  // Tilt: gravity normal to the sheet is g cos φ, and the vertical part of the deflection another
  // cos φ, so l_m grows as cos φ^(-1/2) (vertical) or cos φ^(-1/4) (normal).
  const double l0 = linear_max_unsupported_length_m(1e-3, s);
  const double phi = degrees_to_radians(60.0);
  EXPECT_NEAR(linear_max_unsupported_length_m(1e-3, s, phi) / l0, std::pow(0.5, -0.5), 1e-12);
  EXPECT_NEAR(linear_max_unsupported_length_m(1e-3, s, phi, DeflectionMeasure::Normal) / l0,
              std::pow(0.5, -0.25), 1e-12);
  EXPECT_EQ(linear_max_unsupported_length_m(1e-3, s, 0.5 * pi),
            std::numeric_limits<double>::infinity());
}

TEST(Cantilever, ElasticaLimitAgreesForSmallAndExceedsForLargeDeflection) {
  const SheetStiffness s = printer_paper();
  const double small = 0.1e-3;
  EXPECT_NEAR(elastica_max_unsupported_length_m(small, s) / linear_max_unsupported_length_m(small, s),
              1.0, 1e-3);
  const double large = 20e-3;  // a 2 cm droop: κ well above 1
  EXPECT_GT(elastica_max_unsupported_length_m(large, s),
            1.01 * linear_max_unsupported_length_m(large, s));
  const double lm = elastica_max_unsupported_length_m(large, s);
  EXPECT_NEAR(solve_heavy_elastica(load_parameter(lm, s)).vertical_deflection * lm, large, 1e-9);
  EXPECT_EQ(elastica_max_unsupported_length_m(large, s, -0.5 * pi),
            std::numeric_limits<double>::infinity());
}

TEST(Cantilever, BadInput) {
  EXPECT_THROW(sheet_stiffness(-1.0, 1e-4, 0.08), InputError);
  EXPECT_THROW(sheet_stiffness(2e9, 0.0, 0.08), InputError);
  EXPECT_THROW(linear_tip_deflection_m(-0.01, printer_paper()), InputError);
  EXPECT_THROW(linear_max_unsupported_length_m(0.0, printer_paper()), InputError);
  EXPECT_THROW(linear_max_unsupported_length_m(1e-3, printer_paper(), 2.0), InputError);
  EXPECT_THROW(eq4_tip_deflection_m(800, 1e-4, 2.3e9, std::nan("")), InputError);
}

// docs/references.md: K = 0.5 both ends fixed (the paper's 4π²EI/L²), 0.699 fixed–pinned,
// 1 pinned–pinned, 2 cantilever.
TEST(Column, EulerLoadsAndEndConditions) {
  EXPECT_DOUBLE_EQ(effective_length_factor(EndCondition::FixedFixed), 0.5);
  EXPECT_NEAR(effective_length_factor(EndCondition::FixedPinned), 0.699, 5e-4);
  EXPECT_DOUBLE_EQ(effective_length_factor(EndCondition::PinnedPinned), 1.0);
  EXPECT_DOUBLE_EQ(effective_length_factor(EndCondition::FixedFree), 2.0);
  const double e = 2.3e9, i = 2.5e-11, l = 0.1;
  const double pp = euler_critical_load_n(e, i, l, EndCondition::PinnedPinned);
  EXPECT_NEAR(pp, pi * pi * e * i / (l * l), 1e-12 * pp);
  EXPECT_NEAR(euler_critical_load_n(e, i, l, EndCondition::FixedFixed),
              4.0 * pi * pi * e * i / (l * l), 1e-12 * pp);  // §5.3's formula
  EXPECT_NEAR(euler_critical_load_n(e, i, l, EndCondition::FixedFree) / pp, 0.25, 1e-14);
  // Fixed–pinned: (kL)² = 20.19 (Timoshenko & Gere), i.e. 2.046 times pinned–pinned.
  EXPECT_NEAR(euler_critical_load_n(e, i, l, EndCondition::FixedPinned) / pp, 2.046, 1e-3);
  EXPECT_THROW(euler_critical_load_n(e, -i, l, EndCondition::FixedFixed), InputError);
}

// Second moment of a polygon about the x axis through its centroid, from the vertices alone
// (Green's theorem; independent of the closed forms under test).
struct PolygonMoments {
  double area;
  double ixx;
  double iyy;
};
PolygonMoments polygon_moments(const std::array<std::array<double, 2>, 3>& p) {
  double a = 0, cx = 0, cy = 0, ix = 0, iy = 0;
  for (int k = 0; k < 3; ++k) {
    const auto& u = p[static_cast<std::size_t>(k)];
    const auto& v = p[static_cast<std::size_t>((k + 1) % 3)];
    const double cross = u[0] * v[1] - v[0] * u[1];
    a += cross / 2;
    cx += (u[0] + v[0]) * cross / 6;
    cy += (u[1] + v[1]) * cross / 6;
    ix += (u[1] * u[1] + u[1] * v[1] + v[1] * v[1]) * cross / 12;
    iy += (u[0] * u[0] + u[0] * v[0] + v[0] * v[0]) * cross / 12;
  }
  cx /= a;
  cy /= a;
  return {a, ix - a * cy * cy, iy - a * cx * cx};
}

std::array<std::array<double, 2>, 3> triangle(double side, double x0, double y0) {
  return {{{x0, y0}, {x0 + side, y0}, {x0 + side / 2, y0 + side * std::sqrt(3.0) / 2}}};
}

TEST(Column, EquilateralTriangleSecondMoment) {
  const double s = 0.012;
  const PolygonMoments m = polygon_moments(triangle(s, 0.002, -0.001));
  EXPECT_NEAR(equilateral_triangle_area_m2(s), m.area, 1e-15);
  EXPECT_NEAR(equilateral_triangle_second_moment_m4(s), m.ixx, 1e-10 * m.ixx);
  EXPECT_NEAR(equilateral_triangle_second_moment_m4(s), m.iyy, 1e-10 * m.iyy);  // isotropic
  EXPECT_NEAR(equilateral_triangle_second_moment_m4(s), std::sqrt(3.0) * std::pow(s, 4) / 96,
              1e-20);
}

// §5.3's I = √3/32 (m_o⁴ − m_i⁴) is three times the correct √3/96 (m_o⁴ − m_i⁴).
TEST(Column, PaperPrismFormulaIsThreeTimesTheCorrectOne) {
  for (double t : {0.1e-3, 0.5e-3}) {
    const TriangularPrismSection sec = triangular_prism_section(0.01, t);
    EXPECT_NEAR(sec.paper_second_moment_m4() / sec.second_moment_m4(), 3.0, 1e-12);
    // Correct value = outer triangle minus inner triangle, both from vertices.
    const double outer = polygon_moments(triangle(sec.outer_side_m, 0, 0)).ixx;
    const double inner = polygon_moments(triangle(sec.inner_side_m, 0, 0)).ixx;
    EXPECT_NEAR(sec.second_moment_m4(), outer - inner, 1e-12 * outer);
    EXPECT_NEAR(sec.area_m2(), polygon_moments(triangle(sec.outer_side_m, 0, 0)).area -
                                   polygon_moments(triangle(sec.inner_side_m, 0, 0)).area,
                1e-15);
  }
}

// Walls of thickness t: the inner triangle's sides lie t inside the outer ones (measured along
// the normal), which gives m_i = m_o − 2√3 t, not §5.3's m_o − 2t.
TEST(Column, InnerSideOfWallsOfThicknessT) {
  const double mo = 0.01, t = 0.2e-3;
  const TriangularPrismSection exact = triangular_prism_section(mo, t);
  // Offset the outer triangle A(0,0) B(mo,0) C(mo/2, mo√3/2) inwards by t: the bottom side
  // becomes y = t, the left side n·x = t with inward unit normal n = (√3/2, −1/2). Their
  // intersection is the inner triangle's bottom-left vertex; by symmetry the bottom-right one
  // mirrors it about x = mo/2.
  const double nx = std::sqrt(3.0) / 2, ny = -0.5;
  const double x_left = (t - ny * t) / nx;
  const double inner_side = mo - 2 * x_left;
  EXPECT_NEAR(exact.inner_side_m, inner_side, 1e-15);
  EXPECT_NEAR(exact.wall_thickness_m(), t, 1e-15);
  const TriangularPrismSection paper =
      triangular_prism_section(mo, t, InnerSideRule::PaperApproximation);
  EXPECT_NEAR(paper.inner_side_m, mo - 2 * t, 1e-15);
  // Thin walls: I ≈ t s³ / 4 with s the mid-surface side (three walls, parallel-axis theorem).
  const TriangularPrismSection thin = triangular_prism_section(0.01, 1e-5);
  const double s = thin.wall_width_m();
  EXPECT_NEAR(thin.second_moment_m4() / (1e-5 * s * s * s / 4), 1.0, 1e-5);
  EXPECT_THROW(triangular_prism_section(0.01, 0.004), InputError);  // wall thicker than possible
}

TEST(Column, PlateBucklingStress) {
  // docs/references.md coefficients.
  EXPECT_DOUBLE_EQ(plate_buckling_coefficient::kAllEdgesSimplySupported, 4.0);
  EXPECT_DOUBLE_EQ(plate_buckling_coefficient::kUnloadedEdgesClamped, 6.97);
  EXPECT_DOUBLE_EQ(plate_buckling_coefficient::kOneUnloadedEdgeFree, 0.425);
  const double e = 2.3e9, nu = 0.3, t = 1e-4, b = 0.01;
  const double sigma = plate_buckling_stress_pa(e, nu, t, b, 4.0);
  // D = E t³/(12(1−ν²)); σ_cr = k π² D / (b² t).
  const double d = e * t * t * t / (12 * (1 - nu * nu));
  EXPECT_NEAR(sigma, 4.0 * pi * pi * d / (b * b * t), 1e-9 * sigma);
  EXPECT_NEAR(plate_buckling_stress_pa(e, nu, t, 2 * b, 4.0), sigma / 4, 1e-9 * sigma);
  EXPECT_THROW(plate_buckling_stress_pa(e, 0.6, t, b, 4.0), InputError);
}

// docs/references.md: for walls as thin as paper, local wall buckling comes long before Euler.
TEST(Column, PaperPrismWallsBuckleLongBeforeEuler) {
  const PrismColumnCheck c = check_prism_column(2.3e9, 0.01, 100e-6, 0.10);
  EXPECT_EQ(c.governing, ColumnFailureMode::LocalWallBuckling);
  EXPECT_LT(c.wall_buckling_load_n, c.euler_load_n / 50);
  EXPECT_DOUBLE_EQ(c.critical_load_n, c.wall_buckling_load_n);
  // The paper's own check: 4π²E I_paper/L² with m_i = m_o − 2δ.
  const double mi = 0.01 - 2 * 100e-6;
  const double ipaper = std::sqrt(3.0) / 32 * (std::pow(0.01, 4) - std::pow(mi, 4));
  EXPECT_NEAR(c.paper_euler_load_n, 4 * pi * pi * 2.3e9 * ipaper / 0.01, 1e-9 * c.paper_euler_load_n);
  // A slender thick-walled column fails by Euler buckling.
  const PrismColumnCheck slender = check_prism_column(2.3e9, 0.005, 1e-3, 1.0);
  EXPECT_EQ(slender.governing, ColumnFailureMode::EulerBuckling);
}

// docs/references.md: self-weight buckling of a vertical column at (q L³/EI)_cr = 7.837.
TEST(Column, GreenhillConstant) {
  EXPECT_NEAR(greenhill_self_weight_constant(), 7.837, 5e-4);
  const SheetStiffness s = printer_paper();
  EXPECT_NEAR(load_parameter(self_weight_buckling_length_m(s), s), greenhill_self_weight_constant(),
              1e-9);
}

}  // namespace
}  // namespace papercraft::sim
