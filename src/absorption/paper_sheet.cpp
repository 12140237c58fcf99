#include "paintsph/absorption/paper_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

bool paper_sheet::init(const boundary_set& b, std::span<const paper_material> papers, real spacing, real cell, std::size_t pigments) {
  vec3 lo = vec3::Constant(std::numeric_limits<real>::max()), hi = vec3::Constant(std::numeric_limits<real>::lowest());
  bool any = false;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.kinds[k] != boundary_kind::paper || b.papers[k] >= papers.size()) continue;
    lo = lo.cwiseMin(b.positions[k]);
    hi = hi.cwiseMax(b.positions[k]);
    any = true;
  }
  if (!any) return false;
  const real half = real(0.5) * spacing;
  map_ = paper_map(paper_map_spec::covering(lo - vec3::Constant(half), hi + vec3::Constant(half), cell, hi.y() + half), pigments);
  const std::size_t n = map_.cell_count();

  props_.clear();
  for (const paper_material& p : papers)
    props_.push_back({static_cast<double>(p.capillary_radius), static_cast<double>(p.slip), static_cast<double>(p.contact_angle),
                      static_cast<double>(p.porosity), static_cast<double>(p.thickness)});

  // Each cell's paper is that of its highest paper particle; every paper particle belongs to its cell.
  paper_.assign(n, no_paper);
  std::vector<real> top(n, std::numeric_limits<real>::lowest());
  cell_offsets_.assign(n + 1, 0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.kinds[k] != boundary_kind::paper || b.papers[k] >= papers.size()) continue;
    const std::size_t c = map_.cell_of(b.positions[k].x(), b.positions[k].z());
    ++cell_offsets_[c + 1];
    if (b.positions[k].y() > top[c]) {
      top[c] = b.positions[k].y();
      paper_[c] = b.papers[k];
    }
  }
  for (std::size_t c = 0; c < n; ++c) cell_offsets_[c + 1] += cell_offsets_[c];
  cell_papers_.assign(cell_offsets_[n], 0);
  std::vector<std::size_t> fill(cell_offsets_.begin(), cell_offsets_.end() - 1);
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.kinds[k] != boundary_kind::paper || b.papers[k] >= papers.size()) continue;
    cell_papers_[fill[map_.cell_of(b.positions[k].x(), b.positions[k].z())]++] = static_cast<std::uint32_t>(k);
  }

  factor_.assign(n, 0.0);
  texture_.assign(n, 0.0);
  capacity_.assign(n, 0.0);
  factor_max_ = 0;
  const real c = map_.cell_size();
  for (int iv = 0; iv < map_.rows(); ++iv)
    for (int iu = 0; iu < map_.columns(); ++iu) {
      const std::size_t i = map_.index(iu, iv);
      if (paper_[i] == no_paper) continue;
      const paper_material& p = papers[paper_[i]];
      const paper_props& q = props_[paper_[i]];
      const real x = map_.origin().x() + (static_cast<real>(iu) + real(0.5)) * c;
      const real z = map_.origin().y() + (static_cast<real>(iv) + real(0.5)) * c;
      texture_[i] = static_cast<double>(p.absorbency_at(x, z));
      capacity_[i] = q.porosity * q.thickness;
      if (q.radius > 0) factor_[i] = texture_[i] * (q.radius * q.radius + 4.0 * q.slip * q.radius) * std::cos(q.angle) / (2.0 * q.radius);
      factor_max_ = std::max(factor_max_, factor_[i]);
    }
  taken_.assign(n, 0.0);
  pending_.assign(n, 0.0);
  mix_.assign(n, 0.0);
  delta_.assign(n, 0.0);
  mix_delta_.assign(n, 0.0);
  wet_.assign(n, 0);
  dirty_.assign(n, 0);
  wet_list_.clear();
  dirty_list_.clear();
  // Each list holds a cell at most once: room for all of them, so marking cells never allocates.
  wet_list_.reserve(n);
  dirty_list_.reserve(n);
  fresh_.clear();
  fresh_.reserve(n);
  return true;
}

double paper_sheet::penetration(std::size_t c) const noexcept {
  if (paper_[c] == no_paper) return 0;
  return std::max(taken_[c], map_.cell_wetness(c)) / props_[paper_[c]].porosity;
}

