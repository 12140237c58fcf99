// Clavet double density relaxation, viscosity impulses and plastic springs.
#include <catch2/catch.hpp>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include <utility>
#include <vector>

#include "paintsph/builder.hpp"
#include "paintsph/forces/clavet_springs.hpp"
#include "paintsph/forces/clavet_viscosity.hpp"
#include "paintsph/pressure/clavet_relaxation.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
using clavet_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses>;
using spring_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses,
                                     ps::elasticity::clavet_springs>;
}  // namespace

TEST_CASE("clavet relaxation: a resting blob stays near the rest density") {
  const real s = real(0.01);
  auto sim = ps::simulation_builder<clavet_policies>{}
                 .spacing(s)
                 .gravity(vec3::Zero())
                 .add_fluid(ps::fluid_material{}, ps::shapes::sphere(vec3::Zero(), 6 * s))
                 .build();
  const real h = sim.kernel().support();
  const real rho0 = sim.pressure_policy().rest_density(h, s);
  const ps::pressure::clavet_lattice_sums sums = ps::pressure::clavet_prototype_sums(h, s);
  CHECK(rho0 == Approx(sums.s2));
  const std::size_t n = sim.particles().size();
  bool flags = false;
  for (int frame = 0; frame < 30; ++frame) flags = sim.advance(real(1) / 60).any_flag() || flags;
  CHECK_FALSE(flags);
  // Interior particles (one support inside the blob's surface) read their Clavet density.
  const auto x = sim.particles().positions();
  const auto rho = sim.pressure_policy().densities();
  REQUIRE(rho.size() == n);
  vec3 c = vec3::Zero();
  for (const vec3& p : x) c += p;
  c /= static_cast<real>(n);
  double sum = 0, max_dev = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if ((x[i] - c).norm() > 6 * s - 1.5f * h) continue;
    sum += static_cast<double>(rho[i]);
    max_dev = std::max(max_dev, std::abs(static_cast<double>(rho[i] / rho0) - 1.0));
    ++count;
  }
  REQUIRE(count > 20);
  const double mean = sum / static_cast<double>(count) / static_cast<double>(rho0);
  // The blob must neither explode nor collapse: bounded kinetic state too.
  real vmax = 0;
  for (const vec3& v : sim.particles().velocities()) vmax = std::max(vmax, v.norm());
  INFO(fmt::format("interior particles {}, mean rho/rho0 = {:.4f}, max |rho/rho0 - 1| = {:.4f}, max speed {:.4f} m/s", count, mean, max_dev,
                   static_cast<double>(vmax)));
  WARN(fmt::format("resting blob: interior mean rho/rho0 = {:.4f}, max deviation {:.4f}", mean, max_dev));
  CHECK(mean == Approx(1.0).margin(0.08));
  CHECK(max_dev < 0.12);
  CHECK(vmax < real(0.05));
}

TEST_CASE("clavet relaxation: momentum is conserved by the pair displacements") {
  const real s = real(0.01);
  auto sim = ps::simulation_builder<clavet_policies>{}
                 .spacing(s)
                 .gravity(vec3::Zero())
                 .jitter(real(0.3), 7)
                 .add_fluid(ps::fluid_material{}, ps::shapes::box(vec3::Zero(), vec3::Constant(8 * s)), vec3(real(0.1), 0, 0))
                 .build();
  auto total = [&] {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const vec3& v : sim.particles().velocities()) p += v.cast<double>();
    return p;
  };
  const Eigen::Vector3d p0 = total();
  for (int frame = 0; frame < 5; ++frame) REQUIRE_FALSE(sim.advance(real(1) / 60).any_flag());
  const Eigen::Vector3d p1 = total();
  INFO(fmt::format("momentum/mass before ({:.6f}, {:.6f}, {:.6f}) after ({:.6f}, {:.6f}, {:.6f})", p0.x(), p0.y(), p0.z(), p1.x(), p1.y(),
                   p1.z()));
  CHECK((p1 - p0).norm() < 1e-3 * p0.norm());
}

TEST_CASE("clavet viscosity impulses: approaching pairs slow down, momentum is kept") {
  const real s = real(0.01);
  // Two particles approaching each other head on.
  auto sim = ps::simulation_builder<clavet_policies>{}
                 .spacing(s)
                 .gravity(vec3::Zero())
                 .add_fluid(ps::fluid_material{}, ps::shapes::points({vec3(0, 0, 0)}), vec3(real(0.05), 0, 0))
                 .add_fluid(ps::fluid_material{}, ps::shapes::points({vec3(s, 0, 0)}), vec3(real(-0.05), 0, 0))
                 .pressure({.stiffness = 0, .near_stiffness = 0})
                 .viscosity({.sigma = 20, .beta = 0})
                 .build();
  sim.advance(real(0.01));
  const auto v = sim.particles().velocities();
  INFO(fmt::format("velocities after {:.5f} {:.5f}", v[0].x(), v[1].x()));
  CHECK(std::abs(v[0].x() - v[1].x()) < real(0.1));
  CHECK(v[0].x() + v[1].x() == Approx(0).margin(1e-6));
}

