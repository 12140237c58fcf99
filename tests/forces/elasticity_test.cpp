// elasticity::von_mises: strain rate, plasticity, elastic force (Eq. 5, Appendix A).
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>

#include "forces/force_fixture.hpp"

using namespace forces_test;
namespace el = ps::elasticity;
using ps::mat3;
using ps::sym3;

namespace {

ps::fluid_material binder(real mu_e = 1, real gamma = real(0.1), real alpha = 1) {
  ps::fluid_material m;
  m.name = "binder";
  m.elasticity = mu_e;
  m.yield_strain = gamma;
  m.elastic_decay = alpha;
  return m;
}

real frob(const mat3& m) { return std::sqrt(m.cwiseAbs2().sum()); }

// Sets u = u0 + A x on every particle.
void set_linear(fixture& fx, const vec3& u0, const mat3& a) {
  const auto x = fx.fluid.positions();
  const auto v = fx.fluid.velocities();
  for (std::size_t i = 0; i < x.size(); ++i) v[i] = u0 + a * x[i];
}

// Largest ||G_i - A|| / ||A|| over the selected particles.
template <class Select>
real gradient_error(fixture& fx, const mat3& a, bool correct, Select&& sel, real* mean = nullptr) {
  el::von_mises vm;
  vm.settings.gradient_correction = correct;
  auto ctx = fx.context(real(1e-4));
  vm.compute_velocity_gradients(ctx);
  real worst = 0, sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < fx.fluid.size(); ++i) {
    if (!sel(i)) continue;
    const real e = frob(vm.gradients()[i] - a) / frob(a);
    worst = std::max(worst, e);
    sum += e;
    ++count;
  }
  if (mean) *mean = count ? sum / static_cast<real>(count) : real(0);
  return worst;
}

}  // namespace

TEST_CASE("strain update below the yield point grows linearly", "[elasticity]") {
  mat3 g = mat3::Zero();
  g(0, 1) = real(2);  // u_x = 2 y: strain rate xy = 1 /s
  sym3 e;
  const real dt = real(1e-3);
  for (int k = 1; k <= 50; ++k) {
    e = el::strain_update(e, g, dt, real(0.1), real(5));
    REQUIRE(e.xy == Approx(real(k) * dt).epsilon(1e-5));
  }
  CHECK(e.xx == 0);
}

TEST_CASE("strain update caps the deviatoric norm at the yield point for fast plastic flow", "[elasticity]") {
  mat3 g = mat3::Zero();
  g(0, 1) = real(2);
  sym3 e;
  for (int k = 0; k < 200; ++k) e = el::strain_update(e, g, real(1e-3), real(0.1), real(1e6));
  CHECK(el::deviatoric_norm(e) == Approx(0.1).epsilon(1e-5));
}

TEST_CASE("strain update relaxes the excess strain at the decay rate", "[elasticity]") {
  const real gamma = real(0.05), alpha = real(4), dt = real(1e-3);
  sym3 e{real(0.1), real(-0.05), real(-0.05), real(0.2), 0, 0};
  e.xx += real(0.3);  // a volumetric part, which plasticity must not touch
  e.yy += real(0.3);
  e.zz += real(0.3);
  const real excess0 = el::deviatoric_norm(e) - gamma;
  for (int k = 1; k <= 500; ++k) {
    e = el::strain_update(e, mat3::Zero(), dt, gamma, alpha);
    const real expect = excess0 * std::exp(-alpha * dt * real(k));
    REQUIRE(el::deviatoric_norm(e) - gamma == Approx(expect).epsilon(1e-4).margin(1e-7));
  }
  CHECK((e.xx + e.yy + e.zz) / 3 == Approx(0.3).epsilon(1e-5));
  // Under a steady shear above yield the norm settles where flow balances loading: gamma + |D'| / alpha.
  mat3 g = mat3::Zero();
  g(0, 1) = real(0.2);  // D_xy = D_yx = 0.1 /s, |D'| = 0.1414 /s
  sym3 s;
  for (int k = 0; k < 5000; ++k) s = el::strain_update(s, g, dt, gamma, alpha);
  const real plateau = gamma + std::sqrt(real(2)) * real(0.1) / alpha;
  INFO("plateau " << el::deviatoric_norm(s) << " expected " << plateau);
  CHECK(el::deviatoric_norm(s) == Approx(plateau).epsilon(2e-3));
}

