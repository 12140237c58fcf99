// A user's program on the output component: paintsph/output.hpp and the paintsph::output target
// (find_package(paintsph COMPONENTS output)). Splats a uniform field of a particle lattice onto a plane, writes it
// as a PNG and reads it back, so the test proves the output library and its libpng link and work.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <paintsph/output.hpp>

namespace ps = paintsph;
using ps::real;

int main(int argc, char** argv) {
  // A 10 x 10 sheet of particles at 1 cm spacing, each carrying the value 0.5.
  const real s = real(0.01);
  std::vector<ps::vec3> x;
  for (int k = 0; k < 10; ++k)
    for (int i = 0; i < 10; ++i) x.emplace_back((real(i) + real(0.5)) * s, 0, (real(k) + real(0.5)) * s);
  const std::vector<real> value(x.size(), real(0.5));
  ps::splat::particle_source src{x, {}, {}, s * s * s, {}};
  ps::splat::plane_spec plane;
  plane.spacing = s / 2;
  plane.dims = {20, 20};
  ps::splat::splat_settings settings;
  settings.support = 2 * s;
  const ps::splat::map2 map = ps::splat::splat_to_plane(src, ps::splat::field_view::scalar(value), plane, settings);
  // Shepard normalisation reproduces a uniform field at every node inside the sheet.
  const real centre = map.at(10, 10);
  std::printf("splatted value at the centre: %g (expected 0.5)\n", static_cast<double>(centre));

  ps::image img(static_cast<std::size_t>(map.width()), static_cast<std::size_t>(map.height()));
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i) img.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j)) = ps::colormap(map.at(i, j));
  const std::filesystem::path out = std::filesystem::path(argc > 1 ? argv[1] : ".") / "consumer_output.png";
  ps::io::write_png(out, img);
  const ps::image back = ps::io::read_png(out);
  std::printf("wrote and read %s: %zu x %zu pixels\n", out.string().c_str(), back.width(), back.height());
  if (!(centre > real(0.499) && centre < real(0.501)) || back.width() != img.width() || back.height() != img.height() ||
      back.at(10, 10).r != img.at(10, 10).r) {
    std::printf("FAILED\n");
    return EXIT_FAILURE;
  }
  std::printf("output consumer OK\n");
  return EXIT_SUCCESS;
}
