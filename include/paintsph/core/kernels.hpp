#pragma once
/// @file
/// SPH smoothing kernels in 3D with compact support radius h (W = 0 for r >= h).
///
/// Both kernels are normalised so that the integral of W over space is 1 (units 1/m^3).
/// The cubic spline is the Monaghan M4 kernel written over its full support h (often h = 2 * spacing);
/// Wendland C2 has no pairing instability and is smoother in its gradient.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <numbers>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// What a kernel policy provides. r is a distance in m, d a difference vector x_i - x_j in m.
template <class K>
concept sph_kernel = requires(const K k, real r, const vec3& d) {
  { k.support() } -> std::convertible_to<real>;      // h, m
  { k.value(r) } -> std::convertible_to<real>;       // W(r), 1/m^3
  { k.derivative(r) } -> std::convertible_to<real>;  // dW/dr, 1/m^4
  { k.gradient(d) } -> std::convertible_to<vec3>;    // grad_i W(x_i - x_j), 1/m^4
};

namespace kernels {

/// Cubic B-spline (M4), support radius h.
class cubic_spline {
 public:
  /// @param h support radius, m (> 0)
  explicit cubic_spline(real h) noexcept : h_(h), inv_h_(real(1) / h), sigma_(real(8) / (std::numbers::pi_v<real> * h * h * h)) {}

  /// Support radius h, m.
  [[nodiscard]] real support() const noexcept { return h_; }
  /// 1 / h, 1/m (the factor value() and derivative() scale r by).
  [[nodiscard]] real inverse_support() const noexcept { return inv_h_; }
  /// sigma = 8 / (pi h^3), 1/m^3 (W(0) = sigma).
  [[nodiscard]] real normalisation() const noexcept { return sigma_; }

  /// W(r), 1/m^3.
  /// Branch-free: W = sigma (2 max(1 - q, 0)^3 - 8 max(1/2 - q, 0)^3), which equals the two-piece
  /// spline (1 - 6q^2 + 6q^3 for q <= 1/2, 2(1 - q)^3 up to q = 1); in a neighbour loop the two pieces
  /// alternate at random and a branch would be mispredicted about every other pair.
  [[nodiscard]] real value(real r) const noexcept {
    const real q = r * inv_h_;
    const real t = std::max(real(1) - q, real(0)), u = std::max(real(0.5) - q, real(0));
    return sigma_ * (real(2) * t * t * t - real(8) * u * u * u);
  }

  /// dW/dr, 1/m^4 (<= 0).
  /// Branch-free like value(): dW/dr = sigma/h (24 max(1/2 - q, 0)^2 - 6 max(1 - q, 0)^2).
  [[nodiscard]] real derivative(real r) const noexcept {
    const real q = r * inv_h_;
    const real t = std::max(real(1) - q, real(0)), u = std::max(real(0.5) - q, real(0));
    return sigma_ * inv_h_ * (real(24) * u * u - real(6) * t * t);
  }

  /// Gradient with respect to x_i of W(|x_i - x_j|), given d = x_i - x_j; 1/m^4. Zero at d = 0.
  [[nodiscard]] vec3 gradient(const vec3& d) const noexcept {
    const real r2 = d.squaredNorm();
    if (r2 <= real(0) || r2 >= h_ * h_) return vec3::Zero();
    const real r = std::sqrt(r2);
    return d * (derivative(r) / r);
  }

 private:
  real h_, inv_h_, sigma_;
};

/// Wendland C2 kernel in 3D, support radius h.
class wendland_c2 {
 public:
  /// @param h support radius, m (> 0)
  explicit wendland_c2(real h) noexcept : h_(h), inv_h_(real(1) / h), sigma_(real(21) / (real(2) * std::numbers::pi_v<real> * h * h * h)) {}

  /// Support radius h, m.
  [[nodiscard]] real support() const noexcept { return h_; }

  /// W(r), 1/m^3.
  [[nodiscard]] real value(real r) const noexcept {
    const real q = r * inv_h_;
    if (q >= real(1)) return real(0);
    const real t = real(1) - q;
    const real t2 = t * t;
    return sigma_ * t2 * t2 * (real(1) + real(4) * q);
  }

  /// dW/dr, 1/m^4 (<= 0).
  [[nodiscard]] real derivative(real r) const noexcept {
    const real q = r * inv_h_;
    if (q >= real(1)) return real(0);
    const real t = real(1) - q;
    return -sigma_ * inv_h_ * real(20) * q * t * t * t;
  }

  /// Gradient with respect to x_i of W(|x_i - x_j|), given d = x_i - x_j; 1/m^4. Zero at d = 0.
  [[nodiscard]] vec3 gradient(const vec3& d) const noexcept {
    const real r2 = d.squaredNorm();
    if (r2 <= real(0) || r2 >= h_ * h_) return vec3::Zero();
    const real r = std::sqrt(r2);
    return d * (derivative(r) / r);
  }

 private:
  real h_, inv_h_, sigma_;
};

static_assert(sph_kernel<cubic_spline>);
static_assert(sph_kernel<wendland_c2>);

}  // namespace kernels

/// Particle mass that makes a resting lattice of this spacing read exactly rho0 with this kernel, kg.
/// (The plain rho0 * s^3 reads about 0.3% high with the cubic spline at h = 2 s.)
template <class Kernel>
[[nodiscard]] real calibrated_mass(const Kernel& k, real spacing, real rest_density) {
  const int n = static_cast<int>(std::ceil(k.support() / spacing)) + 1;
  double sum = 0;
  for (int z = -n; z <= n; ++z)
    for (int y = -n; y <= n; ++y)
      for (int x = -n; x <= n; ++x) sum += static_cast<double>(k.value((vec3(real(x), real(y), real(z)) * spacing).norm()));
  return static_cast<real>(static_cast<double>(rest_density) / sum);
}

PAINTSPH_NAMESPACE_END
