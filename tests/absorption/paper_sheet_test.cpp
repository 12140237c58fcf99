// absorption::paper_sheet: sideways wicking against the Washburn sharp-front law, its conservation, and the
// front that belongs to the paper.
#include <cmath>
#include <cstddef>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <paintsph/absorption/paper_sheet.hpp>
#include "absorption/sheet_strip.hpp"

namespace ps = paintsph;
namespace ab = paintsph::absorption;
using ps::real;

namespace {

using sheet_strip::strip;

constexpr double water_gamma_over_mu = 0.0728 / 1e-3;  // m/s

}  // namespace

TEST_CASE("wicking from a saturated edge follows the Washburn front x^2 = k t", "[absorption]") {
  const real dx = real(1e-4);
  const double thickness = 2e-4, phi = 0.5, capacity = phi * thickness;
  strip s(400, 1, dx, static_cast<real>(thickness));  // 40 mm: the front stays inside
  const double area = static_cast<double>(dx) * static_cast<double>(dx);
  const double k = s.sheet.paper_factor(0) * water_gamma_over_mu;  // capillary Washburn rate of the sheet, m^2/s
  CHECK(k == Approx(0.0728 * 1e-6 / 2e-3).epsilon(1e-6));
  const double dt = 2e-4;
  double t = 0, last = 0, previous = 1;
  for (const double until : {0.4, 1.6, 6.4}) {
    while (t < until - 1e-12) {
      // Hold cell 0 saturated (the reservoir), then wick.
      const double deficit = (capacity - s.sheet.taken(0)) * area;
      if (deficit > 0) s.sheet.add_taken(0, deficit, water_gamma_over_mu);
      s.sheet.wick(dt, 1.0, 1e-3, 100000);
      t += dt;
    }
    // Volume per unit edge length taken in beyond the reservoir's centre (the held value sits there).
    double taken = 0;
    std::size_t reach = 0;
    for (std::size_t c = 1; c < 400; ++c) {
      taken += s.sheet.taken(c) * static_cast<double>(dx);
      if (s.sheet.taken(c) > 0.01 * capacity) reach = c;
    }
    taken += 0.5 * capacity * static_cast<double>(dx);
    const double washburn = capacity * std::sqrt(k * t);
    const double err = taken / washburn - 1;
    previous = last == 0 ? 1.0 : std::abs(last);
    last = err;
    fmt::print(
        "wicking 1D, t = {:.1f} s: taken in {:.4e} m^2 per edge length, Washburn phi T sqrt(k t) = {:.4e} (rel. error {:+.4f}); "
        "wet to {:.2f} mm, sharp front sqrt(k t) = {:.2f} mm\n",
        t, taken, washburn, err, static_cast<double>(reach) * static_cast<double>(dx) * 1e3, std::sqrt(k * t) * 1e3);
  }
  // The error shrinks as the front spans more cells (an offset of a few cells near the reservoir).
  CHECK(std::abs(last) < 0.03);
  CHECK(std::abs(last) < previous);
}

TEST_CASE("wicking conserves the liquid and spreads it from wet to dry only", "[absorption]") {
  const real dx = real(1e-3);
  strip s(40, 40, dx, real(2e-4));
  const double area = static_cast<double>(dx) * static_cast<double>(dx);
  // A wet square in the middle, half saturated.
  for (int v = 17; v < 23; ++v)
    for (int u = 17; u < 23; ++u) s.sheet.add_taken(s.sheet.map().index(u, v), 0.5 * 1e-4 * area, water_gamma_over_mu);
  const double v0 = s.total();
  double worst = 0, s_max = 0;
  for (int step = 0; step < 200; ++step) {
    s.sheet.wick(1e-3, 1.0, 1e-3, 100000);
    worst = std::max(worst, std::abs(s.total() - v0) / v0);
  }
  for (std::size_t c = 0; c < s.sheet.map().cell_count(); ++c) s_max = std::max(s_max, s.sheet.taken(c) / 1e-4);
  fmt::print("wicking 2D: {} wet cells after 0.2 s (36 at the start), liquid rel. error {:.2e}, max saturation {:.3f}\n",
             s.sheet.wet_cells(), worst, s_max);
  CHECK(worst < 1e-12);
  CHECK(s.sheet.wet_cells() > 36);
  CHECK(s_max <= 0.5 + 1e-12);  // monotone: no cell above the wettest start
}

TEST_CASE("a paper cell's front continues where the last liquid left it", "[absorption]") {
  const real dx = real(1e-3);
  strip s(3, 3, dx, real(0.01));
  ab::washburn_params water;
  water.surface_tension = 0.0728;
  water.viscosity = 1e-3;
  const std::size_t c = s.sheet.map().index(1, 1);
  const double k = ab::washburn_rate([&] {
    ab::washburn_params w = water;
    w.radius = 1e-6;
    return w;
  }());
  const double l0 = 1e-6, dt = 1e-3;
  // 0.05 s under liquid, 0.05 s dry, 0.05 s under liquid again: the front is at l(0.1 s), not restarted.
  for (int k1 = 0; k1 < 50; ++k1) s.sheet.intake(c, water, 1.0, 1.0, dt, l0, true);
  for (int k1 = 0; k1 < 50; ++k1) s.sheet.intake(c, water, 0.0, 1.0, dt, l0, true);
  for (int k1 = 0; k1 < 50; ++k1) s.sheet.intake(c, water, 1.0, 1.0, dt, l0, true);
  const double l = s.sheet.penetration(c), exact = ab::washburn_length(l0, k, 0.1);
  fmt::print("front kept by the paper: l = {:.5f} mm after 0.1 s under liquid (in two visits), analytic {:.5f} mm\n", l * 1e3, exact * 1e3);
  CHECK(l == Approx(exact).epsilon(1e-6));
  CHECK(s.sheet.pending(c) == Approx(0.5 * l * 1e-6).epsilon(1e-6));
  // No liquid standing there (supply 0): the front does not move.
  s.sheet.intake(c, water, 1.0, s.sheet.pending(c), dt, l0, true);
  CHECK(s.sheet.penetration(c) == Approx(l).epsilon(1e-12));
}
