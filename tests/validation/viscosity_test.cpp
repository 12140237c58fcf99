// Known-answer validation of the viscosity policies: Poiseuille and Couette flow between boundary plates
// (reference/validation.md), for viscosity::explicit_laplacian and viscosity::implicit.
//
// The grid has no periodic axes, so the channel is a finite slab of fluid between two plates that extend
// past it: long in x (the flow direction) and z, free surfaces at its x and z ends. A free surface at a
// z end is a symmetry plane of u_x(y) (zero shear), so only the x ends disturb the flow, over about one
// channel width; the profile is measured in a middle window (|x - x_centre| < 8 s, |z - z_centre| < 2.5 s)
// binned by y rows and compared with the analytic series at an early time (0.1 L^2/nu) and a late one (0.3 L^2/nu,
// where the profile is within a few percent of steady; until 2026-12 it was 0.5 L^2/nu, which cost 40% more
// sub-steps at the explicit limit).
//
// Where the wall is: the fluid fills y in [0, L] (rows at s/2 ... L - s/2), the wall particles start at
// y = -s/2 and L + s/2. The wall coupling treats a wall particle as fluid at the wall velocity, so the
// no-slip plane is the first wall row, not the midpoint: the analytic solution is taken for the width L + s
// with y measured from the first bottom wall row. (Against width L the simulated Poiseuille centre speed of
// the previous Brookshaw operator was 15% high, (13/12)^2 = 1.17 predicted.)
//
// The central operator (forces/viscosity.hpp) against the previous Brookshaw operator, error / u_ref early | late
// (0.5 L^2/nu): Poiseuille explicit 0.000 | 0.024 (was 0.003 | 0.014), implicit 2e-4 s 0.002 | 0.023 (0.001 | 0.013),
// implicit 4e-3 s 0.040 | 0.023 (0.039 | 0.008); Couette explicit 0.003 | 0.011 (0.001 | 0.001), implicit 2e-4 s
// 0.003 | 0.011 (0.004 | 0.001), implicit 4e-3 s 0.035 | 0.010 (0.038 | 0.004). The late (near-steady) profiles
// are about 1% of u_ref further off; scaling the wall coupling (wall_friction 0.9) halves the late error but
// triples the early one, so the coupling is left as it is and the tolerances are unchanged. At the late time
// 0.3 L^2/nu the late errors are: Poiseuille explicit 0.003, implicit 2e-4 s 0.003, 4e-3 s 0.015; Couette explicit
// 0.015, implicit 2e-4 s 0.015, 4e-3 s 0.012 (float, Release).
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include <paintsph/paintsph.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr double pi = std::numbers::pi;

double poiseuille(double y, double t, double f, double nu, double l) {
  double u = f / (2 * nu) * y * (l - y);
  for (int n = 0; n < 200; ++n) {
    const double k = 2 * n + 1;
    u -= 4 * f * l * l / (nu * pi * pi * pi * k * k * k) * std::sin(k * pi * y / l) * std::exp(-k * k * pi * pi * nu * t / (l * l));
  }
  return u;
}

double couette(double y, double t, double v0, double nu, double l) {
  double u = v0 * y / l;
  for (int n = 1; n < 400; ++n) {
    const double sign = (n % 2) ? -1.0 : 1.0;
    u += 2 * v0 * sign / (n * pi) * std::sin(n * pi * y / l) * std::exp(-nu * n * n * pi * pi * t / (l * l));
  }
  return u;
}

constexpr int rows = 12;              // channel width in spacings
constexpr real spacing = real(1e-3);  // m
constexpr real l = rows * spacing;    // channel width, m
constexpr real nu = real(1e-3);       // m^2/s
constexpr real u_ref = real(0.01);    // Poiseuille u_max = Couette plate speed, m/s

template <class Viscosity>
auto make_channel(real force, real dt, const typename Viscosity::settings_type& vs) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, Viscosity>;
  ps::simulation_settings st;
  st.spacing = spacing;
  st.gravity = vec3(force, 0, 0);
  st.fixed_dt = dt;
  st.max_dt = dt;
  ps::fluid_material m;
  m.kinematic_viscosity = nu;
  const real len = 40 * spacing, wid = 10 * spacing;
  return ps::simulation_builder<pol>{}
      .settings(st)
      .viscosity(vs)
      .add_fluid(m, ps::shapes::box(vec3(0, 0, 0), vec3(len, l, wid)))
      .add_wall(ps::shapes::box(vec3(-10 * spacing, -3 * spacing, -3 * spacing), vec3(len + 10 * spacing, 0, wid + 3 * spacing)))
      .add_wall(ps::shapes::box(vec3(-10 * spacing, l, -3 * spacing), vec3(len + 10 * spacing, l + 3 * spacing, wid + 3 * spacing)))
      .build();
}

struct profile_error {
  double max = 0;  // max over rows of |u - u_exact| / u_ref
  double rms = 0;
};