TEST_CASE("steady shear of a binder block below yield gives linear strain growth", "[elasticity]") {
  const real s = real(0.01);
  fixture fx(block(12, 12, 12, s), s, binder(1, real(10), 1));
  mat3 a = mat3::Zero();
  a(0, 1) = real(0.5);
  set_linear(fx, vec3::Zero(), a);
  el::von_mises vm;
  const real dt = real(1e-3);
  for (int k = 0; k < 20; ++k) {
    auto ctx = fx.context(dt);
    vm.apply(ctx);
  }
  real worst = 0;
  for (const auto& e : fx.fluid.strains())
    worst = std::max(worst, std::abs(e.xy - real(0.25) * real(20) * dt) / (real(0.25) * real(20) * dt));
  INFO("worst relative error of eps_xy " << worst);
  CHECK(worst < 1e-4);
}

TEST_CASE("rigid translation and rotation give zero strain rate and zero elastic force", "[elasticity]") {
  const real s = real(0.01);
  const real jitter = GENERATE(real(0), real(0.2));
  fixture fx(block(10, 10, 10, s, jitter, 7), s, binder(1000));
  // Rotation about an axis through the block centre, 5 rad/s, plus a translation of 1 m/s.
  const vec3 w(real(1), real(2), real(-3));
  const vec3 omega = w.normalized() * real(5);
  mat3 a;
  a << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
  set_linear(fx, vec3(1, -1, real(0.5)) - a * vec3::Constant(real(0.05)), a);
  el::von_mises vm;
  const real dt = real(1e-3);
  auto ctx = fx.context(dt);
  vm.apply(ctx);
  real worst_rate = 0, worst_force = 0;
  for (std::size_t i = 0; i < fx.fluid.size(); ++i) {
    const sym3 d = sym3::symmetric_part(vm.gradients()[i]);
    worst_rate = std::max(worst_rate, frob(d.matrix()) / omega.norm());
    worst_force = std::max(worst_force, fx.acceleration[i].norm());
  }
  // Force scale: the largest elastic acceleration of the same block after one step of a pure shear of the
  // same rate (u_x = |omega| y), i.e. what a real deformation of that rate produces.
  real force_scale = 0;
  {
    fixture sh(block(10, 10, 10, s, jitter, 7), s, binder(1000));
    mat3 g = mat3::Zero();
    g(0, 1) = omega.norm();
    set_linear(sh, vec3::Zero(), g);
    el::von_mises vs;
    auto c2 = sh.context(dt);
    vs.apply(c2);
    for (const auto& acc : sh.acceleration) force_scale = std::max(force_scale, acc.norm());
  }
  INFO("jitter " << jitter << ": max |D| / |omega| = " << worst_rate << ", max |a| / scale = " << worst_force / force_scale);
  CHECK(worst_rate < 1e-5);
  CHECK(worst_force / force_scale < 1e-5);
}

