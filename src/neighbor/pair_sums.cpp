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

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__) && !defined(__AVX2__)
#define PAINTSPH_PAIR_SUMS_X86 1
#else
#define PAINTSPH_PAIR_SUMS_X86 0
#endif
// The AVX2 intrinsics below: the float build's run-time AVX2 variant, or the only loop of a float build whose own
// flags have AVX2 (-march=native, PAINTSPH_NATIVE).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !PAINTSPH_DOUBLE && (PAINTSPH_PAIR_SUMS_X86 || defined(__AVX2__))
#define PAINTSPH_PAIR_SUMS_INTRINSICS 1
#else
#define PAINTSPH_PAIR_SUMS_INTRINSICS 0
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
  int fluid_count, boundary_count;  // particles in x and xb
  const real* xm = nullptr;         // (x, y, z, m) of every fluid particle: only the AVX2 density intrinsics read it (set then)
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
// (xm and xs_count are the AVX2 intrinsics' arguments, unused here.)
template <bool Boundary>
[[gnu::always_inline]] inline void density_lanes(real (&part)[lanes], const real* /*xm*/, const real* xs, int /*xs_count*/, const real* w,
                                                 real scale, const std::uint32_t* nb, std::size_t count, real xi, real yi, real zi,
                                                 real inv_h, real sigma) {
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
// The bodies below are macros of their lane loop (LANES: the generic one, or a variant's own with the same
// operations) so that each variant's loop is compiled inside that variant's function, for its instruction set
// (g++ will not inline a target("avx2") function into one without the attribute).
#define PAINTSPH_DENSITY_BODY(LANES)                                                                                                       \
  for (std::size_t i = b; i != e; ++i) {                                                                                                   \
    const real xi = v.x[3 * i], yi = v.x[3 * i + 1], zi = v.x[3 * i + 2];                                                                  \
    const real r0 = v.table[v.material[i]].rest_density;                                                                                   \
    real fluid[lanes] = {}, wall[lanes] = {};                                                                                              \
    LANES<false>(fluid, v.xm, v.x, v.fluid_count, v.m, real(1), v.ff_indices + v.ff_offsets[i], v.ff_offsets[i + 1] - v.ff_offsets[i], xi, \
                 yi, zi, v.inv_h, v.sigma);                                                                                                \
    LANES<true>(wall, nullptr, v.xb, v.boundary_count, v.vb, r0, v.fb_indices + v.fb_offsets[i], v.fb_offsets[i + 1] - v.fb_offsets[i],    \
                xi, yi, zi, v.inv_h, v.sigma);                                                                                             \
    const real d = v.m[i] * v.w0 + lane_total(fluid) + lane_total(wall);                                                                   \
    out[i] = subtract ? d - r0 : d;                                                                                                        \
  }

[[gnu::always_inline]] inline void density_body(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  PAINTSPH_DENSITY_BODY(density_lanes)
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
[[gnu::always_inline]] inline void gradient_lanes(real (&px)[lanes], real (&py)[lanes], real (&pz)[lanes], const real* xs, int /*xs_count*/,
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

#define PAINTSPH_PRESSURE_BODY(LANES)                                                                                                      \
  const density_view& d = v.d;                                                                                                             \
  for (std::size_t i = b; i != e; ++i) {                                                                                                   \
    const real xi = d.x[3 * i], yi = d.x[3 * i + 1], zi = d.x[3 * i + 2];                                                                  \
    const real pi = v.p[i] / (v.rho[i] * v.rho[i]);                                                                                        \
    const real r0 = d.table[d.material[i]].rest_density;                                                                                   \
    real fx[lanes] = {}, fy[lanes] = {}, fz[lanes] = {};                                                                                   \
    real wx[lanes] = {}, wy[lanes] = {}, wz[lanes] = {};                                                                                   \
    const pressure_coefficients fc{d.m, v.p_rho2, pi, real(0), real(0)};                                                                   \
    LANES<pressure_term::fluid>(fx, fy, fz, d.x, d.fluid_count, fc, d.ff_indices + d.ff_offsets[i], d.ff_offsets[i + 1] - d.ff_offsets[i], \
                                xi, yi, zi, d.inv_h, d.sigma, v.h2);                                                                       \
    const std::uint32_t* nb = d.fb_indices + d.fb_offsets[i];                                                                              \
    const std::size_t nb_count = d.fb_offsets[i + 1] - d.fb_offsets[i];                                                                    \
    if (v.pw != nullptr) {                                                                                                                 \
      const pressure_coefficients wc{d.vb, v.pw, pi, r0, real(1) / (r0 * r0)};                                                             \
      LANES<pressure_term::extrapolated_wall>(wx, wy, wz, d.xb, d.boundary_count, wc, nb, nb_count, xi, yi, zi, d.inv_h, d.sigma, v.h2);   \
    } else {                                                                                                                               \
      const pressure_coefficients wc{d.vb, nullptr, pi, real(2) * r0, real(0)};                                                            \
      LANES<pressure_term::mirrored_wall>(wx, wy, wz, d.xb, d.boundary_count, wc, nb, nb_count, xi, yi, zi, d.inv_h, d.sigma, v.h2);       \
    }                                                                                                                                      \
    const real ax = lane_total(fx) + lane_total(wx), ay = lane_total(fy) + lane_total(wy), az = lane_total(fz) + lane_total(wz);           \
    real* o = out + 3 * i;                                                                                                                 \
    if (add) {                                                                                                                             \
      o[0] += ax;                                                                                                                          \
      o[1] += ay;                                                                                                                          \
      o[2] += az;                                                                                                                          \
    } else {                                                                                                                               \
      o[0] = ax;                                                                                                                           \
      o[1] = ay;                                                                                                                           \
      o[2] = az;                                                                                                                           \
    }                                                                                                                                      \
  }

[[gnu::always_inline]] inline void pressure_body(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  PAINTSPH_PRESSURE_BODY(gradient_lanes)
}

// What a variant needs of a viscosity sum.
struct viscosity_view {
  density_view d;
  const real* u;    // fluid velocities, 3 per particle
  const real* rho;  // densities
  const real* nu;   // kinematic viscosity of every fluid particle, or null when every material has nu0
  const real* ub;   // boundary velocities, 3 per particle
  real nu0;         // the common viscosity (nu null), m^2/s
  real wall;        // wall friction (0: no wall term)
  real neg_factor;  // -K
  real eta2;        // 0.01 h^2, m^2
  real h2;          // h^2, m^2
};

// The scalars of particle i that its pair terms read.
struct viscous_particle {
  real x, y, z, ux, uy, uz;
  real rho;   // rho_i
  real nu;    // nu_i (fluid pairs average it with nu_j unless the viscosity is uniform)
  real wall;  // wall friction nu_i (wall pairs)
};

// Kinds of viscous pair: fluid with per-particle viscosities, fluid with one viscosity, wall.
enum class viscous_term { fluid, uniform_fluid, wall };

// One neighbour's central viscous term (viscosity_acceleration() in pair_sums.hpp), subtracted from (ax, ay, az).
template <viscous_term Term>
[[gnu::always_inline]] inline void viscous_pair(real& ax, real& ay, real& az, const viscosity_view& v, const real* xs, const real* us,
                                                const real* w, const viscous_particle& pi, int j, real inv_h, real dw_scale) {
  const int j3 = 3 * j;
  const real dx = pi.x - xs[j3], dy = pi.y - xs[j3 + 1], dz = pi.z - xs[j3 + 2];
  const real r2 = dx * dx + dy * dy + dz * dz;
  const bool inside = r2 > real(0) && r2 < v.h2;
  const real r = std::sqrt(r2);
  const real q = r * inv_h;
  const real t = clamp_positive(real(1) - q), s = clamp_positive(real(0.5) - q);
  const real dw = dw_scale * (real(24) * s * s - real(6) * t * t);  // gradient_term's (a shared helper slowed the pressure tail 5%)
  const real dot = dx * (pi.ux - us[j3]) + dy * (pi.uy - us[j3 + 1]) + dz * (pi.uz - us[j3 + 2]);
  real num, den;
  if constexpr (Term == viscous_term::wall) {
    num = pi.wall * w[j] * (v.neg_factor * dw) * dot;
    den = r * (r2 + v.eta2);
  } else {
    const real nu = Term == viscous_term::fluid ? real(0.5) * (pi.nu + v.nu[j]) : v.nu0;
    num = nu * (real(2) * w[j]) * (v.neg_factor * dw) * dot;
    den = (pi.rho + v.rho[j]) * (r * (r2 + v.eta2));
  }
  const real c_inside = num / (inside ? den : real(1));  // computed in every lane, as in gradient_term
  const real c = inside ? c_inside : real(0);
  ax -= c * dx;
  ay -= c * dy;
  az -= c * dz;
}

template <viscous_term Term>
[[gnu::always_inline]] inline void viscous_lanes(real (&px)[lanes], real (&py)[lanes], real (&pz)[lanes], const viscosity_view& v,
                                                 const real* xs, int /*xs_count*/, const real* us, const real* w,
                                                 const viscous_particle& pi, const std::uint32_t* nb, std::size_t count) {
  const real inv_h = v.d.inv_h, dw_scale = v.d.sigma * v.d.inv_h;
  std::size_t t = 0;
  for (; t + lanes <= count; t += lanes)
    for (std::size_t u = 0; u < lanes; ++u)
      viscous_pair<Term>(px[u], py[u], pz[u], v, xs, us, w, pi, static_cast<int>(nb[t + u]), inv_h, dw_scale);
  for (std::size_t u = 0; t < count; ++t, ++u)
    viscous_pair<Term>(px[u], py[u], pz[u], v, xs, us, w, pi, static_cast<int>(nb[t]), inv_h, dw_scale);
}

[[gnu::always_inline]] inline viscous_particle viscous_particle_of(const viscosity_view& v, std::size_t i) {
  const real nu = v.nu != nullptr ? v.nu[i] : v.nu0;
  return viscous_particle{v.d.x[3 * i], v.d.x[3 * i + 1], v.d.x[3 * i + 2], v.u[3 * i], v.u[3 * i + 1], v.u[3 * i + 2], v.rho[i],
                          nu,           v.wall * nu};
}

// out_i += (fluid lanes) + (wall lanes), each set of lanes pairwise (a macro of its lane loop, as the density body).
#define PAINTSPH_VISCOSITY_BODY(LANES)                                                                                 \
  const density_view& d = v.d;                                                                                         \
  for (std::size_t i = b; i != e; ++i) {                                                                               \
    const viscous_particle pi = viscous_particle_of(v, i);                                                             \
    real fx[lanes] = {}, fy[lanes] = {}, fz[lanes] = {};                                                               \
    real wx[lanes] = {}, wy[lanes] = {}, wz[lanes] = {};                                                               \
    const std::uint32_t* nf = d.ff_indices + d.ff_offsets[i];                                                          \
    const std::size_t nf_count = d.ff_offsets[i + 1] - d.ff_offsets[i];                                                \
    if (v.nu != nullptr) {                                                                                             \
      LANES<viscous_term::fluid>(fx, fy, fz, v, d.x, d.fluid_count, v.u, d.m, pi, nf, nf_count);                       \
    } else {                                                                                                           \
      LANES<viscous_term::uniform_fluid>(fx, fy, fz, v, d.x, d.fluid_count, v.u, d.m, pi, nf, nf_count);               \
    }                                                                                                                  \
    if (v.wall > real(0))                                                                                              \
      LANES<viscous_term::wall>(wx, wy, wz, v, d.xb, d.boundary_count, v.ub, d.vb, pi, d.fb_indices + d.fb_offsets[i], \
                                d.fb_offsets[i + 1] - d.fb_offsets[i]);                                                \
    real* o = out + 3 * i;                                                                                             \
    o[0] += lane_total(fx) + lane_total(wx);                                                                           \
    o[1] += lane_total(fy) + lane_total(wy);                                                                           \
    o[2] += lane_total(fz) + lane_total(wz);                                                                           \
  }

[[gnu::always_inline]] inline void viscosity_body(const viscosity_view& v, real* out, std::size_t b, std::size_t e) {
  PAINTSPH_VISCOSITY_BODY(viscous_lanes)
}

using density_fn = void (*)(const density_view&, real*, bool, std::size_t, std::size_t);
using pressure_fn = void (*)(const pressure_view&, real*, bool, std::size_t, std::size_t);
using viscosity_fn = void (*)(const viscosity_view&, real*, std::size_t, std::size_t);

#if PAINTSPH_PAIR_SUMS_INTRINSICS
// The AVX2 variant of the float build, in intrinsics: the same operations as the bodies above, lane for lane (no fused multiply-add,
// the same order, the same selects), so its results are the baseline's bits. What differs is how a block of eight
// neighbours is read: each position is one unaligned 16-byte load (x, y, z and a fourth value that is not used),
// and the eight are transposed into x, y and z vectors with shuffles, where the auto-vectorised loop gathered x, y
// and z separately. Only the per-neighbour scalars (mass, volume, p / rho^2, wall pressure) are gathered.
namespace avx2 {

// (x, y, z, -) of particle j; the last particle's 16 bytes would pass the array's end, so its fourth value is 0.
__attribute__((target("avx2"), always_inline)) inline __m128 position(const real* xs, int j, int count) {
  const real* p = xs + 3 * j;
  return j + 1 < count ? _mm_loadu_ps(p) : _mm_setr_ps(p[0], p[1], p[2], real(0));
}

struct quad {
  __m256 x, y, z, w;
};

// Eight 4-float rows row(0) .. row(7) transposed: lane u of x, y, z, w holds row(u)'s four values.
template <class Row>
__attribute__((target("avx2"), always_inline)) inline quad transpose8(const Row& row) {
  const __m256 r0 = _mm256_set_m128(row(4), row(0)), r1 = _mm256_set_m128(row(5), row(1));
  const __m256 r2 = _mm256_set_m128(row(6), row(2)), r3 = _mm256_set_m128(row(7), row(3));
  const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpacklo_ps(r2, r3);  // x0 x1 y0 y1 | x4 x5 y4 y5, ...
  const __m256 t2 = _mm256_unpackhi_ps(r0, r1), t3 = _mm256_unpackhi_ps(r2, r3);  // z0 z1 w0 w1 | z4 z5 w4 w5, ...
  return quad{_mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(1, 0, 1, 0)), _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(3, 2, 3, 2)),
              _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(1, 0, 1, 0)), _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(3, 2, 3, 2))};
}