template <class Sim, class Exact>
profile_error measure(const Sim& sim, Exact&& exact) {
  const auto x = sim.particles().positions();
  const auto v = sim.particles().velocities();
  double xc = 0;
  for (const auto& p : x) xc += static_cast<double>(p.x());
  xc /= static_cast<double>(x.size());
  std::vector<double> su(rows, 0), sy(rows, 0), cnt(rows, 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::abs(static_cast<double>(x[i].x()) - xc) > 8 * spacing || std::abs(x[i].z() - 5 * spacing) > real(2.5) * spacing) continue;
    const int b = static_cast<int>(std::floor(x[i].y() / spacing));
    if (b < 0 || b >= rows) continue;
    su[b] += static_cast<double>(v[i].x());
    sy[b] += static_cast<double>(x[i].y());
    cnt[b] += 1;
  }
  profile_error e;
  std::string line;
  for (int b = 0; b < rows; ++b) {
    REQUIRE(cnt[b] > 0);
    const double u = su[b] / cnt[b], y = sy[b] / cnt[b];
    const double ue = exact(y + static_cast<double>(spacing) / 2);
    const double d = std::abs(u - ue) / static_cast<double>(u_ref);
    e.max = std::max(e.max, d);
    e.rms += d * d;
    line += fmt::format(" {:.3f}/{:.3f}", u / static_cast<double>(u_ref), ue / static_cast<double>(u_ref));
  }
  e.rms = std::sqrt(e.rms / rows);
  fmt::print("  t = {:.4f} s, u/u_ref sph/exact per row:{}\n", static_cast<double>(sim.time()), line);
  return e;
}

// The sub-steps: the explicit viscous limit dt_factor h^2 / nu (0.015 h^2 / nu = 6e-5 s), and for the implicit
// solver the steps the Brookshaw operator's tests used, 2e-4 s and 4e-3 s (0.05 and 1 h^2 / nu).
real explicit_limit() {
  const real h = 2 * spacing;
  return ps::viscosity::explicit_laplacian{}.settings.dt_factor * h * h / nu;
}

template <class Viscosity>
void run_poiseuille(const char* name, real dt, double tol_early, double tol_late, const typename Viscosity::settings_type& vs = {}) {
  const real h = 2 * spacing;
  const real dt_multiple = dt / (h * h / nu);
  const real force = 8 * nu * u_ref / ((l + spacing) * (l + spacing));
  auto sim = make_channel<Viscosity>(force, dt, vs);
  const double diffusion_time = static_cast<double>((l + spacing) * (l + spacing) / nu);
  fmt::print("Poiseuille, {}, dt = {:.3f} h^2/nu ({:.2e} s):\n", name, static_cast<double>(dt_multiple), static_cast<double>(dt));
  profile_error early, late;
  for (const double frac : {0.1, 0.3}) {
    const real t_target = static_cast<real>(frac * diffusion_time);
    while (sim.time() < t_target - dt / 2) {
      const auto r = sim.advance(dt);
      REQUIRE_FALSE(r.non_finite_state);
    }
    const double t = static_cast<double>(sim.time());
    const auto e = measure(sim, [&](double y) { return poiseuille(y, t, force, nu, l + spacing); });
    (frac < 0.2 ? early : late) = e;
  }
  fmt::print("  error / u_max: early max {:.3f} rms {:.3f}; late max {:.3f} rms {:.3f}\n", early.max, early.rms, late.max, late.rms);
  CHECK(early.max < tol_early);
  CHECK(late.max < tol_late);
}

template <class Viscosity>
void run_couette(const char* name, real dt, double tol_early, double tol_late, const typename Viscosity::settings_type& vs = {}) {
  const real h = 2 * spacing;
  const real dt_multiple = dt / (h * h / nu);
  auto sim = make_channel<Viscosity>(0, dt, vs);
  auto& b = sim.boundary();
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.positions[k].y() > l) b.velocities[k] = vec3(u_ref, 0, 0);
  const double diffusion_time = static_cast<double>((l + spacing) * (l + spacing) / nu);
  fmt::print("Couette, {}, dt = {:.3f} h^2/nu ({:.2e} s):\n", name, static_cast<double>(dt_multiple), static_cast<double>(dt));
  profile_error early, late;
  for (const double frac : {0.1, 0.3}) {
    const real t_target = static_cast<real>(frac * diffusion_time);
    while (sim.time() < t_target - dt / 2) {
      const auto r = sim.advance(dt);
      REQUIRE_FALSE(r.non_finite_state);
    }
    const double t = static_cast<double>(sim.time());
    const auto e = measure(sim, [&](double y) { return couette(y, t, u_ref, nu, l + spacing); });
    (frac < 0.2 ? early : late) = e;
  }
  fmt::print("  error / V0: early max {:.3f} rms {:.3f}; late max {:.3f} rms {:.3f}\n", early.max, early.rms, late.max, late.rms);
  CHECK(early.max < tol_early);
  CHECK(late.max < tol_late);
}

}  // namespace

TEST_CASE("Poiseuille flow with explicit viscosity", "[validation][viscosity][long]") {
  run_poiseuille<ps::viscosity::explicit_laplacian>("explicit", explicit_limit(), 0.02, 0.05);
}

TEST_CASE("Poiseuille flow with implicit viscosity", "[validation][viscosity][long]") {
  run_poiseuille<ps::viscosity::implicit>("implicit", real(2e-4), 0.02, 0.05);
  run_poiseuille<ps::viscosity::implicit>("implicit", real(4e-3), 0.06, 0.05);
}

TEST_CASE("Couette flow with explicit viscosity", "[validation][viscosity][long]") {
  run_couette<ps::viscosity::explicit_laplacian>("explicit", explicit_limit(), 0.02, 0.02);
}

TEST_CASE("Couette flow with implicit viscosity", "[validation][viscosity][long]") {
  run_couette<ps::viscosity::implicit>("implicit", real(2e-4), 0.02, 0.02);
  run_couette<ps::viscosity::implicit>("implicit", real(4e-3), 0.06, 0.02);
}
