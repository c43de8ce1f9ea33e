#include "papercraft/sim/cantilever.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/sim/elastica.hpp"

namespace papercraft::sim {
namespace {

void require_positive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(what, "must be positive and finite, got " + format_double(value));
}

void require_tilt(double tilt_rad) {
  if (!std::isfinite(tilt_rad) || std::abs(tilt_rad) > 0.5 * pi + 1e-12)
    throw InputError("sheet tilt", "must lie in [-90, 90] degrees, got " +
                                       format_double(radians_to_degrees(tilt_rad)) + " degrees");
}

// cos φ, or cos² φ for the vertical measure: the factor on the horizontal sheet's deflection.
double tilt_factor(double tilt_rad, DeflectionMeasure measure) {
  const double c = std::max(0.0, std::cos(tilt_rad));
  return measure == DeflectionMeasure::Normal ? c : c * c;
}

}  // namespace

double SheetStiffness::bending_length_m() const {
  validate();
  return std::cbrt(bending_stiffness_n_m / weight_per_area_n_m2);
}

void SheetStiffness::validate() const {
  require_positive("SheetStiffness.weight_per_area_n_m2", weight_per_area_n_m2);
  require_positive("SheetStiffness.bending_stiffness_n_m", bending_stiffness_n_m);
}

SheetStiffness sheet_stiffness(double young_modulus_pa, double thickness_m,
                               double grammage_kg_m2, double gravity_m_s2) {
  require_positive("young_modulus_pa", young_modulus_pa);
  require_positive("thickness_m", thickness_m);
  require_positive("grammage_kg_m2", grammage_kg_m2);
  require_positive("gravity_m_s2", gravity_m_s2);
  SheetStiffness s;
  s.weight_per_area_n_m2 = grammage_kg_m2 * gravity_m_s2;
  // I per unit width of a rectangular section: h³/12 (§5.3, I = w h³/12).
  s.bending_stiffness_n_m = young_modulus_pa * thickness_m * thickness_m * thickness_m / 12.0;
  return s;
}

double load_parameter(double length_m, const SheetStiffness& sheet) {
  sheet.validate();
  if (!(length_m >= 0.0) || !std::isfinite(length_m))
    throw InputError("strip length", "must be finite and >= 0, got " + format_double(length_m));
  return sheet.weight_per_area_n_m2 * length_m * length_m * length_m / sheet.bending_stiffness_n_m;
}

double eq4_tip_deflection_m(double density_kg_m3, double thickness_m, double young_modulus_pa,
                            double length_m, double gravity_m_s2) {
  require_positive("density_kg_m3", density_kg_m3);
  require_positive("thickness_m", thickness_m);
  require_positive("young_modulus_pa", young_modulus_pa);
  require_positive("gravity_m_s2", gravity_m_s2);
  if (!(length_m >= 0.0) || !std::isfinite(length_m))
    throw InputError("strip length", "must be finite and >= 0, got " + format_double(length_m));
  const double l2 = length_m * length_m;
  return 3.0 * density_kg_m3 * gravity_m_s2 * l2 * l2 /
         (2.0 * young_modulus_pa * thickness_m * thickness_m);
}

double linear_tip_deflection_m(double length_m, const SheetStiffness& sheet, double tilt_rad,
                               DeflectionMeasure measure) {
  require_tilt(tilt_rad);
  const double kappa = load_parameter(length_m, sheet);
  // Uniform load q on a cantilever: tip deflection q L⁴ / (8 E I) (Eq. 4) = κ L / 8.
  return tilt_factor(tilt_rad, measure) * kappa * length_m / 8.0;
}

double linear_max_unsupported_length_m(double allowed_deflection_m, const SheetStiffness& sheet,
                                       double tilt_rad, DeflectionMeasure measure) {
  require_positive("allowed deflection d_m", allowed_deflection_m);
  require_tilt(tilt_rad);
  sheet.validate();
  const double factor = tilt_factor(tilt_rad, measure);
  if (factor < 1e-12) return std::numeric_limits<double>::infinity();
  return std::pow(8.0 * sheet.bending_stiffness_n_m * allowed_deflection_m /
                      (factor * sheet.weight_per_area_n_m2),
                  0.25);
}

double elastica_max_unsupported_length_m(double allowed_deflection_m, const SheetStiffness& sheet,
                                         double clamp_elevation_rad) {
  require_positive("allowed deflection d_m", allowed_deflection_m);
  require_tilt(clamp_elevation_rad);
  const double c = sheet.bending_length_m();
  if (std::cos(clamp_elevation_rad) < 1e-12 && clamp_elevation_rad < 0.0)
    return std::numeric_limits<double>::infinity();  // hanging straight down: no bending
  ElasticaOptions options;
  options.estimate_error = false;
  // Tip drop L·δ(κ) with L = c κ^(1/3); increasing in κ. Bracket, then bisect in κ.
  auto drop = [&](double kappa) {
    const ElasticaSolution sol = solve_heavy_elastica(kappa, clamp_elevation_rad, options);
    if (!sol.usable())
      throw InputError("elastica l_m", "the elastica did not converge at kappa = " +
                                           format_double(kappa));
    return c * std::cbrt(kappa) * sol.vertical_deflection - allowed_deflection_m;
  };
  double lo = 0.0;
  double hi = 1.0;
  double g_hi = drop(hi);
  while (g_hi < 0.0) {
    lo = hi;
    if (hi >= options.max_kappa)
      throw InputError("elastica l_m", "allowed deflection " +
                                           format_double(allowed_deflection_m) +
                                           " m is not reached within the solver's range (kappa <= " +
                                           format_double(options.max_kappa) + ")");
    hi = std::min(2.0 * hi, options.max_kappa);
    g_hi = drop(hi);
  }
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (drop(mid) < 0.0) lo = mid; else hi = mid;
  }
  return c * std::cbrt(0.5 * (lo + hi));
}

}  // namespace papercraft::sim
