#pragma once
/// @file
/// What advance() reports: flags for physics trouble (never thrown) and statistics.

#include <cstddef>
#include <limits>
#include <vector>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Wall-clock time of each stage of one advance() call, s (std::chrono::steady_clock), summed over its sub-steps;
/// the stages of a slot whose policy is off stay 0. For a game's profiler, as Box2D's b2Profile: timings are not
/// part of the simulated state and differ from run to run.
struct stage_times {
  double neighbors = 0;        ///< moving the boundary, the neighbour search and the periodic reordering
  double density = 0;          ///< the density pass
  double viscosity = 0;        ///< the viscosity policy
  double elasticity = 0;       ///< the elasticity policy
  double surface_tension = 0;  ///< the surface tension policy
  double pressure = 0;         ///< the pressure solver
  double integrate = 0;        ///< the velocity and position update (and the periodic wrap)
  double diffusion = 0;        ///< the diffusion policy
  double absorption = 0;       ///< the absorption policy
  double removal = 0;          ///< removing absorbed particles and, with settings.remove_outside, those outside
  double total = 0;            ///< the whole call: the stages, choosing the sub-steps, the roll-back copy and checks
};

/// Limits of one advance() call beside the settings' (a game's frame budget); 0 leaves a limit off.
struct advance_limits {
  std::size_t max_substeps = 0;  ///< at most this many sub-steps in this call (and never more than settings.max_substeps)
  /// Stop before a sub-step once the call has run this long, s (wall clock), in [0, 1e6]; the first sub-step
  /// always runs, so every call makes progress.
  double max_seconds = 0;
};

/// Flags and statistics of one advance() call (one frame of several sub-steps).
struct step_report {
  // ---- flags ----
  bool pressure_not_converged = false;  ///< some sub-step hit the pressure iteration cap above the tolerance
  bool non_finite_state = false;        ///< a NaN/inf appeared; the state was rolled back to the start of advance()
  bool particles_left_domain = false;   ///< some fluid particle is outside the simulation domain
  bool dt_at_minimum = false;           ///< some sub-step wanted a dt below settings.min_dt (stability not guaranteed)
  /// stopped before reaching the frame end, at settings.max_substeps or at a limit of the call (advance_limits);
  /// the rest of the frame is dropped, not carried: time() advanced by `simulated` only
  bool frame_incomplete = false;
  bool invalid_frame_dt = false;  ///< advance() was given a NaN, infinite, zero or negative frame_dt; nothing was stepped
  /// Not a fault: the frame (or its end) was shorter than the shortest sub-step allowed and was carried into the
  /// next advance() call (settings.min_substep_fraction; basic_simulation::carried_time()).
  bool frame_carried = false;

  // ---- statistics ----
  std::size_t substeps = 0;                        ///< sub-steps taken
  std::size_t pressure_iterations = 0;             ///< pressure solver iterations, summed over sub-steps
  std::size_t max_pressure_iterations = 0;         ///< most iterations in one sub-step
  std::size_t viscosity_iterations = 0;            ///< implicit viscosity solver iterations, summed (0 for explicit)
  real max_density_error = 0;                      ///< largest compression (rho - rho0)/rho0 of any particle, any sub-step
  real mean_density_error = 0;                     ///< largest over sub-steps of the mean compression max(0, rho - rho0)/rho0
  real dt_min = std::numeric_limits<real>::max();  ///< smallest sub-step, s
  real dt_max = 0;                                 ///< largest sub-step, s
  real dt = 0;                                     ///< last sub-step, s
  real simulated = 0;                              ///< simulated time advanced, s
  std::size_t particles_outside = 0;               ///< fluid particles outside the domain at the end
  std::size_t absorbed = 0;                        ///< particles absorbed into paper (removed) during this call
  std::size_t removed_outside = 0;                 ///< particles removed for leaving the domain (settings.remove_outside)
  stage_times times;                               ///< wall-clock time per stage, s

  /// True when any flag is set.
  [[nodiscard]] bool any_flag() const noexcept {
    return pressure_not_converged || non_finite_state || particles_left_domain || dt_at_minimum || frame_incomplete || invalid_frame_dt;
  }
};

/// What settings.remove_outside has taken out of a simulation since it was built (basic_simulation::
/// removed_outside()): sums over the particles at the moment they were removed, in double, so that what the
/// simulation holds plus this is what went in. Saved and restored with the state, and rolled back with it.
struct removed_contents {
  std::size_t particles = 0;    ///< particles removed
  double mass = 0;              ///< their mass, kg
  double volume = 0;            ///< their rest volume (mass / their material's rest density), m^3
  std::vector<double> pigment;  ///< their pigment mass m c_k per pigment k, kg

  /// The members, for the state archive (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(particles, mass, volume, pigment);
  }
};

PAINTSPH_NAMESPACE_END