TEST_CASE("clavet springs: stretching past the yield ratio deforms them plastically") {
  const real s = real(0.01);
  auto sim = ps::simulation_builder<spring_policies>{}
                 .spacing(s)
                 .gravity(vec3::Zero())
                 .add_fluid(ps::fluid_material{}, ps::shapes::points({vec3(0, 0, 0), vec3(s, 0, 0)}))
                 .pressure({.stiffness = 0, .near_stiffness = 0})
                 .viscosity({.sigma = 0, .beta = 0})
                 .elasticity({.stiffness = 0, .yield_ratio = real(0.1), .plasticity = 2})
                 .settings([&] {
                   ps::simulation_settings st;
                   st.spacing = s;
                   st.gravity = vec3::Zero();
                   st.fixed_dt = real(0.01);
                   return st;
                 }())
                 .build();
  const auto ids = sim.particles().ids();
  const ps::particle_id a = ids[0], b = ids[1];
  // First sub-step creates the spring at the current distance.
  sim.advance(real(0.01));
  const real l0 = sim.elasticity_policy().rest_length(a, b);
  REQUIRE(sim.elasticity_policy().spring_count() == 1);
  CHECK(l0 == Approx(s));
  // Within the yield ratio: elastic, the rest length stays.
  auto set_distance = [&](real r) {
    auto x = sim.particles().positions();
    const std::size_t i = sim.particles().find(a), j = sim.particles().find(b);
    x[i] = vec3::Zero();
    x[j] = vec3(r, 0, 0);
    for (auto& v : sim.particles().velocities()) v = vec3::Zero();
  };
  set_distance(real(1.05) * s);
  sim.advance(real(0.01));
  CHECK(sim.elasticity_policy().rest_length(a, b) == Approx(l0));
  // Past the yield ratio: L += dt alpha (r - L - gamma L).
  const real r = real(1.5) * s;
  set_distance(r);
  sim.advance(real(0.01));
  const real l1 = sim.elasticity_policy().rest_length(a, b);
  const real expected = l0 + real(0.01) * 2 * (r - l0 - real(0.1) * l0);
  INFO(fmt::format("rest length {:.6f} -> {:.6f} m (expected {:.6f})", l0, l1, expected));
  CHECK(l1 == Approx(expected).epsilon(1e-4));
  CHECK(l1 > l0);
  // Compressed past yield: shortens.
  set_distance(real(0.5) * s);
  sim.advance(real(0.01));
  CHECK(sim.elasticity_policy().rest_length(a, b) < l1);
  // Pulled apart beyond the support: the spring is removed.
  set_distance(real(3) * s);
  sim.advance(real(0.01));
  CHECK(sim.elasticity_policy().spring_count() == 0);
  CHECK(sim.elasticity_policy().rest_length(a, b) < 0);
}

TEST_CASE("clavet springs: a stretched elastic spring pulls the pair together") {
  const real s = real(0.01);
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3::Zero();
  st.fixed_dt = real(0.001);
  auto sim = ps::simulation_builder<spring_policies>{}
                 .settings(st)
                 .add_fluid(ps::fluid_material{}, ps::shapes::points({vec3(0, 0, 0), vec3(s, 0, 0)}))
                 .pressure({.stiffness = 0, .near_stiffness = 0})
                 .viscosity({.sigma = 0, .beta = 0})
                 .elasticity({.stiffness = 1000, .yield_ratio = 1, .plasticity = 0})
                 .build();
  sim.advance(real(0.001));
  const ps::particle_id a = 0, b = 1;  // ids follow creation order: a at x = 0, b at x = s
  auto x = sim.particles().positions();
  x[sim.particles().find(b)] = x[sim.particles().find(a)] + vec3(real(1.5) * s, 0, 0);
  sim.advance(real(0.001));
  const auto v = sim.particles().velocities();
  const real va = v[sim.particles().find(a)].x(), vb = v[sim.particles().find(b)].x();
  INFO(fmt::format("velocities {:.6f} {:.6f} m/s", va, vb));
  CHECK(va > 0);
  CHECK(vb < 0);
  CHECK(va + vb == Approx(0).margin(1e-6));
}

TEST_CASE("clavet settings: out-of-range values are rejected by build") {
  const real s = real(0.01);
  auto b = ps::simulation_builder<clavet_policies>{}.spacing(s).add_fluid(ps::fluid_material{}, ps::shapes::sphere(vec3::Zero(), 3 * s));
  b.pressure({.stiffness = -1});
  CHECK_THROWS_WITH(b.build(), Catch::Contains("clavet_relaxation.stiffness"));
  b.pressure({});
  b.viscosity({.sigma = std::numeric_limits<real>::quiet_NaN()});
  CHECK_THROWS_WITH(b.build(), Catch::Contains("clavet_impulses.sigma"));
}

TEST_CASE("clavet policies: results are bitwise identical for any thread count", "[threads]") {
  const real s = real(0.01);
  auto run = [&](int threads) {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    auto sim = ps::simulation_builder<spring_policies>{}
                   .spacing(s)
                   .jitter(real(0.2), 3)
                   .add_wall(ps::shapes::box(vec3(-4 * s, -3 * s, -4 * s), vec3(16 * s, 0, 16 * s)))
                   .add_fluid(ps::fluid_material{}, ps::shapes::box(vec3(0, 0, 0), vec3(12 * s, 4 * s, 12 * s)))
                   .viscosity({.sigma = 20, .beta = real(0.5), .wall_friction = real(0.5), .wall_drag = 5})
                   .build();
    for (int f = 0; f < 6; ++f) (void)sim.advance(real(1) / 60);
    std::vector<vec3> x(sim.particles().size());
    for (std::size_t i = 0; i < x.size(); ++i) x[sim.particles().ids()[i]] = sim.particles().positions()[i];
    return std::make_pair(x, sim.elasticity_policy().spring_count());
  };
  const auto one = run(1), four = run(4);
  CHECK(one.second == four.second);
  CHECK(one.first == four.first);
}
