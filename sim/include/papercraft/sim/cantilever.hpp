#pragma once
// Self-weight cantilever of a paper sheet: the paper's Eq. 4 (linear Euler–Bernoulli theory), its
// inverse l_m(d_m) used by support placement (§5.3, Eqs. 5–6), and the same limit from the heavy
// elastica (elastica.hpp).
//
// Everything is per unit width of the sheet: the weight and the bending stiffness both scale with
// the width, so it cancels (Eq. 4's second form 3ρgL⁴/(2Eh²) has no width either).
//
// Sheets at an angle: a sheet tilted by φ from the horizontal carries the gravity component
// w cos φ normal to its plane, which bends it; the in-plane component w sin φ only stretches or
// compresses it and does not enter linear theory. So the deflection normal to the sheet is
// Eq. 4 with g cos φ, and its vertical part is cos φ times that: d_vertical = d₀ cos² φ, where d₀
// is the horizontal sheet's deflection. A vertical sheet (φ = 90°) does not bend in linear theory;
// a strip pointing straight up can still buckle under its own weight (Greenhill, column.hpp).

#include "papercraft/sim/constants.hpp"

namespace papercraft::sim {

/// What a self-weight cantilever needs to know of its paper, per unit width.
struct SheetStiffness {
  double weight_per_area_n_m2 = 0.0;   ///< w = grammage · g
  double bending_stiffness_n_m = 0.0;  ///< S_b = E h³ / 12 (N·m²/m)

  /// Bending length c = (S_b / w)^(1/3): the strip length at which κ = 1.
  double bending_length_m() const;
  /// Throws InputError unless both fields are positive and finite.
  void validate() const;
};

/// S_b = E h³/12 and w = grammage · g. Throws InputError for non-positive or non-finite values.
SheetStiffness sheet_stiffness(double young_modulus_pa, double thickness_m,
                               double grammage_kg_m2, double gravity_m_s2 = standard_gravity_m_s2);

/// κ = w L³ / S_b = (L / c)³, the elastica's load parameter (docs/references.md).
double load_parameter(double length_m, const SheetStiffness& sheet);

/// Eq. 4 exactly as printed in §5.3: d = 3 ρ G L⁴ / (2 E h²), horizontal sheet.
double eq4_tip_deflection_m(double density_kg_m3, double thickness_m, double young_modulus_pa,
                            double length_m, double gravity_m_s2 = standard_gravity_m_s2);

/// Which component of the tip displacement a deflection refers to.
enum class DeflectionMeasure {
  Normal,    ///< normal to the sheet (the bending itself)
  Vertical,  ///< along gravity (what §5.3 bounds by d_m)
};

/// Linear (Eq. 4) tip deflection of a strip of length L on a sheet tilted by `tilt_rad` from the
/// horizontal: w cos φ L⁴ / (8 S_b) normal to the sheet, times cos φ when vertical.
double linear_tip_deflection_m(double length_m, const SheetStiffness& sheet, double tilt_rad = 0.0,
                               DeflectionMeasure measure = DeflectionMeasure::Vertical);

/// l_m(d_m): the longest unsupported length whose linear tip deflection stays within
/// `allowed_deflection_m` (Eq. 4 solved for L): L = (8 S_b d_m / (w cos φ))^(1/4), or with cos² φ
/// for the vertical measure. +infinity for a vertical sheet (no normal load in linear theory).
double linear_max_unsupported_length_m(double allowed_deflection_m, const SheetStiffness& sheet,
                                       double tilt_rad = 0.0,
                                       DeflectionMeasure measure = DeflectionMeasure::Vertical);

/// The same limit from the heavy elastica: the longest strip, clamped at elevation α (the
/// strip's direction above the horizontal), whose tip drops at most `allowed_deflection_m`
/// vertically below the straight strip's tip. Longer than the linear l_m, since Eq. 4
/// overestimates large deflections. +infinity for a strip hanging straight down. Throws
/// InputError when the bound needs κ beyond the elastica solver's range.
double elastica_max_unsupported_length_m(double allowed_deflection_m, const SheetStiffness& sheet,
                                         double clamp_elevation_rad = 0.0);

}  // namespace papercraft::sim