// The vec3s xs[nb[u]] of eight neighbours, neighbour u in lane u of x, y and z (w is not used).
__attribute__((target("avx2"), always_inline)) inline quad load8(const real* xs, int count, const std::uint32_t* nb) {
  return transpose8([&](int u) { return position(xs, static_cast<int>(nb[u]), count); });
}

// The (x, y, z, w) rows xm[4 nb[u] ..] of eight neighbours, neighbour u in lane u (16 bytes each, no guard).
__attribute__((target("avx2"), always_inline)) inline quad load8x4(const real* xm, const std::uint32_t* nb) {
  return transpose8([&](int u) { return _mm_loadu_ps(xm + 4 * static_cast<std::size_t>(nb[u])); });
}

struct block {
  __m256 dx, dy, dz;  // x_i - x_j of the eight neighbours
  __m256i j;          // their indices
};

// The separations of neighbours nb[0 .. 8) from (xi, yi, zi), neighbour u in lane u.
__attribute__((target("avx2"), always_inline)) inline block separations(const real* xs, int count, const std::uint32_t* nb, __m256 xi,
                                                                        __m256 yi, __m256 zi) {
  const quad x = load8(xs, count, nb);
  return block{_mm256_sub_ps(xi, x.x), _mm256_sub_ps(yi, x.y), _mm256_sub_ps(zi, x.z),
               _mm256_loadu_si256(reinterpret_cast<const __m256i*>(nb))};
}

