#pragma once
/// @file
/// The hot neighbour sums, compiled inside the library for the default kernel (kernels::cubic_spline) on a
/// non-periodic domain: the SPH density, PCISPH's predicted density error, the symmetric pressure acceleration
/// (pressure_force.hpp) and the central viscosity of viscosity::explicit_laplacian. The simulation, the pressure
/// solvers and the viscosity call them instead of their generic header loops when the kernel is the cubic spline
/// and no axis is periodic.
///
/// Why compiled: the generic loops are header templates compiled in the user's own files at the user's flags,
/// with one scalar accumulator, and they do not vectorise (about 5.4-7 ns per neighbour pair per core at default
/// flags). Here every particle's neighbours are summed in `pair_sum_lanes` interleaved partial sums (lane u takes
/// neighbours u, u + lanes, ...; a short list fills the first lanes), added pairwise in a fixed order
/// (((0 + 1) + (2 + 3)) + ((4 + 5) + (6 + 7))) to the particle's own term, fluid lanes before boundary lanes, so
/// a compiler can vectorise without reassociating. On x86-64 with g++ the loops are compiled three times
/// (baseline SSE2, AVX2, and x86-64-v4 with AVX-512); AVX2 is used when the CPU has it (it measured fastest,
/// src/neighbor/pair_sums.cpp; in the float build it is written in intrinsics that read each neighbour's position
/// and velocity with one load and transpose eight of them, where the vectorised loops gather every component),
/// the baseline otherwise (a build with -march=native, e.g. PAINTSPH_NATIVE,
/// compiles only its own flags' loop). Every variant performs the same IEEE operations in the same order (no
/// fused multiply-add: the file is compiled with fp-contract off; the square root is the exact one), so the
/// results are bitwise identical on any x86-64 CPU, for any thread count and any task system (the loops run on
/// the fixed partition of parallel.hpp).
///
/// The order differs from the generic loops' single accumulator, so results differ from theirs in the last bits.

#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "paintsph/core/kernels.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/vec.hpp"
#include "paintsph/neighbor/periodic.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor {

/// Interleaved partial sums per particle in the compiled sums.
inline constexpr std::size_t pair_sum_lanes = 8;

/// What a density sum reads. Every span is indexed as in the simulation: fluid quantities by fluid particle,
/// boundary ones by boundary particle; the neighbour lists are those of basic_simulation (fluid -> fluid without
/// the particle itself, fluid -> boundary).
struct density_inputs {
  std::span<const vec3> positions;                     ///< fluid positions x_i (current or predicted), m
  std::span<const real> masses;                        ///< fluid masses m_i, kg
  const neighbor_lists* fluid_neighbors = nullptr;     ///< fluid -> fluid lists (self excluded)
  std::span<const vec3> boundary_positions;            ///< boundary positions x_b, m
  std::span<const real> boundary_volumes;              ///< boundary volumes V_b (Akinci psi), m^3
  const neighbor_lists* boundary_neighbors = nullptr;  ///< fluid -> boundary lists
  std::span<const std::uint16_t> materials;            ///< material index of each fluid particle
  std::span<const fluid_material> material_table;      ///< indexed by `materials` (rest_density read), kg/m^3
};

/// What a pressure acceleration reads: the density inputs (positions are the current ones) plus the fields.
struct pressure_inputs {
  density_inputs particles;              ///< positions, masses, neighbour lists, boundary, rest densities
  std::span<const real> pressures;       ///< fluid pressures p_i, Pa
  std::span<const real> densities;       ///< fluid densities rho_i, kg/m^3 (> 0)
  std::span<const real> wall_pressures;  ///< per boundary particle, Pa (extrapolated walls); empty: p_b = p_i (mirrored)
};

/// What the central viscosity (forces/viscosity.hpp, explicit_laplacian) reads beside the density inputs.
struct viscosity_inputs {
  density_inputs particles;                   ///< positions (current), masses, neighbour lists, boundary, materials
  std::span<const vec3> velocities;           ///< fluid velocities v_i, m/s
  std::span<const real> densities;            ///< fluid densities rho_i, kg/m^3 (> 0)
  std::span<const vec3> boundary_velocities;  ///< boundary velocities v_b, m/s
  real wall_friction = 1;                     ///< scale of the wall term, dimensionless (0: the walls are skipped)
  real factor = 10;                           ///< K of the central term (viscosity::lattice_central_factor()), dimensionless
};

/// The density inputs of a step context (step_context.hpp), with fluid positions `x`, m.
template <class Ctx>
[[nodiscard]] neighbor::density_inputs density_inputs_of(const Ctx& ctx, std::span<const vec3> x) noexcept {
  return neighbor::density_inputs{x,
                                  ctx.fluid.masses(),
                                  &ctx.fluid_neighbors,
                                  ctx.boundary.positions,
                                  ctx.boundary.volumes,
                                  &ctx.boundary_neighbors,
                                  ctx.fluid.materials(),
                                  ctx.materials};
}

/// True when a context's sums can run the library's compiled loops (neighbor/pair_sums.hpp): the kernel is
/// kernels::cubic_spline and no axis is periodic.
template <class Ctx>
[[nodiscard]] bool uses_compiled_pair_sums(const Ctx& ctx) noexcept {
  if constexpr (std::is_same_v<std::remove_cvref_t<decltype(ctx.kernel)>, kernels::cubic_spline>) {
    return !ctx.periodic.any;
  } else {
    return false;
  }
}

