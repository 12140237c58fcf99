// shapes::image_mask: particles from a thresholded PNG, and its errors.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "paintsph/core/error.hpp"
#include "paintsph/core/image_mask.hpp"
#include "paintsph/io/png.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
std::filesystem::path temp_dir() {
  const auto d = std::filesystem::temp_directory_path() / "paintsph_ink_tests";
  std::filesystem::create_directories(d);
  return d;
}

// A 7x5 image: white paper with a dark stroke (5 pixels), a mid-grey pixel and a transparent black pixel.
ps::image stroke_image() {
  ps::image img(7, 5, ps::rgba8{255, 255, 255, 255});
  for (std::size_t x = 1; x <= 5; ++x) img.at(x, 2) = ps::rgba8{10, 10, 10, 255};
  img.at(0, 0) = ps::rgba8{128, 128, 128, 255};  // darkness ~0.5
  img.at(6, 4) = ps::rgba8{0, 0, 0, 0};          // transparent: no ink
  return img;
}
}  // namespace

TEST_CASE("image mask: the particle count equals the pixels above threshold times the layers") {
  const auto path = temp_dir() / "stroke.png";
  ps::io::write_png(path, stroke_image());
  ps::shapes::image_mask_settings s;
  s.threshold = real(0.6);
  s.pixel_size = real(0.002);
  s.origin = vec3(real(0.1), 0, real(-0.05));
  for (const std::size_t layers : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    s.layers = layers;
    const ps::shape sh = ps::shapes::image_mask(path, s);
    CHECK(sh.points.size() == 5 * layers);
  }
  // A lower threshold also picks the grey pixel.
  s.layers = 2;
  s.threshold = real(0.3);
  CHECK(ps::shapes::image_mask(path, s).points.size() == 6 * 2);
  // Alpha channel: every opaque pixel is ink.
  s.channel = ps::shapes::mask_channel::alpha;
  CHECK(ps::shapes::image_mask(path, s).points.size() == (7 * 5 - 1) * 2);
}

TEST_CASE("image mask: particles sit at pixel centres on the plane, layers along the normal") {
  ps::shapes::image_mask_settings s;
  s.threshold = real(0.6);
  s.pixel_size = real(0.002);
  s.layer_spacing = real(0.001);
  s.origin = vec3(real(0.1), 0, real(-0.05));
  const ps::shape sh = ps::shapes::image_mask(stroke_image(), s);
  REQUIRE(sh.points.size() == 10);
  // Layer 0, first stroke pixel (1, 2).
  const vec3 p = sh.points.front();
  CHECK(p.x() == Approx(0.1 + 1.5 * 0.002));
  CHECK(p.y() == Approx(0.0005));
  CHECK(p.z() == Approx(-0.05 + 2.5 * 0.002));
  CHECK(sh.points.back().y() == Approx(0.0015));
  CHECK(sh.bounds.contains(p));
}

TEST_CASE("image mask: bad inputs give clear errors") {
  const auto dir = temp_dir();
  ps::shapes::image_mask_settings s;
  SECTION("missing file") {
    const auto path = dir / "does_not_exist.png";
    std::filesystem::remove(path);
    CHECK_THROWS_AS(ps::shapes::image_mask(path, s), ps::io_error);
    CHECK_THROWS_WITH(ps::shapes::image_mask(path, s), Catch::Contains("does_not_exist.png") && Catch::Contains("no such file"));
  }
  SECTION("not a PNG") {
    const auto path = dir / "not_a_png.png";
    std::ofstream(path) << "this is plain text, not an image\n";
    CHECK_THROWS_AS(ps::shapes::image_mask(path, s), ps::io_error);
    CHECK_THROWS_WITH(ps::shapes::image_mask(path, s), Catch::Contains("not_a_png.png") && Catch::Contains("not a PNG"));
  }
  SECTION("empty mask") {
    const auto path = dir / "blank.png";
    ps::io::write_png(path, ps::image(4, 4, ps::rgba8{255, 255, 255, 255}));
    CHECK_THROWS_AS(ps::shapes::image_mask(path, s), ps::config_error);
    CHECK_THROWS_WITH(ps::shapes::image_mask(path, s), Catch::Contains("blank.png") && Catch::Contains("threshold"));
  }
  SECTION("bad settings") {
    s.layers = 0;
    CHECK_THROWS_WITH(ps::shapes::image_mask(stroke_image(), s), Catch::Contains("image_mask.layers"));
    s.layers = 1;
    s.pixel_size = -1;
    CHECK_THROWS_WITH(ps::shapes::image_mask(stroke_image(), s), Catch::Contains("image_mask.pixel_size"));
    s.pixel_size = real(0.001);
    s.normal = vec3::Zero();
    CHECK_THROWS_WITH(ps::shapes::image_mask(stroke_image(), s), Catch::Contains("image_mask.normal"));
  }
}
