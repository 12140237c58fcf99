// The Lucas-Washburn integration that absorption::lucas_washburn uses (advance_penetration), checked
// against the analytic law and the table of docs/validation.md / reference validation.md.
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <paintsph/absorption/washburn.hpp>

namespace ps = paintsph;
namespace ab = paintsph::absorption;

namespace {

// Integrates with the policy's own update, storing l in the library scalar between sub-steps as the
// particle_set does; the sub-steps vary in length like adaptive ones (1e-5 s .. 1.9e-4 s).
double integrate(double rate, double t_end, double l0) {
  ps::real l = 0;  // a fresh contact
  double t = 0;
  int k = 0;
  while (t < t_end) {
    double dt = 1e-5 * (1 + (k++ % 19));
    if (t + dt > t_end) dt = t_end - t;
    l = ab::advance_penetration(l, rate, dt, l0);
    t += dt;
  }
  return static_cast<double>(l);
}

ab::washburn_params water(double r, double eps = 0) {
  ab::washburn_params p;
  p.radius = r;
  p.slip = eps;
  p.surface_tension = 0.0728;
  p.viscosity = 1.0e-3;
  p.contact_angle = 0;
  return p;
}

}  // namespace

TEST_CASE("Washburn penetration of water follows the analytic law and the validation table", "[absorption]") {
  struct row {
    double r, t, table_mm;
  };
  // reference/validation.md: l(0.1 s), l(1 s) for r = 1e-6 and 1e-5 m.
  const std::vector<row> rows{{1e-6, 0.1, 1.91}, {1e-6, 1.0, 6.03}, {1e-5, 0.1, 6.03}, {1e-5, 1.0, 19.08}};
  const double l0 = 1e-6;
  for (const row& c : rows) {
    const double rate = ab::washburn_rate(water(c.r));
    // l^2/t column of the table: gamma r cos(theta) / (2 mu).
    CHECK(rate == Approx(0.0728 * c.r / 2e-3).epsilon(1e-12));
    const double l = integrate(rate, c.t, l0);
    const double exact = ab::washburn_length(l0, rate, c.t);
    const double err_exact = std::abs(l - exact) / exact;
    const double err_table = std::abs(l * 1e3 - c.table_mm) / c.table_mm;
    fmt::print(
        "washburn r = {:.0e} m, t = {} s: l = {:.4f} mm (analytic {:.4f} mm, table {} mm); rel. error vs analytic {:.2e}, vs table "
        "{:.2e}\n",
        c.r, c.t, l * 1e3, exact * 1e3, c.table_mm, err_exact, err_table);
    CHECK(err_exact < 1e-4);
    CHECK(err_table < 0.01);
  }
}

TEST_CASE("Washburn penetration with slip under a constant extra pressure", "[absorption]") {
  // l^2 = l0^2 + P (r^2 + 4 eps r) t / (4 mu), with P = P_c + P_h.
  auto p = water(2e-6, 5e-7);
  p.contact_angle = 0.6;
  p.extra_pressure = 2000;  // Pa, e.g. a 0.2 m column of water
  const double r = p.radius, eps = p.slip;
  const double pc = 2 * p.surface_tension * std::cos(p.contact_angle) / r;
  CHECK(ab::capillary_pressure(p.surface_tension, p.contact_angle, r) == Approx(pc).epsilon(1e-12));
  const double pressure = pc + p.extra_pressure;
  const double rate = ab::washburn_rate(p);
  CHECK(rate == Approx(pressure * (r * r + 4 * eps * r) / (4 * p.viscosity)).epsilon(1e-12));
  const double l0 = 1e-5;
  for (const double t : {0.01, 0.1, 1.0}) {
    const double l = integrate(rate, t, l0);
    const double exact = std::sqrt(l0 * l0 + pressure * (r * r + 4 * eps * r) * t / (4 * p.viscosity));
    const double err = std::abs(l - exact) / exact;
    fmt::print("washburn with slip eps = {:.0e} m, P = {:.0f} Pa, t = {} s: l = {:.5f} mm, analytic {:.5f} mm, rel. error {:.2e}\n", eps,
               pressure, t, l * 1e3, exact * 1e3, err);
    CHECK(err < 1e-4);
  }
}

TEST_CASE("Washburn rate is zero without a capillary and the start is regular", "[absorption]") {
  CHECK(ab::washburn_rate(water(0)) == 0);
  CHECK(ab::capillary_pressure(0.07, 0, 0) == 0);
  // A fresh contact starts at l0, not at the singular l = 0.
  CHECK(ab::washburn_advance(0, 0, 1, 1e-6) == Approx(1e-6));
  CHECK(ab::washburn_advance(0, 3.64e-5, 0, 1e-6) == Approx(1e-6));
  // One step of any length is exact: the result does not depend on how the interval is cut.
  const double rate = ab::washburn_rate(water(1e-6));
  const double one = ab::washburn_advance(1e-6, rate, 1.0, 1e-6);
  double many = 1e-6;
  for (int k = 0; k < 1000; ++k) many = ab::washburn_advance(many, rate, 1e-3, 1e-6);
  CHECK(many == Approx(one).epsilon(1e-12));
}
