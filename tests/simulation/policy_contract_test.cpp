// Per-material parameters that a policy declares (material_parameter_spec): build() checks each material's values
// against the declarations, fills in the defaults, and the policy reads them through ctx.materials.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "paintsph/builder.hpp"
#include "paintsph/policy_list.hpp"
#include "paintsph/pressure/none.hpp"
#include "paintsph/testing/policy_harness.hpp"

namespace ps = paintsph;
using Catch::Matchers::Contains;
using ps::real;
using ps::vec3;

namespace {

// A drag a = -k v with k per material ("drag_rate", 1/s): what a user-written force with a per-material
// coefficient looks like.
struct material_drag {
  struct settings_type {};
  settings_type settings;
  static constexpr bool enabled = true;
  static constexpr std::array<ps::material_parameter_spec, 1> material_parameters() {
    return {{{"drag_rate", real(2), 0, real(100), "1/s"}}};
  }
  template <class Ctx>
  void apply(Ctx& ctx) const {
    const auto v = ctx.fluid.velocities();
    const auto mat = ctx.fluid.materials();
    ps::parallel_for_each(ctx.fluid.size(),
                          [&](std::size_t i) { ctx.acceleration[i] -= ctx.materials[mat[i]].parameter("drag_rate") * v[i]; });
  }
  // Explicit Euler of the drag: dt <= 0.01 / k keeps the per-step error of exp(-k dt) under 0.005%.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    real k = 0;
    for (const auto& m : ctx.materials) k = std::max(k, m.parameter("drag_rate"));
    return k > 0 ? real(0.01) / k : ps::no_dt_limit;
  }
};

// A second declaration of the same name, for the duplicate check.
struct other_drag : material_drag {};

using drag_bundle = ps::policies<>::with_pressure<ps::pressure::none>::with_surface_tension<material_drag>;

// Two separated blocks in zero gravity moving at 1 m/s along x, material 0 setting drag_rate, material 1 leaving it out.
ps::simulation_builder<drag_bundle> moving_blocks(ps::fluid_material set, ps::fluid_material unset = {}) {
  ps::simulation_builder<drag_bundle> b;
  b.spacing(real(0.01)).gravity(vec3::Zero());
  b.add_fluid(set, ps::shapes::box(vec3::Zero(), vec3::Constant(real(0.03))), vec3(1, 0, 0));
  b.add_fluid(unset, ps::shapes::box(vec3(0, real(0.1), 0), vec3(real(0.03), real(0.13), real(0.03))), vec3(1, 0, 0));
  return b;
}

ps::fluid_material with(real drag) {
  ps::fluid_material m;
  m.parameters = {{"drag_rate", drag}};
  return m;
}

}  // namespace

TEST_CASE("a declared per-material parameter is filled in, checked and read by its policy", "[builder][policy]") {
  auto sim = moving_blocks(with(real(10))).build();
  REQUIRE(sim.materials().size() == 2);
  CHECK(sim.materials()[0].parameter("drag_rate") == real(10));
  CHECK(sim.materials()[1].parameter("drag_rate") == real(2));  // left out: the declared default
  REQUIRE(sim.materials()[1].parameters.size() == 1);

  // 0.1 s of drag: v = exp(-k t). Explicit Euler at dt <= 0.01 / k_max is within 0.5% of it (k^2 t dt / 2 for k = 10).
  sim.advance(real(0.1));
  double v0 = 0, v1 = 0;
  std::size_t n0 = 0, n1 = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const double vx = static_cast<double>(sim.particles().velocities()[i].x());
    if (sim.particles().materials()[i] == 0) {
      v0 += vx;
      ++n0;
    } else {
      v1 += vx;
      ++n1;
    }
  }
  v0 /= static_cast<double>(n0);
  v1 /= static_cast<double>(n1);
  CHECK(v0 == Approx(std::exp(-10 * static_cast<double>(sim.time()))).epsilon(0.01));
  CHECK(v1 == Approx(std::exp(-2 * static_cast<double>(sim.time()))).epsilon(0.01));
}

