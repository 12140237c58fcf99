#pragma once
/// @file
/// pressure::symmetric_pressure_acceleration: the symmetric SPH pressure acceleration shared by the
/// pressure solvers that compute a pressure field (pcisph, wcsph).
///
///   a_i = - sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad W(x_i - x_j)
///         - sum_b 2 rho0_i V_b (p_i / rho_i^2) grad W(x_i - x_b)
///
/// over the fluid neighbours j and the boundary neighbours b of particle i. Walls mirror the particle's own
/// pressure (p_b = p_i, rho_b = rho0_i, m_b = rho0_i V_b): a wall neighbour then pushes as hard as a fluid
/// neighbour at the same pressure would, so a resting fluid stays a kernel radius from the wall instead of
/// being squeezed into it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "paintsph/core/kernels.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/vec.hpp"
#include "paintsph/neighbor/pair_sums.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace pressure {

/// The symmetric pressure acceleration of fluid particle i (see the file comment), m/s^2.
/// ctx: the step context (kernel, neighbour lists, boundary volumes and positions, rest densities);
/// x: fluid positions, m; m: masses, kg; p: pressures, Pa; rho: densities, kg/m^3 (> 0 where used).
/// Terms are summed in neighbour-list order, fluid first, so the result is bitwise deterministic.
template <class Ctx>
[[nodiscard]] vec3 symmetric_pressure_acceleration(const Ctx& ctx, std::size_t i, std::span<const vec3> x, std::span<const real> m,
                                                   std::span<const real> p, std::span<const real> rho) {
  const real pi = p[i] / (rho[i] * rho[i]);
  vec3 a = vec3::Zero();
  for (const std::uint32_t j : ctx.fluid_neighbors.of(i))
    a -= m[j] * (pi + p[j] / (rho[j] * rho[j])) * ctx.kernel.gradient(ctx.separation(x[i], x[j]));
  const real r0i = ctx.rest_density(i);
  const auto& b = ctx.boundary;
  for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
    a -= real(2) * r0i * b.volumes[k] * pi * ctx.kernel.gradient(ctx.separation(x[i], b.positions[k]));
  return a;
}

/// The same with each wall particle b carrying its own pressure p_wall[b] (Pa; extrapolated_wall_pressure,
/// wall_pressure.hpp) instead of mirroring p_i: the wall term is rho0_i V_b (p_i / rho_i^2 + p_b / rho0_i^2) grad W, m/s^2.
template <class Ctx>
[[nodiscard]] vec3 symmetric_pressure_acceleration(const Ctx& ctx, std::size_t i, std::span<const vec3> x, std::span<const real> m,
                                                   std::span<const real> p, std::span<const real> rho, std::span<const real> p_wall) {
  const real pi = p[i] / (rho[i] * rho[i]);
  vec3 a = vec3::Zero();
  for (const std::uint32_t j : ctx.fluid_neighbors.of(i))
    a -= m[j] * (pi + p[j] / (rho[j] * rho[j])) * ctx.kernel.gradient(ctx.separation(x[i], x[j]));
  const real r0i = ctx.rest_density(i);
  const real inv_r0i2 = real(1) / (r0i * r0i);
  const auto& b = ctx.boundary;
  for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
    a -= r0i * b.volumes[k] * (pi + p_wall[k] * inv_r0i2) * ctx.kernel.gradient(ctx.separation(x[i], b.positions[k]));
  return a;
}

/// symmetric_pressure_acceleration() of every fluid particle, m/s^2, written into `out` (or added to it when `add`
/// is true), in parallel; with wall pressures p_wall (Pa, one per boundary particle), or mirrored walls when
/// p_wall is empty. With the cubic spline and no periodic axis it runs the library's compiled loop
/// (neighbor::pressure_acceleration), whose partial sums round differently in the last bits.
template <class Ctx>
void pressure_accelerations(const Ctx& ctx, std::span<const vec3> x, std::span<const real> m, std::span<const real> p,
                            std::span<const real> rho, std::span<const real> p_wall, std::span<vec3> out, bool add) {
  if constexpr (std::is_same_v<std::remove_cvref_t<decltype(ctx.kernel)>, kernels::cubic_spline>) {
    if (neighbor::uses_compiled_pair_sums(ctx)) {
      neighbor::pressure_acceleration(ctx.kernel, neighbor::pressure_inputs{neighbor::density_inputs_of(ctx, x), p, rho, p_wall}, out, add);
      return;
    }
  }
  parallel_for_each(out.size(), [&](std::size_t i) {
    const vec3 a = p_wall.empty() ? symmetric_pressure_acceleration(ctx, i, x, m, p, rho)
                                  : symmetric_pressure_acceleration(ctx, i, x, m, p, rho, p_wall);
    if (add) {
      out[i] += a;
    } else {
      out[i] = a;
    }
  });
}

}  // namespace pressure

PAINTSPH_NAMESPACE_END