void paper_sheet::footprint(real x, real z, real side, std::vector<cell_weight>& out) const {
  out.clear();
  if (!valid() || !std::isfinite(x) || !std::isfinite(z)) return;
  const double c = static_cast<double>(map_.cell_size());
  const double half = 0.5 * std::max(static_cast<double>(side), 1e-3 * c);
  struct span1 {
    int first = 0, last = -1;
    double lo = 0, hi = 0;
  };
  const auto axis = [&](real t, double origin, int cells) {
    span1 s;
    s.lo = (static_cast<double>(t) - origin - half) / c;
    s.hi = (static_cast<double>(t) - origin + half) / c;
    s.first = static_cast<int>(std::clamp(std::floor(s.lo), 0.0, static_cast<double>(cells - 1)));
    s.last = static_cast<int>(std::clamp(std::floor(s.hi), 0.0, static_cast<double>(cells - 1)));
    return s;
  };
  const span1 u = axis(x, static_cast<double>(map_.origin().x()), map_.columns());
  const span1 v = axis(z, static_cast<double>(map_.origin().y()), map_.rows());
  const auto overlap = [](const span1& s, int i) {
    return std::max(0.0, std::min(s.hi, static_cast<double>(i + 1)) - std::max(s.lo, static_cast<double>(i)));
  };
  double sum = 0;
  for (int iv = v.first; iv <= v.last; ++iv) {
    const double ov = overlap(v, iv);
    if (!(ov > 0)) continue;
    for (int iu = u.first; iu <= u.last; ++iu) {
      const double w = overlap(u, iu) * ov;
      const std::size_t i = map_.index(iu, iv);
      if (!(w > 0) || !(factor_[i] > 0)) continue;
      out.push_back({i, w});
      sum += w;
    }
  }
  if (!(sum > 0)) {
    out.clear();
    return;
  }
  for (cell_weight& w : out) w.weight /= sum;
}

double paper_sheet::intake(std::size_t c, const washburn_params& liquid, double coverage, double supply, double dt, double l0,
                           bool saturation) {
  if (!(factor_[c] > 0) || !(dt > 0)) return 0;
  const paper_props& p = props_[paper_[c]];
  washburn_params w = liquid;
  w.radius = p.radius;
  w.slip = p.slip;
  w.contact_angle = p.angle;
  const double rate = washburn_rate(w) * texture_[c] * std::clamp(coverage, 0.0, 1.0);
  const double l = std::max(0.0, penetration(c));
  if (saturation && l >= p.thickness) return 0;
  double next = washburn_advance(l, rate, dt, l0);
  if (saturation) next = std::min(next, p.thickness);
  const double area = static_cast<double>(map_.cell_area());
  const double in = std::min(p.porosity * (next - l) * area, supply - pending_[c]);
  if (!(in > 0)) return 0;
  taken_[c] += in / area;
  pending_[c] += in;
  if (w.viscosity > 0) mix_[c] += in / area * w.surface_tension / w.viscosity;
  make_wet(c);
  return in;
}

double paper_sheet::take(std::size_t c, double want) noexcept {
  const double got = std::clamp(want, 0.0, pending_[c]);
  pending_[c] -= got;
  return got;
}

void paper_sheet::add_taken(std::size_t c, double volume, double gamma_over_mu) {
  if (!(volume > 0)) return;
  const double d = volume / static_cast<double>(map_.cell_area());
  taken_[c] += d;
  mix_[c] += d * gamma_over_mu;
  make_wet(c);
}

void paper_sheet::deposit_volumes(std::span<const cell_weight> cells, double /*gamma_over_mu*/) {
  const double area = static_cast<double>(map_.cell_area());
  for (const cell_weight& w : cells) {
    if (!(w.weight > 0)) continue;
    const double d = w.weight / area;
    map_.add_cell_wetness(w.cell, d);
    mark(w.cell);
  }
}

