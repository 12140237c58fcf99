#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "paintsph/core/error.hpp"
#include "paintsph/io/png.hpp"
#include "paintsph/render/kubelka_munk.hpp"

namespace ps = paintsph;
namespace rd = ps::render;
using ps::real;

namespace {
// One pixel of a 50/50 mix of two pigments at total thickness x over the default paper.
rd::rgb mix_pixel(const rd::km_pigment& a, const rd::km_pigment& b, real x) {
  rd::km_settings st;
  st.pigments = {a, b};
  std::vector<real> layer{x / 2, x / 2};
  rd::km_input in;
  in.width = in.height = 1;
  in.layers = {layer};
  const auto r = rd::kubelka_munk_reflectance(in, st);
  return {r[0], r[1], r[2]};
}
}  // namespace

TEST_CASE("kubelka_munk layer limits: empty, pure absorber, thick opaque layer, energy bound", "[render][km]") {
  const rd::km_layer empty = rd::km_layer_of({1, 1, 1}, {1, 1, 1}, 0);
  CHECK(empty.R[0] == 0);
  CHECK(empty.T[0] == 1);
  const rd::km_layer absorber = rd::km_layer_of({2, 0, 0}, {0, 0, 0}, real(0.5));
  CHECK(absorber.R[0] == 0);
  CHECK(static_cast<double>(absorber.T[0]) == Approx(std::exp(-1.0)).epsilon(1e-6));
  CHECK(absorber.T[1] == 1);
  // Infinitely thick: R -> a - b (the KM R_infinity), T -> 0, with no overflow.
  const rd::km_layer thick = rd::km_layer_of({real(0.5), 0, 1}, {real(0.5), real(0.3), real(1e-3)}, real(1e4));
  const double a = 2.0, rinf = a - std::sqrt(a * a - 1.0);
  CHECK(static_cast<double>(thick.R[0]) == Approx(rinf).epsilon(1e-5));
  CHECK(thick.T[0] == Approx(0).margin(1e-12));
  CHECK(static_cast<double>(thick.R[1]) == Approx(3000.0 / 3001.0).epsilon(1e-4));  // K = 0: R = Sx / (1 + Sx)
  for (const auto& p : rd::pigments::all())
    for (real x : {real(0.01), real(0.3), real(1), real(5)}) {
      const auto l = rd::km_layer_of(p.K, p.S, x);
      for (std::size_t c = 0; c < 3; ++c) {
        INFO(p.name << " x = " << x << " channel " << c);
        CHECK(l.R[c] >= 0);
        CHECK(l.T[c] >= 0);
        CHECK(l.R[c] + l.T[c] <= real(1) + real(1e-6));
      }
    }
}

TEST_CASE("kubelka_munk composite matches the Curtis formulas and a thin split layer", "[render][km]") {
  const rd::km_layer l1{{real(0.2), real(0.3), real(0.1)}, {real(0.5), real(0.6), real(0.7)}};
  const rd::km_layer l2{{real(0.4), real(0.1), real(0.8)}, {real(0.3), real(0.2), real(0.1)}};
  const auto c = rd::km_composite(l1, l2);
  for (std::size_t k = 0; k < 3; ++k) {
    const double r1 = l1.R[k], t1 = l1.T[k], r2 = l2.R[k], t2 = l2.T[k];
    CHECK(static_cast<double>(c.R[k]) == Approx(r1 + t1 * t1 * r2 / (1 - r1 * r2)).epsilon(1e-6));
    CHECK(static_cast<double>(c.T[k]) == Approx(t1 * t2 / (1 - r1 * r2)).epsilon(1e-6));
  }
  // Two layers of thickness x/2 of one pigment composite to one layer of thickness x (KM is exact here).
  const auto& p = rd::pigments::burnt_sienna();
  const auto half = rd::km_layer_of(p.K, p.S, real(0.35));
  const auto whole = rd::km_layer_of(p.K, p.S, real(0.7));
  const auto two = rd::km_composite(half, half);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(two.R[k] == Approx(whole.R[k]).epsilon(1e-4));
    CHECK(two.T[k] == Approx(whole.T[k]).epsilon(1e-4));
  }
}

TEST_CASE("kubelka_munk appearance inversion reproduces the chosen swatch", "[render][km]") {
  const rd::rgb w{real(0.6), real(0.3), real(0.1)}, b{real(0.1), real(0.05), real(0.02)};
  const auto p = rd::km_from_appearance("test", w, b);
  const auto l = rd::km_layer_of(p.K, p.S, 1);
  const auto over_white = rd::km_composite(l, rd::km_layer{{1, 1, 1}, {0, 0, 0}});
  for (std::size_t c = 0; c < 3; ++c) {
    CHECK(over_white.R[c] == Approx(w[c]).epsilon(1e-4));
    CHECK(l.R[c] == Approx(b[c]).epsilon(1e-4));  // over black the layer's own reflectance shows
  }
  CHECK_THROWS_AS(rd::km_from_appearance("bad", {real(0.1), real(0.1), real(0.1)}, {real(0.2), real(0.05), real(0.05)}), ps::config_error);
}

