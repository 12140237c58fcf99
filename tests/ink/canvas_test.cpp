// ink::canvas: the amount of ink each dab adds, layering, stamping distance, PNG output.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

#include <tbb/global_control.h>

#include "paintsph/ink/canvas.hpp"
#include "paintsph/io/png.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
ps::ink::canvas_settings small_canvas() {
  ps::ink::canvas_settings s;
  s.width = 64;
  s.height = 48;
  s.pixel_size = real(0.001);
  s.dab_radius = real(0.004);  // 4 pixels
  s.ink_per_dab = real(0.25);
  s.texture_scale = real(0.005);
  return s;
}
}  // namespace

TEST_CASE("canvas dab: each dab adds ink_per_dab * falloff * texture") {
  auto s = small_canvas();
  ps::ink::canvas c(s);
  REQUIRE(c.total_ink() == 0.0);
  const real cx = real(20.5), cy = real(10.5);  // the centre of pixel (20, 10)
  c.dab(cx, cy);
  double expected_total = 0;
  double max_err = 0;
  for (std::size_t y = 0; y < c.height(); ++y)
    for (std::size_t x = 0; x < c.width(); ++x) {
      const float dx = (static_cast<float>(x) + 0.5f - static_cast<float>(cx)) / c.dab_radius_pixels();
      const float dy = (static_cast<float>(y) + 0.5f - static_cast<float>(cy)) / c.dab_radius_pixels();
      const double e = static_cast<double>(s.ink_per_dab) * ps::ink::canvas::falloff(std::sqrt(dx * dx + dy * dy)) * c.texture(x, y);
      expected_total += e;
      max_err = std::max(max_err, std::abs(static_cast<double>(c.at(x, y)) - e));
    }
  INFO("max pixel error " << max_err);
  CHECK(max_err < 1e-6);
  CHECK(c.at(20, 10) == Approx(0.25 * c.texture(20, 10)));
  CHECK(c.total_ink() == Approx(expected_total).epsilon(1e-5));
  // The texture is in [1 - strength, 1] and not constant.
  float tmin = 2, tmax = -1;
  for (std::size_t y = 0; y < c.height(); ++y)
    for (std::size_t x = 0; x < c.width(); ++x) {
      tmin = std::min(tmin, c.texture(x, y));
      tmax = std::max(tmax, c.texture(x, y));
    }
  CHECK(tmin >= 1.0f - static_cast<float>(s.texture_strength) - 1e-6f);
  CHECK(tmax <= 1.0f);
  CHECK(tmax - tmin > 0.1f);
  // A second dab at the same place adds the same amount again: layering darkens.
  const float first = c.at(20, 10);
  const auto before = c.to_image().at(20, 10);
  c.dab(cx, cy);
  CHECK(c.at(20, 10) == Approx(2 * first));
  CHECK(c.total_ink() == Approx(2 * expected_total).epsilon(1e-5));
  CHECK(c.to_image().at(20, 10).r < before.r);
}

TEST_CASE("canvas dab: without texture the centre pixel gets exactly ink_per_dab") {
  auto s = small_canvas();
  s.texture_strength = 0;
  ps::ink::canvas c(s);
  c.dab(real(5.5), real(7.5), real(2));
  CHECK(c.at(5, 7) == Approx(0.5));
  CHECK(c.at(5 + 4, 7) == 0.0f);  // at the dab radius the falloff is 0
  CHECK(c.at(6, 7) == Approx(0.25 * 2 * std::pow(1.0 - 1.0 / 16.0, 2)));
}

TEST_CASE("canvas stamp: only particles near the plane stamp, at their projected position") {
  auto s = small_canvas();
  s.origin = vec3(real(-0.01), 0, real(0.02));
  s.stamp_distance = real(0.002);
  ps::ink::canvas c(s);
  const std::vector<vec3> pts{vec3(real(0.0105), real(0.001), real(0.0305)),     // near: pixel (20, 10)
                              vec3(real(0.0105), real(0.01), real(0.0305)),      // 1 cm above: no dab
                              vec3(real(0.0105), real(-0.0015), real(0.0305))};  // just under: dabs
  CHECK(c.stamp(pts) == 2);
  const ps::vec2 p = c.to_canvas(pts[0]);
  CHECK(p.x() == Approx(20.5).margin(1e-4));
  CHECK(p.y() == Approx(10.5).margin(1e-4));
  CHECK(c.at(20, 10) == Approx(2 * 0.25 * c.texture(20, 10)).epsilon(1e-5));
}

TEST_CASE("canvas stamp: the result is identical for any thread count", "[threads]") {
  auto s = small_canvas();
  s.width = 200;
  s.height = 150;
  std::vector<vec3> pts;
  for (int i = 0; i < 5000; ++i) {
    const real t = static_cast<real>(i);
    pts.emplace_back(real(0.1) + real(0.09) * std::sin(t * real(0.37)), real(0.0005), real(0.075) + real(0.07) * std::cos(t * real(0.11)));
  }
  std::vector<float> one, two;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    ps::ink::canvas c(s);
    c.stamp(pts);
    one.assign(c.ink().begin(), c.ink().end());
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 4);
    ps::ink::canvas c(s);
    c.stamp(pts);
    two.assign(c.ink().begin(), c.ink().end());
  }
  CHECK(one == two);
}

TEST_CASE("canvas png: the painting goes from paper to ink colour") {
  auto s = small_canvas();
  ps::ink::canvas c(s);
  for (int k = 0; k < 40; ++k) c.dab(real(30.5), real(20.5));
  const auto path = std::filesystem::temp_directory_path() / "paintsph_ink_tests" / "canvas.png";
  ps::ink::write_png(path, c, ps::rgba8{250, 250, 250, 255}, ps::rgba8{0, 0, 80, 255});
  const ps::image img = ps::io::read_png(path);
  REQUIRE(img.width() == 64);
  REQUIRE(img.height() == 48);
  CHECK(img.at(0, 0) == ps::rgba8{250, 250, 250, 255});
  CHECK(img.at(30, 20).r < 10);
  CHECK(img.at(30, 20).b > 75);
}

TEST_CASE("canvas settings: out-of-range values are rejected") {
  auto s = small_canvas();
  s.width = 0;
  CHECK_THROWS_WITH(ps::ink::canvas(s), Catch::Contains("canvas.width"));
  s = small_canvas();
  s.v_axis = s.u_axis;
  CHECK_THROWS_WITH(ps::ink::canvas(s), Catch::Contains("canvas.v_axis"));
}