TEST_CASE("velocity gradient correction makes grad u exact for linear fields", "[elasticity]") {
  // Measures the error of Eq. A.4 with and without the correction M^-1 on a general linear field,
  // for interior and free-surface particles, on a lattice and on jittered particles.
  const real s = real(0.01);
  mat3 a;
  a << real(0.3), real(-1.2), real(0.5), real(0.7), real(-0.4), real(0.2), real(-0.6), real(0.9), real(0.1);
  for (const real jitter : {real(0), real(0.1), real(0.25)}) {
    fixture fx(block(14, 14, 14, s, jitter, 3), s, binder());
    set_linear(fx, vec3(real(0.1), 0, 0), a);
    const auto x = fx.fluid.positions();
    const real h = fx.kernel.support();
    auto depth = [&](std::size_t i) {
      const vec3 p = x[i];
      const vec3 hi = vec3::Constant(14 * s) - p;
      return std::min(p.minCoeff(), hi.minCoeff());
    };
    auto interior = [&](std::size_t i) { return depth(i) > h; };
    auto surface = [&](std::size_t i) { return depth(i) < s; };
    real mi_raw, mi_cor, ms_raw, ms_cor;
    const real wi_raw = gradient_error(fx, a, false, interior, &mi_raw);
    const real wi_cor = gradient_error(fx, a, true, interior, &mi_cor);
    const real ws_raw = gradient_error(fx, a, false, surface, &ms_raw);
    const real ws_cor = gradient_error(fx, a, true, surface, &ms_cor);
    fmt::print(
        "grad u error, jitter {:.2f}: interior raw mean {:.2e} max {:.2e} | corrected mean {:.2e} max {:.2e}; "
        "surface raw mean {:.2e} max {:.2e} | corrected mean {:.2e} max {:.2e}\n",
        jitter, mi_raw, wi_raw, mi_cor, wi_cor, ms_raw, ws_raw, ms_cor, ws_cor);
    CHECK(wi_cor < 1e-4);
    CHECK(ws_cor < 1e-4);
    CHECK(ws_raw > real(0.1));  // the uncorrected sum misses the outside half of the kernel
    if (jitter > 0) CHECK(mi_raw > 10 * mi_cor);
  }
}

TEST_CASE("elastic forces conserve momentum", "[elasticity]") {
  const real s = real(0.01);
  // A binder block and a solvent block touching it: the reaction reaches the solvent.
  auto x = block(8, 8, 8, s, real(0.2), 5);
  const auto y = block(4, 8, 8, s, real(0.2), 6, vec3(8 * s, 0, 0));
  x.insert(x.end(), y.begin(), y.end());
  ps::fluid_material solvent;
  fixture fx(x, s, binder(1000, real(10)));
  fx.materials.push_back(solvent);
  for (std::size_t i = 512; i < fx.fluid.size(); ++i) fx.fluid.materials()[i] = 1;
  std::mt19937 rng(11);
  std::uniform_real_distribution<real> u(real(-0.05), real(0.05));
  for (std::size_t i = 0; i < 512; ++i) fx.fluid.strains()[i] = sym3{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
  el::von_mises vm;
  for (const bool dev : {true, false}) {
    vm.settings.deviatoric_force = dev;
    std::fill(fx.acceleration.begin(), fx.acceleration.end(), vec3::Zero());
    auto ctx = fx.context(real(1e-4));
    vm.add_accelerations(ctx);
    vec3 p = vec3::Zero();
    real total = 0, solvent_push = 0;
    for (std::size_t i = 0; i < fx.fluid.size(); ++i) {
      p += fx.fluid.masses()[i] * fx.acceleration[i];
      total += fx.fluid.masses()[i] * fx.acceleration[i].norm();
      if (i >= 512) solvent_push += fx.acceleration[i].norm();
    }
    INFO("deviatoric " << dev << ": |sum m a| / sum m |a| = " << p.norm() / total);
    CHECK(p.norm() / total < 1e-5);
    CHECK(solvent_push > 0);
  }
}

TEST_CASE("elastic time-step limit", "[elasticity]") {
  const real s = real(0.01);
  fixture fx(block(3, 3, 3, s), s, binder(400));
  el::von_mises vm;
  auto ctx = fx.context(real(1e-3));
  CHECK(vm.max_dt(ctx) == Approx(0.25 * 0.02 / 20.0));
  fx.materials[0].elasticity = 0;
  CHECK(vm.max_dt(ctx) == ps::no_dt_limit);
  // No binder: apply() leaves everything untouched.
  fx.fluid.velocities()[0] = vec3(1, 0, 0);
  vm.apply(ctx);
  for (const auto& a : fx.acceleration) CHECK(a.norm() == 0);
  for (const auto& e : fx.fluid.strains()) CHECK(el::deviatoric_norm(e) == 0);
}

TEST_CASE("elasticity settings validation", "[elasticity]") {
  el::von_mises::settings_type st;
  CHECK_NOTHROW(st.validate());
  st.dt_factor = 0;
  CHECK_THROWS_AS(st.validate(), ps::config_error);
  st.dt_factor = real(0.25);
  st.min_correction_det = std::numeric_limits<real>::quiet_NaN();
  CHECK_THROWS_AS(st.validate(), ps::config_error);
}