TEST_CASE("kubelka_munk blue plus yellow comes out green, not grey", "[render][km]") {
  struct pair {
    const rd::km_pigment* blue;
    const rd::km_pigment* yellow;
  };
  const pair pairs[] = {{&rd::pigments::ultramarine(), &rd::pigments::cadmium_yellow()},
                        {&rd::pigments::phthalo_blue(), &rd::pigments::hansa_yellow()},
                        {&rd::pigments::cerulean_blue(), &rd::pigments::cadmium_yellow()}};
  for (const auto& pr : pairs)
    for (real x : {real(0.5), real(1), real(2)}) {
      const auto c = mix_pixel(*pr.blue, *pr.yellow, x);
      INFO(pr.blue->name << " + " << pr.yellow->name << " at thickness " << x << ": linear RGB = (" << c[0] << ", " << c[1] << ", " << c[2]
                         << ")");
      CHECK(c[1] > real(1.15) * c[0]);
      CHECK(c[1] > real(1.6) * c[2]);
    }
  // The pure pigments keep their hue.
  const auto blue = mix_pixel(rd::pigments::ultramarine(), rd::pigments::ultramarine(), 1);
  CHECK(blue[2] > 2 * blue[0]);
  const auto yellow = mix_pixel(rd::pigments::cadmium_yellow(), rd::pigments::cadmium_yellow(), 1);
  CHECK(yellow[0] > 5 * yellow[2]);
  CHECK(yellow[1] > 5 * yellow[2]);
  const auto black = mix_pixel(rd::pigments::ivory_black(), rd::pigments::ivory_black(), 2);
  const auto white = mix_pixel(rd::pigments::titanium_white(), rd::pigments::titanium_white(), 2);
  CHECK(black[1] < real(0.05));
  CHECK(white[1] > real(0.8));
}

TEST_CASE("kubelka_munk renders glazes and a paper texture to an image and a PNG", "[render][km]") {
  const std::size_t w = 32, h = 16;
  rd::km_settings st;
  st.pigments = {rd::pigments::ultramarine(), rd::pigments::alizarin_crimson()};
  std::vector<real> top(w * h * 2, 0), bottom(w * h * 2, 0), paper(w * h, 1);
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x) {
      const std::size_t p = y * w + x;
      top[2 * p + 0] = x < w / 2 ? real(1) : real(0);     // ultramarine on the left half
      bottom[2 * p + 1] = y < h / 2 ? real(1) : real(0);  // crimson in the top half
      paper[p] = (x + y) % 2 == 0 ? real(1) : real(0.8);
    }
  rd::km_input in;
  in.width = w;
  in.height = h;
  in.layers = {top, bottom};
  in.paper_map = paper;
  const ps::image img = rd::kubelka_munk(in, st);
  REQUIRE(img.width() == w);
  const auto bare = img.at(w - 1, h - 1), blue = img.at(0, h - 1), red = img.at(w - 1, 0), glaze = img.at(0, 0);
  INFO("bare " << int(bare.r) << "," << int(bare.g) << "," << int(bare.b) << "  blue " << int(blue.r) << "," << int(blue.g) << ","
               << int(blue.b) << "  red " << int(red.r) << "," << int(red.g) << "," << int(red.b) << "  glaze " << int(glaze.r) << ","
               << int(glaze.g) << "," << int(glaze.b));
  CHECK(bare.r > 200);
  CHECK(blue.b > blue.r + 60);
  CHECK(red.r > red.g + 60);
  CHECK(int(glaze.r) + glaze.g + glaze.b < int(blue.r) + blue.g + blue.b);  // a glaze is darker than either layer
  CHECK(img.at(w - 1, h - 1).g != img.at(w - 2, h - 1).g);                  // the paper texture shows
  const auto path = std::filesystem::temp_directory_path() / "paintsph_km_test" / "glaze.png";
  ps::io::write_png(path, img);
  const ps::image back = ps::io::read_png(path);
  CHECK(std::equal(back.pixels().begin(), back.pixels().end(), img.pixels().begin()));
  std::filesystem::remove_all(path.parent_path());
}

TEST_CASE("kubelka_munk rejects bad input with a config_error naming the field", "[render][km]") {
  rd::km_settings st;
  rd::km_input in;
  in.width = in.height = 2;
  CHECK_THROWS_WITH(rd::kubelka_munk(in, st), Catch::Contains("km_settings.pigments"));
  st.pigments = {rd::pigments::quinacridone_rose()};
  std::vector<real> layer(3, 0);
  in.layers = {layer};
  CHECK_THROWS_WITH(rd::kubelka_munk(in, st), Catch::Contains("km_input.layers[0].size()") && Catch::Contains("= 4"));
  std::vector<real> ok(4, 0), paper(5, 1);
  in.layers = {ok};
  in.paper_map = paper;
  CHECK_THROWS_WITH(rd::kubelka_munk(in, st), Catch::Contains("km_input.paper_map.size()"));
  in.paper_map = {};
  st.paper[1] = real(1.5);
  CHECK_THROWS_WITH(rd::kubelka_munk(in, st), Catch::Contains("km_settings.paper[1]"));
  CHECK_THROWS_WITH(rd::pigments::by_name("unobtainium"), Catch::Contains("ultramarine"));
}
