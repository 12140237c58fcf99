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
  // Index of each id: the hint when it still holds, else one map built over the current ids.
  std::vector<std::size_t> index_of;
  bool map_built = false;
  std::size_t driven = 0;
  for (std::size_t k = 0; k < handle.ids.size(); ++k) {
    const particle_id id = handle.ids[k];
    std::size_t i = handle.hints[k];
    if (i >= ids.size() || ids[i] != id) {
      if (!map_built) {
        particle_id max_id = 0;
        for (const particle_id q : ids) max_id = std::max(max_id, q);
        index_of.assign(ids.empty() ? 0 : static_cast<std::size_t>(max_id) + 1, ids.size());
        for (std::size_t j = 0; j < ids.size(); ++j) index_of[ids[j]] = j;
        map_built = true;
      }
      i = id < index_of.size() ? index_of[id] : ids.size();
      if (i >= ids.size()) continue;  // removed (e.g. absorbed)
      handle.hints[k] = i;
    }
    v[i] = rate * (target + handle.offsets[k] - x[i]);
    ++driven;
  }
  return driven;
}

PAINTSPH_NAMESPACE_END
