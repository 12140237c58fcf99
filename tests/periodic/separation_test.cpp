// step_context::separation() on a scene without periodic axes is the plain x_i - x_j: the explicit viscosity
// (a pair loop that does little besides reading the separation) gives bitwise the accelerations of a copy of
// the same loop written with x[i] - x[j], on a 40 x 40 x 12 block. The kernel is the cubic spline under another
// type, so that the policy runs its generic header loop (with the cubic spline itself it runs the compiled loop of
// neighbor/pair_sums.hpp, which reads no separation()).
#include <catch2/catch.hpp>

#include "forces/force_fixture.hpp"

using namespace forces_test;

namespace {

struct generic_spline : ps::kernels::cubic_spline {
  using cubic_spline::cubic_spline;
};

struct generic_fixture : ps::testing::policy_harness<generic_spline> {
  generic_fixture(const std::vector<vec3>& x, real spacing_m, const ps::fluid_material& mat) : policy_harness(spacing_m) {
    add_material(mat);
    for (const auto& p : x) add_fluid(p, 0);
    refresh();
  }
};

// viscosity::explicit_laplacian::apply with x[i] - x[j] in place of ctx.separation() (fluid pairs only).
template <class Ctx>
void plain_viscosity(Ctx& ctx, real factor) {
  const auto x = ctx.fluid.positions();
  const auto v = ctx.fluid.velocities();
  const auto m = ctx.fluid.masses();
  const auto rho = ctx.fluid.densities();
  const auto mat = ctx.fluid.materials();
  const real h = ctx.kernel.support(), eta2 = real(0.01) * h * h;
  ps::parallel_for_each(ctx.fluid.size(), [&](std::size_t i) {
    const real nu_i = ctx.materials[mat[i]].kinematic_viscosity;
    vec3 acc = vec3::Zero();
    for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
      const real nu_ij = real(0.5) * (nu_i + ctx.materials[mat[j]].kinematic_viscosity);
      const vec3 d = x[i] - x[j];
      const real c = ps::viscosity::central_coefficient(ctx.kernel, d.squaredNorm(), eta2, factor);
      acc -= (nu_ij * ps::viscosity::pair_volume(m[j], rho[i], rho[j]) * c * d.dot(v[i] - v[j])) * d;
    }
    ctx.acceleration[i] += acc;
  });
}

}  // namespace

TEST_CASE("separation() without periodic axes is bitwise the plain pair vector", "[periodic]") {
  ps::fluid_material mat;
  mat.kinematic_viscosity = real(0.01);
  generic_fixture f(block(40, 40, 12, real(0.01), real(0.1)), real(0.01), mat);
  for (std::size_t i = 0; i < f.fluid.size(); ++i) f.fluid.velocities()[i] = vec3(f.fluid.positions()[i].y(), 0, 0);
  ps::viscosity::explicit_laplacian visc;
  visc.settings.wall_friction = 0;  // fluid pairs only, as in the copy
  const real factor = ps::viscosity::lattice_central_factor(f.kernel, f.spacing);
  auto ctx = f.context(real(1e-4));
  std::fill(f.acceleration.begin(), f.acceleration.end(), vec3::Zero());
  visc.apply(ctx);
  const std::vector<vec3> a_lib = f.acceleration;
  std::fill(f.acceleration.begin(), f.acceleration.end(), vec3::Zero());
  plain_viscosity(ctx, factor);
  CHECK(a_lib == f.acceleration);
}
