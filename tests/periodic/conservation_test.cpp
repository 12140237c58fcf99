// A fluid block in a fully periodic box (settings.periodic): a box filled with a resting lattice reads the rest
// density everywhere (every particle has a full neighbourhood across the faces), and a block moving diagonally
// through the faces keeps its mass, particle count and momentum (the pressure and viscous pair forces are
// antisymmetric, so a pair seen with the wrong image on one side would show up as a momentum change).
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <random>

#include <paintsph/paintsph.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real spacing = real(0.005);  // m
constexpr int cells = 12;              // box edge in spacings (6 supports)

ps::simulation_settings periodic_settings() {
  ps::simulation_settings st;
  st.spacing = spacing;
  st.gravity = vec3::Zero();
  st.domain = ps::aabb{vec3::Zero(), vec3::Constant(cells * spacing)};
  st.periodic = {true, true, true};
  return st;
}

Eigen::Vector3d momentum(const ps::particle_set& f) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < f.size(); ++i) p += static_cast<double>(f.masses()[i]) * f.velocities()[i].cast<double>();
  return p;
}

double mass(const ps::particle_set& f) {
  double m = 0;
  for (std::size_t i = 0; i < f.size(); ++i) m += static_cast<double>(f.masses()[i]);
  return m;
}

}  // namespace

TEST_CASE("fully periodic box filled with fluid reads the rest density everywhere", "[periodic][simulation]") {
  ps::fluid_material water;
  auto sim = ps::simulation_builder<>{}
                 .settings(periodic_settings())
                 .add_fluid(water, ps::shapes::box(vec3::Zero(), vec3::Constant(cells * spacing)))
                 .build();
  const auto& f = sim.particles();
  REQUIRE(f.size() == static_cast<std::size_t>(cells * cells * cells));
  const auto& nl = sim.fluid_neighbors();
  // h = 2 s: the 26 lattice points closer than 2 s, plus those of the 6 at exactly 2 s (W = 0 there) that the
  // rounding of the coordinates puts inside, for every particle (a particle at a face without the wrap: 17 or fewer).
  std::size_t fewest = 1000;
  double worst = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    fewest = std::min(fewest, nl.of(i).size());
    CHECK(nl.of(i).size() >= 26);
    CHECK(nl.of(i).size() <= 32);
    worst = std::max(worst, std::abs(static_cast<double>(f.densities()[i] / water.rest_density) - 1));
  }
  fmt::print("periodic filled box: at least {} neighbours each, max |rho / rho0 - 1| = {:.2e}\n", fewest, worst);
  CHECK(worst < 1e-5);
  // A step at rest changes nothing but rounding.
  const auto r = sim.advance(0.002);
  CHECK_FALSE(r.any_flag());
  double v_max = 0;
  for (const vec3& v : f.velocities()) v_max = std::max(v_max, static_cast<double>(v.norm()));
  CHECK(v_max < 1e-5);
}

TEST_CASE("fluid block crossing the faces of a fully periodic box keeps mass and momentum", "[periodic][simulation]") {
  ps::fluid_material water;
  water.kinematic_viscosity = real(1e-3);
  const vec3 u(real(-0.3), real(0.2), real(0.1));  // m/s: the block wraps around the 6 cm box in 0.2 s along x
  auto sim = ps::simulation_builder<>{}
                 .settings(periodic_settings())
                 .add_fluid(water, ps::shapes::box(vec3::Zero(), vec3(6 * spacing, cells * spacing, 8 * spacing)), u)
                 .build();
  auto& f = sim.particles();
  // A random perturbation of +-0.05 m/s per component (seeded), so that viscosity and pressure both act.
  std::mt19937 rng(11);
  std::uniform_real_distribution<real> du(real(-0.05), real(0.05));
  for (vec3& v : f.velocities()) v += vec3(du(rng), du(rng), du(rng));
  const std::size_t n0 = f.size();
  const double m0 = mass(f);
  const Eigen::Vector3d p0 = momentum(f);
  double scale = 0;  // sum m |v|, kg m/s
  for (std::size_t i = 0; i < f.size(); ++i) scale += static_cast<double>(f.masses()[i] * f.velocities()[i].norm());
  std::size_t steps = 0;
  double crossed = 0;
  for (int frame = 0; frame < 12; ++frame) {
    const auto r = sim.advance(0.02);
    REQUIRE_FALSE(r.non_finite_state);
    CHECK(r.particles_outside == 0);
    steps += r.substeps;
    crossed += 0.02 * std::abs(static_cast<double>(u.x()));
  }
  const double dp = (momentum(f) - p0).norm() / scale;
  fmt::print("periodic moving block: {} particles, {} sub-steps, moved {:.3f} m along x (box {:.3f} m), |dP| / sum m|v| = {:.2e}\n", n0,
             steps, crossed, static_cast<double>(cells * spacing), dp);
  CHECK(f.size() == n0);
  CHECK(mass(f) == Approx(m0).epsilon(1e-12));
  CHECK(crossed > static_cast<double>(cells * spacing));  // the block went all the way round
  CHECK(dp < 1e-4);
  const ps::aabb d = sim.settings().domain;
  for (const vec3& x : f.positions()) {
    CHECK((x.array() >= d.lo.array()).all());
    CHECK((x.array() < d.hi.array()).all());
  }
}

TEST_CASE("periodic settings are validated", "[periodic][simulation]") {
  ps::fluid_material water;
  auto base = [&] {
    return ps::simulation_builder<>{}.spacing(spacing).add_fluid(water, ps::shapes::box(vec3::Zero(), vec3::Constant(8 * spacing)));
  };
  // No domain given: a periodic axis needs one.
  CHECK_THROWS_AS(base().periodic(true, false, false).build(), ps::config_error);
  // An extent below 3 supports (3 * 2 s = 6 s) on a periodic axis.
  CHECK_THROWS_WITH(base().domain(ps::aabb{vec3::Zero(), vec3(5 * spacing, 8 * spacing, 8 * spacing)}).periodic(true, false, false).build(),
                    Catch::Contains("settings.periodic[0]"));
  CHECK_NOTHROW(base().domain(ps::aabb{vec3::Zero(), vec3(8 * spacing, 8 * spacing, 8 * spacing)}).periodic(true, false, true).build());
}
