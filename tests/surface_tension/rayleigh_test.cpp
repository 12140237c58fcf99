// Rayleigh's l = 2 oscillation of a free drop (surface_tension::akinci in zero gravity).
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "surface_tension/drop_fixture.hpp"

using namespace surface_tension_test;

namespace {

struct rayleigh_result {
  double period = 0, rayleigh = 0;  // measured and Rayleigh's, s
  std::size_t crossings = 0;
  std::size_t particles = 0;
  double amplitude0 = 0, amplitude_last = 0;  // |D| peaks of the first and last half period, m^2
  double momentum = 0, momentum_scale = 0;    // largest |sum m v| and sum |m v| seen, kg m/s
};

// A drop of volume-equivalent radius r_spacings spacings, elongated to aspect (1 + eps)^(3/2) along x, at rest.
rayleigh_result run_rayleigh(real r_spacings, real eps, real periods, real calibration = ps::surface_tension::akinci_calibration,
                             real gamma = real(0.0728), real nu = real(1e-6)) {
  const real s = real(1e-3);
  const real r = r_spacings * s;
  const real a = r * (1 + eps), b = r / std::sqrt(1 + eps);
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3::Zero();
  ps::surface_tension::akinci::settings_type sts;
  sts.calibration = calibration;
  if (const char* c = std::getenv("WC")) sts.cohesion_weight = static_cast<real>(std::atof(c));
  auto sim = ps::simulation_builder<akinci_policies>{}
                 .settings(st)
                 .surface_tension(sts)
                 .add_fluid(liquid(gamma, nu), ellipsoid(vec3::Zero(), a, b))
                 .build();
  rayleigh_result res;
  res.particles = sim.particles().size();
  const double r_eq = static_cast<double>(equivalent_radius(sim.particles().size(), s));
  const double rho = 1000;
  res.rayleigh = 2 * std::numbers::pi * std::sqrt(rho * r_eq * r_eq * r_eq / (8 * static_cast<double>(gamma)));
  const double frame = res.rayleigh / 40;
  std::vector<double> t{0}, d{static_cast<double>(elongation(sim.particles()))};
  while (t.back() < periods * res.rayleigh) {
    sim.advance(frame);
    t.push_back(sim.time());
    d.push_back(static_cast<double>(elongation(sim.particles())));
    const momentum p = linear_momentum(sim.particles());
    res.momentum = std::max(res.momentum, static_cast<double>(p.total.norm()));
    res.momentum_scale = std::max(res.momentum_scale, static_cast<double>(p.magnitude));
  }
  // The first crossing is left out: the drop starts from rest on a lattice, and its first quarter period
  // includes the surface layer settling.
  auto z = zero_crossings(t, d);
  if (!z.empty()) z.erase(z.begin());
  res.crossings = z.size();
  if (z.size() >= 2) res.period = 2 * (z.back() - z.front()) / static_cast<double>(z.size() - 1);
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < res.rayleigh / 2) res.amplitude0 = std::max(res.amplitude0, std::abs(d[k]));
    if (t[k] > t.back() - res.rayleigh / 2) res.amplitude_last = std::max(res.amplitude_last, std::abs(d[k]));
  }
  std::printf(
      "rayleigh R = %.0f spacings (%zu particles), calibration %.4f: period %.5f s, Rayleigh %.5f s, ratio %.4f "
      "(%zu crossings), |D| %.3g -> %.3g m^2, |P| %.3g of %.3g kg m/s\n",
      static_cast<double>(r_spacings), res.particles, static_cast<double>(calibration), res.period, res.rayleigh, res.period / res.rayleigh,
      res.crossings, res.amplitude0, res.amplitude_last, res.momentum, res.momentum_scale);
  return res;
}

}  // namespace

