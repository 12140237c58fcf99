// libFuzzer target: builds a small scene from fuzzed settings and advances it a few frames. The bytes pick one
// of a fixed set of scenes and policies and every numeric setting: mostly in a sensible range, sometimes a bad
// value (NaN, inf, negative, zero, huge). Every input must end in a config_error from build() or advance(), or in
// a state that is finite unless the step_report says otherwise; never a crash, UB, leak or hang (particle counts
// and sub-steps are bounded so that one input runs in milliseconds).
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <limits>

#include "fuzz_util.hpp"
#include "paintsph/absorption/lucas_washburn.hpp"
#include "paintsph/builder.hpp"
#include "paintsph/diffusion/fick.hpp"
#include "paintsph/pressure/wcsph.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

// Drop, pigments and a sheet of paper: weakly compressible pressure, Fick diffusion, Lucas-Washburn absorption.
using paper_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::wcsph, ps::viscosity::explicit_laplacian,
                                    ps::elasticity::none, ps::diffusion::fick, ps::absorption::lucas_washburn>;

// A value in [lo, hi] (log-uniform when log is set), or about one time in eight a bad one.
real pick(FuzzedDataProvider& in, real lo, real hi, bool log = false) {
  static constexpr std::array<real, 8> bad = {std::numeric_limits<real>::quiet_NaN(),
                                              std::numeric_limits<real>::infinity(),
                                              -std::numeric_limits<real>::infinity(),
                                              0,
                                              -1,
                                              real(1e30),
                                              real(1e-30),
                                              -real(1e-3)};
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) return in.PickValueInArray(bad);
  const real t = in.ConsumeProbability<real>();
  return log ? lo * std::pow(hi / lo, t) : lo + (hi - lo) * t;
}

vec3 pick_vec(FuzzedDataProvider& in, real lo, real hi) { return {pick(in, lo, hi), pick(in, lo, hi), pick(in, lo, hi)}; }

// The settings shared by both scenes; the fluid is a box of at most 4^3 particles in a container of 1-2 layers.
struct common {
  ps::simulation_settings st;
  ps::fluid_material water;
  vec3 box_hi = vec3::Zero(), velocity = vec3::Zero();
  real wall = 0;
  std::array<double, 2> frames{};
};

common decode(FuzzedDataProvider& in) {
  common c;
  c.st.spacing = pick(in, real(1e-4), real(0.1), true);
  c.st.smoothing_ratio = pick(in, real(1.2), real(4));
  c.st.gravity = pick_vec(in, -20, 20);
  c.st.cfl = pick(in, real(1e-3), 1);
  c.st.force_factor = pick(in, real(1e-3), 1);
  c.st.max_dt = pick(in, real(1e-5), real(0.01), true);
  c.st.min_dt = c.st.max_dt * pick(in, real(1e-4), 1, true);
  if (in.ConsumeBool()) c.st.fixed_dt = pick(in, real(1e-5), real(0.01), true);
  c.st.min_substep_fraction = pick(in, real(0.01), 1);
  c.st.max_substeps = in.ConsumeIntegralInRange<std::size_t>(0, 6);  // 0 is out of range
  c.st.reorder_interval = in.ConsumeIntegralInRange<std::size_t>(0, 4);
  c.st.max_particles = in.ConsumeBool() ? 400 : in.ConsumeIntegralInRange<std::size_t>(0, 400);
  c.st.remove_outside = in.ConsumeBool();
  c.st.move_boundaries = in.ConsumeBool();
  c.water.rest_density = pick(in, 100, 3000);
  c.water.kinematic_viscosity = pick(in, real(1e-7), real(1e-1), true);
  c.water.surface_tension = pick(in, 0, real(0.1));
  c.water.diffusivity = pick(in, real(1e-10), real(1e-3), true);
  const std::size_t pigments = in.ConsumeIntegralInRange<std::size_t>(0, 3);
  for (std::size_t k = 0; k < pigments; ++k) c.water.concentrations.push_back(pick(in, 0, 1));
  const real s = std::isfinite(c.st.spacing) && c.st.spacing > 0 ? c.st.spacing : real(0.01);
  for (int a = 0; a < 3; ++a) c.box_hi[a] = s * static_cast<real>(in.ConsumeIntegralInRange<int>(1, 4));
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0) c.box_hi[in.ConsumeIntegralInRange<int>(0, 2)] = pick(in, -1, 1);
  c.velocity = pick_vec(in, -2, 2);
  c.wall = s * pick(in, 0, 2);
  for (double& f : c.frames) f = static_cast<double>(pick(in, real(1e-5), real(0.02), true));
  return c;
}

// Every fluid position and velocity is finite (the report flags a NaN it rolled back: then the state is the
// one before the frame, which is finite too).
template <class Sim>
void check_state(const Sim& sim) {
  for (const vec3& x : sim.particles().positions()) fuzz::require(fuzz::finite(x), "a non-finite position without a flag");
  for (const vec3& v : sim.particles().velocities()) fuzz::require(fuzz::finite(v), "a non-finite velocity without a flag");
  fuzz::require(std::isfinite(sim.time()), "a non-finite simulation time");
}

template <class Sim>
void run(Sim sim, const common& c) {
  check_state(sim);
  for (const double f : c.frames) {
    const ps::step_report r = sim.advance(f);
    fuzz::require(r.substeps <= sim.settings().max_substeps, "more sub-steps than settings.max_substeps");
    if (!(f > 0) || !std::isfinite(f)) fuzz::require(r.invalid_frame_dt, "a bad frame_dt without invalid_frame_dt");
    check_state(sim);
  }
}

void tank(FuzzedDataProvider& in) {
  const common c = decode(in);
  ps::pressure::pcisph::settings_type p;
  p.tolerance = pick(in, real(1e-4), real(0.1), true);
  p.max_iterations = in.ConsumeIntegralInRange<std::size_t>(0, 20);  // 0 is out of range
  ps::simulation_builder<> b;
  b.settings(c.st).pressure(p).add_fluid(c.water, ps::shapes::box(vec3::Zero(), c.box_hi), c.velocity);
  if (in.ConsumeBool()) b.add_wall(ps::shapes::container(vec3::Zero(), c.box_hi, c.wall));
  if (in.ConsumeBool()) b.jitter(pick(in, 0, real(0.3)), in.ConsumeIntegral<std::uint32_t>());
  run(b.build(), c);
}

void paper(FuzzedDataProvider& in) {
  const common c = decode(in);
  ps::pressure::wcsph::settings_type p;
  p.speed_of_sound = pick(in, 1, 50);
  ps::paper_material sheet;
  sheet.capillary_radius = pick(in, real(1e-7), real(1e-4), true);
  sheet.thickness = pick(in, real(1e-4), real(0.02), true);
  sheet.porosity = pick(in, real(0.1), 1);
  ps::absorption::lucas_washburn::settings_type a;
  a.deposition_rate = pick(in, 0, 100);
  const real s = std::isfinite(c.st.spacing) && c.st.spacing > 0 ? c.st.spacing : real(0.01);
  const vec3 lo(-s, -3 * s, -s), hi(c.box_hi.x() + s, -s, c.box_hi.z() + s);
  ps::simulation_builder<paper_policies> b;
  b.settings(c.st).pressure(p).absorption(a).add_fluid(c.water, ps::shapes::box(vec3::Zero(), c.box_hi), c.velocity);
  b.add_paper(sheet, ps::shapes::box(lo, hi));
  run(b.build(), c);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const bool use_paper = in.ConsumeBool();
  (void)fuzz::clear_error([&] { use_paper ? paper(in) : tank(in); });
  return 0;
}
