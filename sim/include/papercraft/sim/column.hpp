#pragma once
// Columns: Euler buckling with end-condition factors, the section of the paper's support (a hollow
// equilateral triangular prism, §5.1/§5.3), local buckling of its thin flat walls, and Greenhill's
// self-weight buckling of an upright strip.
//
// Which formula is used where (docs/references.md, "Beams and columns"):
//  * §5.3 writes I = √3/32 (m_o⁴ − m_i⁴) for the hollow triangle. The second moment of a solid
//    equilateral triangle of side s about any centroidal axis is √3 s⁴/96 (e.g. Gere & Goodno,
//    *Mechanics of Materials*, App. E), so the paper's value is three times too large.
//    `TriangularPrismSection::second_moment_m4()` is the correct one and is what the library uses
//    for checks; `paper_second_moment_m4()` reproduces §5.3 as printed, for comparison only.
//  * §5.3 takes m_i ≈ m_o − 2δ_m. Offsetting the sides of an equilateral triangle inwards by the
//    wall thickness t shrinks the inradius by t, and the side by 2√3 t (inradius = s/(2√3)), so
//    the exact inner side is m_o − 2√3 t. Both are available (InnerSideRule).
//  * For walls as thin as paper, local (plate) buckling of the flat walls between the prism's
//    corner lines governs long before the Euler load (docs/references.md); check_prism_column() reports
//    both and which one governs.

#include "papercraft/sim/cantilever.hpp"

namespace papercraft::sim {

/// End conditions of a column and their effective-length factors K in F = π² E I / (K L)²
/// (Timoshenko & Gere, *Theory of Elastic Stability*, 2nd ed., §2.1–2.4; docs/references.md).
enum class EndCondition {
  FixedFixed,    ///< K = 0.5: §5.3's F = 4π² E I / L²
  FixedPinned,   ///< K = π / 4.4934 ≈ 0.699, from the root of tan(kL) = kL
  PinnedPinned,  ///< K = 1
  FixedFree,     ///< K = 2 (flagpole)
};

const char* to_string(EndCondition ends);
/// K for the end condition. FixedPinned is computed from the first positive root of tan x = x.
double effective_length_factor(EndCondition ends);

/// F = π² E I / (K L)².
double euler_critical_load_n(double young_modulus_pa, double second_moment_m4, double length_m,
                             double effective_length_factor);
double euler_critical_load_n(double young_modulus_pa, double second_moment_m4, double length_m,
                             EndCondition ends);

/// Solid equilateral triangle of side s: area √3 s²/4, centroidal second moment √3 s⁴/96
/// (the same about every centroidal axis, by the triangle's three-fold symmetry).
double equilateral_triangle_area_m2(double side_m);
double equilateral_triangle_second_moment_m4(double side_m);

enum class InnerSideRule {
  Exact,               ///< m_i = m_o − 2√3 t (walls of thickness t, measured normal to them)
  PaperApproximation,  ///< m_i = m_o − 2t (§5.3)
};

/// Hollow equilateral triangular prism section: outer side m_o, inner side m_i.
struct TriangularPrismSection {
  double outer_side_m = 0.0;
  double inner_side_m = 0.0;

  /// √3/4 (m_o² − m_i²).
  double area_m2() const;
  /// Correct centroidal second moment √3/96 (m_o⁴ − m_i⁴).
  double second_moment_m4() const;
  /// §5.3 as printed: √3/32 (m_o⁴ − m_i⁴) = 3 × second_moment_m4().
  double paper_second_moment_m4() const;
  /// Wall thickness normal to the walls: (m_o − m_i) / (2√3).
  double wall_thickness_m() const;
  /// Flat width of one wall between the corner lines, along its mid-surface: (m_o + m_i) / 2.
  double wall_width_m() const;
  /// Throws InputError unless 0 ≤ m_i < m_o, finite.
  void validate() const;
};

TriangularPrismSection triangular_prism_section(double outer_side_m, double wall_thickness_m,
                                                InnerSideRule rule = InnerSideRule::Exact);

/// Plate buckling coefficients k for a long flat plate under uniform compression along its
/// length (Timoshenko & Gere §9.2–9.3; Bulson, *The Stability of Flat Plates*; docs/references.md).
namespace plate_buckling_coefficient {
inline constexpr double kAllEdgesSimplySupported = 4.0;
inline constexpr double kUnloadedEdgesClamped = 6.97;
inline constexpr double kOneUnloadedEdgeFree = 0.425;
}  // namespace plate_buckling_coefficient

/// σ_cr = k π² E t² / (12 (1 − ν²) b²) for a plate of width b and thickness t.
double plate_buckling_stress_pa(double young_modulus_pa, double poisson_ratio, double thickness_m,
                                double width_m, double coefficient_k);

struct PrismColumnOptions {
  EndCondition ends = EndCondition::FixedFixed;  ///< §5.3 uses fixed–fixed
  InnerSideRule inner_side = InnerSideRule::Exact;
  /// k for one wall. Adjacent walls of a closed prism rotate together at the corner lines, which
  /// then act roughly as simple supports; 4.0 is the classical value for that (docs/references.md).
  double wall_buckling_coefficient = plate_buckling_coefficient::kAllEdgesSimplySupported;
  double poisson_ratio = 0.3;  ///< paper MD→CD, docs/references.md (Niskanen, *Paper Physics*)
  void validate() const;
};

enum class ColumnFailureMode { EulerBuckling, LocalWallBuckling };
const char* to_string(ColumnFailureMode mode);

struct PrismColumnCheck {
  TriangularPrismSection section;
  double euler_load_n = 0.0;        ///< with the correct I and the chosen end condition
  double paper_euler_load_n = 0.0;  ///< §5.3 as printed: 4π² E I_paper / L², m_i = m_o − 2δ
  double wall_buckling_stress_pa = 0.0;
  double wall_buckling_load_n = 0.0;  ///< σ_cr × section area
  double critical_load_n = 0.0;       ///< min of the two
  ColumnFailureMode governing = ColumnFailureMode::EulerBuckling;
};

/// Euler and local wall buckling of a paper prism support of outer side m_o, wall thickness t
/// (one sheet), length L, modulus E along its axis. Elastic estimates: they ignore the glued seam,
/// imperfections and crushing of the paper.
PrismColumnCheck check_prism_column(double young_modulus_pa, double outer_side_m,
                                    double wall_thickness_m, double length_m,
                                    const PrismColumnOptions& options = {});

/// Greenhill's self-weight buckling constant for an upright column clamped at its foot and free at
/// its top: the smallest κ = q L³ / (E I) for which φ'' + κ (1 − s) φ = 0, φ(0) = 0, φ'(1) = 0
/// has a non-trivial solution. Computed here by shooting (≈ 7.837, docs/references.md; Greenhill 1881;
/// Timoshenko & Gere §2.10), not tabulated.
double greenhill_self_weight_constant();

/// Tallest upright strip that stands under its own weight: L = c · 7.837^(1/3) ≈ 1.986 c.
double self_weight_buckling_length_m(const SheetStiffness& sheet);

}  // namespace papercraft::sim
