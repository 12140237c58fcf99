// Bad-input corpus, part 2: calls on a running simulation (add_particles, advance, grab / drag, nozzle). Each
// case must give a clear error (a config_error naming field, value and range, or a step_report flag for
// advance) AND leave the simulation exactly as it was: particle count, positions, velocities, ids and time.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "bad_input.hpp"
#include "paintsph/builder.hpp"
#include "paintsph/emitter.hpp"
#include "paintsph/interaction.hpp"

namespace ps = paintsph;
using bad_input::bad_case;
using bad_input::pinf;
using bad_input::qnan;
using ps::real;
using ps::vec3;

namespace {

constexpr real spacing = real(0.01);

using sim_type = ps::basic_simulation<>;

sim_type small_sim(std::size_t max_particles = 100'000'000) {
  ps::simulation_settings st;
  st.spacing = spacing;
  st.max_particles = max_particles;
  st.domain = {vec3(-4 * spacing, -4 * spacing, -4 * spacing), vec3(12 * spacing, 12 * spacing, 12 * spacing)};
  return ps::simulation_builder<>{}
      .settings(st)
      .add_fluid({}, ps::shapes::box(vec3::Zero(), vec3(4 * spacing, 4 * spacing, 4 * spacing)), vec3(0, real(0.1), 0))
      .build();
}

// Everything a user reads from a simulation between calls.
struct snapshot {
  std::vector<vec3> x, v;
  std::vector<ps::particle_id> ids;
  double time = 0;
  explicit snapshot(const sim_type& sim)
      : x(sim.particles().positions().begin(), sim.particles().positions().end()),
        v(sim.particles().velocities().begin(), sim.particles().velocities().end()),
        ids(sim.particles().ids().begin(), sim.particles().ids().end()),
        time(sim.time()) {}
  bool operator==(const snapshot& o) const { return x == o.x && v == o.v && ids == o.ids && time == o.time; }
};

// Runs the cases against one simulation and checks after each that it is unchanged.
std::size_t run_unchanged(sim_type& sim, const std::vector<bad_case>& cases) {
  const snapshot before(sim);
  for (const bad_case& c : cases) {
    bad_input::run<ps::config_error>({c});
    INFO("case: " << c.name);
    CHECK(snapshot(sim) == before);
  }
  return cases.size();
}

}  // namespace

TEST_CASE("bad input: add_particles leaves the simulation unchanged") {
  sim_type sim = small_sim(200);
  const std::vector<vec3> good{vec3(spacing, 6 * spacing, spacing)};
  const std::vector<bad_case> cases = {
      {"unknown material", [&] { sim.add_particles(3, good); }, "add_particles.material", "= 3 ", "an index below 1"},
      {"NaN position",
       [&] {
         sim.add_particles(0, std::vector<vec3>{vec3(spacing, 6 * spacing, spacing), vec3(qnan, 0, 0)});
       },
       "add_particles.positions", "nan", "finite"},
      {"infinite position", [&] { sim.add_particles(0, std::vector<vec3>{vec3(0, pinf, 0)}); }, "add_particles.positions", "inf"},
      {"position outside the domain",
       [&] {
         sim.add_particles(0, std::vector<vec3>{vec3(spacing, 6 * spacing, spacing), vec3(1, 0, 0)});
       },
       "add_particles.positions", "(1, 0, 0) m", "inside settings.domain"},
      {"particle_mass of an unknown material", [&] { (void)sim.particle_mass(7); }, "particle_mass.material", "= 7 ", "an index below 1"},
      {"NaN velocity", [&] { sim.add_particles(0, good, vec3(0, qnan, 0)); }, "add_particles.velocity", "nan"},
      {"past max_particles", [&] { sim.add_particles(0, std::vector<vec3>(137, vec3(spacing, 6 * spacing, spacing))); },
       "add_particles.positions", "137 new particles beside 64 fluid", "settings.max_particles = 200"},
  };
  CHECK(run_unchanged(sim, cases) == 7);
  CHECK(sim.add_particles(0, good) == 64);  // the same simulation still takes a good call
}