// clamp_positive(a): a < 0 ? 0 : a is max(0, a) with 0 as the first operand (vmaxps returns the second operand
// unless the first is greater, as the select does for -0 and NaN).
__attribute__((target("avx2"), always_inline)) inline __m256 positive(__m256 a) { return _mm256_max_ps(_mm256_setzero_ps(), a); }

// ((dx dx + dy dy) + dz dz)
__attribute__((target("avx2"), always_inline)) inline __m256 squared_norm(const block& b) {
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(b.dx, b.dx), _mm256_mul_ps(b.dy, b.dy)), _mm256_mul_ps(b.dz, b.dz));
}

// dW/dr of kernels::cubic_spline::derivative() at r = sqrt(r2) (dw_scale = sigma / h), and the lanes inside
// 0 < r2 < h2, as gradient_term computes them.
struct slope {
  __m256 inside, r, dw;
};
__attribute__((target("avx2"), always_inline)) inline slope spline_slope(__m256 r2, __m256 h2, __m256 inv_h, __m256 dw_scale) {
  const __m256 one = _mm256_set1_ps(1), half = _mm256_set1_ps(0.5F), c24 = _mm256_set1_ps(24), c6 = _mm256_set1_ps(6);
  const __m256 inside = _mm256_and_ps(_mm256_cmp_ps(r2, _mm256_setzero_ps(), _CMP_GT_OQ), _mm256_cmp_ps(r2, h2, _CMP_LT_OQ));
  const __m256 r = _mm256_sqrt_ps(r2);
  const __m256 q = _mm256_mul_ps(r, inv_h);
  const __m256 a = positive(_mm256_sub_ps(one, q)), s = positive(_mm256_sub_ps(half, q));
  return slope{inside, r,
               _mm256_mul_ps(dw_scale, _mm256_sub_ps(_mm256_mul_ps(_mm256_mul_ps(c24, s), s), _mm256_mul_ps(_mm256_mul_ps(c6, a), a)))};
}

