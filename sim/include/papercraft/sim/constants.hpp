#pragma once
// Physical constants shared by the physics code. SI units throughout
// (docs/architecture.md, "Data model").

namespace papercraft::sim {

/// Standard acceleration of gravity, exact by definition (3rd CGPM, 1901; ISO 80000-3).
inline constexpr double standard_gravity_m_s2 = 9.80665;

inline constexpr double pi = 3.141592653589793238462643383279502884;

inline constexpr double degrees_to_radians(double degrees) { return degrees * (pi / 180.0); }
inline constexpr double radians_to_degrees(double radians) { return radians * (180.0 / pi); }

}  // namespace papercraft::sim
