// Decay of a shear wave u_x = U cos(k y) under the central viscosity (forces/viscosity.hpp,
// forces/implicit_viscosity.hpp): the amplitude falls as exp(-nu k^2 t), tau = 1 / (nu k^2). A block of two
// wavelengths in y (lambda = 20 spacings, k h = 0.63), zero gravity and pressure::none (the flow is
// divergence-free and the particles stay on their lattice rows).
//
// The block's free surfaces are stress-free planes of cos(k y) in the continuum, but their particles miss
// half their neighbours and decay at about half the rate; the lag spreads inward by diffusion, sqrt(nu t).
// In a 14-spacing-wide block it halved the fitted rate over one tau. So the block is 32 spacings wide in x
// and z, the amplitude is projected on cos(k y) over the interior (at least 5 supports from the x and z
// surfaces, the middle wavelength in y) and the rate is fitted to log A(t) over t in [0.05, 0.25] tau,
// before the surface lag arrives (fitted over [0.05, 0.5] tau with a 40-spacing block it drifted 0.5% lower).
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include <paintsph/paintsph.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real s = real(0.001);           // spacing, m
constexpr int nx = 32, ny = 40, nz = 32;  // two wavelengths in y
constexpr real nu = real(0.01);           // m^2/s
constexpr real amplitude = real(1e-3);    // U, m/s

template <class Viscosity>
double decay_rate(const char* name, real fixed_dt, bool calibrated = true) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::none, Viscosity>;
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3::Zero();
  st.fixed_dt = fixed_dt;
  ps::fluid_material m;
  m.kinematic_viscosity = nu;
  typename Viscosity::settings_type vs;
  vs.lattice_calibrated = calibrated;
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .viscosity(vs)
                 .add_fluid(m, ps::shapes::box(vec3::Zero(), vec3(nx * s, ny * s, nz * s)))
                 .build();
  const double k = 2 * std::numbers::pi * 2 / (ny * static_cast<double>(s));
  {
    const auto x = sim.particles().positions();
    const auto v = sim.particles().velocities();
    for (std::size_t i = 0; i < x.size(); ++i)
      v[i] = vec3(amplitude * static_cast<real>(std::cos(k * static_cast<double>(x[i].y()))), 0, 0);
  }
  const real h = 2 * s;
  auto project = [&] {
    const auto x = sim.particles().positions();
    const auto v = sim.particles().velocities();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const vec3 p = x[i];
      if (std::abs(p.y() - ny * s / 2) > ny * s / 4) continue;
      if (std::abs(p.x() - nx * s / 2) > nx * s / 2 - 5 * h || std::abs(p.z() - nz * s / 2) > nz * s / 2 - 5 * h) continue;
      const double c = std::cos(k * static_cast<double>(p.y()));
      num += static_cast<double>(v[i].x()) * c;
      den += c * c;
    }
    return num / den;
  };
  const double rate0 = static_cast<double>(nu) * k * k, tau = 1 / rate0;
  // Least-squares slope of log A(t) over t in [0.05, 0.25] tau.
  double st_ = 0, sa = 0, stt = 0, sta = 0;
  int cnt = 0;
  std::size_t substeps = 0;
  const int frames = 20;
  for (int f = 1; f <= frames; ++f) {
    const auto r = sim.advance(static_cast<real>(0.25 * tau / frames));
    REQUIRE_FALSE(r.non_finite_state);
    substeps += r.substeps;
    const double t = static_cast<double>(sim.time());
    if (t < 0.05 * tau) continue;
    const double la = std::log(project() / static_cast<double>(amplitude));
    st_ += t;
    sa += la;
    stt += t * t;
    sta += t * la;
    ++cnt;
  }
  const double slope = (cnt * sta - st_ * sa) / (cnt * stt - st_ * st_);
  const double ratio = -slope / rate0;
  fmt::print("shear wave ({} particles, lambda = {} spacings), {}{}: decay rate / (nu k^2) = {:.4f} (nu k^2 = {:.1f} 1/s, {} sub-steps)\n",
             sim.particles().size(), ny / 2, name, calibrated ? "" : " with the literature factor 10", ratio, rate0, substeps);
  return ratio;
}

}  // namespace

TEST_CASE("shear wave decays at nu k^2 with explicit viscosity", "[viscosity]") {
  const double ratio = decay_rate<ps::viscosity::explicit_laplacian>("explicit", 0);
  CHECK(std::abs(ratio - 1) < 0.02);
  // The uncalibrated factor 2 (d + 2) = 10 on the cubic lattice: about 0.7 (lattice_central_factor()).
  // (The explicit step is 0.015 h^2 / nu: nu k^2 dt = 0.006, forward Euler's rate error +0.3%.)
  const double literature = decay_rate<ps::viscosity::explicit_laplacian>("explicit", 0, false);
  CHECK(literature < 0.8);
}

TEST_CASE("shear wave decays at nu k^2 with implicit viscosity", "[viscosity]") {
  // dt = 5e-6 s: nu k^2 dt = 0.005, so backward Euler's own rate error ln(1 + x) / x - 1 is -0.25%.
  const double ratio = decay_rate<ps::viscosity::implicit>("implicit", real(5e-6));
  CHECK(std::abs(ratio - 1) < 0.02);
}