// part += weight(j) W(|x_i - x_j|) over whole blocks of eight, then the rest as density_lanes does it.
// Fluid neighbours are read from the packed (x, y, z, m) array xm (their masses too, where the boundary's
// volumes are gathered); boundary neighbours from xs (xm unused).
template <bool Boundary>
__attribute__((target("avx2"), always_inline)) inline void density_lanes(real (&part)[lanes], const real* xm, const real* xs, int xs_count,
                                                                         const real* w, real scale, const std::uint32_t* nb,
                                                                         std::size_t count, real xi, real yi, real zi, real inv_h,
                                                                         real sigma) {
  const __m256 vx = _mm256_set1_ps(xi), vy = _mm256_set1_ps(yi), vz = _mm256_set1_ps(zi);
  const __m256 vinv_h = _mm256_set1_ps(inv_h), vsigma = _mm256_set1_ps(sigma), vscale = _mm256_set1_ps(scale);
  const __m256 one = _mm256_set1_ps(1), half = _mm256_set1_ps(0.5F), two = _mm256_set1_ps(2), eight = _mm256_set1_ps(8);
  __m256 acc = _mm256_loadu_ps(part);
  std::size_t t = 0;
  for (; t + lanes <= count; t += lanes) {
    block b;
    __m256 weight;
    if constexpr (!Boundary) {
      const quad p = load8x4(xm, nb + t);
      b = block{_mm256_sub_ps(vx, p.x), _mm256_sub_ps(vy, p.y), _mm256_sub_ps(vz, p.z), _mm256_setzero_si256()};
      weight = p.w;
    } else {
      b = separations(xs, xs_count, nb + t, vx, vy, vz);
      weight = _mm256_i32gather_ps(w, b.j, 4);
    }
    const __m256 q = _mm256_mul_ps(_mm256_sqrt_ps(squared_norm(b)), vinv_h);
    const __m256 a = positive(_mm256_sub_ps(one, q)), u = positive(_mm256_sub_ps(half, q));
    const __m256 kernel = _mm256_mul_ps(vsigma, _mm256_sub_ps(_mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(two, a), a), a),
                                                              _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(eight, u), u), u)));
    if constexpr (Boundary) weight = _mm256_mul_ps(vscale, weight);
    acc = _mm256_add_ps(acc, _mm256_mul_ps(weight, kernel));
  }
  _mm256_storeu_ps(part, acc);
  neighbor::density_lanes<Boundary>(part, xm, xs, xs_count, w, scale, nb + t, count - t, xi, yi, zi, inv_h, sigma);
}

