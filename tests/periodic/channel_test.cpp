// Start-up of plane Couette and Poiseuille flow from rest in a channel periodic in x (the flow direction) and z,
// between two boundary plates of 3 particle layers (y), compared with the Fourier-series solutions:
// viscosity::explicit_laplacian with pressure::none (which holds the density to 1e-5 in the start-up; PCISPH at the explicit
// step adds rounding noise, see docs/validation.md) and viscosity::implicit at 8 times the explicit step with PCISPH
// at its defaults; no gravity but the body force.
//
// Geometry: fluid rows at y = (j + 1/2) s, j = 0 .. rows - 1; plate rows at y = -s/2, -3s/2, -5s/2 and
// rows s + s/2, ...; the periodic box is 6 x 6 spacings in x and z (3 supports, the least allowed). The plates do not move
// (settings.move_boundaries = false); the top plate of the Couette case carries the velocity U in
// boundary_set::velocities, which the wall term of the central viscosity reads as the velocity of a fluid
// particle at the wall particle's position.
//
// Where the no-slip holds: the wall term treats each wall particle like a fluid particle moving with the wall,
// so the discrete operator sees the fluid lattice continued by the plate lattice, and a linear profile through
// the fluid rows that reaches the wall velocity at the first plate row (u = U (y + s/2) / (W), W = (rows + 1) s)
// is an exact steady state of the interior rows and of the rows next to the plates (the plate particles beyond
// the first row only see rows at which the profile is still linear). So the analytic solution is taken for the
// width W = (rows + 1) s with y measured from the first bottom plate row (as in tests/validation/viscosity_test.cpp).
// Taking the wall half a spacing outside the last fluid row instead (width rows s, the midpoint) makes the
// Couette error about 1 / (2 (rows + 1)) at the rows next to the plates: 3.8% at 12 rows.
//
// Error norm: max over all fluid rows (including the rows next to the plates) and over the comparison times of
// |<u_x>_row - u_exact(y_row, t)| / U, with <u_x>_row the mean over the row's particles, u_exact the series solution of
// the start-up from rest (series_solution below) and U the plate speed (Couette) or the analytic steady centre speed
// (Poiseuille). The visible cases compare at t = 0.05 and 0.1 W^2 / nu: the slowest mode, exp(-pi^2 nu t / W^2), is then
// at 0.61 and 0.37 of its start, and its amplitude is the most sensitive to the viscosity near t = W^2 / (pi^2 nu); a
// viscosity 10% off moves the series profile by 2.3% of U at 0.1 W^2 / nu in both flows (the steady Couette profile
// does not depend on the viscosity at all). The hidden studies run to 0.8 W^2 / nu (the slowest mode below 5e-4 U),
// near the steady state, and compare there.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include <paintsph/paintsph.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real s = real(0.002);  // spacing, m
constexpr real nu = real(0.02);  // kinematic viscosity, m^2/s
constexpr int width_xz = 6;      // periodic extent in x and z, spacings

constexpr real default_reynolds = real(0.005);  // u_ref W / nu

// Comparison times, in units of W^2 / nu: the start-up (the visible cases) and the near-steady state (the hidden studies).
const std::vector<double> start_up_times = {0.05, 0.1};
const std::vector<double> steady_times = {0.8};

enum class flow { couette, poiseuille };

struct result {
  double max_error = 0;   // max over the comparison times and rows of |u - u_exact(y, t)| / u_ref
  double seconds = 0;     // wall-clock time of the run, s
  std::size_t steps = 0;  // sub-steps
  double density = 0;     // max |rho / rho0 - 1| at the end
};

// Start-up from rest of the flow between walls at y' = 0 and y' = w (y' = y + s/2), series solution at time t:
// Couette (top wall at u_ref): u = u_ref (y'/w - sum_n 2 (-1)^(n+1) / (n pi) sin(n pi y'/w) exp(-n^2 pi^2 nu t / w^2));
// Poiseuille (body force f): u = f y' (w - y') / (2 nu) - sum_(n odd) 4 f w^2 / (nu n^3 pi^3) sin(n pi y'/w) exp(-n^2 pi^2 nu t / w^2).
double series_solution(flow kind, double y, double t, double w, double u_ref, double force) {
  const double pi = 3.14159265358979323846, yw = y + static_cast<double>(s) / 2, n_u = static_cast<double>(nu);
  double u = kind == flow::couette ? u_ref * yw / w : force / (2 * n_u) * yw * (w - yw);
  for (int n = 1; n <= 400; ++n) {
    const double k = n * pi / w, decay = std::exp(-k * k * n_u * t);
    if (decay < 1e-17) break;
    if (kind == flow::couette)
      u -= u_ref * 2 * (n % 2 == 1 ? 1 : -1) / (n * pi) * std::sin(k * yw) * decay;
    else if (n % 2 == 1)
      u -= 4 * force * w * w / (n_u * n * n * n * pi * pi * pi) * std::sin(k * yw) * decay;
  }
  return u;
}

