#pragma once
/// @file
/// pressure::wcsph: weakly compressible SPH with the Tait equation (Becker & Teschner 2007),
/// p = B ((rho / rho0)^gamma - 1), B = rho0 c^2 / gamma, clamped at >= 0. Explicit: the sub-step must
/// resolve the speed of sound c, dt <= cfl * h / c. Walls carry the pressure extrapolated from the fluid
/// (wall_pressure.hpp) unless `wall = wall_model::mirrored`.

#include <algorithm>
#include <cmath>

#include "paintsph/core/parallel.hpp"
#include "paintsph/policies.hpp"
#include "paintsph/pressure/pressure_force.hpp"
#include "paintsph/pressure/wall_pressure.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace pressure {

/// WCSPH pressure (one evaluation per sub-step, no iteration).
class wcsph {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real speed_of_sound = 20;                    ///< c, m/s, in (0, 1e4]; about 10x the largest flow speed keeps compression near 1%
    real exponent = 7;                           ///< Tait gamma, dimensionless, in [1, 10]
    real cfl = real(0.2);                        ///< acoustic limit dt <= cfl * h / c (h = kernel support), in (0, 1]
    wall_model wall = wall_model::extrapolated;  ///< the wall pressure (wall_pressure.hpp)
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("wcsph.speed_of_sound", speed_of_sound, real(1e-3), real(1e4));
      validate::in_range("wcsph.exponent", exponent, real(1), real(10));
      validate::in_range("wcsph.cfl", cfl, real(1e-3), real(1));
      require_pressure_field_wall("wcsph.wall", wall);
    }
  };
  settings_type settings;  ///< settings

  /// Computes the Tait pressure from the current density and adds its acceleration.
  template <class Ctx>
  pressure_result solve(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    pressure_result res;
    res.iterations = 1;
    if (n == 0) return res;
    const auto x = f.positions();
    const auto m = f.masses();
    const auto rho = f.densities();
    const auto p = f.pressures();
    const real c2 = settings.speed_of_sound * settings.speed_of_sound, g = settings.exponent;
    parallel_for_each(n, [&](std::size_t i) {
      const real r0 = ctx.rest_density(i);
      p[i] = std::max(real(0), r0 * c2 / g * (std::pow(rho[i] / r0, g) - real(1)));
    });
    // The symmetric pressure acceleration (pressure_force.hpp).
    std::span<const real> pw;
    if (settings.wall == wall_model::extrapolated) {
      walls_.prepare(ctx);
      walls_.update(p);
      pw = walls_.pressures();
    }
    pressure_accelerations(ctx, x, m, p, rho, pw, ctx.acceleration, true);
    measure_compression(
        n, [&](std::size_t i) { return rho[i] / ctx.rest_density(i) - real(1); }, res);
    return res;
  }

  /// Acoustic limit cfl * h / c, s.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const noexcept {
    return settings.cfl * ctx.kernel.support() / settings.speed_of_sound;
  }

 private:
  extrapolated_wall_pressure walls_;
};

static_assert(pressure_policy<wcsph>);

}  // namespace pressure

PAINTSPH_NAMESPACE_END