TEST_CASE("bad input: advance with a bad frame time reports it and steps nothing") {
  sim_type sim = small_sim();
  const snapshot before(sim);
  std::size_t n = 0;
  for (const double dt : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(), 0.0, -0.01, -1e-300}) {
    INFO("frame_dt = " << dt);
    const ps::step_report r = sim.advance(dt);
    CHECK(r.invalid_frame_dt);
    CHECK(r.any_flag());
    CHECK(r.substeps == 0);
    CHECK(snapshot(sim) == before);
    ++n;
  }
  CHECK(n == 6);
}

TEST_CASE("bad input: grab and drag") {
  sim_type sim = small_sim();
  const vec3 centre(2 * spacing, 2 * spacing, 2 * spacing);
  ps::drag_handle h = ps::grab(sim.particles(), centre, 2 * spacing);
  REQUIRE(h.size() > 0);
  const ps::drag_handle h0 = h;
  ps::drag_handle broken = h;
  broken.offsets.pop_back();
  const std::vector<bad_case> cases = {
      {"grab at NaN", [&] { (void)ps::grab(sim.particles(), vec3(qnan, 0, 0), spacing); }, "grab.point", "nan", "finite"},
      {"grab at infinity", [&] { (void)ps::grab(sim.particles(), vec3(0, pinf, 0), spacing); }, "grab.point", "inf"},
      {"grab radius zero", [&] { (void)ps::grab(sim.particles(), centre, 0); }, "grab.radius", "= 0 ", "> 0"},
      {"grab radius negative", [&] { (void)ps::grab(sim.particles(), centre, -spacing); }, "grab.radius", "-0.01"},
      {"grab radius NaN", [&] { (void)ps::grab(sim.particles(), centre, qnan); }, "grab.radius", "nan"},
      {"drag toward NaN", [&] { ps::drag(sim.particles(), h, vec3(qnan, 0, 0), 10, real(0.01)); }, "drag.target", "nan", "finite"},
      {"drag toward infinity", [&] { ps::drag(sim.particles(), h, vec3(0, 0, -pinf), 10, real(0.01)); }, "drag.target", "-inf"},
      {"drag stiffness negative", [&] { ps::drag(sim.particles(), h, centre, -1, real(0.01)); }, "drag.stiffness", "-1", ">= 0"},
      {"drag stiffness NaN", [&] { ps::drag(sim.particles(), h, centre, qnan, real(0.01)); }, "drag.stiffness", "nan"},
      {"drag stiffness infinite", [&] { ps::drag(sim.particles(), h, centre, pinf, real(0.01)); }, "drag.stiffness", "inf"},
      {"drag dt NaN", [&] { ps::drag(sim.particles(), h, centre, 10, qnan); }, "drag.dt", "nan"},
      {"drag with a broken handle", [&] { ps::drag(sim.particles(), broken, centre, 10, real(0.01)); }, "drag.handle", "offsets",
       "a handle from grab()"},
  };
  CHECK(run_unchanged(sim, cases) == 12);
  CHECK(h.ids == h0.ids);
  CHECK(h.hints == h0.hints);
}

