#include "paintsph/splat/grid.hpp"

#include <cmath>

#include "paintsph/core/error.hpp"
#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace splat {

namespace {
void check_total(std::string_view field, std::size_t nodes, std::size_t components) {
  if (components == 0) throw config_error("components", "0", "at least 1 value per node");
  if (nodes > max_grid_values / components)
    throw config_error(std::string(field), fmt::format("{} nodes x {} components", nodes, components),
                       fmt::format("at most {} values in total", max_grid_values));
}
}  // namespace

void grid_spec::validate(std::size_t components) const {
  validate::finite("grid_spec.origin", origin);
  validate::positive("grid_spec.spacing", spacing);
  if (dims.x() < 1 || dims.y() < 1 || dims.z() < 1)
    throw config_error("grid_spec.dims", fmt::format("({}, {}, {})", dims.x(), dims.y(), dims.z()), "at least 1 node per axis");
  check_total("grid_spec.dims", node_count(), components);
}

grid_spec grid_spec::covering(const aabb& box, real spacing) {
  validate::finite("grid_spec.covering box.lo", box.lo);
  validate::finite("grid_spec.covering box.hi", box.hi);
  if (!box.valid()) throw config_error("grid_spec.covering box", "a box with hi < lo", "hi >= lo on every axis");
  validate::positive("grid_spec.spacing", spacing);
  grid_spec g;
  g.origin = box.lo;
  g.spacing = spacing;
  for (int a = 0; a < 3; ++a) {
    const double n = std::ceil(static_cast<double>(box.hi[a] - box.lo[a]) / static_cast<double>(spacing)) + 1.0;
    if (n > 1e9) throw config_error("grid_spec.dims", fmt::format("{} nodes on axis {}", n, a), "fewer than 1e9 nodes per axis");
    g.dims[a] = static_cast<int>(n);
  }
  return g;
}

grid3::grid3(const grid_spec& spec, std::size_t components) : spec_(spec), components_(components) {
  spec.validate(components);
  data_.assign(spec.node_count() * components, real(0));
}

void plane_spec::validate(std::size_t components) const {
  validate::finite("plane_spec.origin", origin);
  validate::finite("plane_spec.u_axis", u_axis);
  validate::finite("plane_spec.v_axis", v_axis);
  const real tol = real(1e-4);
  if (std::abs(u_axis.norm() - real(1)) > tol)
    throw config_error("plane_spec.u_axis", fmt::format("length {}", u_axis.norm()), "a unit vector");
  if (std::abs(v_axis.norm() - real(1)) > tol)
    throw config_error("plane_spec.v_axis", fmt::format("length {}", v_axis.norm()), "a unit vector");
  if (std::abs(u_axis.dot(v_axis)) > tol)
    throw config_error("plane_spec.v_axis", fmt::format("u_axis . v_axis = {}", u_axis.dot(v_axis)), "orthogonal to u_axis");
  validate::positive("plane_spec.spacing", spacing);
  if (dims[0] < 1 || dims[1] < 1)
    throw config_error("plane_spec.dims", fmt::format("({}, {})", dims[0], dims[1]), "at least 1 node per axis");
  check_total("plane_spec.dims", node_count(), components);
}

map2::map2(const plane_spec& spec, std::size_t components) : spec_(spec), components_(components) {
  spec.validate(components);
  data_.assign(spec.node_count() * components, real(0));
}

}  // namespace splat

PAINTSPH_NAMESPACE_END
