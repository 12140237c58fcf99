#include "paintsph/interaction.hpp"

#include <algorithm>
#include <cmath>

#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

drag_handle grab(const particle_set& particles, const vec3& point, real radius) {
  validate::finite("grab.point", point);
  validate::positive("grab.radius", radius);
  drag_handle h;
  h.point = point;
  const auto x = particles.positions();
  const auto ids = particles.ids();
  const real r2 = radius * radius;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!((x[i] - point).squaredNorm() <= r2)) continue;
    h.ids.push_back(ids[i]);
    h.offsets.push_back(x[i] - point);
    h.hints.push_back(i);
  }
  return h;
}

std::size_t drag(particle_set& particles, drag_handle& handle, const vec3& target, real stiffness, real dt) {
  validate::finite("drag.target", target);
  validate::non_negative("drag.stiffness", stiffness);
  if (std::isnan(dt)) throw config_error("drag.dt", "nan", "a frame time in s (> 0; a value <= 0 is ignored)");
  if (handle.ids.size() != handle.offsets.size() || handle.ids.size() != handle.hints.size())
    throw config_error("drag.handle",
                       fmt::format("{} ids, {} offsets, {} hints", handle.ids.size(), handle.offsets.size(), handle.hints.size()),
                       "a handle from grab() (as many offsets and hints as ids)");
  if (handle.empty()) return 0;
  const auto ids = particles.ids();
  const auto x = particles.positions();
  const auto v = particles.velocities();
  const real rate = dt > 0 ? std::min(stiffness, real(1) / dt) : stiffness;
  // Index of each id: the hint when it still holds, else the particle set's id table (O(1)).
  std::size_t driven = 0;
  for (std::size_t k = 0; k < handle.ids.size(); ++k) {
    const particle_id id = handle.ids[k];
    std::size_t i = handle.hints[k];
    if (i >= ids.size() || ids[i] != id) {
      i = particles.find(id);
      if (i >= ids.size()) continue;  // removed (e.g. absorbed)
      handle.hints[k] = i;
    }
    v[i] = rate * (target + handle.offsets[k] - x[i]);
    ++driven;
  }
  return driven;
}

PAINTSPH_NAMESPACE_END
