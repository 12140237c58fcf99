// The neighbour search is a real slot (issue 18, item 3): a user's search that has no cell_order() runs in a
// bundle (the particles then stay in their order), the builder uses the slot's type for the boundary volumes, and
// one slot of a bundle can be replaced without spelling the others (policies<...>::with_*).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <span>
#include <type_traits>

#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
// A user's neighbour search: the uniform grid behind the slot's required functions only (no cell_order(), no
// periodic axes).
struct grid_without_order {
  ps::neighbor::uniform_grid grid;

  ps::neighbor::index_stats index(std::span<const ps::vec3> x, real h, const ps::aabb& d) { return grid.index(x, h, d); }
  void build_self_lists(ps::neighbor::neighbor_lists& l) const { grid.build_self_lists(l); }
  void build_query_lists(std::span<const ps::vec3> q, ps::neighbor::neighbor_lists& l) const { grid.build_query_lists(q, l); }
};
static_assert(ps::neighbor::neighbor_search<grid_without_order>);
static_assert(!ps::neighbor::orders_cells<grid_without_order>);

using own_search = ps::policies<>::with_neighbor<grid_without_order>;
static_assert(std::is_same_v<own_search::neighbor_type, grid_without_order>);
static_assert(std::is_same_v<own_search::pressure_type, ps::pressure::pcisph>);
using swapped = ps::policies<>::with_pressure<ps::pressure::dfsph>::with_absorption<ps::absorption::lucas_washburn>;
static_assert(std::is_same_v<swapped, ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph, ps::viscosity::explicit_laplacian,
                                                   ps::elasticity::none, ps::diffusion::none, ps::absorption::lucas_washburn>>);

template <class P>
ps::basic_simulation<P> column(std::size_t reorder_interval) {
  ps::scenes::hydrostatic_column scene;
  ps::simulation_settings s;
  s.reorder_interval = reorder_interval;
  ps::simulation_builder<P> b;
  b.settings(s);
  scene.configure(b);  // sets the spacing only
  return b.build();
}
}  // namespace

TEST_CASE("neighbour slot: a user's search without cell_order runs the simulation as the grid does without reordering",
          "[simulation][policies]") {
  auto own = column<own_search>(25);  // the interval has no effect without cell_order()
  auto grid = column<ps::policies<>>(0);
  for (int f = 0; f < 3; ++f) {
    (void)own.advance(1.0 / 60);
    (void)grid.advance(1.0 / 60);
  }
  CHECK(ps::state_hash(own) == ps::state_hash(grid));
  const auto ids = own.particles().ids();
  CHECK(std::is_sorted(ids.begin(), ids.end()));  // never reordered
}
