// The nozzle emitter (emitter.hpp): emitted volume against rate x time, the fields of new and existing
// particles, rejected settings, and 1- vs 2-thread determinism of a run with a moving nozzle.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "paintsph/builder.hpp"
#include "paintsph/emitter.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real spacing = real(0.01);

ps::fluid_material paint(std::vector<real> c) {
  ps::fluid_material m;
  m.name = "paint";
  m.kinematic_viscosity = real(1e-3);
  m.concentrations = std::move(c);
  return m;
}

// A floor, one seed drop of material 0 (red) and a second material (blue) that only the nozzle emits.
ps::simulation make_sim() {
  ps::simulation_settings st;
  st.spacing = spacing;
  st.domain = ps::aabb{vec3(-real(0.3), -real(0.05), -real(0.3)), vec3(real(0.3), real(0.4), real(0.3))};
  return ps::simulation_builder<>{}
      .settings(st)
      .add_wall(ps::shapes::box(vec3(-real(0.25), -3 * spacing, -real(0.25)), vec3(real(0.25), 0, real(0.25))))
      .add_fluid(paint({real(0.3), real(0)}), ps::shapes::sphere(vec3(real(0.1), real(0.04), 0), real(0.03)))
      .add_fluid(paint({real(0), real(0.5)}), ps::shapes::points({vec3(-real(0.2), real(0.005), -real(0.2))}, "blue seed"))
      .build();
}

ps::nozzle_settings pour() {
  ps::nozzle_settings n;
  n.position = vec3(0, real(0.25), 0);
  n.direction = vec3(0, -1, 0);
  n.exit_speed = real(0.5);
  n.radius = real(0.025);  // 21 lattice points at 1 cm: i^2 + j^2 <= 6.25
  n.rate = real(8e-4);     // plug flow at 0.5 m/s through 21 cm^2 would be 1.05e-3 m^3/s; this is below it
  n.material = 1;
  return n;
}

}  // namespace

TEST_CASE("nozzle: emitted volume matches rate x time within one layer", "[emitter]") {
  auto sim = make_sim();
  ps::nozzle noz(pour());
  const std::size_t n_disc = noz.disc(spacing).size();
  REQUIRE(n_disc == 21);
  const std::size_t n0 = sim.particles().size();
  const real frame = real(1.0 / 60);
  real min_gap = std::numeric_limits<real>::max();
  for (int f = 0; f < 30; ++f) {
    const std::size_t before = sim.particles().size();
    const std::size_t added = noz.emit(sim, frame);
    REQUIRE(sim.particles().size() == before + added);
    REQUIRE(added % n_disc == 0);
    // No new particle sits on top of one already there.
    const auto x = sim.particles().positions();
    for (std::size_t i = before; i < x.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) min_gap = std::min(min_gap, (x[i] - x[j]).norm());
    const auto rep = sim.advance(frame);
    REQUIRE_FALSE(rep.non_finite_state);
  }
  const double t = 30.0 * static_cast<double>(frame);
  const double cell = static_cast<double>(spacing) * static_cast<double>(spacing) * static_cast<double>(spacing);
  const double emitted = static_cast<double>(sim.particles().size() - n0) * cell;
  const double asked = static_cast<double>(pour().rate) * t;
  const double layer = static_cast<double>(n_disc) * cell;
  fmt::print(
      "nozzle: {} layers, emitted {:.4e} m^3, rate x time {:.4e} m^3, difference {:.3f} layers, owed {:.2f} particles, "
      "closest new particle {:.3f} spacings\n",
      noz.layers(), emitted, asked, (asked - emitted) / layer, noz.owed(), static_cast<double>(min_gap / spacing));
  CHECK(noz.emitted() == sim.particles().size() - n0);
  CHECK(std::abs(noz.requested_volume() - asked) < 1e-9 * asked);
  CHECK(std::abs(emitted - asked) <= layer);
  CHECK(noz.owed() < static_cast<double>(n_disc));
  CHECK(min_gap > real(0.9) * spacing);
}

