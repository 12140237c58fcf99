// Backruns and blooms (absorption::paper_sheet's wicking transport): clear water soaking into a damp, pigmented wash
// pushes the wash's loose pigment outward into a dark rim around a pale centre; the pigment is conserved, nothing moves
// with the transport off, and the bloom's shape converges as the paper's cells shrink.
#include <algorithm>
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

constexpr double bloom_width = 0.02;           // sheet edge, m
constexpr double bloom_capacity = 0.5 * 2e-4;  // porosity * thickness, m
constexpr double bloom_gamma_over_mu = 0.0728 / 1e-3;
constexpr double bloom_wash = 1e-3;  // pigment of the damp wash, kg/m^2
constexpr double bloom_drop = 2e-3;  // radius of the clear water held at saturation, m

// A square sheet of `cells` x `cells` paper particles (one per map cell), at saturation `wetness` everywhere (0.1:
// damp) and carrying a uniform wash of one pigment.
struct damp_wash : sheet_strip::strip {
  double cell = 0;
  explicit damp_wash(int cells, double wetness = 0.1)
      : strip(cells, cells, static_cast<real>(bloom_width / cells), real(2e-4)), cell(bloom_width / cells) {
    const double area = cell * cell;
    for (std::size_t c = 0; c < sheet.map().cell_count(); ++c) {
      sheet.add_taken(c, wetness * bloom_capacity * area, bloom_gamma_over_mu);
      sheet.map().add_cell_pigment(c, 0, bloom_wash);
    }
  }
  double radius(std::size_t c) const {
    const int cols = sheet.map().columns();
    const double x = (static_cast<double>(c % static_cast<std::size_t>(cols)) + 0.5) * cell - 0.5 * bloom_width;
    const double z = (static_cast<double>(c / static_cast<std::size_t>(cols)) + 0.5) * cell - 0.5 * bloom_width;
    return std::hypot(x, z);
  }
  // Clear water soaks in under a drop of radius bloom_drop for `hold` s (the cells under it are kept saturated), then
  // the sheet wicks on its own until `until` s; sub-steps of 1 ms.
  void run(double hold, double until, double transport) {
    const double dt = 1e-3, area = cell * cell;
    for (double t = 0; t < until - 1e-9; t += dt) {
      if (t < hold)
        for (std::size_t c = 0; c < sheet.map().cell_count(); ++c) {
          const double deficit = (bloom_capacity - sheet.taken(c)) * area;
          if (radius(c) < bloom_drop && deficit > 0) sheet.add_taken(c, deficit, bloom_gamma_over_mu);
        }
      sheet.wick(dt, 1.0, 1e-3, 1000000, transport);
    }
  }
};

// The bloom's shape: the mean pigment inside half the drop's radius and the ring-averaged profile's peak (relative to
// the wash), and the rim's radius (the mean radius of the pigment in excess of the wash).
struct bloom_shape {
  double centre = 0, rim = 0, rim_radius = 0, total = 0;
};
bloom_shape measure(const damp_wash& w) {
  const ab::paper_map& map = w.sheet.map();
  constexpr int bins = 40;  // rings of 0.25 mm out to 10 mm
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  bloom_shape s;
  double centre = 0, centre_n = 0, excess = 0, excess_r = 0;
  for (std::size_t c = 0; c < map.cell_count(); ++c) {
    const double r = w.radius(c), p = map.cell_pigment(c, 0);
    s.total += p * w.cell * w.cell;
    if (p > bloom_wash) {
      excess += p - bloom_wash;
      excess_r += (p - bloom_wash) * r;
    }
    if (r < 0.5 * bloom_drop) {
      centre += p;
      ++centre_n;
    }
    const int b = static_cast<int>(r / 2.5e-4);
    if (b < bins) {
      sum[static_cast<std::size_t>(b)] += p;
      ++count[static_cast<std::size_t>(b)];
    }
  }
  s.centre = centre / centre_n / bloom_wash;
  s.rim_radius = excess > 0 ? excess_r / excess : 0;
  for (int b = 0; b < bins; ++b)
    if (count[static_cast<std::size_t>(b)] > 0)
      s.rim = std::max(s.rim, sum[static_cast<std::size_t>(b)] / count[static_cast<std::size_t>(b)] / bloom_wash);
  return s;
}

}  // namespace

