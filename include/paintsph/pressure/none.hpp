#pragma once
/// @file
/// pressure::none: a pressure slot that does nothing, for scenes without pressure (a free blob in zero
/// gravity that tests a force policy, a pure diffusion or viscosity set-up). enabled == false, so the
/// simulation never calls solve() and the sub-step pays nothing for it; particles are not kept apart and
/// the density is free to change.

#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace pressure {

/// No pressure: no acceleration, no iterations, no time-step limit.
struct none {
  static constexpr bool enabled = false;  ///< never called by the simulation
  /// Settings of a policy without settings.
  struct settings_type {
    /// Nothing to check.
    void validate() const noexcept {}
  };
  settings_type settings;  ///< unused

  /// Does nothing; returns zero iterations and zero error (converged).
  template <class Ctx>
  pressure_result solve(Ctx&) noexcept {
    return {};
  }

  /// No limit, s.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx&) const noexcept {
    return no_dt_limit;
  }
};

static_assert(pressure_policy<none>);

}  // namespace pressure

PAINTSPH_NAMESPACE_END
