// viscosity::implicit: backward Euler with the central operator of viscosity::explicit_laplacian, solved by
// block-Jacobi preconditioned CG.
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>

#include "forces/force_fixture.hpp"

using namespace forces_test;

namespace {

ps::fluid_material viscous(real nu) {
  ps::fluid_material m;
  m.kinematic_viscosity = nu;
  return m;
}

// A jittered block over a plate, with a random velocity field.
fixture make_block(real nu, unsigned seed = 2) {
  const real s = real(0.01);
  auto walls = block(14, 3, 14, s, 0, 1, vec3(-2 * s, -3 * s, -2 * s));
  fixture fx(block(10, 10, 10, s, real(0.2), seed), s, viscous(nu), walls);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(real(-1), real(1));
  for (auto& v : fx.fluid.velocities()) v = vec3(u(rng), u(rng), u(rng));
  return fx;
}

}  // namespace

TEST_CASE("implicit viscosity matches explicit viscosity for a small time step", "[viscosity]") {
  const real nu = real(1e-3);
  fixture fx = make_block(nu);
  const real dt = real(1e-3) * real(0.125) * fx.kernel.support() * fx.kernel.support() / nu;
  ps::viscosity::explicit_laplacian ex;
  auto c1 = fx.context(dt);
  ex.apply(c1);
  const std::vector<vec3> a_ex = fx.acceleration;
  std::fill(fx.acceleration.begin(), fx.acceleration.end(), vec3::Zero());
  ps::viscosity::implicit im;
  im.settings.tolerance = real(1e-6);
  auto c2 = fx.context(dt);
  im.apply(c2);
  real num = 0, den = 0;
  for (std::size_t i = 0; i < fx.acceleration.size(); ++i) {
    num += (fx.acceleration[i] - a_ex[i]).squaredNorm();
    den += a_ex[i].squaredNorm();
  }
  const real rel = std::sqrt(num / den);
  INFO("relative difference " << rel << " after " << im.last_solve().iterations << " iterations");
  CHECK(rel < real(0.01));
  CHECK(fx.report.viscosity_iterations == im.last_solve().iterations);
}

TEST_CASE("implicit viscosity converges at large time steps and the warm start saves iterations", "[viscosity]") {
  const real nu = real(0.08);
  fixture fx = make_block(nu);
  const real limit = real(0.125) * fx.kernel.support() * fx.kernel.support() / nu;
  for (const real k : {real(1), real(10), real(100)}) {
    ps::viscosity::implicit im;
    im.settings.max_iterations = 500;
    std::size_t iters[2] = {0, 0};
    for (int step = 0; step < 2; ++step) {
      std::fill(fx.acceleration.begin(), fx.acceleration.end(), vec3::Zero());
      auto ctx = fx.context(k * limit);
      im.apply(ctx);
      iters[step] = im.last_solve().iterations;
      CHECK(im.last_solve().converged);
      CHECK(im.last_solve().residual <= im.settings.tolerance);
    }
    // The second solve of the same system starts from the first one's answer.
    fmt::print("implicit viscosity, dt = {:>5.0f} x viscous limit: {} CG iterations cold, {} warm\n", static_cast<double>(k), iters[0],
               iters[1]);
    CHECK(iters[1] < iters[0]);
  }
}

TEST_CASE("implicit viscosity dissipates kinetic energy and conserves momentum without walls", "[viscosity]") {
  const real s = real(0.01), nu = real(1);
  fixture fx(block(8, 8, 8, s, real(0.2), 4), s, viscous(nu));
  std::mt19937 rng(9);
  std::uniform_real_distribution<real> u(real(-1), real(1));
  for (auto& v : fx.fluid.velocities()) v = vec3(u(rng), u(rng), u(rng));
  const real dt = real(1000) * real(0.125) * fx.kernel.support() * fx.kernel.support() / nu;  // far past the limit
  ps::viscosity::implicit im;
  im.settings.tolerance = real(1e-6);
  im.settings.max_iterations = 2000;
  auto ctx = fx.context(dt);
  im.apply(ctx);
  CHECK(im.last_solve().converged);
  // The central form's pair forces are equal, opposite and along x_ij (weight 2 m_i m_j / (rho_i + rho_j)), so the
  // solve conserves the mass-weighted linear and angular momentum up to its residual, for any densities.
  vec3 q0 = vec3::Zero(), q1 = vec3::Zero(), l0 = vec3::Zero(), l1 = vec3::Zero();
  real e0 = 0, e1 = 0, qscale = 0, lscale = 0;
  const auto v = fx.fluid.velocities();
  const auto x = fx.fluid.positions();
  const auto m = fx.fluid.masses();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const vec3 vn = v[i] + dt * fx.acceleration[i];
    q0 += m[i] * v[i];
    q1 += m[i] * vn;
    qscale += m[i] * v[i].norm();
    l0 += m[i] * x[i].cross(v[i]);
    l1 += m[i] * x[i].cross(vn);
    lscale += m[i] * x[i].norm() * v[i].norm();
    e0 += m[i] * v[i].squaredNorm();
    e1 += m[i] * vn.squaredNorm();
  }
  fmt::print(
      "implicit viscosity at 1000 x the limit ({} CG iterations): |d sum m v| / sum m|v| = {:.2e}, |d sum m x x v| / sum m|x||v| = {:.2e}, "
      "energy ratio {:.2e}\n",
      im.last_solve().iterations, static_cast<double>((q1 - q0).norm() / qscale), static_cast<double>((l1 - l0).norm() / lscale),
      static_cast<double>(e1 / e0));
  CHECK((q1 - q0).norm() / qscale < real(1e-4));
  CHECK((l1 - l0).norm() / lscale < real(1e-4));
  CHECK(e1 < e0);
}

TEST_CASE("implicit viscosity settings validation", "[viscosity]") {
  ps::viscosity::implicit::settings_type st;
  CHECK_NOTHROW(st.validate());
  st.tolerance = 0;
  CHECK_THROWS_AS(st.validate(), ps::config_error);
  st.tolerance = real(1e-4);
  st.min_iterations = 1000;
  CHECK_THROWS_AS(st.validate(), ps::config_error);
}
