// The logo falling into solvent (Lee et al. 2013, Figure 8; shared/scenes/logo.hpp) at a small
// size: the shipped PSPH mask, letters released one after another into solvent over absorbent paper.
// Checks that no frame is flagged, that pigment and liquid are conserved (fluid + what the paper took),
// that the side-view image is neither blank nor saturated, and that pigment spreads from the letters into
// the solvent.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "scenes/logo.hpp"
#include "scenes/painting.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

std::filesystem::path logo_mask() {
  const char* src = std::getenv("PAINTSPH_SOURCE_DIR");
  const std::filesystem::path root = src != nullptr ? std::filesystem::path(src) : std::filesystem::path(__FILE__).parent_path() / "../..";
  return root / "examples/logo_into_solvent/logo.png";
}

// Pigment mass carried by solvent particles (material 0), kg.
template <class Sim>
double solvent_pigment(const Sim& sim) {
  const auto& f = sim.particles();
  double sum = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.materials()[i] != 0) continue;
    for (const real c : f.concentration(i)) sum += static_cast<double>(f.masses()[i]) * static_cast<double>(c);
  }
  return sum;
}

}  // namespace

TEST_CASE("logo into solvent") {
  ps::scenes::logo_into_solvent scene;
  scene.mask = logo_mask();
  scene.spacing = real(1.6e-3);
  scene.release_interval = real(0.05);
  ps::simulation_builder<ps::scenes::logo_policies> b;
  scene.configure(b);
  auto sim = b.build();
  REQUIRE(scene.letters.size() == 4);
  REQUIRE(sim.particles().pigment_count() == 4);

  ps::scenes::painting_totals expected = ps::scenes::measure_totals(sim);
  const real frame = real(1.0 / 30.0);
  const int frames = 12;  // 0.4 s: the last letter is released at 0.15 s and lands by about 0.2 s
  double max_pigment = 0, max_liquid = 0, solvent_at_last_release = -1;
  std::size_t substeps = 0;
  for (int f = 0; f < frames; ++f) {
    scene.release(sim, &expected);
    const ps::step_report r = sim.advance(frame);
    substeps += r.substeps;
    INFO("frame " << f << " t = " << sim.time());
    CHECK_FALSE(r.any_flag());
    const auto e = ps::scenes::compare_totals(ps::scenes::measure_totals(sim), expected);
    max_pigment = std::max(max_pigment, e.pigment);
    max_liquid = std::max(max_liquid, e.liquid_volume);
    if (solvent_at_last_release < 0 && std::all_of(scene.letters.begin(), scene.letters.end(), [](const auto& l) { return l.released; }))
      solvent_at_last_release = solvent_pigment(sim);
  }
  double all = 0;
  for (const double p : expected.pigment) all += p;
  const double in_solvent = solvent_pigment(sim);
  const auto& ab = sim.absorption_policy().statistics();

  // Side view: count pixels that differ from the background, and pixels that are black.
  const real s = scene.spacing, w = static_cast<real>(scene.wall_layers) * s;
  ps::scenes::side_view_settings view;
  view.lo = vec3(-w, -static_cast<real>(scene.paper_layers) * s, 0);
  view.hi = vec3(scene.width() + w, scene.wall_height + real(0.02), scene.depth());
  view.pixel = real(5e-4);
  view.support = sim.settings().support();
  view.pigments = scene.km_pigments();
  view.full_liquid = scene.depth();
  view.thickness_scale = real(2) / (scene.binder().rest_density * scene.concentration * scene.letter_thickness);
  const ps::image img = ps::scenes::side_view(sim, view);
  const ps::rgba8 bg = img.at(0, 0);
  std::size_t coloured = 0, black = 0, white = 0;
  for (const auto& p : img.pixels()) {
    // "Coloured" = a pigment hue: channels apart by more than 40 (walls, paper and liquid tint are near grey or beige).
    const int hi = std::max({p.r, p.g, p.b}), lo = std::min({p.r, p.g, p.b});
    coloured += hi - lo > 40 && !(p.r == 222 && p.g == 208 && p.b == 176) ? 1 : 0;
    black += hi < 16 ? 1 : 0;
    white += (p.r == bg.r && p.g == bg.g && p.b == bg.b) ? 1 : 0;
  }
  const double n = static_cast<double>(img.pixels().size());
  const double coloured_share = static_cast<double>(coloured) / n, black_share = static_cast<double>(black) / n;
  const double background_share = static_cast<double>(white) / n;

  fmt::print(
      "logo into solvent: {} paint, {} fluid now, {} boundary particles, {} sub-steps; absorbed {}; conservation: pigment {:.2e}, liquid "
      "{:.2e} (max relative); pigment in solvent {:.2f}% at the last release, {:.2f}% at t = {:.2f} s; side view: {:.1f}% coloured, "
      "{:.1f}% black, {:.1f}% background\n",
      scene.paint_particles(), sim.particles().size(), sim.boundary().size(), substeps, ab.absorbed, max_pigment, max_liquid,
      100 * solvent_at_last_release / all, 100 * in_solvent / all, sim.time(), 100 * coloured_share, 100 * black_share,
      100 * background_share);

  CHECK(max_pigment < 1e-5);
  CHECK(max_liquid < 1e-5);
  CHECK(ab.absorbed > 0);  // the paper drank the solvent over it
  CHECK(coloured_share > 0.02);
  CHECK(coloured_share < 0.6);
  CHECK(black_share < 0.01);
  CHECK(background_share > 0.05);
  CHECK(in_solvent > 0.01 * all);
  CHECK(in_solvent > solvent_at_last_release);
}
