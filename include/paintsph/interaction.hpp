#pragma once
/// @file
/// Interaction: grab the particles near a point and drag them toward a moving target (the seed's
/// left-click-and-drag). A game calls grab() once when the button goes down and drag() every frame
/// before advance(); the handle keeps the grabbed particles by id, so it survives reordering and
/// removal inside the simulation.
///
///   auto h = paintsph::grab(sim.particles(), cursor, 0.01f);          // m
///   every frame: paintsph::drag(sim.particles(), h, cursor, 20.0f, frame_dt);  // m, 1/s, s
///
/// drag() sets each grabbed particle's velocity to rate * (goal - x), where goal = target + the particle's
/// offset from the grab point at grab time (the selection keeps its shape) and rate = min(stiffness, 1/dt)
/// (so a particle never overshoots its goal within dt). Only velocities change; positions move in advance().

#include <cstddef>
#include <vector>

#include "paintsph/core/particle_set.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// The particles held by one grab.
struct drag_handle {
  std::vector<particle_id> ids;    ///< grabbed particles
  std::vector<vec3> offsets;       ///< position minus grab point at grab time, m (one per id)
  std::vector<std::size_t> hints;  ///< last known index of each id (refreshed by drag())
  vec3 point = vec3::Zero();       ///< grab point, m
  /// Number of grabbed particles.
  [[nodiscard]] std::size_t size() const noexcept { return ids.size(); }
  /// True when nothing was grabbed.
  [[nodiscard]] bool empty() const noexcept { return ids.empty(); }
};

/// Grabs every particle within `radius` (m, finite, > 0) of `point` (m, finite). An empty handle when none is
/// near. Throws config_error ("grab.point", "grab.radius") on a non-finite point or a radius that is not > 0.
[[nodiscard]] drag_handle grab(const particle_set& particles, const vec3& point, real radius);

/// Sets the velocities of the handle's particles toward target + offset: v = min(stiffness, 1/dt) (goal - x).
/// stiffness in 1/s (>= 0), dt the frame time in s (> 0; ignored when <= 0). Particles of the handle that
/// no longer exist are skipped. Returns how many particles were driven. Throws config_error, changing no
/// velocity, on a non-finite target ("drag.target"), a negative or non-finite stiffness ("drag.stiffness"),
/// a NaN dt ("drag.dt") or a handle whose offsets or hints do not match its ids ("drag.handle").
std::size_t drag(particle_set& particles, drag_handle& handle, const vec3& target, real stiffness, real dt);

PAINTSPH_NAMESPACE_END