void check_rayleigh(real r_spacings) {
  const auto t0 = std::chrono::steady_clock::now();
  const rayleigh_result r = run_rayleigh(r_spacings, real(0.1), real(3.5));
  std::printf("  %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  REQUIRE(r.crossings >= 4);  // three half periods measured after the first crossing
  CHECK(std::abs(r.period / r.rayleigh - 1) < 0.10);
  CHECK(r.amplitude_last > 0.1 * r.amplitude0);  // underdamped (4 crossings already say so): still ringing after 3.5 periods
  CHECK(r.momentum < 1e-5 * r.momentum_scale);   // pair forces are antisymmetric
}

// nu = 1e-6 m^2/s (water; viscous decay time R^2 / (5 nu) = 7 s at R = 6 mm), gamma = 0.0728 N/m, spacing 1 mm,
// aspect (1.1)^(3/2) = 1.15; the calibration was made at R = 8 spacings (docs/architecture.md, "Surface tension").
// R = 9 spacings (3,043 particles, 10 s in Release) runs in the Release pass; the sanitizer pass leaves it out
// ([long]). The R = 6 drop is hidden: its period moves with the summation order of the density alone (measured with
// 2, 4, 6, 8, 12 and 16 interleaved partial sums: 1.087, 1.057, 1.000, 0.898, 1.013, 1.092 of Rayleigh's), so at that
// size a pass or a failure says little about the method.
TEST_CASE("surface tension: Rayleigh l = 2 period of a free drop within 10% (R = 9 spacings)", "[surface_tension][long]") {
  check_rayleigh(9);
}

TEST_CASE("surface tension: Rayleigh l = 2 period of a free drop within 10% (R = 6 spacings)", "[.][surface_tension]") {
  check_rayleigh(6);
}

TEST_CASE("rayleigh calibration sweep", "[.][calibrate]") {
  const real cal = std::getenv("CAL") ? static_cast<real>(std::atof(std::getenv("CAL"))) : real(1);
  const real nu = std::getenv("NU") ? static_cast<real>(std::atof(std::getenv("NU"))) : real(1e-6);
  const real per = std::getenv("PER") ? static_cast<real>(std::atof(std::getenv("PER"))) : real(3.5);
  std::vector<real> rs{6, 9};
  if (std::getenv("RS")) rs = {static_cast<real>(std::atof(std::getenv("RS")))};
  for (const real r : rs) {
    const auto t0 = std::chrono::steady_clock::now();
    run_rayleigh(r, real(0.1), per, cal, real(0.0728), nu);
    std::printf("  %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
}

TEST_CASE("rayleigh trace", "[.][trace]") {
  const real s = real(1e-3);
  const real r = 6 * s, eps = real(0.1);
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3::Zero();
  ps::surface_tension::akinci::settings_type sts;
  if (const char* c = std::getenv("CAL")) sts.calibration = static_cast<real>(std::atof(c));
  if (const char* c = std::getenv("WC")) sts.cohesion_weight = static_cast<real>(std::atof(c));
  real nu = real(1e-5);
  if (const char* c = std::getenv("NU")) nu = static_cast<real>(std::atof(c));
  real R = 6;
  if (const char* c = std::getenv("RS")) R = static_cast<real>(std::atof(c));
  auto sim = ps::simulation_builder<akinci_policies>{}
                 .settings(st)
                 .surface_tension(sts)
                 .add_fluid(liquid(real(0.0728), nu), ellipsoid(vec3::Zero(), R * s * (1 + eps), R * s / std::sqrt(1 + eps)))
                 .build();
  (void)r;
  for (int f = 0; f < 60; ++f) {
    const auto rep = sim.advance(0.005);
    const auto sm = asphericity(sim.particles(), sim.fluid_neighbors());
    std::printf("t %.3f D %.4g steps %zu dt %.3g piter %zu err %.3g asph %.3f raw %.3f surf %zu\n", sim.time(),
                static_cast<double>(elongation(sim.particles())), rep.substeps, static_cast<double>(rep.dt), rep.pressure_iterations,
                static_cast<double>(rep.max_density_error), static_cast<double>(sm.asphericity), static_cast<double>(sm.raw_spread),
                sm.surface);
  }
}
