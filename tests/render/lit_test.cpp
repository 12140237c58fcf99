#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "paintsph/core/error.hpp"
#include "paintsph/render/lit.hpp"

namespace ps = paintsph;
namespace rd = ps::render;
using ps::real;
using ps::vec3;

namespace {

constexpr std::size_t size = 64;    // pixels per side
constexpr double px = 1e-4;         // m per pixel
constexpr double cx = 32, cy = 32;  // bump centre, pixels
constexpr double radius_px = 12;    // bump radius, pixels
constexpr double radius = radius_px * px;

// A hemisphere of radius 1.2 mm standing on a flat sheet, on a uniform grey albedo.
struct bump_scene {
  std::vector<real> heights = std::vector<real>(size * size, real(0));
  std::vector<real> albedo = std::vector<real>(3 * size * size, real(0.5));
  bump_scene() {
    for (std::size_t y = 0; y < size; ++y)
      for (std::size_t x = 0; x < size; ++x) {
        const double dx = (static_cast<double>(x) - cx) * px, dy = (static_cast<double>(y) - cy) * px;
        const double r2 = dx * dx + dy * dy;
        if (r2 < radius * radius) heights[y * size + x] = static_cast<real>(std::sqrt(radius * radius - r2));
      }
  }
  [[nodiscard]] rd::lit_input input() const { return {size, size, heights, albedo, {}}; }
};

// Light from +x at 45 degrees elevation, linear output.
rd::lit_settings from_plus_x() {
  rd::lit_settings s;
  s.pixel_size = static_cast<real>(px);
  s.to_light = vec3(1, 0, 1);
  s.srgb = false;
  return s;
}

double lum(const std::vector<real>& rgb, std::size_t x, std::size_t y) {
  const std::size_t p = y * size + x;
  return (static_cast<double>(rgb[3 * p]) + static_cast<double>(rgb[3 * p + 1]) + static_cast<double>(rgb[3 * p + 2])) / 3.0;
}

std::string field_of(const auto& f) {
  try {
    f();
  } catch (const ps::config_error& e) {
    return e.field();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("lit settings and paper settings validation names the field", "[render][lit]") {
  const auto lit = [](auto change) {
    rd::lit_settings s;
    s.pixel_size = real(1e-4);
    change(s);
    return field_of([&] { s.validate(); });
  };
  CHECK(lit([](rd::lit_settings&) {}) == "(no error)");
  CHECK(lit([](rd::lit_settings& s) { s.pixel_size = 0; }) == "lit_settings.pixel_size");
  CHECK(lit([](rd::lit_settings& s) { s.to_light = vec3(1, 0, 0); }) == "lit_settings.to_light");
  CHECK(lit([](rd::lit_settings& s) { s.to_light = vec3(1, 0, std::numeric_limits<real>::quiet_NaN()); }) == "lit_settings.to_light");
  CHECK(lit([](rd::lit_settings& s) { s.light = -1; }) == "lit_settings.light");
  CHECK(lit([](rd::lit_settings& s) { s.ambient = -1; }) == "lit_settings.ambient");
  CHECK(lit([](rd::lit_settings& s) { s.light = s.ambient = 0; }) == "lit_settings.light + lit_settings.ambient");
  CHECK(lit([](rd::lit_settings& s) { s.specular = -1; }) == "lit_settings.specular");
  CHECK(lit([](rd::lit_settings& s) { s.shininess = real(0.5); }) == "lit_settings.shininess");
  CHECK(lit([](rd::lit_settings& s) { s.gloss = real(1.5); }) == "lit_settings.gloss");
  CHECK(lit([](rd::lit_settings& s) { s.height_scale = -1; }) == "lit_settings.height_scale");
  CHECK(lit([](rd::lit_settings& s) { s.light_size = 61; }) == "lit_settings.light_size");
  CHECK(lit([](rd::lit_settings& s) {
          s.to_light = vec3(1, 0, real(0.1));  // 5.7 degrees up: a 12 degree light would reach below the sheet
          s.light_size = 12;
        }) == "lit_settings.light_size");
  CHECK(lit([](rd::lit_settings& s) { s.exposure = 0; }) == "lit_settings.exposure");

  const auto paper = [](auto change) {
    rd::paper_settings s;
    s.width = s.height = 8;
    s.pixel_size = real(1e-4);
    change(s);
    return field_of([&] { s.validate(); });
  };
  CHECK(paper([](rd::paper_settings&) {}) == "(no error)");
  CHECK(paper([](rd::paper_settings& s) { s.width = 0; }) == "paper_settings.width x height");
  CHECK(paper([](rd::paper_settings& s) { s.pixel_size = -1; }) == "paper_settings.pixel_size");
  CHECK(paper([](rd::paper_settings& s) { s.relief = real(0.02); }) == "paper_settings.relief");
  CHECK(paper([](rd::paper_settings& s) { s.grain_size = 0; }) == "paper_settings.grain_size");
  CHECK(paper([](rd::paper_settings& s) { s.grain_size = real(1.5e-4); }) == "paper_settings.grain_size");  // 1.5 pixels
  CHECK(paper([](rd::paper_settings& s) { s.octaves = 0; }) == "paper_settings.octaves");
  CHECK(paper([](rd::paper_settings& s) { s.roughness = 2; }) == "paper_settings.roughness");
  CHECK(paper([](rd::paper_settings& s) { s.albedo[1] = real(1.1); }) == "paper_settings.albedo[1]");
  CHECK(paper([](rd::paper_settings& s) { s.albedo_variation = -1; }) == "paper_settings.albedo_variation");

  // Inputs: sizes and values, naming the pixel.
  const bump_scene b;
  rd::lit_input in = b.input();
  std::vector<real> bad = b.heights;
  bad[5 * size + 3] = std::numeric_limits<real>::infinity();
  in.heights = bad;
  CHECK(field_of([&] { (void)rd::lit_radiance(in, from_plus_x()); }) == "lit_input.heights[323] (pixel (3, 5))");
  in = b.input();
  in.albedo = std::span<const real>(b.albedo).first(10);
  CHECK(field_of([&] { (void)rd::lit_radiance(in, from_plus_x()); }) == "lit_input.albedo.size()");
  std::vector<real> gloss(size * size, real(2));
  in = b.input();
  in.gloss = gloss;
  CHECK(field_of([&] { (void)rd::lit_radiance(in, from_plus_x()); }) == "lit_input.gloss[0] (pixel (0, 0))");
}

TEST_CASE("lit: a flat surface renders uniformly, at its albedo", "[render][lit]") {
  std::vector<real> heights(size * size, real(3e-4)), albedo(3 * size * size);
  for (std::size_t p = 0; p < size * size; ++p) {
    albedo[3 * p] = real(0.7);
    albedo[3 * p + 1] = real(0.4);
    albedo[3 * p + 2] = real(0.2);
  }
  for (const real gloss : {real(0), real(1)}) {
    rd::lit_settings s = from_plus_x();
    s.gloss = gloss;
    const auto out = rd::lit_radiance({size, size, heights, albedo, {}}, s);
    for (std::size_t p = 0; p < size * size; ++p)
      for (std::size_t c = 0; c < 3; ++c) REQUIRE(out[3 * p + c] == out[c]);
    if (gloss == 0) {
      // Matte and flat: exactly the albedo (the lit image of a flat painting is its Kubelka-Munk image).
      CHECK(out[0] == Approx(0.7).epsilon(1e-6));
      CHECK(out[1] == Approx(0.4).epsilon(1e-6));
      CHECK(out[2] == Approx(0.2).epsilon(1e-6));
    }
  }
}

TEST_CASE("lit: a bump lit from +x is bright on its +x flank and casts its shadow toward -x", "[render][lit]") {
  const bump_scene b;
  const auto out = rd::lit_radiance(b.input(), from_plus_x());
  const auto y = static_cast<std::size_t>(cy);
  const double flat = lum(out, 2, 2);
  CHECK(flat == Approx(0.5).epsilon(1e-5));
  // Flanks, 8 pixels either side of the centre.
  const double plus = lum(out, 40, y), minus = lum(out, 24, y);
  INFO("+x flank " << plus << ", -x flank " << minus << ", flat " << flat);
  CHECK(plus > flat);
  CHECK(minus < 0.5 * plus);
  // Just beyond the bump (radius 12 px): the -x side lies in its shadow (which reaches 12 sqrt(2) = 17 px from the
  // centre at 45 degrees), the +x side is lit like the flat sheet.
  for (const std::size_t d : {14, 15, 16}) {
    const double shadow = lum(out, static_cast<std::size_t>(cx) - d, y), lit = lum(out, static_cast<std::size_t>(cx) + d, y);
    INFO("distance " << d << ": -x " << shadow << ", +x " << lit);
    CHECK(shadow < 0.6 * lit);
    CHECK(lit == Approx(flat).epsilon(1e-5));
  }
  // Past the shadow's end the sheet is lit again; hard shadows are darker inside and as lit outside.
  CHECK(lum(out, static_cast<std::size_t>(cx) - 20, y) == Approx(flat).epsilon(1e-5));
  rd::lit_settings hard = from_plus_x();
  hard.light_size = 0;
  const auto h = rd::lit_radiance(b.input(), hard);
  CHECK(lum(h, static_cast<std::size_t>(cx) - 14, y) <= lum(out, static_cast<std::size_t>(cx) - 14, y));
  // Shadows off: the same pixel is as lit as the flat sheet (the ambient and direct light of a flat pixel).
  rd::lit_settings none = from_plus_x();
  none.shadows = false;
  CHECK(lum(rd::lit_radiance(b.input(), none), static_cast<std::size_t>(cx) - 14, y) == Approx(flat).epsilon(1e-5));
}

TEST_CASE("lit: the specular peak sits where the normal is the half-vector, and gloss 0 removes it", "[render][lit]") {
  const bump_scene b;
  rd::lit_settings s = from_plus_x();
  s.to_light = vec3(1, real(0.5), 1);  // off-axis, so both image axes are checked
  s.shininess = 200;
  s.gloss = 1;
  const auto glossy = rd::lit_radiance(b.input(), s);
  s.gloss = 0;
  const auto matte = rd::lit_radiance(b.input(), s);
  std::size_t best = 0;
  double peak = -1, most = 0;
  for (std::size_t p = 0; p < size * size; ++p) {
    const double d = lum(glossy, p % size, p / size) - lum(matte, p % size, p / size);
    most = std::max(most, std::abs(d));
    if (d > peak) {
      peak = d;
      best = p;
    }
  }
  // On a hemisphere the normal at offset r (dx, dy) from the centre is (dx, dy, ...) / r: it equals the half-vector
  // h at offset r (h_x, h_y).
  const Eigen::Vector3d l = Eigen::Vector3d(1, 0.5, 1).normalized();
  const Eigen::Vector3d h = (l + Eigen::Vector3d(0, 0, 1)).normalized();
  const double ex = cx + radius_px * h.x(), ey = cy + radius_px * h.y();
  const double gx = static_cast<double>(best % size), gy = static_cast<double>(best / size);
  INFO("peak at (" << gx << ", " << gy << "), analytic (" << ex << ", " << ey << "), height " << peak);
  CHECK(std::hypot(gx - ex, gy - ey) <= 1.5);
  CHECK(peak > 0.3);
  // Gloss 0 is matte everywhere: the per-pixel gloss map of zeros gives the matte image bit for bit.
  s.gloss = 1;
  const std::vector<real> zeros(size * size, real(0));
  rd::lit_input in = b.input();
  in.gloss = zeros;
  CHECK(rd::lit_radiance(in, s) == matte);
}

TEST_CASE("lit: image and paper texture are bitwise identical for 1 and 2 threads", "[render][lit][threads]") {
  rd::paper_settings ps;
  ps.width = ps.height = size;
  ps.pixel_size = static_cast<real>(px);
  ps.grain_size = real(1e-3);
  const bump_scene b;
  std::vector<rd::paper_surface> papers;
  std::vector<std::vector<real>> images;
  for (const auto kind : {rd::paper_kind::cold_press, rd::paper_kind::canvas})
    for (const int threads : {1, 2}) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      ps.kind = kind;
      rd::paper_surface paper = rd::paper_texture(ps);
      std::vector<real> heights = paper.heights;
      for (std::size_t p = 0; p < heights.size(); ++p) heights[p] += b.heights[p];
      rd::lit_settings s = from_plus_x();
      s.to_light = vec3(-1, real(-0.7), real(0.8));
      s.gloss = real(0.7);
      images.push_back(rd::lit_radiance({size, size, heights, paper.albedo, {}}, s));
      papers.push_back(std::move(paper));
    }
  CHECK(papers[0].heights == papers[1].heights);
  CHECK(papers[0].albedo == papers[1].albedo);
  CHECK(papers[2].heights == papers[3].heights);
  CHECK(images[0] == images[1]);
  CHECK(images[2] == images[3]);
  CHECK(papers[0].heights != papers[2].heights);  // the two kinds differ
}

TEST_CASE("lit: paper textures stay in [0, relief], vary with the seed, and follow the grain size", "[render][lit]") {
  rd::paper_settings s;
  s.width = s.height = 128;
  s.pixel_size = real(5e-5);
  s.relief = real(5e-5);
  s.grain_size = real(8e-4);  // 16 pixels
  for (const auto kind : {rd::paper_kind::cold_press, rd::paper_kind::canvas}) {
    s.kind = kind;
    s.seed = 1;
    const auto a = rd::paper_texture(s);
    s.seed = 2;
    const auto b = rd::paper_texture(s);
    CHECK(a.heights != b.heights);
    double lo = 1, hi = -1, mean = 0;
    for (const real h : a.heights) {
      lo = std::min(lo, static_cast<double>(h));
      hi = std::max(hi, static_cast<double>(h));
      mean += static_cast<double>(h);
    }
    mean /= static_cast<double>(a.heights.size());
    INFO("kind " << static_cast<int>(kind) << ": heights in [" << lo << ", " << hi << "], mean " << mean);
    CHECK(lo >= 0);
    CHECK(hi <= 5e-5);
    CHECK(hi - lo > 0.4 * 5e-5);  // real relief, not a flat sheet
    // Albedo: the sheet's colour, darker in the valleys by at most albedo_variation.
    for (std::size_t p = 0; p < a.heights.size(); ++p) {
      REQUIRE(a.albedo[3 * p] <= s.albedo[0] + real(1e-6));
      REQUIRE(a.albedo[3 * p] >= s.albedo[0] * (1 - s.albedo_variation) - real(1e-6));
    }
  }
  // Canvas: the weave repeats every two threads (the pattern of warp i over weft j when i + j is even), so heights
  // correlate better at a shift of two pitches (32 px) than at one pitch plus half (24 px).
  s.kind = rd::paper_kind::canvas;
  s.roughness = 0;
  const auto c = rd::paper_texture(s);
  const auto diff = [&](std::size_t shift) {
    double d = 0;
    for (std::size_t y = 0; y < s.height; ++y)
      for (std::size_t x = 0; x + shift < s.width; ++x)
        d += std::abs(static_cast<double>(c.heights[y * s.width + x] - c.heights[y * s.width + x + shift]));
    return d;
  };
  CHECK(diff(32) < 0.1 * diff(24));
}

TEST_CASE("lit: paint_thickness is the volume per area, top_field sees the top layer, resample_bilinear keeps ramps", "[render][lit]") {
  // A 9 x 9 x 3 block of particles of spacing 1 mm and volume 1 mm^3: 3 mm of paint in the middle.
  std::vector<ps::vec3> x;
  for (int k = 0; k < 3; ++k)
    for (int j = -4; j <= 4; ++j)
      for (int i = -4; i <= 4; ++i) x.emplace_back(real(1e-3) * real(i), real(1e-3) * (real(k) + real(0.5)), real(1e-3) * real(j));
  ps::splat::particle_source src;
  src.positions = x;
  src.uniform_volume = real(1e-9);
  ps::splat::plane_spec plane;
  plane.origin = vec3(real(-8e-3), 0, real(-8e-3));
  plane.spacing = real(5e-4);
  plane.dims = {33, 33};
  ps::splat::splat_settings st;
  st.support = real(2e-3);
  st.mode = ps::splat::normalization::shepard;  // ignored: thickness is always a raw sum
  const auto t = rd::paint_thickness(src, plane, st);
  CHECK(t.at(16, 16) == Approx(3e-3).epsilon(0.02));
  CHECK(t.at(0, 0) == 0);
  // The edge trim: the thin tail past the block's edge (4.5 mm from the centre, 9 nodes) is cut, the middle is not.
  const auto trimmed = rd::paint_thickness(src, plane, st, real(1.5e-3));
  CHECK(trimmed.at(16, 16) == t.at(16, 16));
  CHECK(t.at(16 + 11, 16) > 0);
  CHECK(trimmed.at(16 + 11, 16) == 0);
  CHECK(field_of([&] { (void)rd::paint_thickness(src, plane, st, real(-1)); }) == "paint_thickness edge");

  // top_field: the bottom two layers carry pigment 0, the top layer pigment 1; seen from above it is mostly pigment 1,
  // while the column mean would be 1/3.
  std::vector<real> conc(2 * x.size(), real(0));
  for (std::size_t i = 0; i < x.size(); ++i) conc[2 * i + (x[i].y() > real(2e-3) ? 1 : 0)] = 1;
  const auto top = rd::top_field(src, ps::splat::field_view::multi(conc, 2), t, real(5e-4), st);
  INFO("top layer share " << top.at(16, 16, 1));
  CHECK(top.at(16, 16, 1) > real(0.8));
  CHECK(top.at(16, 16, 0) + top.at(16, 16, 1) == Approx(1).epsilon(1e-5));  // Shepard: a partition of unity
  CHECK(top.at(0, 0, 0) == 0);                                              // no paint, no field
  CHECK(field_of([&] { (void)rd::top_field(src, ps::splat::field_view::multi(conc, 2), t, 0, st); }) == "top_field depth");

  const std::vector<real> ramp{0, 1, 2, 3};  // 2 x 2, one component: value = x + 2 y
  const auto r = rd::resample_bilinear(ramp, 2, 2, 1, 4, 4);
  // Output pixel centres at 0.25, 0.75, 1.25, 1.75 of the input's 2: sampled at -0.25 (clamped), 0.25, 0.75, 1.25 (clamped).
  CHECK(r[0] == 0);
  CHECK(r[1] == Approx(0.25));
  CHECK(r[2] == Approx(0.75));
  CHECK(r[3] == 1);
  CHECK(r[4 * 1 + 1] == Approx(0.25 + 0.5));
  const std::vector<real> flat(5 * 3 * 2, real(0.3));
  for (const real v : rd::resample_bilinear(flat, 5, 3, 2, 17, 11)) REQUIRE(v == Approx(0.3));
  CHECK(field_of([&] { (void)rd::resample_bilinear(flat, 5, 3, 3, 17, 11); }) == "resample_bilinear values.size()");
}
