#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <string>

#include "paintsph/builder.hpp"
#include "paintsph/core/state_hash.hpp"

namespace ps = paintsph;
using Catch::Matchers::Contains;
using ps::real;

namespace {
ps::simulation_builder<> small_scene() {
  ps::simulation_builder<> b;
  b.spacing(real(0.01))
      .add_wall(ps::shapes::container(ps::vec3::Zero(), ps::vec3(real(0.1), real(0.1), real(0.1)), real(0.03)))
      .add_fluid(ps::fluid_material{}, ps::shapes::box(ps::vec3::Zero(), ps::vec3(real(0.05), real(0.05), real(0.05))));
  return b;
}
const real not_a_number = std::numeric_limits<real>::quiet_NaN();
}  // namespace

TEST_CASE("builder builds a valid scene", "[builder]") {
  auto sim = small_scene().build();
  CHECK(sim.particles().size() == 125);
  CHECK(sim.boundary().size() > 0);
  // A resting lattice reads rho0 in its interior (calibrated mass).
  const auto x = sim.particles().positions();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].x() > 0.015f && x[i].x() < 0.035f && x[i].y() > 0.015f && x[i].y() < 0.035f && x[i].z() > 0.015f && x[i].z() < 0.035f)
      CHECK(sim.particles().densities()[i] == Approx(1000).epsilon(1e-4));
  }
}

TEST_CASE("builder rejects a NaN setting and names it", "[builder]") {
  auto b = small_scene();
  b.spacing(not_a_number);
  CHECK_THROWS_WITH(b.build(), Contains("settings.spacing") && Contains("nan") && Contains("[1e-06, 10]"));
  ps::fluid_material m;
  m.rest_density = not_a_number;
  auto b2 = small_scene();
  b2.add_fluid(m, ps::shapes::box(ps::vec3(real(0.06), 0, 0), ps::vec3(real(0.09), real(0.03), real(0.03))));
  CHECK_THROWS_WITH(b2.build(), Contains("fluid[1].rest_density"));
  auto b3 = small_scene();
  b3.gravity(ps::vec3(0, not_a_number, 0));
  CHECK_THROWS_WITH(b3.build(), Contains("settings.gravity"));
}

TEST_CASE("builder rejects a negative spacing", "[builder]") {
  auto b = small_scene();
  b.spacing(real(-0.01));
  CHECK_THROWS_AS(b.build(), ps::config_error);
  CHECK_THROWS_WITH(b.build(), Contains("settings.spacing = -0.01"));
}

TEST_CASE("builder rejects zero particles", "[builder]") {
  ps::simulation_builder<> none;
  CHECK_THROWS_WITH(none.build(), Contains("builder.fluids"));
  // A thin spherical shell whose radius falls between lattice points holds none of them.
  ps::shape shell{"shell",
                  ps::aabb{ps::vec3::Constant(real(-0.1)), ps::vec3::Constant(real(0.1))},
                  [](const ps::vec3& p) { return std::abs(p.norm() - real(0.0502)) < real(1e-5); },
                  {},
                  {}};
  ps::simulation_builder<> b;
  b.spacing(real(0.01)).add_fluid(ps::fluid_material{}, shell);
  CHECK_THROWS_WITH(b.build(), Contains("fluid[0]") && Contains("0 particles"));
}

TEST_CASE("builder rejects fluid outside the domain", "[builder]") {
  auto b = small_scene();
  b.domain(ps::aabb{ps::vec3::Constant(real(-0.05)), ps::vec3::Constant(real(0.03))});
  CHECK_THROWS_WITH(b.build(), Contains("fluid[0].shape") && Contains("inside settings.domain"));
}

TEST_CASE("builder rejects a spacing larger than a shape", "[builder]") {
  ps::simulation_builder<> b;
  b.spacing(real(0.02)).add_fluid(ps::fluid_material{}, ps::shapes::box(ps::vec3::Zero(), ps::vec3(real(0.1), real(0.01), real(0.1))));
  CHECK_THROWS_WITH(b.build(), Contains("fluid[0] (box)") && Contains("smallest extent 0.01 m") && Contains("at least the spacing 0.02 m"));
}

TEST_CASE("builder rejects more concentrations than pigments", "[builder]") {
  auto b = small_scene();
  ps::fluid_material m;
  m.concentrations = {real(0.5), real(0.5)};
  b.add_fluid(m, ps::shapes::box(ps::vec3(real(0.06), 0, 0), ps::vec3(real(0.09), real(0.03), real(0.03)))).pigments(1);
  CHECK_THROWS_WITH(b.build(), Contains("fluid[1].concentrations") && Contains("at most pigments = 1"));
}

TEST_CASE("builder rejects out-of-range policy settings", "[builder]") {
  auto b = small_scene();
  b.pressure({.tolerance = real(2)});
  CHECK_THROWS_WITH(b.build(), Contains("pcisph.tolerance"));
}

