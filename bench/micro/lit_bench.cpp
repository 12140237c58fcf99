// Lit renderer microbenchmarks (render/lit.hpp) at the gallery size: 1024 x 768 pixels of 0.156 mm (a 16 x 12 cm
// canvas, as examples/pollock renders it). The surface is a woven canvas texture (0.15 mm relief, 1 mm threads)
// under 60 ropes of paint: capsules of radius 1.5-4 mm along random segments, standing up to 8 mm (the Pollock
// scene's piles reach 23 mm at 2.5 mm spacing), glossy in proportion to their thickness, on about half the canvas.
// Light from the upper left at 40 degrees, light size 3 degrees (the defaults).
// Each benchmark is a template over the thread count (1 or 2). Counters: ns_per_pixel.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <tbb/global_control.h>

#include "paintsph/render/lit.hpp"

namespace ps = paintsph;
namespace rd = ps::render;
using ps::real;

namespace {

constexpr std::size_t width = 1024, height = 768;
constexpr double pixel = 0.16 / 1024;  // m

rd::paper_settings canvas_settings(rd::paper_kind kind) {
  rd::paper_settings s;
  s.width = width;
  s.height = height;
  s.pixel_size = static_cast<real>(pixel);
  s.kind = kind;
  s.relief = kind == rd::paper_kind::canvas ? real(1.5e-4) : real(8e-5);
  s.grain_size = real(1e-3);
  return s;
}

struct scene {
  std::vector<real> heights, albedo, gloss;
  double painted = 0;  // fraction of pixels with paint
};

const scene& make_scene() {
  static const scene s = [] {
    scene out;
    const rd::paper_surface canvas = rd::paper_texture(canvas_settings(rd::paper_kind::canvas));
    std::vector<real> thick(width * height, real(0));
    out.albedo = canvas.albedo;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int rope = 0; rope < 60; ++rope) {
      const double x0 = u(rng) * width, y0 = u(rng) * height, len = 100 + 300 * u(rng), a = 6.283185 * u(rng);
      const double x1 = x0 + len * std::cos(a), y1 = y0 + len * std::sin(a);
      const double r = (1.5e-3 + 2.5e-3 * u(rng)) / pixel, squash = 0.5 + 0.5 * u(rng);  // radius in pixels
      const real colour[3] = {static_cast<real>(u(rng)), static_cast<real>(u(rng)), static_cast<real>(u(rng))};
      for (std::size_t y = 0; y < height; ++y)
        for (std::size_t x = 0; x < width; ++x) {
          const double px = static_cast<double>(x) - x0, py = static_cast<double>(y) - y0, dx = x1 - x0, dy = y1 - y0;
          const double t = std::clamp((px * dx + py * dy) / (dx * dx + dy * dy), 0.0, 1.0);
          const double d2 = (px - t * dx) * (px - t * dx) + (py - t * dy) * (py - t * dy);
          if (d2 >= r * r) continue;
          const auto h = static_cast<real>(squash * std::sqrt(r * r - d2) * pixel);
          const std::size_t p = y * width + x;
          if (h > thick[p]) {
            thick[p] = h;
            for (std::size_t c = 0; c < 3; ++c) out.albedo[3 * p + c] = colour[c];
          }
        }
    }
    out.heights = rd::paint_surface(canvas.heights, thick);
    out.gloss.resize(width * height);
    std::size_t painted = 0;
    for (std::size_t p = 0; p < thick.size(); ++p) {
      out.gloss[p] = std::clamp(thick[p] / real(2.5e-3), real(0), real(1));
      painted += thick[p] > 0 ? 1 : 0;
    }
    out.painted = static_cast<double>(painted) / static_cast<double>(thick.size());
    return out;
  }();
  return s;
}

void per_pixel(benchmark::State& state) {
  state.counters["ns_per_pixel"] = benchmark::Counter(static_cast<double>(width * height) * static_cast<double>(state.iterations()) * 1e-9,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

rd::lit_settings settings(bool shadows) {
  rd::lit_settings s;
  s.pixel_size = static_cast<real>(pixel);
  s.shadows = shadows;
  return s;
}

// lit_image: shading, shadows and 8-bit sRGB encoding of the whole image (arg 1 = shadows on, 0 = off).
template <int threads>
void BM_lit_image(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const scene& s = make_scene();
  const rd::lit_settings ls = settings(state.range(0) != 0);
  for (auto _ : state) {
    ps::image img = rd::lit_image({width, height, s.heights, s.albedo, s.gloss}, ls);
    benchmark::DoNotOptimize(img.pixels().data());
  }
  per_pixel(state);
  state.counters["painted_fraction"] = s.painted;
}

// paper_texture at the gallery size (arg 0 = cold press, 1 = canvas).
template <int threads>
void BM_paper_texture(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const rd::paper_settings ps_ = canvas_settings(state.range(0) == 0 ? rd::paper_kind::cold_press : rd::paper_kind::canvas);
  for (auto _ : state) {
    rd::paper_surface p = rd::paper_texture(ps_);
    benchmark::DoNotOptimize(p.heights.data());
  }
  per_pixel(state);
}

// Kubelka-Munk reflectance of 3 pigments over the canvas texture at the gallery size (what an example computes before
// lighting).
template <int threads>
void BM_km_gallery(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const scene& s = make_scene();
  std::vector<real> amounts(width * height * 3);
  for (std::size_t p = 0; p < width * height; ++p)
    for (std::size_t q = 0; q < 3; ++q) amounts[3 * p + q] = s.gloss[p] * s.albedo[3 * p + q];
  rd::km_settings km;
  km.pigments = {rd::pigments::ivory_black(), rd::pigments::cadmium_yellow(), rd::pigments::alizarin_crimson()};
  rd::km_input in;
  in.width = width;
  in.height = height;
  in.layers.push_back(amounts);
  in.paper_map = s.albedo;
  for (auto _ : state) {
    std::vector<real> r = rd::kubelka_munk_reflectance(in, km);
    benchmark::DoNotOptimize(r.data());
  }
  per_pixel(state);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_lit_image, 1)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_lit_image, 2)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_paper_texture, 1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_paper_texture, 2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_km_gallery, 1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_km_gallery, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
