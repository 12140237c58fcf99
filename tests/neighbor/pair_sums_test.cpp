#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <tbb/global_control.h>

#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/core/task_system.hpp"
#include "paintsph/forces/viscosity.hpp"
#include "paintsph/neighbor/pair_sums.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/pressure/pressure_force.hpp"
#include "paintsph/step_context.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;
using ps::neighbor::pair_sum_isa;

namespace {

// A jittered block of fluid particles (two materials) above a wall layer, with their neighbour lists.
struct pair_sums_scene {
  real spacing = real(0.01);
  ps::kernels::cubic_spline kernel{real(2) * real(0.01)};
  ps::particle_set fluid{0};
  ps::boundary_set boundary;
  std::vector<ps::fluid_material> table;
  ps::neighbor::neighbor_lists ff, fb;
  std::vector<real> wall_pressure;

  pair_sums_scene() {
    table.resize(2);
    table[0].rest_density = 1000;
    table[1].rest_density = 1250;
    std::mt19937 rng(7);
    std::uniform_real_distribution<real> jitter(real(-0.2) * spacing, real(0.2) * spacing);
    std::uniform_real_distribution<real> unit(0, 1);
    const real mass = real(1000) * spacing * spacing * spacing;
    for (int z = 0; z < 14; ++z)
      for (int y = 0; y < 13; ++y)
        for (int x = 0; x < 17; ++x) {
          const vec3 p(real(x) * spacing + jitter(rng), real(y) * spacing + jitter(rng), real(z + 1) * spacing + jitter(rng));
          const std::size_t i = fluid.add(p, mass * (real(0.9) + real(0.2) * unit(rng)), static_cast<std::uint16_t>((x + y + z) % 2));
          fluid.densities()[i] = real(1000) * (real(0.95) + real(0.1) * unit(rng));
          fluid.pressures()[i] = real(500) * unit(rng);
        }
    for (int y = -2; y < 15; ++y)
      for (int x = -2; x < 19; ++x) {
        boundary.add(vec3(real(x) * spacing, real(y) * spacing, 0), ps::boundary_kind::wall);
        boundary.volumes.back() = spacing * spacing * spacing * (real(0.8) + real(0.4) * unit(rng));
        wall_pressure.push_back(real(300) * unit(rng));
      }
    ps::aabb box{vec3::Constant(real(-0.05)), vec3::Constant(real(0.25))};
    ps::neighbor::uniform_grid g, gb;
    g.index(fluid.positions(), kernel.support(), box);
    g.build_self_lists(ff);
    gb.index(boundary.positions, kernel.support(), box);
    gb.build_query_lists(fluid.positions(), fb);
  }

  [[nodiscard]] ps::neighbor::density_inputs inputs() const {
    return {fluid.positions(), fluid.masses(), &ff, boundary.positions, boundary.volumes, &fb, fluid.materials(), table};
  }
};

std::vector<real> pair_sums_density(const pair_sums_scene& s, bool error = false) {
  std::vector<real> rho(s.fluid.size());
  if (error) {
    ps::neighbor::density_error_sum(s.kernel, s.inputs(), rho);
  } else {
    ps::neighbor::density_sum(s.kernel, s.inputs(), rho);
  }
  return rho;
}

std::vector<vec3> pair_sums_pressure(const pair_sums_scene& s, bool walls) {
  std::vector<vec3> a(s.fluid.size());
  const std::span<const real> pw = walls ? std::span<const real>(s.wall_pressure) : std::span<const real>();
  ps::neighbor::pressure_acceleration(s.kernel, {s.inputs(), s.fluid.pressures(), s.fluid.densities(), pw}, a);
  return a;
}

template <class T>
bool pair_sums_same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

const real pair_sums_tolerance = ps::is_double_precision ? real(1e-12) : real(2e-6);

// The cubic spline under another type: a context with it runs the policies' generic loops.
struct generic_spline : ps::kernels::cubic_spline {
  using cubic_spline::cubic_spline;
};

// explicit_laplacian's acceleration of the scene's fluid, whose velocities are random, with the kernel type K
// (cubic_spline: the compiled loop; generic_spline: the generic one), viscosities nu0 and nu1 and the given wall
// friction (1: no-slip walls, 0: no wall term).
template <class K>
std::vector<vec3> pair_sums_viscosity(const pair_sums_scene& s, real nu0, real nu1, real wall_friction = 1) {
  auto& fluid = const_cast<ps::particle_set&>(s.fluid);
  auto& boundary = const_cast<ps::boundary_set&>(s.boundary);
  std::mt19937 rng(11);
  std::uniform_real_distribution<real> speed(real(-0.1), real(0.1));
  for (vec3& v : fluid.velocities()) v = vec3(speed(rng), speed(rng), speed(rng));
  for (vec3& v : boundary.velocities) v = vec3(speed(rng), 0, speed(rng));
  std::vector<ps::fluid_material> table = s.table;
  table[0].kinematic_viscosity = nu0;
  table[1].kinematic_viscosity = nu1;
  const K kernel(s.kernel.support());
  std::vector<vec3> accel(s.fluid.size(), vec3::Zero());
  std::vector<std::uint8_t> remove(s.fluid.size(), 0);
  ps::step_report report;
  ps::step_context<K> ctx{fluid, boundary, s.ff,       s.fb,      table,   {},           kernel,
                          accel, remove,   real(1e-4), s.spacing, real(0), vec3::Zero(), report};
  ps::viscosity::explicit_laplacian policy;
  policy.settings.wall_friction = wall_friction;
  policy.apply(ctx);
  return accel;
}

// Restores the variant the library picked when a test ends.
struct pair_sums_isa_guard {
  pair_sum_isa saved = ps::neighbor::current_pair_sum_isa();
  ~pair_sums_isa_guard() { ps::neighbor::set_pair_sum_isa(saved); }
};

}  // namespace