TEST_CASE("a bloom: clear water on a damp wash pushes its pigment into a dark rim", "[absorption][bloom]") {
  std::vector<bloom_shape> shapes;
  for (const int cells : {40, 80, 160}) {
    damp_wash w(cells);
    const double total0 = measure(w).total;
    w.run(0.2, 0.5, 1.0);
    const bloom_shape s = measure(w);
    fmt::print("bloom on {} mm cells: centre {:.3f} of the wash, rim {:.3f} at r = {:.2f} mm (drop {:.1f} mm); pigment rel. error {:.1e}\n",
               w.cell * 1e3, s.centre, s.rim, s.rim_radius * 1e3, bloom_drop * 1e3, std::abs(s.total - total0) / total0);
    CHECK(std::abs(s.total - total0) / total0 < 1e-12);
    CHECK(s.centre < 0.6);  // pale: lost more than 40%
    CHECK(s.rim > 1.5);
    CHECK(s.rim_radius > bloom_drop);
    double lowest = 1;
    for (std::size_t c = 0; c < w.sheet.map().cell_count(); ++c) lowest = std::min(lowest, w.sheet.map().cell_pigment(c, 0));
    CHECK(lowest >= 0);
    shapes.push_back(s);
  }
  // Under refinement the bloom keeps its place and its pale centre (the rim's peak sharpens: the pigment piles up at
  // a front, which a finer grid resolves more narrowly, so its height is not a converging quantity).
  const auto gap = [&](std::size_t a, std::size_t b) {
    return std::max(std::abs(shapes[a].centre - shapes[b].centre),
                    std::abs(shapes[a].rim_radius - shapes[b].rim_radius) / shapes[b].rim_radius);
  };
  fmt::print("bloom under refinement: largest change 0.5 -> 0.25 mm {:.3f}, 0.25 -> 0.125 mm {:.3f}\n", gap(0, 1), gap(1, 2));
  CHECK(gap(0, 1) < 0.02);
  CHECK(gap(1, 2) < 0.02);
}

TEST_CASE("the same water on a wet wash blooms far less than on a damp one", "[absorption][bloom]") {
  damp_wash w(80, 0.8);
  w.run(0.2, 0.5, 1.0);
  const bloom_shape s = measure(w);
  fmt::print("the same water on a wet wash (saturation 0.8, 0.25 mm cells): centre {:.3f} of the wash, rim {:.3f}\n", s.centre, s.rim);
  CHECK(s.rim < 1.2);
  CHECK(s.centre > 0.6);
}

TEST_CASE("wicking without transport leaves the deposited pigment where it landed", "[absorption][bloom]") {
  damp_wash w(40);
  const std::vector<real> before(w.sheet.map().pigment().begin(), w.sheet.map().pigment().end());
  w.run(0.1, 0.2, 0.0);
  CHECK(std::vector<real>(w.sheet.map().pigment().begin(), w.sheet.map().pigment().end()) == before);
}

TEST_CASE("the paper dries from its surface at paper_drying_rate and conserves the liquid", "[absorption][bloom]") {
  damp_wash w(20, 0.6);
  ab::paper_sheet& sheet = w.sheet;
  const double area = w.cell * w.cell;
  // The liquid that has left the fluid: wetness equal to what the fronts took (to the float cell area: 1e-6 below).
  std::vector<ab::cell_weight> cells;
  for (std::size_t c = 0; c < sheet.map().cell_count(); ++c) cells.push_back({c, sheet.taken(c) * area});
  sheet.deposit_volumes(cells, bloom_gamma_over_mu);
  const double before = sheet.map().total_wetness_volume();
  const double depth = 0.25 * 0.6 * bloom_capacity;  // a quarter of what each cell holds
  const double gone = sheet.evaporate(depth);
  CHECK(gone == Approx(0.25 * before).epsilon(1e-6));
  CHECK(sheet.map().total_wetness_volume() == Approx(0.75 * before).epsilon(1e-6));
  CHECK(sheet.taken(0) == Approx(0.75 * 0.6 * bloom_capacity).epsilon(1e-6));
  // More than is left takes what is there and no more.
  CHECK(sheet.evaporate(1.0) == Approx(0.75 * before).epsilon(1e-6));
  CHECK(sheet.map().total_wetness_volume() == 0);
  CHECK(sheet.taken(0) < 1e-6 * bloom_capacity);  // (the wetness was put in through the float cell area)
  CHECK(sheet.evaporate(1.0) == 0);
}