TEST_CASE("build rejects an undeclared, out-of-range or repeated per-material parameter, naming it", "[builder][policy]") {
  ps::fluid_material typo;
  typo.parameters = {{"drag_rte", real(1)}};
  CHECK_THROWS_WITH(moving_blocks(typo).build(), Contains("fluid[0].parameters[0].name") && Contains("drag_rte") && Contains("drag_rate"));
  CHECK_THROWS_WITH(moving_blocks(with(real(200))).build(), Contains("fluid[0].parameters.drag_rate = 200") && Contains("[0, 100] 1/s"));
  CHECK_THROWS_WITH(moving_blocks({}, with(std::numeric_limits<real>::quiet_NaN())).build(),
                    Contains("fluid[1].parameters.drag_rate = nan"));
  ps::fluid_material twice = with(real(1));
  twice.parameters.push_back({"drag_rate", real(3)});
  CHECK_THROWS_WITH(moving_blocks(twice).build(), Contains("fluid[0].parameters[1].name") && Contains("once per material"));

  // try_build() gives the same message without raising it.
  const auto r = moving_blocks(with(real(200))).try_build();
  REQUIRE_FALSE(r);
  CHECK(r.error->field() == "fluid[0].parameters.drag_rate");

  // A bundle without any declaration names that in the error.
  ps::simulation_builder<> plain;
  plain.spacing(real(0.01)).add_fluid(with(real(1)), ps::shapes::box(vec3::Zero(), vec3::Constant(real(0.03))));
  CHECK_THROWS_WITH(plain.build(), Contains("no policy of the bundle declares"));

  // Two policies of one bundle declaring the same name.
  using clash = ps::policies<>::with_pressure<ps::pressure::none>::with_surface_tension<ps::policy_list<material_drag, other_drag>>;
  ps::simulation_builder<clash> c;
  c.spacing(real(0.01)).add_fluid({}, ps::shapes::box(vec3::Zero(), vec3::Constant(real(0.03))));
  CHECK_THROWS_WITH(c.build(), Contains("material_parameters[1] (drag_rate).name") && Contains("declared once"));
}

TEST_CASE("policy_harness computes the lists, boundary volumes and densities the simulation computes", "[policy][harness]") {
  ps::simulation_builder<> b;
  b.spacing(real(0.01))
      .add_wall(ps::shapes::container(vec3::Zero(), vec3::Constant(real(0.1)), real(0.03)))
      .add_fluid(ps::fluid_material{}, ps::shapes::box(vec3::Zero(), vec3(real(0.06), real(0.05), real(0.04))));
  const auto sim = b.build();

  ps::testing::policy_harness<> h(real(0.01));
  h.add_material(ps::fluid_material{});
  for (const vec3& x : sim.particles().positions()) h.add_fluid(x, 0);
  for (const vec3& x : sim.boundary().positions) h.add_boundary(x);
  h.refresh();
  REQUIRE(h.fluid.size() == sim.particles().size());
  for (std::size_t k = 0; k < h.boundary.size(); ++k) CHECK(h.boundary.volumes[k] == Approx(sim.boundary().volumes[k]).epsilon(1e-6));
  for (std::size_t i = 0; i < h.fluid.size(); ++i) {
    CHECK(h.fluid.masses()[i] == sim.particles().masses()[i]);
    CHECK(h.fluid.densities()[i] == Approx(sim.particles().densities()[i]).epsilon(1e-5));
    CHECK(h.fluid_neighbors.of(i).size() == sim.fluid_neighbors().of(i).size());
  }
  const auto ctx = h.context(real(1e-3), 0, vec3(0, real(-9.81), 0));
  CHECK(ctx.acceleration.size() == h.fluid.size());
  CHECK(ctx.boundary_neighbors.pairs() > 0);
}

TEST_CASE("policy_harness attaches a policy as build() does", "[policy][harness]") {
  ps::testing::policy_harness<> h(real(0.01));
  h.add_material(with(real(7)));
  h.add_material(ps::fluid_material{});
  material_drag drag;
  h.attach(drag);
  CHECK(h.materials[0].parameter("drag_rate") == real(7));
  CHECK(h.materials[1].parameter("drag_rate") == real(2));
  h.add_fluid(vec3::Zero(), 0, vec3(1, 0, 0));
  h.add_fluid(vec3(real(0.5), 0, 0), 1, vec3(1, 0, 0));
  h.refresh();
  auto ctx = h.context(real(1e-3));
  drag.apply(ctx);
  CHECK(h.acceleration[0].x() == Approx(-7));
  CHECK(h.acceleration[1].x() == Approx(-2));

  ps::testing::policy_harness<> bad(real(0.01));
  bad.add_material(with(real(-1)));
  CHECK_THROWS_WITH(bad.attach(drag), Contains("material[0].parameters.drag_rate = -1"));
  CHECK_THROWS_WITH(ps::testing::policy_harness<>(real(0)), Contains("policy_harness.spacing"));
  CHECK_THROWS_WITH(h.add_material(with(std::numeric_limits<real>::infinity())), Contains("material[2]"));
}
