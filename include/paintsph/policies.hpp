#pragma once
/// @file
/// The policy slots of a simulation, their concepts, the `none` policies, and the policies<> bundle.
///
/// A slot's concept is checked when basic_simulation is instantiated, so a wrong policy fails with a
/// readable "constraints not satisfied" error naming the slot. A policy with `enabled == false` is never
/// called: the simulation skips it with `if constexpr`, so it costs nothing.

#include <algorithm>
#include <concepts>

#include "paintsph/core/kernels.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/step_context.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// What a pressure solver returns for one sub-step.
struct pressure_result {
  std::size_t iterations = 0;  ///< solver iterations
  real max_error = 0;          ///< largest relative compression max(0, rho - rho0)/rho0
  real mean_error = 0;         ///< mean relative compression over all fluid particles
  bool converged = true;       ///< error under the tolerance within the iteration cap
};

/// Fills r.max_error and r.mean_error from each particle's relative density error e(i), counting
/// compression only (clamped at >= 0), with a deterministic reduction. Shared by the pressure solvers.
template <class F>
void measure_compression(std::size_t n, F&& e, pressure_result& r) {
  struct stats {
    real max = 0, sum = 0;
  };
  const auto s = parallel_reduce_each(
      n, stats{},
      [&](std::size_t i) {
        const real c = std::max(real(0), e(i));
        return stats{c, c};
      },
      [](stats a, stats b) {
        return stats{std::max(a.max, b.max), a.sum + b.sum};
      });
  r.max_error = s.max;
  r.mean_error = n > 0 ? s.sum / static_cast<real>(n) : real(0);
}

/// The canonical context the concepts are checked against.
using canonical_context = step_context<kernels::cubic_spline>;

/// What the builder needs of every policy: default construction, copies (it keeps a policy object per slot and
/// copies it into the simulation), and public settings of type settings_type (the builder's setters take one).
template <class P>
concept configurable_policy = std::default_initializable<P> && std::copyable<P> && requires(P p) {
  typename P::settings_type;
  { p.settings } -> std::same_as<typename P::settings_type&>;
};

/// Pressure slot: adds the pressure acceleration to ctx.acceleration, given the other accelerations.
template <class P, class Ctx = canonical_context>
concept pressure_policy = configurable_policy<P> && requires(P p, const P cp, Ctx& ctx) {
  { P::enabled } -> std::convertible_to<bool>;
  { p.solve(ctx) } -> std::same_as<pressure_result>;
  { cp.max_dt(ctx) } -> std::convertible_to<real>;
};

/// Force slots (viscosity, elasticity) and post-integration slots (diffusion, absorption): apply() acts
/// on the context, max_dt() is the policy's stability limit on the sub-step (no_dt_limit if none).
template <class P, class Ctx = canonical_context>
concept step_policy = configurable_policy<P> && requires(P p, const P cp, Ctx& ctx) {
  { P::enabled } -> std::convertible_to<bool>;
  p.apply(ctx);
  { cp.max_dt(ctx) } -> std::convertible_to<real>;
};

/// A slot filler that does nothing and costs nothing.
struct none_policy {
  static constexpr bool enabled = false;  ///< never called by the simulation
  /// Settings of a policy without settings.
  struct settings_type {};
  settings_type settings;  ///< unused
  /// Does nothing.
  template <class Ctx>
  void apply(Ctx&) noexcept {}
  /// No limit.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx&) const noexcept {
    return no_dt_limit;
  }
};

namespace viscosity {
/// No viscosity.
struct none : none_policy {};
}  // namespace viscosity
namespace elasticity {
/// No elasticity.
struct none : none_policy {};
}  // namespace elasticity
namespace diffusion {
/// No pigment diffusion.
struct none : none_policy {};
}  // namespace diffusion
namespace absorption {
/// No absorption into paper.
struct none : none_policy {};
}  // namespace absorption
namespace surface_tension {
/// No surface tension (the default).
struct none : none_policy {};
}  // namespace surface_tension

static_assert(step_policy<viscosity::none>);

PAINTSPH_NAMESPACE_END
