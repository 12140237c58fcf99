#include "paintsph/absorption/granulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

namespace {

std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// One periodic 3 x 3 box average of an n x n grid.
void box_pass(std::vector<double>& v, std::size_t n) {
  std::vector<double> out(v.size(), 0.0);
  for (std::size_t iv = 0; iv < n; ++iv)
    for (std::size_t iu = 0; iu < n; ++iu) {
      double sum = 0;
      for (std::size_t dv = 0; dv < 3; ++dv)
        for (std::size_t du = 0; du < 3; ++du) sum += v[((iv + n + dv - 1) % n) * n + (iu + n + du - 1) % n];
      out[iv * n + iu] = sum / 9.0;
    }
  v.swap(out);
}

}  // namespace

void cold_press_height(paper_material& paper, std::size_t columns, real cell, real amplitude, std::uint64_t seed) {
  validate::in_range("cold_press_height.columns", columns, std::size_t{2}, std::size_t{4096});
  validate::in_range("cold_press_height.cell", cell, real(1e-6), real(1));
  validate::in_range("cold_press_height.amplitude", amplitude, real(0), real(1e-3));
  const std::size_t n = columns;
  std::vector<double> v(n * n);
  std::uint64_t state = seed;
  for (double& x : v) x = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53 - 0.5;  // uniform in [-0.5, 0.5)
  box_pass(v, n);
  box_pass(v, n);
  double mean = 0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double largest = 0;
  for (double& x : v) {
    x -= mean;
    largest = std::max(largest, std::abs(x));
  }
  const double scale = largest > 0 ? static_cast<double>(amplitude) / largest : 0.0;
  paper.height.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) paper.height[i] = static_cast<real>(std::clamp(v[i] * scale, -1e-3, 1e-3));
  paper.height_columns = n;
  paper.height_cell = cell;
}

void granulation::prepare(const paper_sheet& sheet, std::span<const paper_material> papers) {
  const paper_map& map = sheet.map();
  if (heights_.size() == map.cell_count()) return;
  heights_.assign(map.cell_count(), 0.0);
  const real c = map.cell_size();
  for (int iv = 0; iv < map.rows(); ++iv)
    for (int iu = 0; iu < map.columns(); ++iu) {
      const std::size_t i = map.index(iu, iv);
      const std::uint16_t p = sheet.paper_index(i);
      if (p == paper_sheet::no_paper || p >= papers.size()) continue;
      const real x = map.origin().x() + (static_cast<real>(iu) + real(0.5)) * c;
      const real z = map.origin().y() + (static_cast<real>(iv) + real(0.5)) * c;
      heights_[i] = static_cast<double>(papers[p].height_at(x, z));
    }
}

void granulation::deposit(paper_map& map, real x, real z, std::size_t k, double mass, double g, double height_scale, int reach) {
  if (!(g > 0) || reach < 1 || !(height_scale > 0) || heights_.size() != map.cell_count()) {
    map.deposit_pigment(x, z, k, mass);
    return;
  }
  if (!map.valid() || k >= map.pigment_count() || !(mass != 0)) return;
  // Tent of radius `reach` cells on the cell centres, the position clamped to the span of centres (as cloud-in-cell).
  const double c = static_cast<double>(map.cell_size());
  const double r = static_cast<double>(reach);
  const auto centre = [&](real t, double origin, int n) {
    const double s = std::isfinite(t) ? (static_cast<double>(t) - origin) / c - 0.5 : 0.0;
    return std::clamp(s, 0.0, static_cast<double>(n - 1));
  };
  const double su = centre(x, static_cast<double>(map.origin().x()), map.columns());
  const double sv = centre(z, static_cast<double>(map.origin().y()), map.rows());
  const int u0 = static_cast<int>(std::floor(su)), v0 = static_cast<int>(std::floor(sv));
  cells_.clear();
  exponents_.clear();
  double largest = -std::numeric_limits<double>::infinity();
  const double rate = g / height_scale;
  for (int iv = std::max(v0 - reach + 1, 0); iv <= std::min(v0 + reach, map.rows() - 1); ++iv) {
    const double bv = 1.0 - std::abs(static_cast<double>(iv) - sv) / r;
    if (!(bv > 0)) continue;
    for (int iu = std::max(u0 - reach + 1, 0); iu <= std::min(u0 + reach, map.columns() - 1); ++iu) {
      const double bu = 1.0 - std::abs(static_cast<double>(iu) - su) / r;
      if (!(bu > 0)) continue;
      const std::size_t cell = map.index(iu, iv);
      const double e = -rate * heights_[cell];
      largest = std::max(largest, e);
      cells_.push_back({cell, bu * bv});
      exponents_.push_back(e);
    }
  }
  double sum = 0;
  for (std::size_t q = 0; q < cells_.size(); ++q) {
    cells_[q].weight *= std::exp(exponents_[q] - largest);
    sum += cells_[q].weight;
  }
  if (!(sum > 0)) {  // (cannot happen: the cell of the largest exponent has weight b_c > 0)
    map.deposit_pigment(x, z, k, mass);
    return;
  }
  const double per_area = mass / (sum * c * c);
  for (const tent_cell& t : cells_) map.add_cell_pigment(t.cell, k, per_area * t.weight);
}

}  // namespace absorption

PAINTSPH_NAMESPACE_END
