// The compiled neighbour sums of pair_sums.hpp.
//
// Each sum is one body template, inlined into one function per instruction set. The bodies are written so that
// the vectoriser can take the lane loop (u) as one vector: positions are read as a flat array of reals (a gather
// cannot scale an index by sizeof(vec3) = 12, so the index is 3 j), the kernel is the branch-free spline of
// kernels::cubic_spline (selects instead of branches), and the partial sums are independent. No variant may
// contract a * b + c into a fused multiply-add, which would round differently from the baseline: the pragma
// below turns contraction off for every function of this file (g++ contracts by default in its GNU modes). It also
// sets no-trapping-math, which lets g++ if-convert the kernel's selects (without it no loop here vectorises); that
// changes no result (no reassociation, no contraction), only whether an operation whose result is discarded may
// still be executed, and every lane here works on real neighbours with no division by zero.

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off", "no-trapping-math")
#endif

#include "paintsph/neighbor/pair_sums.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__) && !defined(__AVX2__)
#define PAINTSPH_PAIR_SUMS_X86 1
#else
#define PAINTSPH_PAIR_SUMS_X86 0
#endif

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor {

namespace {

static_assert(sizeof(vec3) == 3 * sizeof(real), "pair sums read positions as a flat array of reals");

constexpr std::size_t lanes = pair_sum_lanes;

// What a variant needs of a density sum, with the spans reduced to pointers.
struct density_view {
  const real* x;  // fluid positions, 3 per particle
  const real* m;  // masses
  const std::uint32_t* ff_offsets;
  const std::uint32_t* ff_indices;
  const real* xb;  // boundary positions, 3 per particle
  const real* vb;  // boundary volumes
  const std::uint32_t* fb_offsets;
  const std::uint32_t* fb_indices;
  const std::uint16_t* material;
  const fluid_material* table;
  real inv_h, sigma, w0;
};

struct pressure_view {
  density_view d;
  const real* p;       // pressures
  const real* rho;     // densities
  const real* p_rho2;  // p_j / rho_j^2 of every fluid particle
  const real* pw;      // wall pressures, or null (mirrored walls)
  real h2;             // h^2, m^2
};

// max(a, 0) as std::max(a, real(0)) computes it ((a < 0) ? 0 : a), written out so that nothing is left to inline.
[[gnu::always_inline]] inline real clamp_positive(real a) { return a < real(0) ? real(0) : a; }

// Sum of part[Begin .. Begin + Count), pairwise: first half + second half, each half the same way.
template <std::size_t Count, std::size_t Begin = 0>
[[gnu::always_inline]] inline real lane_total(const real (&part)[lanes]) {
  if constexpr (Count == 1) {
    return part[Begin];
  } else {
    return lane_total<Count / 2, Begin>(part) + lane_total<Count - Count / 2, Begin + Count / 2>(part);
  }
}
[[gnu::always_inline]] inline real lane_total(const real (&part)[lanes]) { return lane_total<lanes, 0>(part); }

// W(r) of kernels::cubic_spline::value(), same operations in the same order.
[[gnu::always_inline]] inline real spline_value(real r, real inv_h, real sigma) {
  const real q = r * inv_h;
  const real t = clamp_positive(real(1) - q), u = clamp_positive(real(0.5) - q);
  return sigma * (real(2) * t * t * t - real(8) * u * u * u);
}

// The weight of neighbour j in a density sum: m_j (fluid) or rho0_i V_j (boundary, scale = rho0_i).
template <bool Boundary>
[[gnu::always_inline]] inline real density_weight(const real* w, int j, real scale) {
  if constexpr (Boundary) {
    return scale * w[j];
  } else {
    return w[j];
  }
}

// part[u] += weight(j) W(|x_i - x_j|) over the list nb[0 .. count), neighbour t in lane t mod lanes.
template <bool Boundary>
[[gnu::always_inline]] inline void density_lanes(real (&part)[lanes], const real* xs, const real* w, real scale, const std::uint32_t* nb,
                                                 std::size_t count, real xi, real yi, real zi, real inv_h, real sigma) {
  std::size_t t = 0;
  for (; t + lanes <= count; t += lanes) {
    for (std::size_t u = 0; u < lanes; ++u) {
      const int j = static_cast<int>(nb[t + u]);
      const int j3 = 3 * j;
      const real dx = xi - xs[j3], dy = yi - xs[j3 + 1], dz = zi - xs[j3 + 2];
      part[u] += density_weight<Boundary>(w, j, scale) * spline_value(std::sqrt(dx * dx + dy * dy + dz * dz), inv_h, sigma);
    }
  }
  for (std::size_t u = 0; t < count; ++t, ++u) {
    const int j = static_cast<int>(nb[t]);
    const int j3 = 3 * j;
    const real dx = xi - xs[j3], dy = yi - xs[j3 + 1], dz = zi - xs[j3 + 2];
    part[u] += density_weight<Boundary>(w, j, scale) * spline_value(std::sqrt(dx * dx + dy * dy + dz * dz), inv_h, sigma);
  }
}

// rho_i (or rho_i - rho0_i) of particles [b, e): (own term + fluid lanes) + boundary lanes, each set of lanes pairwise.
[[gnu::always_inline]] inline void density_body(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  for (std::size_t i = b; i != e; ++i) {
    const real xi = v.x[3 * i], yi = v.x[3 * i + 1], zi = v.x[3 * i + 2];
    const real r0 = v.table[v.material[i]].rest_density;
    real fluid[lanes] = {}, wall[lanes] = {};
    density_lanes<false>(fluid, v.x, v.m, real(1), v.ff_indices + v.ff_offsets[i], v.ff_offsets[i + 1] - v.ff_offsets[i], xi, yi, zi,
                         v.inv_h, v.sigma);
    density_lanes<true>(wall, v.xb, v.vb, r0, v.fb_indices + v.fb_offsets[i], v.fb_offsets[i + 1] - v.fb_offsets[i], xi, yi, zi, v.inv_h,
                        v.sigma);
    const real d = v.m[i] * v.w0 + lane_total(fluid) + lane_total(wall);
    out[i] = subtract ? d - r0 : d;
  }
}

// The coefficient of grad W for neighbour j of particle i in the pressure acceleration (pressure_force.hpp).
enum class pressure_term { fluid, mirrored_wall, extrapolated_wall };

struct pressure_coefficients {
  const real* a;  // fluid: m_j; walls: V_b
  const real* b;  // fluid: p_j / rho_j^2; extrapolated wall: p_b; mirrored: unused
  real pi;        // p_i / rho_i^2
  real r0;        // fluid: unused; mirrored: 2 rho0_i; extrapolated: rho0_i
  real inv_r02;   // extrapolated: 1 / rho0_i^2
};

template <pressure_term Term>
[[gnu::always_inline]] inline real pressure_coefficient(const pressure_coefficients& c, int j) {
  if constexpr (Term == pressure_term::fluid) {
    return c.a[j] * (c.pi + c.b[j]);
  } else if constexpr (Term == pressure_term::mirrored_wall) {
    return c.r0 * c.a[j] * c.pi;
  } else {
    return c.r0 * c.a[j] * (c.pi + c.b[j] * c.inv_r02);
  }
}

// One neighbour's term: part[u] -= coefficient grad W(x_i - x_j), grad W as kernels::cubic_spline::gradient():
// d (dW/dr / r) inside 0 < r^2 < h^2, zero elsewhere (selected, and no lane divides by zero).
template <pressure_term Term>
[[gnu::always_inline]] inline void gradient_term(real& px, real& py, real& pz, const real* xs, const pressure_coefficients& c, int j,
                                                 real xi, real yi, real zi, real inv_h, real dw_scale, real h2) {
  const int j3 = 3 * j;
  const real dx = xi - xs[j3], dy = yi - xs[j3 + 1], dz = zi - xs[j3 + 2];
  const real r2 = dx * dx + dy * dy + dz * dz;
  const bool inside = r2 > real(0) && r2 < h2;
  const real r = std::sqrt(r2);
  const real q = r * inv_h;
  const real t = clamp_positive(real(1) - q), s = clamp_positive(real(0.5) - q);
  const real dw = dw_scale * (real(24) * s * s - real(6) * t * t);
  const real f_inside = dw / (inside ? r : real(1));  // computed in every lane (a conditional division would not vectorise)
  const real f = inside ? f_inside : real(0);
  const real k = pressure_coefficient<Term>(c, j);
  px -= k * (dx * f);
  py -= k * (dy * f);
  pz -= k * (dz * f);
}

template <pressure_term Term>
[[gnu::always_inline]] inline void gradient_lanes(real (&px)[lanes], real (&py)[lanes], real (&pz)[lanes], const real* xs,
                                                  const pressure_coefficients& c, const std::uint32_t* nb, std::size_t count, real xi,
                                                  real yi, real zi, real inv_h, real sigma, real h2) {
  const real dw_scale = sigma * inv_h;
  std::size_t t = 0;
  for (; t + lanes <= count; t += lanes)
    for (std::size_t u = 0; u < lanes; ++u)
      gradient_term<Term>(px[u], py[u], pz[u], xs, c, static_cast<int>(nb[t + u]), xi, yi, zi, inv_h, dw_scale, h2);
  for (std::size_t u = 0; t < count; ++t, ++u)
    gradient_term<Term>(px[u], py[u], pz[u], xs, c, static_cast<int>(nb[t]), xi, yi, zi, inv_h, dw_scale, h2);
}

[[gnu::always_inline]] inline void pressure_body(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  const density_view& d = v.d;
  for (std::size_t i = b; i != e; ++i) {
    const real xi = d.x[3 * i], yi = d.x[3 * i + 1], zi = d.x[3 * i + 2];
    const real pi = v.p[i] / (v.rho[i] * v.rho[i]);
    const real r0 = d.table[d.material[i]].rest_density;
    real fx[lanes] = {}, fy[lanes] = {}, fz[lanes] = {};
    real wx[lanes] = {}, wy[lanes] = {}, wz[lanes] = {};
    const pressure_coefficients fc{d.m, v.p_rho2, pi, real(0), real(0)};
    gradient_lanes<pressure_term::fluid>(fx, fy, fz, d.x, fc, d.ff_indices + d.ff_offsets[i], d.ff_offsets[i + 1] - d.ff_offsets[i], xi, yi,
                                         zi, d.inv_h, d.sigma, v.h2);
    const std::uint32_t* nb = d.fb_indices + d.fb_offsets[i];
    const std::size_t nb_count = d.fb_offsets[i + 1] - d.fb_offsets[i];
    if (v.pw != nullptr) {
      const pressure_coefficients wc{d.vb, v.pw, pi, r0, real(1) / (r0 * r0)};
      gradient_lanes<pressure_term::extrapolated_wall>(wx, wy, wz, d.xb, wc, nb, nb_count, xi, yi, zi, d.inv_h, d.sigma, v.h2);
    } else {
      const pressure_coefficients wc{d.vb, nullptr, pi, real(2) * r0, real(0)};
      gradient_lanes<pressure_term::mirrored_wall>(wx, wy, wz, d.xb, wc, nb, nb_count, xi, yi, zi, d.inv_h, d.sigma, v.h2);
    }
    const real ax = lane_total(fx) + lane_total(wx), ay = lane_total(fy) + lane_total(wy), az = lane_total(fz) + lane_total(wz);
    real* o = out + 3 * i;
    if (add) {
      o[0] += ax;
      o[1] += ay;
      o[2] += az;
    } else {
      o[0] = ax;
      o[1] = ay;
      o[2] = az;
    }
  }
}

using density_fn = void (*)(const density_view&, real*, bool, std::size_t, std::size_t);
using pressure_fn = void (*)(const pressure_view&, real*, bool, std::size_t, std::size_t);

void density_baseline(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  density_body(v, out, subtract, b, e);
}
void pressure_baseline(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) { pressure_body(v, out, add, b, e); }

#if PAINTSPH_PAIR_SUMS_X86
__attribute__((target("avx2"))) void density_avx2(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  density_body(v, out, subtract, b, e);
}
__attribute__((target("avx2"))) void pressure_avx2(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  pressure_body(v, out, add, b, e);
}
__attribute__((target("arch=x86-64-v4"))) void density_avx512(const density_view& v, real* out, bool subtract, std::size_t b,
                                                              std::size_t e) {
  density_body(v, out, subtract, b, e);
}
__attribute__((target("arch=x86-64-v4"))) void pressure_avx512(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  pressure_body(v, out, add, b, e);
}
#endif

bool cpu_has(pair_sum_isa isa) noexcept {
  switch (isa) {
    case pair_sum_isa::baseline:
      return true;
#if PAINTSPH_PAIR_SUMS_X86
    case pair_sum_isa::avx2:
      return __builtin_cpu_supports("avx2") != 0;
    case pair_sum_isa::avx512:
      return __builtin_cpu_supports("x86-64-v4") != 0;
#else
    default:
      return false;
#endif
  }
  return false;
}

// AVX2 when the CPU has it. The x86-64-v4 variant is not picked by itself: on the AMD EPYC this was measured on
// (bench/micro BM_density_csr_isa, one thread, N = 1e5 and 1e6) it took 2.32-2.38 ns per pair against AVX2's
// 2.03-2.06 (and the baseline's 2.24-2.30); set_pair_sum_isa() selects it.
pair_sum_isa best_isa() noexcept {
  if (cpu_has(pair_sum_isa::avx2)) return pair_sum_isa::avx2;
  return pair_sum_isa::baseline;
}

std::atomic<pair_sum_isa>& isa_choice() noexcept {
  static std::atomic<pair_sum_isa> choice{best_isa()};
  return choice;
}

density_fn density_variant() noexcept {
#if PAINTSPH_PAIR_SUMS_X86
  switch (isa_choice().load(std::memory_order_relaxed)) {
    case pair_sum_isa::avx512:
      return density_avx512;
    case pair_sum_isa::avx2:
      return density_avx2;
    default:
      break;
  }
#endif
  return density_baseline;
}

pressure_fn pressure_variant() noexcept {
#if PAINTSPH_PAIR_SUMS_X86
  switch (isa_choice().load(std::memory_order_relaxed)) {
    case pair_sum_isa::avx512:
      return pressure_avx512;
    case pair_sum_isa::avx2:
      return pressure_avx2;
    default:
      break;
  }
#endif
  return pressure_baseline;
}

density_view view_of(const kernels::cubic_spline& w, const density_inputs& in) {
  const neighbor_lists& ff = *in.fluid_neighbors;
  const neighbor_lists& fb = *in.boundary_neighbors;
  PAINTSPH_ASSERT(ff.queries() == in.positions.size() && fb.queries() == in.positions.size());
  PAINTSPH_ASSERT(in.positions.size() < std::size_t{1} << 29 && in.boundary_positions.size() < std::size_t{1} << 29);  // 3 j fits an int
  return density_view{in.positions.data()->data(),
                      in.masses.data(),
                      ff.offsets.data(),
                      ff.indices.data(),
                      in.boundary_positions.empty() ? nullptr : in.boundary_positions.data()->data(),
                      in.boundary_volumes.data(),
                      fb.offsets.data(),
                      fb.indices.data(),
                      in.materials.data(),
                      in.material_table.data(),
                      w.inverse_support(),
                      w.normalisation(),
                      w.value(0)};
}

void run_density(const kernels::cubic_spline& w, const density_inputs& in, std::span<real> out, bool subtract) {
  const std::size_t n = in.positions.size();
  if (n == 0) return;
  const density_view v = view_of(w, in);
  const density_fn f = density_variant();
  real* o = out.data();
  parallel_for_ranges(n, parallel_block, [&](std::size_t b, std::size_t e) { f(v, o, subtract, b, e); });
}

}  // namespace

void density_sum(const kernels::cubic_spline& w, const density_inputs& in, std::span<real> rho) { run_density(w, in, rho, false); }

void density_error_sum(const kernels::cubic_spline& w, const density_inputs& in, std::span<real> error) { run_density(w, in, error, true); }

void pressure_acceleration(const kernels::cubic_spline& w, const pressure_inputs& in, std::span<vec3> out, bool add) {
  const std::size_t n = in.particles.positions.size();
  if (n == 0) return;
  // p_j / rho_j^2 once per particle instead of once per pair (the same operations, so the same bits).
  // (Kept per calling thread; the blocks, which may run on other threads, write it through a pointer.)
  thread_local std::vector<real> p_rho2_scratch;
  p_rho2_scratch.resize(n);
  real* const p_rho2 = p_rho2_scratch.data();
  const auto p = in.pressures;
  const auto rho = in.densities;
  parallel_for_each(n, [&](std::size_t j) { p_rho2[j] = p[j] / (rho[j] * rho[j]); });
  const real h = w.support();
  const pressure_view v{
      view_of(w, in.particles), p.data(), rho.data(), p_rho2, in.wall_pressures.empty() ? nullptr : in.wall_pressures.data(), h * h};
  const pressure_fn f = pressure_variant();
  real* o = out.data()->data();
  parallel_for_ranges(n, parallel_block, [&](std::size_t b, std::size_t e) { f(v, o, add, b, e); });
}

pair_sum_isa current_pair_sum_isa() noexcept { return isa_choice().load(std::memory_order_relaxed); }

bool pair_sum_isa_available(pair_sum_isa isa) noexcept { return cpu_has(isa); }

bool set_pair_sum_isa(pair_sum_isa isa) noexcept {
  if (!cpu_has(isa)) return false;
  isa_choice().store(isa, std::memory_order_relaxed);
  return true;
}

}  // namespace neighbor

PAINTSPH_NAMESPACE_END