TEST_CASE("compiled density sums equal the generic loop", "[neighbor][pair_sums]") {
  const pair_sums_scene s;
  REQUIRE(s.fb.pairs() > 0);
  std::vector<real> generic(s.fluid.size()), generic_error(s.fluid.size());
  ps::neighbor::generic_density_sum(s.kernel, ps::neighbor::periodic_box{}, s.inputs(), generic);
  ps::neighbor::generic_density_sum(s.kernel, ps::neighbor::periodic_box{}, s.inputs(), generic_error, true);
  const auto rho = pair_sums_density(s);
  const auto err = pair_sums_density(s, true);
  for (std::size_t i = 0; i < rho.size(); ++i) {
    REQUIRE(rho[i] == Approx(generic[i]).epsilon(pair_sums_tolerance));
    const real r0 = s.table[s.fluid.materials()[i]].rest_density;
    REQUIRE(err[i] == rho[i] - r0);  // the same sum, then one subtraction
    REQUIRE(std::abs(err[i] - generic_error[i]) <= pair_sums_tolerance * r0);
  }
}

TEST_CASE("compiled pressure acceleration equals the generic loop", "[neighbor][pair_sums]") {
  const pair_sums_scene s;
  std::vector<vec3> accel(s.fluid.size(), vec3::Zero());
  std::vector<std::uint8_t> remove(s.fluid.size(), 0);
  ps::step_report report;
  auto& fluid = const_cast<ps::particle_set&>(s.fluid);
  auto& boundary = const_cast<ps::boundary_set&>(s.boundary);
  const ps::step_context<ps::kernels::cubic_spline> ctx{fluid, boundary, s.ff,       s.fb,      s.table, {},           s.kernel,
                                                        accel, remove,   real(1e-4), s.spacing, real(0), vec3::Zero(), report};
  for (const bool walls : {false, true}) {
    const auto a = pair_sums_pressure(s, walls);
    const std::span<const real> pw = walls ? std::span<const real>(s.wall_pressure) : std::span<const real>();
    real scale = 0;
    std::vector<vec3> generic(s.fluid.size());
    for (std::size_t i = 0; i < generic.size(); ++i) {
      generic[i] = walls ? ps::pressure::symmetric_pressure_acceleration(ctx, i, s.fluid.positions(), s.fluid.masses(), s.fluid.pressures(),
                                                                         s.fluid.densities(), pw)
                         : ps::pressure::symmetric_pressure_acceleration(ctx, i, s.fluid.positions(), s.fluid.masses(), s.fluid.pressures(),
                                                                         s.fluid.densities());
      scale = std::max(scale, generic[i].norm());
    }
    REQUIRE(scale > 0);
    // The terms cancel (a particle inside the block is pushed from every side), so the error is bounded by the
    // largest acceleration, not by each particle's own.
    for (std::size_t i = 0; i < a.size(); ++i) REQUIRE((a[i] - generic[i]).norm() <= real(50) * pair_sums_tolerance * scale);
    // pressure_accelerations() (what pcisph and wcsph call) runs the compiled loop for this context.
    std::vector<vec3> via_ctx(s.fluid.size(), vec3::Ones());
    ps::pressure::pressure_accelerations(ctx, s.fluid.positions(), s.fluid.masses(), s.fluid.pressures(), s.fluid.densities(), pw, via_ctx,
                                         false);
    REQUIRE(pair_sums_same_bits(via_ctx, a));
    ps::pressure::pressure_accelerations(ctx, s.fluid.positions(), s.fluid.masses(), s.fluid.pressures(), s.fluid.densities(), pw, via_ctx,
                                         true);
    for (std::size_t i = 0; i < a.size(); ++i) REQUIRE(via_ctx[i] == a[i] + a[i]);
  }
}