template <class Viscosity, class Pressure = ps::pressure::pcisph>
result run_channel(flow kind, int rows, real dt_over_limit, const std::vector<double>& times, real reynolds = default_reynolds) {
  using pol = ps::policies<ps::neighbor::uniform_grid, Pressure, Viscosity>;
  const real l = static_cast<real>(rows) * s;
  const real w = l + s;  // distance between the first plate rows, m
  const real h = 2 * s;
  const real u_ref = reynolds * nu / w;  // plate speed (Couette) and centre speed (Poiseuille), m/s
  const real dt = dt_over_limit * ps::viscosity::explicit_laplacian{}.settings.dt_factor * h * h / nu;
  const real force = kind == flow::poiseuille ? 8 * nu * u_ref / (w * w) : real(0);
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3(force, 0, 0);
  st.fixed_dt = dt;
  st.max_dt = dt;
  st.move_boundaries = false;
  st.periodic = {true, false, true};
  const real lx = width_xz * s;
  st.domain = ps::aabb{vec3(0, -6 * s, 0), vec3(lx, l + 6 * s, lx)};
  ps::fluid_material m;
  m.kinematic_viscosity = nu;
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .add_fluid(m, ps::shapes::box(vec3(0, 0, 0), vec3(lx, l, lx)))
                 .add_wall(ps::shapes::box(vec3(0, -3 * s, 0), vec3(lx, 0, lx)))
                 .add_wall(ps::shapes::box(vec3(0, l, 0), vec3(lx, l + 3 * s, lx)))
                 .build();
  if (kind == flow::couette) {
    auto& b = sim.boundary();
    for (std::size_t k = 0; k < b.size(); ++k)
      if (b.positions[k].y() > l) b.velocities[k] = vec3(u_ref, 0, 0);
  }
  const double diffusion_time = static_cast<double>(w * w / nu);  // W^2 / nu, s
  auto exact = [&](double y, double t) {
    return series_solution(kind, y, t, static_cast<double>(w), static_cast<double>(u_ref), static_cast<double>(force));
  };
  auto profile = [&] {
    std::vector<double> u(static_cast<std::size_t>(rows), 0), y(u.size(), 0), count(u.size(), 0);
    const auto x = sim.particles().positions();
    const auto v = sim.particles().velocities();
    for (std::size_t i = 0; i < x.size(); ++i) {
      const int j = static_cast<int>(std::floor(x[i].y() / s));
      if (j < 0 || j >= rows) continue;
      const auto jj = static_cast<std::size_t>(j);
      u[jj] += static_cast<double>(v[i].x());
      y[jj] += static_cast<double>(x[i].y());
      count[jj] += 1;
    }
    for (std::size_t j = 0; j < u.size(); ++j) {
      u[j] /= std::max(count[j], 1.0);
      y[j] /= std::max(count[j], 1.0);
    }
    return std::pair{u, y};
  };
  result res;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> errors;
  for (const double tau : times) {
    while (sim.time() < tau * diffusion_time - 0.5 * static_cast<double>(dt)) {
      const auto r = sim.advance(static_cast<double>(dt));
      REQUIRE_FALSE(r.non_finite_state);
      res.steps += r.substeps;
    }
    const double t = sim.time();
    const auto [u, y] = profile();
    double error = 0;
    for (std::size_t j = 0; j < u.size(); ++j) error = std::max(error, std::abs(u[j] - exact(y[j], t)) / static_cast<double>(u_ref));
    errors.push_back(error);
    res.max_error = std::max(res.max_error, error);
    if (std::getenv("PAINTSPH_PRINT_PROFILE") != nullptr) {
      fmt::print("  t = {:.3f} W^2/nu, max |u - u_exact| / U = {:.4f}\n", t / diffusion_time, error);
      for (std::size_t j = 0; j < u.size(); ++j)
        fmt::print("    row {:2d} y = {:.5f} m: u / U = {:.4f}, exact {:.4f}\n", j, y[j], u[j] / static_cast<double>(u_ref),
                   exact(y[j], t) / static_cast<double>(u_ref));
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const real rho : sim.particles().densities())
    res.density = std::max(res.density, std::abs(static_cast<double>(rho / m.rest_density) - 1));
  std::string at;
  for (std::size_t k = 0; k < times.size(); ++k) at += fmt::format("{}{:.3g}: {:.4f}", k == 0 ? "" : ", ", times[k], errors[k]);
  fmt::print(
      "{} {} pressure {}, {} rows, Re {:.3g}, dt = {:.2f} x explicit limit: {} sub-steps in {:.2f} s; max |u - u_exact| / U = {:.4f} "
      "(at t / (W^2/nu) = {}), max |rho/rho0 - 1| = {:.1e}\n",
      kind == flow::couette ? "Couette" : "Poiseuille", std::is_same_v<Viscosity, ps::viscosity::implicit> ? "implicit" : "explicit",
      std::is_same_v<Pressure, ps::pressure::none> ? "none" : "pcisph", rows, static_cast<double>(reynolds),
      static_cast<double>(dt_over_limit), res.steps, res.seconds, res.max_error, at, res.density);
  return res;
}

}  // namespace