__attribute__((target("avx2"))) void density(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  PAINTSPH_DENSITY_BODY(avx2::density_lanes)
}

// px -= coefficient grad W over whole blocks of eight (gradient_term's operations), then the rest as
// gradient_lanes does it.
template <pressure_term Term>
__attribute__((target("avx2"), always_inline)) inline void gradient_lanes(real (&px)[lanes], real (&py)[lanes], real (&pz)[lanes],
                                                                          const real* xs, int xs_count, const pressure_coefficients& c,
                                                                          const std::uint32_t* nb, std::size_t count, real xi, real yi,
                                                                          real zi, real inv_h, real sigma, real h2) {
  const __m256 vx = _mm256_set1_ps(xi), vy = _mm256_set1_ps(yi), vz = _mm256_set1_ps(zi);
  const __m256 vinv_h = _mm256_set1_ps(inv_h), vdw = _mm256_set1_ps(sigma * inv_h), vh2 = _mm256_set1_ps(h2);
  const __m256 one = _mm256_set1_ps(1);
  const __m256 pi = _mm256_set1_ps(c.pi), r0 = _mm256_set1_ps(c.r0), inv_r02 = _mm256_set1_ps(c.inv_r02);
  __m256 ax = _mm256_loadu_ps(px), ay = _mm256_loadu_ps(py), az = _mm256_loadu_ps(pz);
  std::size_t t = 0;
  for (; t + lanes <= count; t += lanes) {
    const block b = separations(xs, xs_count, nb + t, vx, vy, vz);
    const __m256 r2 = squared_norm(b);
    const slope k_r = spline_slope(r2, vh2, vinv_h, vdw);
    const __m256 inside = k_r.inside, r = k_r.r, dw = k_r.dw;
    const __m256 f = _mm256_and_ps(inside, _mm256_div_ps(dw, _mm256_blendv_ps(one, r, inside)));
    const __m256 wa = _mm256_i32gather_ps(c.a, b.j, 4);
    __m256 k;
    if constexpr (Term == pressure_term::fluid) {
      k = _mm256_mul_ps(wa, _mm256_add_ps(pi, _mm256_i32gather_ps(c.b, b.j, 4)));
    } else if constexpr (Term == pressure_term::mirrored_wall) {
      k = _mm256_mul_ps(_mm256_mul_ps(r0, wa), pi);
    } else {
      k = _mm256_mul_ps(_mm256_mul_ps(r0, wa), _mm256_add_ps(pi, _mm256_mul_ps(_mm256_i32gather_ps(c.b, b.j, 4), inv_r02)));
    }
    ax = _mm256_sub_ps(ax, _mm256_mul_ps(k, _mm256_mul_ps(b.dx, f)));
    ay = _mm256_sub_ps(ay, _mm256_mul_ps(k, _mm256_mul_ps(b.dy, f)));
    az = _mm256_sub_ps(az, _mm256_mul_ps(k, _mm256_mul_ps(b.dz, f)));
  }
  _mm256_storeu_ps(px, ax);
  _mm256_storeu_ps(py, ay);
  _mm256_storeu_ps(pz, az);
  neighbor::gradient_lanes<Term>(px, py, pz, xs, xs_count, c, nb + t, count - t, xi, yi, zi, inv_h, sigma, h2);
}