TEST_CASE("builder rejects a wall model the pressure solver does not have", "[builder]") {
  auto b = small_scene();
  ps::pressure::pcisph::settings_type st;
  st.wall = ps::pressure::wall_model::akinci;
  b.pressure(st);
  CHECK_THROWS_WITH(b.build(), Contains("pcisph.wall") && Contains("akinci"));
}

TEST_CASE("shapes sample a lattice inside box, sphere, cylinder and their union", "[shapes]") {
  const real s = real(0.01);
  CHECK(ps::shapes::sample(ps::shapes::box(ps::vec3::Zero(), ps::vec3(real(0.1), real(0.05), real(0.02))), s).size() == 10 * 5 * 2);
  const auto sphere = ps::shapes::sample(ps::shapes::sphere(ps::vec3::Zero(), real(0.1)), s);
  // The lattice count approximates the volume over s^3 (4/3 pi 10^3 = 4189).
  CHECK(static_cast<double>(sphere.size()) == Approx(4188.8).epsilon(0.02));
  const auto cyl = ps::shapes::sample(ps::shapes::cylinder(ps::vec3::Zero(), real(0.05), real(0.1)), s);
  CHECK(static_cast<double>(cyl.size()) == Approx(3.14159 * 25 * 10).epsilon(0.05));
  const auto u = ps::shapes::union_of({ps::shapes::box(ps::vec3::Zero(), ps::vec3::Constant(real(0.05))),
                                       ps::shapes::box(ps::vec3(real(0.02), 0, 0), ps::vec3(real(0.07), real(0.05), real(0.05)))});
  CHECK(ps::shapes::sample(u, s).size() == 7 * 5 * 5);
  // Jitter moves particles by at most jitter * spacing per axis, reproducibly.
  const auto a = ps::shapes::sample(ps::shapes::box(ps::vec3::Zero(), ps::vec3::Constant(real(0.05))), s, real(0.2), 7);
  const auto b = ps::shapes::sample(ps::shapes::box(ps::vec3::Zero(), ps::vec3::Constant(real(0.05))), s, real(0.2), 7);
  const auto lattice = ps::shapes::sample(ps::shapes::box(ps::vec3::Zero(), ps::vec3::Constant(real(0.05))), s);
  REQUIRE(a.size() == lattice.size());
  CHECK(a == b);
  for (std::size_t i = 0; i < a.size(); ++i) CHECK((a[i] - lattice[i]).cwiseAbs().maxCoeff() <= real(0.2) * s * real(1.0001));
}

TEST_CASE("add_particles emits particles at run time with every field set", "[simulation][emitter]") {
  ps::fluid_material ink;
  ink.concentrations = {real(0.25), real(0.75)};
  ps::simulation_builder<> b;
  b.spacing(real(0.01))
      .domain(ps::aabb{ps::vec3::Constant(real(-0.2)), ps::vec3::Constant(real(0.2))})
      .add_fluid(ps::fluid_material{}, ps::shapes::box(ps::vec3::Zero(), ps::vec3::Constant(real(0.03))))
      .add_fluid(ink, ps::shapes::box(ps::vec3(real(0.05), 0, 0), ps::vec3(real(0.08), real(0.03), real(0.03))));
  auto sim = b.build();
  const std::size_t before = sim.particles().size();
  const ps::particle_id last_id = sim.particles().ids()[before - 1];
  const std::vector<ps::vec3> nozzle{ps::vec3(0, real(0.1), 0), ps::vec3(real(0.01), real(0.1), 0)};
  const std::size_t first = sim.add_particles(1, nozzle, ps::vec3(0, -1, 0));
  REQUIRE(sim.particles().size() == before + 2);
  CHECK(first == before);
  for (std::size_t i = first; i < first + 2; ++i) {
    CHECK(sim.particles().ids()[i] > last_id);
    CHECK(sim.particles().materials()[i] == 1);
    CHECK(sim.particles().masses()[i] == sim.particle_mass(1));
    CHECK(sim.particles().velocities()[i] == ps::vec3(0, -1, 0));
    CHECK(sim.particles().concentration(i)[1] == real(0.75));
  }
  CHECK_THROWS_WITH(sim.add_particles(7, nozzle), Contains("add_particles.material"));
  const std::vector<ps::vec3> outside{ps::vec3(0, real(5), 0)};
  CHECK_THROWS_WITH(sim.add_particles(0, outside), Contains("add_particles.positions"));
  CHECK(sim.particles().size() == before + 2);  // a rejected call adds nothing
  CHECK_FALSE(sim.advance(real(0.01)).non_finite_state);
}

