#pragma once
/// @file
/// The Lucas-Washburn law (Lee et al. 2013, Eq. 9-10; Washburn 1921) and its exact integration.
///
///   dl/dt = (P_h + P_c) (r^2 + 4 eps r) / (8 mu l),     P_c = 2 gamma cos(theta) / r
///
/// Written for the square of the penetration, d(l^2)/dt = 2 l dl/dt = (P_h + P_c)(r^2 + 4 eps r) / (4 mu),
/// the right-hand side does not depend on l. Under a pressure that is constant during a sub-step, l^2
/// therefore grows linearly and one update l^2 <- l^2 + k dt is exact, whatever dt is: no singularity
/// at l = 0 and no time-step limit. The policy (lucas_washburn.hpp) calls these very functions.
///
/// All of it runs in double: l^2 of a micrometre start is 1e-12 m^2, and adding a rate times a small dt
/// to it in float would lose most digits.

#include <algorithm>
#include <cmath>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

/// The inputs of Eq. 9-10 for one contact, SI units.
struct washburn_params {
  double radius = 0;           ///< capillary radius r, m (>= 0; 0 = no absorption)
  double slip = 0;             ///< slip length epsilon, m (>= 0)
  double contact_angle = 0;    ///< theta, rad, in [0, pi/2]
  double surface_tension = 0;  ///< gamma, N/m (>= 0)
  double viscosity = 1e-3;     ///< dynamic viscosity mu, Pa s (> 0)
  double extra_pressure = 0;   ///< hydrostatic (or any other) driving pressure P_h, Pa (>= 0)
};

/// Capillary pressure P_c = 2 gamma cos(theta) / r, Pa (Eq. 10); 0 when r = 0.
[[nodiscard]] inline double capillary_pressure(double surface_tension, double contact_angle, double radius) noexcept {
  if (!(radius > 0)) return 0;
  return 2.0 * surface_tension * std::cos(contact_angle) / radius;
}

/// d(l^2)/dt = (P_h + P_c)(r^2 + 4 eps r) / (4 mu), m^2/s (>= 0; 0 when r = 0 or the pressure is <= 0).
[[nodiscard]] inline double washburn_rate(const washburn_params& p) noexcept {
  if (!(p.radius > 0) || !(p.viscosity > 0)) return 0;
  const double pressure = p.extra_pressure + capillary_pressure(p.surface_tension, p.contact_angle, p.radius);
  if (!(pressure > 0)) return 0;
  return pressure * (p.radius * p.radius + 4.0 * p.slip * p.radius) / (4.0 * p.viscosity);
}

/// Exact advance of the penetration over dt under a constant rate k = d(l^2)/dt: sqrt(l^2 + k dt), m.
/// l below l0 (a fresh contact) starts at l0, which removes the singularity of dl/dt at l = 0.
[[nodiscard]] inline double washburn_advance(double l, double rate, double dt, double l0) noexcept {
  const double start = std::max(l, l0);
  return std::sqrt(start * start + std::max(0.0, rate) * std::max(0.0, dt));
}

/// The analytic law l(t) = sqrt(l0^2 + k t), m, for a constant rate k = d(l^2)/dt (validation reference).
[[nodiscard]] inline double washburn_length(double l0, double rate, double t) noexcept { return std::sqrt(l0 * l0 + rate * t); }

/// One policy update of a stored penetration: reads l in the library scalar, advances it in double with
/// washburn_advance and rounds once back. This is the exact code path lucas_washburn::apply() runs.
[[nodiscard]] inline real advance_penetration(real l, double rate, double dt, double l0) noexcept {
  return static_cast<real>(washburn_advance(static_cast<double>(l), rate, dt, l0));
}

}  // namespace absorption

PAINTSPH_NAMESPACE_END
