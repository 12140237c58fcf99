#include <catch2/catch.hpp>

#include <cmath>

#include "paintsph/core/kernels.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
// Sums W over a cubic lattice of spacing dx around the origin: a Riemann sum of the kernel integral.
template <class K>
double lattice_integral(const K& k, double dx, ps::vec3 offset = ps::vec3::Zero()) {
  const int n = static_cast<int>(std::ceil(k.support() / dx)) + 1;
  double sum = 0;
  for (int z = -n; z <= n; ++z)
    for (int y = -n; y <= n; ++y)
      for (int x = -n; x <= n; ++x) {
        const ps::vec3 p = ps::vec3(real(x), real(y), real(z)) * static_cast<real>(dx) + offset;
        sum += static_cast<double>(k.value(p.norm()));
      }
  return sum * dx * dx * dx;
}
}  // namespace

TEMPLATE_TEST_CASE("kernel integrates to one on a fine lattice", "[kernels]", ps::kernels::cubic_spline, ps::kernels::wendland_c2) {
  const TestType k(real(0.1));
  const double sum = lattice_integral(k, 0.1 / 40, ps::vec3(real(0.0011), real(0.0007), real(0.0003)));
  INFO("integral = " << sum);
  CHECK(std::abs(sum - 1.0) < 1e-3);
}

TEMPLATE_TEST_CASE("kernel gradient is antisymmetric", "[kernels]", ps::kernels::cubic_spline, ps::kernels::wendland_c2) {
  const TestType k(real(1));
  for (int s = 0; s < 50; ++s) {
    const ps::vec3 d(std::sin(real(s)) * real(0.6), std::cos(real(3 * s)) * real(0.5), std::sin(real(7 * s)) * real(0.4));
    const ps::vec3 g1 = k.gradient(d), g2 = k.gradient(-d);
    CHECK((g1 + g2).norm() <= real(1e-6) * (g1.norm() + real(1e-12)));
    // The gradient with respect to x_i points from x_i towards x_j: W grows as they approach.
    if (d.norm() < real(1) && d.norm() > real(1e-3)) CHECK(g1.dot(d) < real(0));
  }
}

TEMPLATE_TEST_CASE("kernel support is compact and values are non-negative", "[kernels]", ps::kernels::cubic_spline,
                   ps::kernels::wendland_c2) {
  const real h = real(0.02);
  const TestType k(h);
  for (int s = 0; s <= 400; ++s) {
    const real r = h * real(1.5) * real(s) / real(400);
    CHECK(k.value(r) >= real(0));
    if (r >= h) {
      CHECK(k.value(r) == real(0));
      CHECK(k.derivative(r) == real(0));
      CHECK(k.gradient(ps::vec3(r, 0, 0)).isZero());
    }
  }
  CHECK(k.gradient(ps::vec3::Zero()).isZero());
}

TEMPLATE_TEST_CASE("kernel derivative matches a finite difference of the value", "[kernels]", ps::kernels::cubic_spline,
                   ps::kernels::wendland_c2) {
  const TestType k(real(1));
  for (double r = 0.05; r < 0.95; r += 0.05) {
    const double e = 1e-3;
    const double fd =
        (static_cast<double>(k.value(static_cast<real>(r + e))) - static_cast<double>(k.value(static_cast<real>(r - e)))) / (2 * e);
    CHECK(static_cast<double>(k.derivative(static_cast<real>(r))) == Approx(fd).margin(2e-3 * std::abs(static_cast<double>(k.value(0)))));
  }
}