/// rho_i = m_i W(0) + sum_j m_j W(|x_i - x_j|) + sum_b rho0_i V_b W(|x_i - x_b|), kg/m^3, into `rho` (one per
/// fluid particle) with the cubic spline `w`, no periodic axis. The compiled counterpart of
/// generic_density_sum().
void density_sum(const kernels::cubic_spline& w, const density_inputs& in, std::span<real> rho);

/// The same sum minus the rest density, rho_i - rho0_i, kg/m^3, into `error`: PCISPH's density error at the
/// predicted positions (in.positions).
void density_error_sum(const kernels::cubic_spline& w, const density_inputs& in, std::span<real> error);

/// The symmetric pressure acceleration of every fluid particle (pressure_force.hpp), m/s^2, with the cubic spline
/// `w` and no periodic axis:
///   a_i = - sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad W - sum_b rho0_i V_b (p_i / rho_i^2 + p_b / rho0_i^2) grad W
/// with p_b = in.wall_pressures[b], or with the mirrored wall 2 rho0_i V_b (p_i / rho_i^2) grad W when
/// wall_pressures is empty. Written into `out` (assigned), or added to it when `add` is true.
void pressure_acceleration(const kernels::cubic_spline& w, const pressure_inputs& in, std::span<vec3> out, bool add = false);

/// The central viscous acceleration of every fluid particle (viscosity::explicit_laplacian), m/s^2, added to `acc`,
/// with the cubic spline `w` and no periodic axis:
///   a_i -= sum_j nu_ij (2 m_j / (rho_i + rho_j)) c_ij ((v_i - v_j) . x_ij) x_ij
///          + sum_b wall_friction nu_i V_b c_ib ((v_i - v_b) . x_ib) x_ib,
///   c = -K (dW/dr / r) / (r^2 + 0.01 h^2) inside 0 < r < h,
/// with nu_ij = (nu_i + nu_j) / 2 from the materials' kinematic viscosities. Each pair's coefficient is one
/// division, (nu_ij 2 m_j (-K dW/dr) (v_ij . x_ij)) / ((rho_i + rho_j) r (r^2 + 0.01 h^2)), where the generic
/// loop divides twice, so the two differ in the last bits.
void viscosity_acceleration(const kernels::cubic_spline& w, const viscosity_inputs& in, std::span<vec3> acc);

/// The generic single-accumulator density loop (any kernel, periodic axes through `box`), kg/m^3, into `out`;
/// with `subtract_rest_density` it writes rho_i - rho0_i. Terms are summed in neighbour-list order, the
/// particle's own term first, then the fluid, then the boundary neighbours.
template <class Kernel>
void generic_density_sum(const Kernel& w, const periodic_box& box, const density_inputs& in, std::span<real> out,
                         bool subtract_rest_density = false) {
  const auto x = in.positions;
  const auto m = in.masses;
  const neighbor_lists& ff = *in.fluid_neighbors;
  const neighbor_lists& fb = *in.boundary_neighbors;
  const real w0 = w.value(0);
  parallel_for_each(x.size(), [&](std::size_t i) {
    real d = m[i] * w0;
    for (const std::uint32_t j : ff.of(i)) d += m[j] * w.value(box.separation(x[i], x[j]).norm());
    const real r0 = in.material_table[in.materials[i]].rest_density;
    for (const std::uint32_t k : fb.of(i))
      d += r0 * in.boundary_volumes[k] * w.value(box.separation(x[i], in.boundary_positions[k]).norm());
    out[i] = subtract_rest_density ? d - r0 : d;
  });
}

/// The SPH density of every fluid particle, kg/m^3, into `rho`: density_sum() for the cubic spline on a domain
/// without periodic axes, generic_density_sum() otherwise. What basic_simulation and testing::policy_harness call.
template <class Kernel>
void sph_density(const Kernel& w, const periodic_box& box, const density_inputs& in, std::span<real> rho) {
  if constexpr (std::is_same_v<Kernel, kernels::cubic_spline>) {
    if (!box.any) {
      density_sum(w, in, rho);
      return;
    }
  }
  generic_density_sum(w, box, in, rho);
}

/// Instruction sets of the compiled sums' variants (x86-64 with g++; elsewhere only `baseline` exists).
enum class pair_sum_isa : std::uint8_t {
  baseline,  ///< the build's own flags (SSE2 on a default x86-64 build)
  avx2,      ///< AVX2, no FMA (float: transposed loads; double: the vectorised loops' gathers)
  avx512,    ///< x86-64-v4 (AVX-512 F/BW/CD/DQ/VL), no FMA contraction
};

/// The variant the compiled sums use now (avx2 when the CPU has it, else baseline, unless set_pair_sum_isa() chose one).
[[nodiscard]] pair_sum_isa current_pair_sum_isa() noexcept;

/// True when this build has the variant and this CPU can run it.
[[nodiscard]] bool pair_sum_isa_available(pair_sum_isa isa) noexcept;

/// Makes the compiled sums use `isa` (for tests and benchmarks that compare the variants); false, and nothing
/// changes, when it is not available. Not to be called while a sum runs.
bool set_pair_sum_isa(pair_sum_isa isa) noexcept;

}  // namespace neighbor

PAINTSPH_NAMESPACE_END
