// Angular and linear momentum of the central viscosity (forces/viscosity.hpp, forces/implicit_viscosity.hpp):
// a free blob spinning rigidly in zero gravity keeps its angular momentum, and a rigid motion feels no
// viscous force. For comparison the previous component-wise Brookshaw operator is rebuilt here
// (brookshaw_reference) and run on the same blob.
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>

#include "forces/force_fixture.hpp"

using namespace forces_test;

namespace {

// The viscous operator the library used before the central form: 2 sum_j V_j (v_i - v_j)(x_ij . grad W) /
// (r^2 + 0.01 h^2), walls omitted (the blob is free). Its pair forces lie along v_i - v_j, not x_ij.
struct brookshaw_reference {
  static constexpr bool enabled = true;
  struct settings_type {};
  settings_type settings;
  template <class Ctx>
  void apply(Ctx& ctx) const {
    const auto x = ctx.fluid.positions();
    const auto v = ctx.fluid.velocities();
    const auto m = ctx.fluid.masses();
    const auto rho = ctx.fluid.densities();
    const real h = ctx.kernel.support(), eta2 = real(0.01) * h * h;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const real nu = ctx.materials[0].kinematic_viscosity;
      vec3 acc = vec3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const vec3 d = x[i] - x[j];
        acc += ((m[j] / rho[j]) * real(2) * nu * d.dot(ctx.kernel.gradient(d)) / (d.squaredNorm() + eta2)) * (v[i] - v[j]);
      }
      ctx.acceleration[i] += acc;
    }
  }
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    const real h = ctx.kernel.support();
    return real(0.05) * h * h / ctx.materials[0].kinematic_viscosity;
  }
};

struct momenta {
  vec3 linear = vec3::Zero();   // sum m v, kg m/s
  vec3 angular = vec3::Zero();  // sum m (x - c) x v about the centre of mass c, kg m^2/s
  double scale = 0;             // sum m |v|, kg m/s
  double omega = 0;             // L . axis / I_axis, rad/s
};

momenta measure(const ps::particle_set& f, const vec3& axis) {
  const auto x = f.positions();
  const auto v = f.velocities();
  const auto m = f.masses();
  double mass = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero(), l = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    mass += static_cast<double>(m[i]);
    c += static_cast<double>(m[i]) * x[i].cast<double>();
  }
  c /= mass;
  const Eigen::Vector3d a = axis.cast<double>().normalized();
  double inertia = 0, scale = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d r = x[i].cast<double>() - c, u = v[i].cast<double>();
    const double mi = static_cast<double>(m[i]);
    p += mi * u;
    l += mi * r.cross(u);
    inertia += mi * (r.squaredNorm() - r.dot(a) * r.dot(a));
    scale += mi * u.norm();
  }
  return {p.cast<real>(), l.cast<real>(), scale, l.dot(a) / inertia};
}

struct spin_result {
  double l_change_20ms = 0, l_change = 0, p_change = 0, omega_20ms = 0, omega = 0;
  std::size_t substeps = 0, n = 0;
};

// A sphere of fluid 2 cm across (spacing 2 mm, 515 particles) spinning rigidly at 5 rad/s about a tilted axis,
// zero gravity, for 0.1 s; |L(t) - L(0)| / |L(0)|, |P(t)| / sum m|v|, and the effective L/I.
template <class Pressure, class Viscosity>
spin_result spin(real nu, real max_dt = real(1e-3)) {
  using pol = ps::policies<ps::neighbor::uniform_grid, Pressure, Viscosity>;
  const real s = real(0.002), radius = real(0.01), omega = 5;
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3::Zero();
  st.max_dt = max_dt;
  st.domain = {vec3::Constant(real(-0.02)), vec3::Constant(real(0.02))};  // the blob spreads to about 1.12 cm
  ps::fluid_material mat;
  mat.kinematic_viscosity = nu;
  auto sim = ps::simulation_builder<pol>{}.settings(st).add_fluid(mat, ps::shapes::sphere(vec3::Zero(), radius)).build();
  const vec3 axis = vec3(1, 2, 3).normalized();
  {
    auto& f = sim.particles();
    const auto x = f.positions();
    const auto v = f.velocities();
    for (std::size_t i = 0; i < x.size(); ++i) v[i] = omega * axis.cross(x[i]);
  }
  const momenta m0 = measure(sim.particles(), axis);
  spin_result res;
  res.n = sim.particles().size();
  for (int frame = 1; frame <= 5; ++frame) {
    const auto r = sim.advance(real(0.02));
    REQUIRE_FALSE(r.non_finite_state);
    res.substeps += r.substeps;
    const momenta mt = measure(sim.particles(), axis);
    const double dl = static_cast<double>((mt.angular - m0.angular).norm() / m0.angular.norm());
    if (frame == 1) {
      res.l_change_20ms = dl;
      res.omega_20ms = mt.omega;
    }
    res.l_change = dl;
    res.omega = mt.omega;
    res.p_change = std::max(res.p_change, static_cast<double>(mt.linear.norm()) / m0.scale);
  }
  return res;
}

