#include "paintsph/absorption/paper_map.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

void paper_map_spec::validate() const {
  validate::finite("paper_map_spec.origin", vec3(origin.x(), origin.y(), 0));
  validate::in_range("paper_map_spec.cell", cell, real(1e-7), real(1));
  validate::in_range("paper_map_spec.columns", columns, 1, 16384);
  validate::in_range("paper_map_spec.rows", rows, 1, 16384);
  validate::finite("paper_map_spec.surface_y", vec3(0, surface_y, 0));
}

paper_map_spec paper_map_spec::covering(const vec3& lo, const vec3& hi, real cell, real surface_y) {
  paper_map_spec s;
  s.origin = vec2(lo.x(), lo.z());
  s.cell = cell;
  s.surface_y = surface_y;
  validate::in_range("paper_map_spec.cell", cell, real(1e-7), real(1));
  validate::finite("paper_map_spec covering lo", lo);
  validate::finite("paper_map_spec covering hi", hi);
  const auto count = [&](real extent, const char* field) {
    // The tolerance keeps an extent that is a whole number of cells (up to rounding) from gaining one.
    const double n = std::ceil(static_cast<double>(std::max(extent, real(0))) / static_cast<double>(cell) - 1e-4);
    if (n > 16384.0)  // a clamped map would not cover the sheet: its far part would pile into the edge cells
      throw config_error(field, fmt::format("{} cells of {} m over an extent of {} m", n, cell, extent),
                         "at most 16384 cells per axis (a larger cell, e.g. absorption.map_cell)");
    return static_cast<int>(std::max(n, 1.0));
  };
  s.columns = count(hi.x() - lo.x(), "paper_map_spec.columns");
  s.rows = count(hi.z() - lo.z(), "paper_map_spec.rows");
  return s;
}

paper_map::paper_map(const paper_map_spec& spec, std::size_t pigments) : spec_(spec), pigments_(pigments) {
  spec_.validate();
  validate::in_range("paper_map.pigments", pigments, std::size_t{0}, max_pigments);
  const std::size_t n = static_cast<std::size_t>(spec_.columns) * static_cast<std::size_t>(spec_.rows);
  pigment_.assign(n * pigments_, real(0));
  pigment_exact_.assign(n * pigments_, 0.0);
  residue_.assign(n, real(0));
  wetness_.assign(n, real(0));
  wetness_exact_.assign(n, 0.0);
}

std::size_t paper_map::cell_of(real x, real z) const noexcept {
  const auto clamp_cell = [](real t, int n) {
    if (!std::isfinite(t)) return 0;
    return static_cast<int>(std::clamp(std::floor(static_cast<double>(t)), 0.0, static_cast<double>(n - 1)));
  };
  return index(clamp_cell((x - spec_.origin.x()) / spec_.cell, spec_.columns), clamp_cell((z - spec_.origin.y()) / spec_.cell, spec_.rows));
}

template <class Add>
void paper_map::cloud_in_cell(real x, real z, Add&& add) const noexcept {
  // Cloud-in-cell on cell centres; positions clamped to the span of centres so the weights sum to 1.
  const double c = static_cast<double>(spec_.cell);
  const auto axis = [&](real t, double o, int n, int& i0, double& f) {
    double s = std::isfinite(t) ? (static_cast<double>(t) - o) / c - 0.5 : 0.0;
    s = std::clamp(s, 0.0, static_cast<double>(n - 1));
    i0 = std::min(static_cast<int>(std::floor(s)), std::max(n - 2, 0));
    f = n > 1 ? s - static_cast<double>(i0) : 0.0;
  };
  int iu = 0, iv = 0;
  double fu = 0, fv = 0;
  axis(x, static_cast<double>(spec_.origin.x()), spec_.columns, iu, fu);
  axis(z, static_cast<double>(spec_.origin.y()), spec_.rows, iv, fv);
  add(iu, iv, (1 - fu) * (1 - fv));
  if (spec_.columns > 1) add(iu + 1, iv, fu * (1 - fv));
  if (spec_.rows > 1) add(iu, iv + 1, (1 - fu) * fv);
  if (spec_.columns > 1 && spec_.rows > 1) add(iu + 1, iv + 1, fu * fv);
}