TEST_CASE("periodic start-up Couette flow with explicit viscosity within 2% of the series solution", "[periodic][validation]") {
  const result r = run_channel<ps::viscosity::explicit_laplacian, ps::pressure::none>(flow::couette, 12, 1, start_up_times);
  CHECK(r.max_error < 0.02);
}

TEST_CASE("periodic start-up Poiseuille flow with explicit viscosity within 2% of the series solution", "[periodic][validation]") {
  const result r = run_channel<ps::viscosity::explicit_laplacian, ps::pressure::none>(flow::poiseuille, 12, 1, start_up_times);
  CHECK(r.max_error < 0.02);
}

TEST_CASE("periodic start-up Couette flow with implicit viscosity within 2% of the series solution", "[periodic][validation]") {
  const result r = run_channel<ps::viscosity::implicit>(flow::couette, 12, 8, start_up_times);
  CHECK(r.max_error < 0.02);
}

TEST_CASE("periodic start-up Poiseuille flow with implicit viscosity within 2% of the series solution", "[periodic][validation]") {
  const result r = run_channel<ps::viscosity::implicit>(flow::poiseuille, 12, 8, start_up_times);
  CHECK(r.max_error < 0.02);
}

// Resolution sweep (hidden): 8, 12, 16 and 24 rows across the channel, both flows, explicit viscosity. The error
// must not grow with refinement. Run: build/<dir>/tests/test_periodic "[.channel_sweep]"
// Lattice strain (hidden): the same channels at Reynolds numbers 0.005, 0.05 and 0.5 (u_ref W / nu), where the
// accumulated strain at the plates over the run is 0.016, 0.16 and 1.6 (Poiseuille) and the error grows with it.
// Run: build/<dir>/tests/test_periodic "[.channel_strain]"
TEST_CASE("periodic channel lattice strain study", "[.channel_strain]") {
  for (const flow kind : {flow::couette, flow::poiseuille})
    for (const real re : {real(0.005), real(0.05), real(0.5)}) {
      run_channel<ps::viscosity::explicit_laplacian, ps::pressure::none>(kind, 12, 1, steady_times, re);
      run_channel<ps::viscosity::explicit_laplacian>(kind, 12, 1, steady_times, re);
      run_channel<ps::viscosity::implicit>(kind, 12, 8, steady_times, re);
    }
}

TEST_CASE("periodic channel resolution sweep", "[.channel_sweep]") {
  for (const flow kind : {flow::couette, flow::poiseuille}) {
    double previous = 1;
    for (const int rows : {8, 12, 16, 24}) {
      const result r = run_channel<ps::viscosity::explicit_laplacian, ps::pressure::none>(kind, rows, 1, steady_times);
      run_channel<ps::viscosity::implicit>(kind, rows, 8, steady_times);
      CHECK(r.max_error <= previous + 1e-3);
      previous = r.max_error;
    }
  }
}
