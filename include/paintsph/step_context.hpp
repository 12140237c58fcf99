#pragma once
/// @file
/// step_context: what the simulation hands each policy during one sub-step. Policies read and write
/// only through it, so a user-written policy needs nothing from the library's internals.

#include <cstdint>
#include <limits>
#include <span>

#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/neighbor/periodic.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/step_report.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// The state of one sub-step, as seen by the policies.
///
/// Order of the sub-step: neighbours -> density -> viscosity.apply, elasticity.apply and surface_tension.apply
/// add to `acceleration` (which starts as gravity) -> pressure.solve adds its acceleration -> integration
/// (v += dt a, x += dt v) -> diffusion.apply -> absorption.apply -> removal of flagged particles.
template <class Kernel>
struct step_context {
  particle_set& fluid;                                 ///< fluid particles (densities are current)
  boundary_set& boundary;                              ///< wall and paper particles
  const neighbor::neighbor_lists& fluid_neighbors;     ///< fluid -> fluid neighbours within h (self excluded)
  const neighbor::neighbor_lists& boundary_neighbors;  ///< fluid -> boundary neighbours within h
  std::span<const fluid_material> materials;           ///< indexed by particle_set::materials()
  std::span<const paper_material> papers;              ///< indexed by boundary_set::papers
  const Kernel& kernel;                                ///< smoothing kernel, support h
  std::span<vec3> acceleration;                        ///< per fluid particle, m/s^2
  std::span<std::uint8_t> remove;                      ///< set to 1 to remove a fluid particle after the sub-step
  real dt = 0;                                         ///< sub-step, s
  real spacing = 0;                                    ///< particle spacing, m
  real time = 0;                                       ///< simulated time at the start of the sub-step, s
  vec3 gravity = vec3::Zero();                         ///< m/s^2
  step_report& report;                                 ///< statistics the policies add to
  /// Periodic axes of the domain (settings.periodic); none by default. Pair loops read separations through
  /// separation(), never as x_i - x_j.
  neighbor::periodic_box periodic{};

  /// Separation a - b of two particles (fluid or boundary), m: the nearest image on periodic axes. Without
  /// periodic axes it is a - b and costs one always-false branch.
  [[nodiscard]] vec3 separation(const vec3& a, const vec3& b) const noexcept { return periodic.separation(a, b); }

  /// Rest density of fluid particle i, kg/m^3.
  [[nodiscard]] real rest_density(std::size_t i) const noexcept { return materials[fluid.materials()[i]].rest_density; }
};

/// No limit on the time step.
inline constexpr real no_dt_limit = std::numeric_limits<real>::max();

PAINTSPH_NAMESPACE_END