int paper_sheet::wick(double dt, double scale, double wet_threshold, int max_cycles, double transport) {
  if (!(scale > 0) || !(dt > 0) || wet_list_.empty()) return 0;
  const std::size_t kp = map_.pigment_count();
  const bool carry = transport > 0 && kp > 0;
  if (carry && pigment_delta_.size() != map_.cell_count() * kp) pigment_delta_.assign(map_.cell_count() * kp, 0.0);
  // Bound of the face diffusivity alpha * scale * p_f * (gamma/mu) * s_f over the wet cells.
  double mix_max = 0, s_max = 1, p_max = 0;
  for (const std::size_t c : wet_list_) {
    const double w = taken_[c];
    if (!(w > 0)) continue;
    mix_max = std::max(mix_max, mix_[c] / w);
    s_max = std::max(s_max, w / capacity_[c]);
    p_max = std::max(p_max, factor_[c]);
  }
  const double d_max = washburn_match * scale * std::min(2 * p_max, factor_max_) * mix_max * s_max;
  if (!(d_max > 0)) return 0;
  const double c2 = static_cast<double>(map_.cell_size()) * static_cast<double>(map_.cell_size());
  const double stable = 0.9 * c2 / (4 * d_max);
  const int cycles = static_cast<int>(std::clamp(std::ceil(dt / stable), 1.0, static_cast<double>(std::max(max_cycles, 1))));
  const double h = std::min(dt / cycles, stable);
  const double k = washburn_match * scale * h / c2;
  const int cols = map_.columns(), rows = map_.rows();

  for (int cycle = 0; cycle < cycles; ++cycle) {
    const std::size_t m = wet_list_.size();
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t a = wet_list_[q];
      const int iu = static_cast<int>(a % static_cast<std::size_t>(cols)), iv = static_cast<int>(a / static_cast<std::size_t>(cols));
      const double wa = taken_[a], sa = wa / capacity_[a];
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int e = 0; e < 4; ++e) {
        const int nu = iu + du[e], nv = iv + dv[e];
        if (nu < 0 || nv < 0 || nu >= cols || nv >= rows) continue;
        const std::size_t b = map_.index(nu, nv);
        if (!(factor_[b] > 0)) continue;
        if (wet_[b] == 1 && b < a) continue;                   // that face is done from b
        if (wet_[b] != 1 && !(sa >= wet_threshold)) continue;  // too dry to wet a dry neighbour
        const double wb = taken_[b], sb = wb / capacity_[b];
        const double ds = sa - sb;
        if (!(ds != 0)) continue;
        const double pa = factor_[a], pb = factor_[b];
        const double p = 2 * pa * pb / (pa + pb);
        const double cap = 2 * capacity_[a] * capacity_[b] / (capacity_[a] + capacity_[b]);
        const std::size_t donor = ds > 0 ? a : b;
        const double wd = taken_[donor];
        const double g = wd > 0 ? mix_[donor] / wd : 0.0;
        const double flux = k * p * g * 0.5 * (sa + sb) * ds * cap;  // m, from a to b
        delta_[a] -= flux;
        delta_[b] += flux;
        mix_delta_[a] -= flux * g;
        mix_delta_[b] += flux * g;
        if (carry) {
          // Of the donor's loose pigment; at most a quarter per face, so that a cell never gives more than it holds.
          const double share = std::min(transport * std::abs(flux) / wd, 0.25);
          const double sign = ds > 0 ? 1.0 : -1.0;  // + from a to b
          for (std::size_t j = 0; j < kp; ++j) {
            const double moved = sign * share * map_.cell_pigment(donor, j);
            pigment_delta_[a * kp + j] -= moved;
            pigment_delta_[b * kp + j] += moved;
          }
        }
        if (wet_[b] == 0) {
          wet_[b] = 2;  // wet from the next cycle on
          fresh_.push_back(b);
        }
      }
    }
    const auto apply = [&](std::size_t c) {
      taken_[c] += delta_[c];
      mix_[c] += mix_delta_[c];
      delta_[c] = 0;
      mix_delta_[c] = 0;
      if (!carry) return;
      for (std::size_t j = 0; j < kp; ++j) {
        double& d = pigment_delta_[c * kp + j];
        if (d != 0) map_.add_cell_pigment(c, j, d);
        d = 0;
      }
    };
    for (std::size_t q = 0; q < m; ++q) apply(wet_list_[q]);
    for (const std::size_t c : fresh_) {
      apply(c);
      wet_[c] = 1;
      wet_list_.push_back(c);
    }
    fresh_.clear();
  }
  return cycles;
}

double paper_sheet::dry() {
  if (!valid()) return 0;
  const double gone = map_.total_wetness_volume();
  for (std::size_t c = 0; c < map_.cell_count(); ++c) {
    const double w = map_.cell_wetness(c);
    if (w == 0 && wet_[c] == 0) continue;
    if (w != 0) map_.add_cell_wetness(c, -w);  // exactly 0
    taken_[c] = 0;
    pending_[c] = 0;
    mix_[c] = 0;
    wet_[c] = 0;
    mark(c);
  }
  wet_list_.clear();
  return gone;
}

double paper_sheet::evaporate(double depth) {
  if (!valid() || !(depth > 0)) return 0;
  double gone = 0;
  for (const std::size_t c : wet_list_) {
    const double w = map_.cell_wetness(c), d = std::min({depth, w, taken_[c]});
    if (!(d > 0)) continue;
    const double keep = (taken_[c] - d) / taken_[c];
    map_.add_cell_wetness(c, -d);
    taken_[c] -= d;
    mix_[c] *= keep;
    gone += d;
    mark(c);
  }
  return gone * static_cast<double>(map_.cell_area());
}

void paper_sheet::sync_boundary(boundary_set& b) {
  const double area = static_cast<double>(map_.cell_area());
  for (const std::size_t c : dirty_list_) {
    const auto ids = papers_of(c);
    if (!ids.empty()) {
      const real share = static_cast<real>(map_.cell_wetness(c) * area / static_cast<double>(ids.size()));
      for (const std::uint32_t k : ids)
        if (k < b.wetness.size()) b.wetness[k] = share;
    }
    dirty_[c] = 0;
  }
  dirty_list_.clear();
}

void paper_sheet::clear() {
  for (const std::size_t c : wet_list_) mark(c);
  for (const std::size_t c : wet_list_) wet_[c] = 0;
  wet_list_.clear();
  std::fill(taken_.begin(), taken_.end(), 0.0);
  std::fill(pending_.begin(), pending_.end(), 0.0);
  std::fill(mix_.begin(), mix_.end(), 0.0);
  map_.clear();
}

void paper_sheet::mark(std::size_t c) {
  if (dirty_[c] != 0) return;
  dirty_[c] = 1;
  dirty_list_.push_back(c);
}

void paper_sheet::make_wet(std::size_t c) {
  if (wet_[c] != 0) return;
  wet_[c] = 1;
  wet_list_.push_back(c);
}

}  // namespace absorption

PAINTSPH_NAMESPACE_END