__attribute__((target("avx2"))) void pressure(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  PAINTSPH_PRESSURE_BODY(avx2::gradient_lanes)
}

// The central viscous terms over whole blocks of eight (viscous_pair's operations), then the rest as
// viscous_lanes does it.
template <viscous_term Term>
__attribute__((target("avx2"), always_inline)) inline void viscous_lanes(real (&px)[lanes], real (&py)[lanes], real (&pz)[lanes],
                                                                         const viscosity_view& v, const real* xs, int xs_count,
                                                                         const real* us, const real* w, const viscous_particle& pi,
                                                                         const std::uint32_t* nb, std::size_t count) {
  const __m256 vx = _mm256_set1_ps(pi.x), vy = _mm256_set1_ps(pi.y), vz = _mm256_set1_ps(pi.z);
  const __m256 ux = _mm256_set1_ps(pi.ux), uy = _mm256_set1_ps(pi.uy), uz = _mm256_set1_ps(pi.uz);
  const __m256 vinv_h = _mm256_set1_ps(v.d.inv_h), vdw = _mm256_set1_ps(v.d.sigma * v.d.inv_h), vh2 = _mm256_set1_ps(v.h2);
  const __m256 one = _mm256_set1_ps(1), half = _mm256_set1_ps(0.5F), two = _mm256_set1_ps(2);
  const __m256 eta2 = _mm256_set1_ps(v.eta2), nf = _mm256_set1_ps(v.neg_factor);
  const __m256 rho_i = _mm256_set1_ps(pi.rho), nu_i = _mm256_set1_ps(pi.nu), nu0 = _mm256_set1_ps(v.nu0), wall = _mm256_set1_ps(pi.wall);
  __m256 ax = _mm256_loadu_ps(px), ay = _mm256_loadu_ps(py), az = _mm256_loadu_ps(pz);
  std::size_t t = 0;
  for (; t + lanes <= count; t += lanes) {
    const block b = separations(xs, xs_count, nb + t, vx, vy, vz);
    const quad u = load8(us, xs_count, nb + t);
    const __m256 r2 = squared_norm(b);
    const slope k_r = spline_slope(r2, vh2, vinv_h, vdw);
    const __m256 inside = k_r.inside, r = k_r.r, dw = k_r.dw;
    const __m256 dot =
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(b.dx, _mm256_sub_ps(ux, u.x)), _mm256_mul_ps(b.dy, _mm256_sub_ps(uy, u.y))),
                      _mm256_mul_ps(b.dz, _mm256_sub_ps(uz, u.z)));
    const __m256 wj = _mm256_i32gather_ps(w, b.j, 4);
    __m256 num, den;
    if constexpr (Term == viscous_term::wall) {
      num = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(wall, wj), _mm256_mul_ps(nf, dw)), dot);
      den = _mm256_mul_ps(r, _mm256_add_ps(r2, eta2));
    } else {
      __m256 nu = nu0;
      if constexpr (Term == viscous_term::fluid) nu = _mm256_mul_ps(half, _mm256_add_ps(nu_i, _mm256_i32gather_ps(v.nu, b.j, 4)));
      num = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(nu, _mm256_mul_ps(two, wj)), _mm256_mul_ps(nf, dw)), dot);
      den = _mm256_mul_ps(_mm256_add_ps(rho_i, _mm256_i32gather_ps(v.rho, b.j, 4)), _mm256_mul_ps(r, _mm256_add_ps(r2, eta2)));
    }
    const __m256 c = _mm256_and_ps(inside, _mm256_div_ps(num, _mm256_blendv_ps(one, den, inside)));
    ax = _mm256_sub_ps(ax, _mm256_mul_ps(c, b.dx));
    ay = _mm256_sub_ps(ay, _mm256_mul_ps(c, b.dy));
    az = _mm256_sub_ps(az, _mm256_mul_ps(c, b.dz));
  }
  _mm256_storeu_ps(px, ax);
  _mm256_storeu_ps(py, ay);
  _mm256_storeu_ps(pz, az);
  neighbor::viscous_lanes<Term>(px, py, pz, v, xs, xs_count, us, w, pi, nb + t, count - t);
}