template <class Add>
void paper_map::spread(real x, real z, double amount, Add&& add) noexcept {
  if (!valid() || !(amount != 0)) return;
  const double c = static_cast<double>(spec_.cell);
  const double per_area = amount / (c * c);
  cloud_in_cell(x, z, [&](int u, int v, double w) {
    if (w > 0) add(index(u, v), per_area * w);
  });
}

void paper_map::deposit_residue(real x, real z, double volume) noexcept {
  spread(x, z, volume, [&](std::size_t c, double a) { residue_[c] = static_cast<real>(static_cast<double>(residue_[c]) + a); });
}

void paper_map::add_wetness(real x, real z, double volume) noexcept {
  spread(x, z, volume, [&](std::size_t c, double a) { add_cell_wetness(c, a); });
}

void paper_map::deposit_pigment(real x, real z, std::size_t k, double mass) noexcept {
  if (k >= pigments_) return;
  spread(x, z, mass, [&](std::size_t c, double a) {
    const std::size_t q = c * pigments_ + k;
    pigment_exact_[q] += a;
    pigment_[q] = static_cast<real>(pigment_exact_[q]);
  });
}

void paper_map::clear() noexcept {
  std::fill(pigment_.begin(), pigment_.end(), real(0));
  std::fill(pigment_exact_.begin(), pigment_exact_.end(), 0.0);
  std::fill(residue_.begin(), residue_.end(), real(0));
  std::fill(wetness_.begin(), wetness_.end(), real(0));
  std::fill(wetness_exact_.begin(), wetness_exact_.end(), 0.0);
  dried_count_ = 0;
  dried_.clear();
  dried_exact_.clear();
}

void paper_map::seal_layer() {
  if (dried_count_ >= max_dried_layers)
    throw config_error("paper_map.dried_layers", std::to_string(dried_count_ + 1),
                       fmt::format("at most {} dried layers", max_dried_layers));
  dried_.insert(dried_.end(), pigment_.begin(), pigment_.end());
  dried_exact_.insert(dried_exact_.end(), pigment_exact_.begin(), pigment_exact_.end());
  ++dried_count_;
  std::fill(pigment_.begin(), pigment_.end(), real(0));
  std::fill(pigment_exact_.begin(), pigment_exact_.end(), 0.0);
}

std::span<const real> paper_map::dried_layer(std::size_t i) const noexcept {
  if (i >= dried_count_) return {};
  return std::span<const real>(dried_).subspan((dried_count_ - 1 - i) * pigment_.size(), pigment_.size());
}

namespace {
double layer_total(const std::vector<real>& layer, std::size_t stride, std::size_t k, real area) {
  double sum = 0;
  for (std::size_t i = k; i < layer.size(); i += stride) sum += static_cast<double>(layer[i]);
  return sum * static_cast<double>(area);
}
}  // namespace

double paper_map::active_pigment(std::size_t k) const noexcept {
  if (k >= pigments_) return 0.0;
  double sum = 0;
  for (std::size_t i = k; i < pigment_exact_.size(); i += pigments_) sum += pigment_exact_[i];
  return sum * static_cast<double>(cell_area());
}

double paper_map::total_pigment(std::size_t k) const noexcept {
  if (k >= pigments_) return 0.0;
  double sum = 0;
  for (std::size_t i = k; i < dried_exact_.size(); i += pigments_) sum += dried_exact_[i];
  return active_pigment(k) + sum * static_cast<double>(cell_area());
}
double paper_map::total_residue_volume() const noexcept { return layer_total(residue_, 1, 0, cell_area()); }
double paper_map::total_wetness_volume() const noexcept {
  double sum = 0;
  for (const double w : wetness_exact_) sum += w;
  return sum * static_cast<double>(cell_area());
}

}  // namespace absorption

PAINTSPH_NAMESPACE_END