TEST_CASE("bad input: nozzle settings and emit") {
  sim_type sim = small_sim(10'000);
  auto make = [](auto edit) {
    return [edit] {
      ps::nozzle_settings st;
      edit(st);
      ps::nozzle n(st);
    };
  };
  ps::nozzle_settings ok;
  ok.position = vec3(2 * spacing, 10 * spacing, 2 * spacing);
  ok.radius = spacing;
  ok.rate = real(1e-4);  // 100 particles per second at this spacing
  auto emit = [&](auto edit, real dt) {
    return [&sim, ok, edit, dt] {
      ps::nozzle n(ok);
      edit(n);
      (void)n.emit(sim, dt);
    };
  };
  const std::vector<bad_case> cases = {
      {"position NaN", make([](auto& st) { st.position = vec3(qnan, 0, 0); }), "nozzle.position", "nan"},
      {"direction zero", make([](auto& st) { st.direction = vec3::Zero(); }), "nozzle.direction", "(0, 0, 0)", "a non-zero vector"},
      {"direction infinite", make([](auto& st) { st.direction = vec3(0, -pinf, 0); }), "nozzle.direction", "-inf"},
      {"velocity NaN", make([](auto& st) { st.velocity = vec3(0, 0, qnan); }), "nozzle.velocity", "nan"},
      {"exit speed zero", make([](auto& st) { st.exit_speed = 0; }), "nozzle.exit_speed", "= 0 ", "[0.0001, 100]"},
      {"radius zero", make([](auto& st) { st.radius = 0; }), "nozzle.radius", "= 0 "},
      {"radius NaN", make([](auto& st) { st.radius = qnan; }), "nozzle.radius", "nan"},
      {"rate negative", make([](auto& st) { st.rate = -1; }), "nozzle.rate", "-1", "[0, 10]"},
      {"rate NaN", make([](auto& st) { st.rate = qnan; }), "nozzle.rate", "nan"},
      {"emit dt zero", emit([](ps::nozzle&) {}, 0), "nozzle.emit.dt", "= 0 ", "> 0"},
      {"emit dt NaN", emit([](ps::nozzle&) {}, qnan), "nozzle.emit.dt", "nan"},
      {"emit dt negative", emit([](ps::nozzle&) {}, -1), "nozzle.emit.dt", "-1"},
      {"settings spoiled after construction", emit([](ps::nozzle& n) { n.settings.radius = -1; }, real(0.01)), "nozzle.radius", "-1"},
      {"aim at NaN", emit([](ps::nozzle& n) { n.aim(vec3(qnan, 0, 0), real(0.01)); }, real(0.01)), "nozzle.aim.next", "nan"},
      {"aim with dt zero", emit([](ps::nozzle& n) { n.aim(vec3::Zero(), 0); }, real(0.01)), "nozzle.aim.dt", "= 0 "},
      {"unknown material",
       emit(
           [](ps::nozzle& n) {
             n.settings.material = 9;
             n.settings.rate = real(1e-4);
           },
           real(1)),
       "add_particles.material", "= 9 "},
      {"nozzle outside the domain",
       emit(
           [](ps::nozzle& n) {
             n.settings.position = vec3(5, 5, 5);
             n.settings.rate = real(1e-4);
           },
           real(1)),
       "add_particles.positions", "inside settings.domain"},
      {"a flow of 1e7 particles", emit([](ps::nozzle& n) { n.settings.rate = 10; }, real(1)), "nozzle.rate", "particles due",
       "settings.max_particles = 10000"},
      {"a flow of infinitely many particles", emit([](ps::nozzle& n) { n.settings.rate = 1; }, real(1e30)), "nozzle.rate",
       "1e+36 particles due"},
      {"a disc of 1e14 lattice points", [&] { (void)ps::nozzle(ok).disc(real(1e-6)); }, "nozzle.radius", "0.01 m at spacing 1e-06 m",
       "shapes::max_points"},
      {"a disc at spacing zero", [&] { (void)ps::nozzle(ok).disc(0); }, "nozzle.radius", "at spacing 0 m"},
  };
  CHECK(run_unchanged(sim, cases) == 21);
  // A failed emit leaves the nozzle as it was too.
  ps::nozzle held(ok);
  held.settings.material = 9;
  CHECK_THROWS_AS(held.emit(sim, real(1)), ps::config_error);
  CHECK(held.owed() == 0);
  CHECK(held.emitted() == 0);
  CHECK(held.elapsed() == 0);
  CHECK(held.settings.position == ok.position);
  ps::nozzle good(ok);
  CHECK(good.emit(sim, real(0.05)) > 0);  // the same simulation still takes a good call
}
