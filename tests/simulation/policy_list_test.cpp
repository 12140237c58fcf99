// policy_list (issue 18, item 3): several policies in one slot. A list of one policy runs bitwise as the policy
// does alone (apply, max_dt from the settings given to the builder, and the checkpointed state), a list of
// disabled parts costs nothing, and each part's settings are validated by build().
#include <catch2/catch.hpp>

#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
using explicit_list = ps::policy_list<ps::viscosity::explicit_laplacian>;
static_assert(ps::step_policy<explicit_list>);
static_assert(explicit_list::enabled);
static_assert(!ps::policy_list<ps::viscosity::none, ps::elasticity::none>::enabled);

template <class P>
ps::basic_simulation<P> column(const typename P::viscosity_type::settings_type& viscosity) {
  ps::scenes::hydrostatic_column scene;
  scene.viscosity = real(0.05);  // a viscosity limit on the sub-step, so that max_dt() matters
  ps::simulation_builder<P> b;
  scene.configure(b).viscosity(viscosity);
  return b.build();
}
}  // namespace

TEST_CASE("policy list: one policy in a list runs bitwise as the policy alone", "[simulation][policies]") {
  ps::viscosity::explicit_laplacian::settings_type s;
  s.dt_factor = real(0.05);
  s.wall_friction = real(0.5);
  auto alone = column<ps::policies<>>(s);
  auto listed = column<ps::policies<>::with_viscosity<explicit_list>>({{s}});
  for (int f = 0; f < 3; ++f) {
    const auto a = alone.advance(1.0 / 60);
    const auto b = listed.advance(1.0 / 60);
    CHECK(a.substeps == b.substeps);
  }
  CHECK(ps::state_hash(listed) == ps::state_hash(alone));
  CHECK(listed.viscosity_policy().part<0>().settings.dt_factor == s.dt_factor);
}

TEST_CASE("policy list: the parts' state is checkpointed", "[simulation][policies][checkpoint]") {
  using implicit_list = ps::policy_list<ps::viscosity::implicit>;
  using bundle = ps::policies<>::with_viscosity<implicit_list>;
  auto a = column<bundle>({});
  for (int f = 0; f < 2; ++f) (void)a.advance(1.0 / 60);
  const auto saved = a.save_state();
  for (int f = 0; f < 2; ++f) (void)a.advance(1.0 / 60);
  auto b = column<bundle>({});
  b.restore_state(saved);
  for (int f = 0; f < 2; ++f) (void)b.advance(1.0 / 60);
  CHECK(ps::state_hash(b) == ps::state_hash(a));
  CHECK(b.save_state() == a.save_state());
}

TEST_CASE("policy list: build() validates each part's settings", "[simulation][policies]") {
  ps::viscosity::explicit_laplacian::settings_type bad;
  bad.dt_factor = real(-1);
  CHECK_THROWS_WITH(column<ps::policies<>::with_viscosity<explicit_list>>({{bad}}), Catch::Contains("viscosity.dt_factor"));
}