__attribute__((target("avx2"))) void viscosity(const viscosity_view& v, real* out, std::size_t b, std::size_t e) {
  PAINTSPH_VISCOSITY_BODY(avx2::viscous_lanes)
}

}  // namespace avx2

#endif

#if PAINTSPH_PAIR_SUMS_INTRINSICS && !PAINTSPH_PAIR_SUMS_X86
// The build's own flags have AVX2: its one loop is the intrinsics.
void density_baseline(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  avx2::density(v, out, subtract, b, e);
}
void pressure_baseline(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) { avx2::pressure(v, out, add, b, e); }
void viscosity_baseline(const viscosity_view& v, real* out, std::size_t b, std::size_t e) { avx2::viscosity(v, out, b, e); }
constexpr density_fn density_intrinsics = density_baseline;  // the variant that reads density_view::xm
#else
void density_baseline(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  density_body(v, out, subtract, b, e);
}
void pressure_baseline(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) { pressure_body(v, out, add, b, e); }
void viscosity_baseline(const viscosity_view& v, real* out, std::size_t b, std::size_t e) { viscosity_body(v, out, b, e); }
#endif

#if PAINTSPH_PAIR_SUMS_X86 && PAINTSPH_PAIR_SUMS_INTRINSICS
__attribute__((target("avx2"))) void density_avx2(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  avx2::density(v, out, subtract, b, e);
}
constexpr density_fn density_intrinsics = density_avx2;  // the variant that reads density_view::xm
__attribute__((target("avx2"))) void pressure_avx2(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  avx2::pressure(v, out, add, b, e);
}
__attribute__((target("avx2"))) void viscosity_avx2(const viscosity_view& v, real* out, std::size_t b, std::size_t e) {
  avx2::viscosity(v, out, b, e);
}
#elif PAINTSPH_PAIR_SUMS_X86
__attribute__((target("avx2"))) void density_avx2(const density_view& v, real* out, bool subtract, std::size_t b, std::size_t e) {
  density_body(v, out, subtract, b, e);
}
__attribute__((target("avx2"))) void pressure_avx2(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  pressure_body(v, out, add, b, e);
}
__attribute__((target("avx2"))) void viscosity_avx2(const viscosity_view& v, real* out, std::size_t b, std::size_t e) {
  viscosity_body(v, out, b, e);
}
#endif
#if !PAINTSPH_PAIR_SUMS_INTRINSICS
constexpr density_fn density_intrinsics = nullptr;  // no variant reads density_view::xm
#endif
#if PAINTSPH_PAIR_SUMS_X86
__attribute__((target("arch=x86-64-v4"))) void density_avx512(const density_view& v, real* out, bool subtract, std::size_t b,
                                                              std::size_t e) {
  density_body(v, out, subtract, b, e);
}
__attribute__((target("arch=x86-64-v4"))) void pressure_avx512(const pressure_view& v, real* out, bool add, std::size_t b, std::size_t e) {
  pressure_body(v, out, add, b, e);
}
__attribute__((target("arch=x86-64-v4"))) void viscosity_avx512(const viscosity_view& v, real* out, std::size_t b, std::size_t e) {
  viscosity_body(v, out, b, e);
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

#if PAINTSPH_PAIR_SUMS_X86
// The variant of one sum that isa_choice() names.
template <class Fn>
Fn chosen(Fn baseline, Fn avx2, Fn avx512) noexcept {
  switch (isa_choice().load(std::memory_order_relaxed)) {
    case pair_sum_isa::avx512:
      return avx512;
    case pair_sum_isa::avx2:
      return avx2;
    default:
      return baseline;
  }
}
density_fn density_variant() noexcept { return chosen<density_fn>(density_baseline, density_avx2, density_avx512); }
pressure_fn pressure_variant() noexcept { return chosen<pressure_fn>(pressure_baseline, pressure_avx2, pressure_avx512); }
viscosity_fn viscosity_variant() noexcept { return chosen<viscosity_fn>(viscosity_baseline, viscosity_avx2, viscosity_avx512); }
#else
density_fn density_variant() noexcept { return density_baseline; }
pressure_fn pressure_variant() noexcept { return pressure_baseline; }
viscosity_fn viscosity_variant() noexcept { return viscosity_baseline; }
#endif

// The fluid's (x, y, z, m) in one array, for the AVX2 intrinsics (`wanted`), else null. Kept per calling thread.
const real* packed_positions_masses(bool wanted, const density_inputs& in) {
  if (!wanted) return nullptr;
  thread_local std::vector<real> scratch;
  const std::size_t n = in.positions.size();
  scratch.resize(4 * n);
  real* const xm = scratch.data();
  const auto x = in.positions;
  const auto m = in.masses;
  parallel_for_each(n, [&](std::size_t j) {
    xm[4 * j] = x[j].x();
    xm[4 * j + 1] = x[j].y();
    xm[4 * j + 2] = x[j].z();
    xm[4 * j + 3] = m[j];
  });
  return xm;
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
                      w.value(0),
                      static_cast<int>(in.positions.size()),
                      static_cast<int>(in.boundary_positions.size())};
}