TEST_CASE("add_material registers paint that add_particles brings in later", "[simulation][emitter]") {
  ps::fluid_material ink;
  ink.name = "ink";
  ink.concentrations = {real(0.5)};
  const ps::aabb domain{ps::vec3::Constant(real(-0.2)), ps::vec3::Constant(real(0.2))};
  // No particle at the start: a wall to stand on and the ink's material only.
  auto sim = ps::simulation_builder<>{}
                 .spacing(real(0.01))
                 .domain(domain)
                 .add_wall(ps::shapes::box(ps::vec3(real(-0.1), real(-0.03), real(-0.1)), ps::vec3(real(0.1), 0, real(0.1))))
                 .add_material(ink)
                 .build();
  CHECK(sim.particles().size() == 0);
  REQUIRE(sim.materials().size() == 1);
  CHECK(sim.materials()[0].name == "ink");
  CHECK_FALSE(sim.advance(real(0.01)).any_flag());
  const std::vector<ps::vec3> drop{ps::vec3(0, real(0.05), 0), ps::vec3(real(0.01), real(0.05), 0)};
  sim.add_particles(0, drop);
  CHECK(sim.particles().size() == 2);
  CHECK(sim.particles().concentration(0)[0] == real(0.5));
  CHECK_FALSE(sim.advance(real(0.01)).non_finite_state);
  // Without a shape to size the domain from, the domain must be given.
  CHECK_THROWS_WITH(ps::simulation_builder<>{}.spacing(real(0.01)).add_material(ink).build(), Contains("settings.domain"));
}

namespace {
// A force policy that is complete but for its settings: the slot's concept must refuse it at the slot, not deep
// inside the builder.
struct no_settings_force {
  static constexpr bool enabled = true;
  template <class Ctx>
  void apply(Ctx&) {}
  template <class Ctx>
  [[nodiscard]] ps::real max_dt(const Ctx&) const noexcept {
    return ps::no_dt_limit;
  }
};
struct with_settings_force : no_settings_force {
  struct settings_type {};
  settings_type settings;
};
}  // namespace

TEST_CASE("the policy concepts require what the builder needs: settings_type and settings", "[builder][policy]") {
  STATIC_REQUIRE_FALSE(ps::step_policy<no_settings_force>);
  STATIC_REQUIRE(ps::step_policy<with_settings_force>);
  STATIC_REQUIRE(ps::pressure_policy<ps::pressure::pcisph>);
  STATIC_REQUIRE(ps::step_policy<ps::viscosity::explicit_laplacian>);
}

TEST_CASE("try_build returns the error build() throws, and the same simulation when all is valid", "[simulation][builder]") {
  struct bad_case {
    const char* name;
    void (*apply)(ps::simulation_builder<>&);
  };
  const bad_case cases[] = {
      {"spacing", [](ps::simulation_builder<>& b) { b.spacing(-1); }},
      {"NaN cfl and a bad jitter (the first is reported)",
       [](ps::simulation_builder<>& b) {
         ps::simulation_settings s;
         s.spacing = real(0.01);
         s.cfl = std::numeric_limits<real>::quiet_NaN();
         b.settings(s).jitter(real(0.9));
       }},
      {"material",
       [](ps::simulation_builder<>& b) {
         ps::fluid_material m;
         m.rest_density = -5;
         b.add_fluid(m, ps::shapes::sphere(ps::vec3(0, real(0.05), 0), real(0.02)));
       }},
      {"paper absorbency columns",
       [](ps::simulation_builder<>& b) {
         ps::paper_material p;
         p.absorbency = {1, 1, 1};
         p.absorbency_columns = 0;  // the check after it divides by the columns: it must not run on 0
         b.add_paper(p, ps::shapes::box(ps::vec3(0, -0.1F, 0), ps::vec3(0.1F, -0.07F, 0.1F)));
       }},
      {"a shape thinner than the spacing",
       [](ps::simulation_builder<>& b) { b.add_wall(ps::shapes::box(ps::vec3(0, 0, 0), ps::vec3(real(0.001), real(0.05), real(0.05)))); }},
      {"too many particles",
       [](ps::simulation_builder<>& b) {
         ps::simulation_settings s;
         s.spacing = real(0.01);
         s.max_particles = 100;
         b.settings(s);
       }},
      {"fluid outside the domain",
       [](ps::simulation_builder<>& b) {
         b.domain(ps::aabb{ps::vec3(-0.1F, -0.1F, -0.1F), ps::vec3(0.2F, 0.02F, 0.2F)});  // the fluid reaches y = 0.05
       }},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    auto b = small_scene();
    c.apply(b);
    std::string thrown;
    try {
      (void)b.build();
    } catch (const ps::config_error& e) {
      thrown = e.what();
    }
    REQUIRE_FALSE(thrown.empty());
    const auto r = b.try_build();
    CHECK_FALSE(r);
    CHECK_FALSE(r.simulation.has_value());
    REQUIRE(r.error.has_value());
    CHECK(std::string(r.error->what()) == thrown);
    // Outside try_build() a bad value is raised again, not recorded.
    CHECK_THROWS_AS(ps::validate::positive("after", real(-1)), ps::config_error);
  }
  auto good = small_scene().try_build();
  REQUIRE(good);
  CHECK_FALSE(good.error.has_value());
  auto direct = small_scene().build();
  CHECK(ps::state_hash(*good.simulation) == ps::state_hash(direct));
}
