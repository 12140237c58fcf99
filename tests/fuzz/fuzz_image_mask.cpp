// libFuzzer target: shapes::image_mask on a PNG file with fuzzed settings. The first 5 bytes choose the settings
// (channel, threshold, layers, pixel size, axes; some choices are out of range), the rest is the PNG. Must return
// finite points (ink pixels times layers of them) or throw io_error / config_error.
#include <array>
#include <limits>

#include "fuzz_util.hpp"
#include "paintsph/core/image_mask.hpp"
#include "paintsph/io/png.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  constexpr real nan = std::numeric_limits<real>::quiet_NaN();
  ps::shapes::image_mask_settings s;
  s.channel = (data[0] & 1) != 0 ? ps::shapes::mask_channel::alpha : ps::shapes::mask_channel::darkness;
  static constexpr std::array<real, 4> bad_threshold = {nan, -real(0.1), 1, std::numeric_limits<real>::infinity()};
  s.threshold = data[1] < 240 ? static_cast<real>(data[1]) / 240 : bad_threshold[data[1] % 4];
  static constexpr std::array<std::size_t, 2> bad_layers = {0, 1025};
  s.layers = data[2] < 250 ? 1 + data[2] % 3 : bad_layers[data[2] % 2];
  static constexpr std::array<real, 6> sizes = {real(1e-3), real(0.01), real(1e-7), real(1e-8), nan, 11};
  s.pixel_size = sizes[data[3] % 6];
  s.layer_spacing = (data[3] & 0x80) != 0 ? real(2e-3) : 0;
  switch (data[4] % 8) {
    case 1:
      s.u_axis = vec3::Zero();
      break;
    case 2:
      s.normal = vec3(nan, 0, 0);
      break;
    case 3:
      s.origin = vec3(0, std::numeric_limits<real>::infinity(), 0);
      break;
    case 4:
      s.u_axis = vec3(3, 4, 0);  // not unit: normalised
      break;
    default:
      break;
  }
  const auto& path = fuzz::write_input("image_mask", data + 5, size - 5);
  (void)fuzz::clear_error([&] {
    // A 4 kB 1-bit PNG can hold 3e7 pixels: masked with 3 layers that is a legitimate 1 GB of points (under
    // shapes::max_points), which would trip libFuzzer's memory limit. Images over 2^20 pixels are only read.
    const ps::image img = ps::io::read_png(path);
    if (img.width() * img.height() > (std::size_t{1} << 20)) return;
    const ps::shape sh = ps::shapes::image_mask(path, s);
    fuzz::require(!sh.points.empty(), "image_mask returned no points");
    for (const vec3& p : sh.points) fuzz::require(fuzz::finite(p), "image_mask returned a non-finite point");
    fuzz::require(sh.points.size() == ps::shapes::image_mask_count(img, s) * s.layers, "image_mask returned the wrong number of points");
  });
  return 0;
}