void run_density(const kernels::cubic_spline& w, const density_inputs& in, std::span<real> out, bool subtract) {
  const std::size_t n = in.positions.size();
  if (n == 0) return;
  density_view v = view_of(w, in);
  const density_fn f = density_variant();
  v.xm = packed_positions_masses(f == density_intrinsics, in);
  real* o = out.data();
  parallel_for_ranges(n, parallel_block, [&](std::size_t b, std::size_t e) { f(v, o, subtract, b, e); });
}

#undef PAINTSPH_DENSITY_BODY
#undef PAINTSPH_PRESSURE_BODY
#undef PAINTSPH_VISCOSITY_BODY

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

void viscosity_acceleration(const kernels::cubic_spline& w, const viscosity_inputs& in, std::span<vec3> acc) {
  const density_inputs& d = in.particles;
  const std::size_t n = d.positions.size();
  if (n == 0) return;
  PAINTSPH_ASSERT(in.velocities.size() == n && in.densities.size() == n && acc.size() == n &&
                  in.boundary_velocities.size() == d.boundary_positions.size());
  // nu_j per particle, unless every material has the same viscosity ((nu + nu) / 2 = nu exactly, so the uniform
  // form is the same sum).
  const auto table = d.material_table;
  const real nu0 = table.empty() ? real(0) : table[0].kinematic_viscosity;
  const bool uniform = std::all_of(table.begin(), table.end(), [&](const fluid_material& m) { return m.kinematic_viscosity == nu0; });
  thread_local std::vector<real> nu_scratch;  // per calling thread, as pressure_acceleration()'s
  if (!uniform) {
    nu_scratch.resize(n);
    real* const nu = nu_scratch.data();
    const auto mat = d.materials;
    parallel_for_each(n, [&](std::size_t j) { nu[j] = table[mat[j]].kinematic_viscosity; });
  }
  const real h = w.support();
  const viscosity_view v{view_of(w, d),
                         in.velocities.data()->data(),
                         in.densities.data(),
                         uniform ? nullptr : nu_scratch.data(),
                         in.boundary_velocities.empty() ? nullptr : in.boundary_velocities.data()->data(),
                         nu0,
                         in.wall_friction,
                         -in.factor,
                         real(0.01) * h * h,
                         h * h};
  const viscosity_fn f = viscosity_variant();
  real* o = acc.data()->data();
  parallel_for_ranges(n, parallel_block, [&](std::size_t b, std::size_t e) { f(v, o, b, e); });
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
