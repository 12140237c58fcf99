// The Pollock scene (scenes/pollock.hpp, Figure 6) at a small size: pour and drip from three moving
// nozzles, then let the paint land. No step flags, pigment and liquid conserved, a K-M image that is
// neither blank nor saturated, and thick paint standing on the canvas.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "scenes/pollock.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
// The scene at a small size: 4 mm spacing on a 10 x 8 cm canvas.
ps::scenes::pollock small_scene() {
  ps::scenes::pollock scene;
  scene.spacing = real(0.004);
  scene.canvas_width = real(0.1);
  scene.canvas_depth = real(0.08);
  scene.nozzle_height = real(0.04);
  scene.sweep = real(0.6);
  scene.path_frequency = real(8);
  scene.nozzle_radius = real(0.006);  // 9 lattice points at 4 mm
  return scene;
}
}  // namespace

TEST_CASE("pollock", "[scenes][pollock]") {
  ps::scenes::pollock scene = small_scene();
  ps::simulation_builder<ps::scenes::pollock_policies> b;
  auto sim = scene.configure(b).build();
  const std::size_t primed = sim.particles().size();

  const real frame = real(1.0 / 30);
  const int pour_frames = 18, settle_frames = 6;
  std::size_t flagged = 0, substeps = 0;
  double worst_pigment = 0, worst_volume = 0, worst_mass = 0;
  for (int f = 0; f < pour_frames + settle_frames; ++f) {
    if (f < pour_frames) scene.emit(sim, frame);
    const auto rep = sim.advance(frame);
    substeps += rep.substeps;
    if (rep.any_flag()) {
      ++flagged;
      WARN(fmt::format("frame {}: flags set (non-finite {}, pressure {}, dt_min {}, left domain {}, incomplete {})", f,
                       rep.non_finite_state, rep.pressure_not_converged, rep.dt_at_minimum, rep.particles_left_domain,
                       rep.frame_incomplete));
    }
    const auto now = ps::scenes::measure_totals(sim);
    const auto err = ps::scenes::compare_totals(now, scene.budget());
    worst_pigment = std::max(worst_pigment, err.pigment);
    worst_volume = std::max(worst_volume, err.liquid_volume);
    worst_mass = std::max(worst_mass, std::abs(now.liquid_mass - scene.budget().liquid_mass) / scene.budget().liquid_mass);
  }
  const std::size_t paint = sim.particles().size();
  // The nozzles wait while the stream under them is held back (emitter.hpp): emitted vs asked for.
  double asked = 0;
  for (const auto& n : scene.nozzles()) asked += n.requested_volume();
  const double s3 = static_cast<double>(scene.spacing) * static_cast<double>(scene.spacing) * static_cast<double>(scene.spacing);
  fmt::print("pollock: nozzles emitted {:.3e} m^3 of {:.3e} m^3 asked for ({:.0f}%)\n", static_cast<double>(paint - primed) * s3, asked,
             100 * static_cast<double>(paint - primed) * s3 / asked);

  // Top-down K-M image and standing height.
  const auto view = scene.view(sim);
  const ps::splat::map2 pigment = ps::scenes::pigment_map(sim, view);
  const ps::splat::map2 height = ps::scenes::height_map(sim, view);
  const ps::image img = ps::scenes::render_painting(pigment, scene.km());
  const ps::image bare = ps::scenes::render_painting(ps::splat::map2(pigment.spec(), pigment.components()), scene.km());
  const ps::rgba8 canvas_px = bare.pixels()[0];
  std::size_t painted = 0, dark = 0;
  for (const auto& px : img.pixels()) {
    if (std::abs(px.r - canvas_px.r) + std::abs(px.g - canvas_px.g) + std::abs(px.b - canvas_px.b) > 12) ++painted;
    if (px.r < 8 && px.g < 8 && px.b < 8) ++dark;
  }
  const double painted_share = static_cast<double>(painted) / static_cast<double>(img.pixels().size());
  real max_height = 0;
  for (const real h : height.values()) max_height = std::max(max_height, h);

  fmt::print(
      "pollock: {} paint particles ({} emitted), {} canvas particles, {} sub-steps, {} flagged frames; conservation: pigment {:.2e}, "
      "liquid volume {:.2e}, liquid mass {:.2e}; image {}x{}: {:.1f}% painted, {} black pixels; tallest paint {:.2f} mm ({:.1f} "
      "spacings)\n",
      paint, paint - primed, sim.boundary().size(), substeps, flagged, worst_pigment, worst_volume, worst_mass, img.width(), img.height(),
      100 * painted_share, dark, static_cast<double>(max_height) * 1e3, static_cast<double>(max_height / scene.spacing));

  CHECK(paint > primed + 200);
  CHECK(flagged == 0);
  CHECK(worst_pigment < 1e-5);
  CHECK(worst_volume < 1e-9);
  CHECK(worst_mass < 1e-9);
  CHECK(painted_share > 0.02);  // not blank
  CHECK(painted_share < 0.98);  // not saturated: bare canvas shows
  CHECK(dark < img.pixels().size() / 2);
  CHECK(max_height > 2 * scene.spacing);  // thick paint stands on the canvas
}

TEST_CASE("pollock: the nozzles close at pour_duration", "[scenes][pollock]") {
  ps::scenes::pollock scene = small_scene();
  scene.pour_duration = real(0.1);
  CHECK(scene.nozzle_rate(0, real(0.05)) > 0);
  CHECK(scene.nozzle_rate(0, real(0.1)) == 0);
  ps::simulation_builder<ps::scenes::pollock_policies> b;
  auto sim = scene.configure(b).build();
  const real frame = real(1.0 / 30);
  std::size_t before = 0, after = 0;
  for (int f = 0; f < 6; ++f) {
    const std::size_t added = scene.emit(sim, frame);
    (sim.time() < 0.1 ? before : after) += added;
    (void)sim.advance(frame);
  }
  CHECK(before > 0);
  CHECK(after == 0);
  scene.pour_duration = real(-1);
  CHECK_THROWS_WITH(scene.validate(), Catch::Contains("pollock.pour_duration"));
}