TEST_CASE("compiled central viscosity equals the generic loop and conserves momentum", "[neighbor][pair_sums]") {
  const pair_sums_scene s;
  for (const auto& [nu0, nu1] : {std::pair{real(0.01), real(0.01)}, std::pair{real(0.01), real(0.03)}}) {
    CAPTURE(nu0, nu1);
    const auto a = pair_sums_viscosity<ps::kernels::cubic_spline>(s, nu0, nu1);
    const auto generic = pair_sums_viscosity<generic_spline>(s, nu0, nu1);
    real scale = 0;
    for (const vec3& g : generic) scale = std::max(scale, g.norm());
    REQUIRE(scale > 0);
    for (std::size_t i = 0; i < a.size(); ++i) REQUIRE((a[i] - generic[i]).norm() <= real(50) * pair_sums_tolerance * scale);
    // Without the walls every pair force is equal and opposite: sum m_i a_i = 0 up to rounding.
    const auto m = s.fluid.masses();
    const auto accel = pair_sums_viscosity<ps::kernels::cubic_spline>(s, nu0, nu1, 0);
    Eigen::Vector3d momentum = Eigen::Vector3d::Zero(), magnitude = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < accel.size(); ++i) {
      momentum += (m[i] * accel[i]).cast<double>();
      magnitude += (m[i] * accel[i]).cwiseAbs().cast<double>();
    }
    CHECK(momentum.norm() <= 1e-5 * magnitude.norm());
  }
}

TEST_CASE("compiled pair sums are bitwise identical for every variant and thread count", "[neighbor][pair_sums]") {
  const pair_sums_scene s;
  const pair_sums_isa_guard guard;
  REQUIRE(ps::neighbor::set_pair_sum_isa(pair_sum_isa::baseline));
  const auto rho = pair_sums_density(s);
  const auto err = pair_sums_density(s, true);
  const auto a_mirrored = pair_sums_pressure(s, false);
  const auto a_walls = pair_sums_pressure(s, true);
  const auto visc = pair_sums_viscosity<ps::kernels::cubic_spline>(s, real(0.01), real(0.03));
  const auto visc_uniform = pair_sums_viscosity<ps::kernels::cubic_spline>(s, real(0.02), real(0.02));
  int variants = 0;
  for (const pair_sum_isa isa : {pair_sum_isa::baseline, pair_sum_isa::avx2, pair_sum_isa::avx512}) {
    if (!ps::neighbor::set_pair_sum_isa(isa)) continue;
    ++variants;
    CAPTURE(static_cast<int>(isa));
    for (const int threads : {1, 2}) {
      CAPTURE(threads);
      const tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      CHECK(pair_sums_same_bits(pair_sums_density(s), rho));
      CHECK(pair_sums_same_bits(pair_sums_density(s, true), err));
      CHECK(pair_sums_same_bits(pair_sums_pressure(s, false), a_mirrored));
      CHECK(pair_sums_same_bits(pair_sums_pressure(s, true), a_walls));
      CHECK(pair_sums_same_bits(pair_sums_viscosity<ps::kernels::cubic_spline>(s, real(0.01), real(0.03)), visc));
      CHECK(pair_sums_same_bits(pair_sums_viscosity<ps::kernels::cubic_spline>(s, real(0.02), real(0.02)), visc_uniform));
    }
    const ps::task_scope serial(ps::serial_task_system());
    CHECK(pair_sums_same_bits(pair_sums_density(s), rho));
    CHECK(pair_sums_same_bits(pair_sums_pressure(s, true), a_walls));
    CHECK(pair_sums_same_bits(pair_sums_viscosity<ps::kernels::cubic_spline>(s, real(0.01), real(0.03)), visc));
  }
  REQUIRE(variants >= 1);
  WARN("compiled pair-sum variants checked on this CPU: " << variants);
}