TEST_CASE("nozzle: new particles carry the material's fields, existing particles are untouched", "[emitter]") {
  auto sim = make_sim();
  sim.advance(real(0.01));
  const auto& p = sim.particles();
  const std::size_t n0 = p.size();
  const std::vector<vec3> x0(p.positions().begin(), p.positions().end()), v0(p.velocities().begin(), p.velocities().end());
  const std::vector<real> m0(p.masses().begin(), p.masses().end()), rho0(p.densities().begin(), p.densities().end()),
      pr0(p.pressures().begin(), p.pressures().end()), c0(p.concentrations().begin(), p.concentrations().end());
  const std::vector<std::uint16_t> mat0(p.materials().begin(), p.materials().end());
  const std::vector<ps::particle_id> id0(p.ids().begin(), p.ids().end());
  ps::particle_id max_id = 0;
  for (const auto id : id0) max_id = std::max(max_id, id);

  ps::nozzle_settings s = pour();
  s.velocity = vec3(real(0.2), 0, 0);
  ps::nozzle noz(s);
  const std::size_t added = noz.emit(sim, real(0.05));
  REQUIRE(added > 0);
  REQUIRE(p.size() == n0 + added);
  for (std::size_t i = 0; i < n0; ++i) {
    CHECK(p.positions()[i] == x0[i]);
    CHECK(p.velocities()[i] == v0[i]);
    CHECK(p.masses()[i] == m0[i]);
    CHECK(p.densities()[i] == rho0[i]);
    CHECK(p.pressures()[i] == pr0[i]);
    CHECK(p.materials()[i] == mat0[i]);
    CHECK(p.ids()[i] == id0[i]);
  }
  CHECK(std::equal(c0.begin(), c0.end(), p.concentrations().begin()));
  const vec3 v_expected = s.exit_speed * s.direction + s.velocity;
  std::vector<ps::particle_id> ids;
  for (std::size_t i = n0; i < p.size(); ++i) {
    CHECK(p.materials()[i] == 1);
    CHECK(p.masses()[i] == sim.particle_mass(1));
    CHECK((p.velocities()[i] - v_expected).norm() < real(1e-6));
    CHECK(p.concentration(i)[0] == real(0));
    CHECK(p.concentration(i)[1] == real(0.5));
    CHECK(p.strains()[i].xx == real(0));
    CHECK(p.strains()[i].xy == real(0));
    CHECK(p.penetrations()[i] == real(0));
    CHECK(p.absorbed_volumes()[i] == real(0));
    CHECK(p.ids()[i] > max_id);
    ids.push_back(p.ids()[i]);
  }
  std::sort(ids.begin(), ids.end());
  CHECK(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
  // The nozzle moved with its velocity.
  CHECK((noz.settings.position - (pour().position + real(0.05) * s.velocity)).norm() < real(1e-6));
}

TEST_CASE("nozzle: bad settings throw config_error naming the field", "[emitter]") {
  const auto field_of = [](ps::nozzle_settings s) {
    try {
      ps::nozzle n(s);
    } catch (const ps::config_error& e) {
      INFO(e.what());
      return e.field();
    }
    return std::string("(nothing thrown)");
  };
  ps::nozzle_settings s = pour();
  s.radius = -1;
  CHECK(field_of(s) == "nozzle.radius");
  s = pour();
  s.direction = vec3::Zero();
  CHECK(field_of(s) == "nozzle.direction");
  s = pour();
  s.rate = std::numeric_limits<real>::quiet_NaN();
  CHECK(field_of(s) == "nozzle.rate");
  s = pour();
  s.exit_speed = 0;
  CHECK(field_of(s) == "nozzle.exit_speed");
  s = pour();
  s.position.x() = std::numeric_limits<real>::infinity();
  CHECK(field_of(s) == "nozzle.position");

  auto sim = make_sim();
  const std::size_t n0 = sim.particles().size();
  ps::nozzle noz(pour());
  CHECK_THROWS_AS(noz.emit(sim, 0), ps::config_error);
  noz.settings.material = 7;  // the simulation has two materials
  try {
    noz.emit(sim, real(0.05));
    FAIL("no exception");
  } catch (const ps::config_error& e) {
    INFO(e.what());
    CHECK(e.field() == "add_particles.material");
  }
  noz = ps::nozzle(pour());
  noz.settings.position = vec3(0, real(1), 0);  // above the domain
  try {
    noz.emit(sim, real(0.05));
    FAIL("no exception");
  } catch (const ps::config_error& e) {
    INFO(e.what());
    CHECK(e.field() == "add_particles.positions");
  }
  CHECK(sim.particles().size() == n0);
  noz.settings.radius = 0;  // edited after construction: emit() validates again
  noz.settings.position = pour().position;
  CHECK_THROWS_AS(noz.emit(sim, real(0.05)), ps::config_error);
}

TEST_CASE("determinism: a moving nozzle gives bitwise identical results with 1 and 2 threads", "[emitter][determinism][threads]") {
  auto run = [](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    auto sim = make_sim();
    ps::nozzle noz(pour());
    const real frame = real(1.0 / 60);
    for (int f = 0; f < 20; ++f) {
      const real t = static_cast<real>(f + 1) * frame;
      noz.aim(vec3(real(0.1) * std::sin(real(6) * t), real(0.25), real(0.1) * std::cos(real(6) * t) - real(0.1)), frame);
      noz.emit(sim, frame);
      sim.advance(frame);
    }
    const auto& p = sim.particles();
    return std::make_tuple(std::vector<vec3>(p.positions().begin(), p.positions().end()),
                           std::vector<vec3>(p.velocities().begin(), p.velocities().end()),
                           std::vector<real>(p.concentrations().begin(), p.concentrations().end()),
                           std::vector<ps::particle_id>(p.ids().begin(), p.ids().end()));
  };
  const auto one = run(1), two = run(2);
  fmt::print("nozzle determinism: {} particles after 20 frames\n", std::get<0>(one).size());
  CHECK(std::get<3>(one) == std::get<3>(two));
  CHECK(std::get<0>(one) == std::get<0>(two));
  CHECK(std::get<1>(one) == std::get<1>(two));
  CHECK(std::get<2>(one) == std::get<2>(two));
}

TEST_CASE("nozzle: a layer waits while another stream is at the exit, and the stream catches up afterwards", "[emitter]") {
  auto sim = make_sim();
  // A pours in place; B (the same disc and rate) sweeps through A's position from 12 cm away to 12 cm past it. At
  // 5e-4 m^3/s a nozzle owes 24 layers per second and can emit 50 (exit speed / spacing), so a held stream
  // catches up at 26 layers per second.
  ps::nozzle_settings sa = pour();
  sa.rate = real(5e-4);
  ps::nozzle a(sa);
  ps::nozzle_settings sb = sa;
  sb.position = vec3(-real(0.12), real(0.25), 0);
  ps::nozzle b(sb);
  const std::size_t n_disc = b.disc(spacing).size();
  const real frame = real(1.0 / 60);
  const int frames = 40;
  real min_gap = std::numeric_limits<real>::max();
  double most_owed = 0;
  for (int f = 0; f < frames; ++f) {
    const std::size_t before = sim.particles().size();
    (void)a.emit(sim, frame);
    const real along = std::min(real(1), static_cast<real>(f + 1) / real(20));  // over A at frame 10, then 12 cm past it
    b.aim(vec3(-real(0.12) + real(0.24) * along, real(0.25), 0), frame);
    (void)b.emit(sim, frame);
    most_owed = std::max(most_owed, b.owed());
    const auto x = sim.particles().positions();
    for (std::size_t i = before; i < x.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) min_gap = std::min(min_gap, (x[i] - x[j]).norm());
    const auto rep = sim.advance(frame);
    REQUIRE_FALSE(rep.non_finite_state);
  }
  // B had to wait while the streams overlapped (more than a layer owed), no new particle was put within 0.9
  // spacings of liquid, and by the end B has emitted what it was asked for, within one layer.
  INFO("most owed by B " << most_owed << " particles, " << n_disc << " per layer");
  CHECK(most_owed > static_cast<double>(n_disc));
  CHECK(min_gap >= real(0.9) * spacing * real(0.999));
  const double cell = static_cast<double>(spacing) * static_cast<double>(spacing) * static_cast<double>(spacing);
  const double asked = static_cast<double>(sb.rate) * frames * static_cast<double>(frame);
  CHECK(std::abs(static_cast<double>(b.emitted()) * cell - asked) <= static_cast<double>(n_disc) * cell);
  CHECK(b.owed() < static_cast<double>(n_disc));
  CHECK(a.owed() < static_cast<double>(n_disc));
}