void print(const char* what, real nu, const spin_result& r) {
  fmt::print(
      "spinning blob ({} particles), {}, nu = {} m^2/s: omega = L/I {:.3f} rad/s at 20 ms, {:.3f} at 0.1 s (no viscosity "
      "4.950, 4.000); |dL|/|L0| {:.2e} at 20 ms, {:.2e} at 0.1 s; max |P| / sum m|v| {:.1e}; {} sub-steps\n",
      r.n, what, static_cast<double>(nu), r.omega_20ms, r.omega, r.l_change_20ms, r.l_change, r.p_change, r.substeps);
}

}  // namespace

TEST_CASE("a spinning blob without viscosity, and with the previous Brookshaw operator", "[viscosity][momentum]") {
  using none = ps::pressure::none;
  // Without viscosity every particle flies on a straight line, so the blob spreads and L/I falls as
  // 5 / (1 + (5 t)^2) while L stays: 4.95 rad/s at 20 ms, 4.0 at 0.1 s.
  const auto free = spin<none, ps::viscosity::none>(real(0.01));
  print("no viscosity", real(0.01), free);
  CHECK(free.l_change < 1e-5);
  CHECK(std::abs(free.omega - 4.0) < 0.02);
  // The previous component-wise operator, for comparison: it brakes the spin.
  const auto old = spin<none, brookshaw_reference>(real(0.01));
  print("previous Brookshaw operator (reference)", real(0.01), old);
  CHECK(old.l_change > 0.5);
}

// Linear momentum: pair forces cancel to round-off (explicit) and to the CG residual (implicit, tolerance 1e-4).
// Viscosity resists the spreading shear, so the blob turns nearly like a rigid body (L/I above the 4.0 rad/s
// of the inviscid blob).
void check_explicit(real nu) {
  const auto ex = spin<ps::pressure::none, ps::viscosity::explicit_laplacian>(nu);
  print("explicit", nu, ex);
  CHECK(ex.l_change < 0.005);
  CHECK(ex.p_change < 1e-4);
  CHECK(ex.omega > 4.5);
}

TEST_CASE("explicit central viscosity conserves the angular momentum of a spinning blob", "[viscosity][momentum]") {
  check_explicit(real(0.01));
}

// 33,000 sub-steps (the explicit viscous limit 0.015 h^2 / nu = 3 us): the longest case here.
TEST_CASE("explicit central viscosity conserves the angular momentum of a stiff spinning blob", "[viscosity][momentum]") {
  check_explicit(real(0.08));
}

TEST_CASE("implicit central viscosity conserves the angular momentum of a spinning blob", "[viscosity][momentum]") {
  for (const real nu : {real(0.01), real(0.08)}) {
    const auto im = spin<ps::pressure::none, ps::viscosity::implicit>(nu);
    print("implicit", nu, im);
    CHECK(im.l_change < 0.005);
    CHECK(im.p_change < 1e-4);
    CHECK(im.omega > 4.5);
  }
  // With PCISPH (pressure pair forces are central too; the spreading blob is under-dense, so they stay zero).
  const auto pc = spin<ps::pressure::pcisph, ps::viscosity::implicit>(real(0.08));
  print("implicit + pcisph", real(0.08), pc);
  CHECK(pc.l_change < 0.005);
  CHECK(pc.p_change < 1e-4);
}

TEST_CASE("central viscosity gives no acceleration for a rigid motion", "[viscosity][momentum]") {
  const real s = real(0.01), nu = real(0.1);
  ps::fluid_material mat;
  mat.kinematic_viscosity = nu;
  fixture fx(block(8, 8, 8, s, real(0.2), 11), s, mat);
  const vec3 omega(real(1), real(-2), real(3)), drift(real(0.3), real(0.1), real(-0.2));
  const vec3 centre = vec3::Constant(4 * s);
  auto v = fx.fluid.velocities();
  const auto x = fx.fluid.positions();
  auto max_accel = [&](auto& policy) {
    std::fill(fx.acceleration.begin(), fx.acceleration.end(), vec3::Zero());
    auto ctx = fx.context(real(1e-4));
    policy.apply(ctx);
    real a = 0;
    for (const auto& ai : fx.acceleration) a = std::max(a, ai.norm());
    return a;
  };
  // Reference: the same operator on a random field of similar speed.
  std::mt19937 rng(5);
  std::uniform_real_distribution<real> u(real(-1), real(1));
  const real speed = omega.norm() * 4 * s + drift.norm();
  for (auto& vi : v) vi = speed * vec3(u(rng), u(rng), u(rng));
  ps::viscosity::explicit_laplacian ex;
  ps::viscosity::implicit im;
  im.settings.tolerance = real(1e-6);
  brookshaw_reference old;
  const real ref_ex = max_accel(ex), ref_old = max_accel(old);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = drift + omega.cross(x[i] - centre);
  const real a_ex = max_accel(ex), a_im = max_accel(im), a_old = max_accel(old);
  fmt::print(
      "rigid motion (512 jittered particles): max |a| / max |a(random field)| = {:.1e} explicit, {:.1e} implicit (a = (v_new - v) / dt), "
      "{:.2f} previous Brookshaw operator\n",
      static_cast<double>(a_ex / ref_ex), static_cast<double>(a_im / ref_ex), static_cast<double>(a_old / ref_old));
  CHECK(a_ex < real(1e-5) * ref_ex);
  CHECK(a_im < real(1e-5) * ref_ex);
  CHECK(a_old > real(0.01) * ref_old);
}
