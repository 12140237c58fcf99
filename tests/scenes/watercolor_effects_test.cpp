// The watercolor effects sheet (shared/scenes/watercolor_effects.hpp; examples/watercolor_effects) at its default
// 0.5 mm spacing: each panel shows its effect in the measured figures, pigment and liquid are conserved over the time
// line (fluid + paper map, all layers + residue + evaporated), and the dried layer holds only the first wash. One
// resolution only: this is the example's scene; the effects' own convergence is tested in tests/absorption.
#include <catch2/catch.hpp>

#include <algorithm>

#include <fmt/format.h>

#include "scenes/painting.hpp"
#include "scenes/watercolor_effects.hpp"

namespace ps = paintsph;
using ps::real;

TEST_CASE("the watercolor effects sheet shows each effect and conserves pigment and liquid", "[scenes][watercolor][long]") {
  using scene_type = ps::scenes::watercolor_effects;
  const scene_type scene;
  auto sim = [&] {
    ps::simulation_builder<scene_type::policies_type> b;
    scene.configure(b);
    return b.build();
  }();
  ps::scenes::painting_totals expected = ps::scenes::measure_totals(sim);
  ps::scenes::conservation_error worst;
  std::size_t flagged = 0, non_finite = 0, left = 0;
  double events_until = -1;
  const real frame = real(0.1);
  for (int f = 0; f < 35; ++f) {
    scene.before_frame(sim, static_cast<double>(frame), events_until, expected);
    const ps::step_report r = sim.advance(frame);
    flagged += r.any_flag() ? 1 : 0;
    non_finite += r.non_finite_state ? 1 : 0;
    left += r.particles_left_domain ? 1 : 0;
    worst.keep_worst(ps::scenes::compare_totals(ps::scenes::measure_totals(sim), expected));
  }
  const scene_type::figures fig = scene.measure(sim.absorption_policy().map());
  fmt::print(
      "watercolor effects at 0.5 mm, 3.5 s: ring {:.2f}; bleed wet-on-wet {:.3f}, wet-on-dry {:.3f}; bloom centre {:.2f}, rim {:.2f}; "
      "granulation {:.2f}; glaze under {:.3e}, over {:.3e}, out of layer {:.1e}; conservation pigment {:.1e}, liquid {:.1e}; "
      "{} of 35 frames flagged\n",
      fig.ring, fig.bleed, fig.dry_bleed, fig.bloom_centre, fig.bloom_rim, fig.granulation, fig.glaze_under, fig.glaze_over,
      fig.glaze_mixed, worst.pigment, worst.liquid_volume, flagged);
  CHECK(non_finite == 0);
  CHECK(left == 0);
  CHECK(worst.pigment < 1e-5);
  CHECK(worst.liquid_volume < 1e-5);
  CHECK(fig.ring > 1.1);                 // 1: the rim of the dried drop is darker than its centre
  CHECK(fig.bleed > 4 * fig.dry_bleed);  // 2: wet-on-wet bleeds far beyond the paint's edge, wet-on-dry does not
  CHECK(fig.bloom_centre < 0.7);         // 3: the bloom's centre is pale
  CHECK(fig.bloom_rim > 1.5);            //    and its rim dark
  CHECK(fig.granulation > 1.1);          // 4: ultramarine gathers in the valleys
  CHECK(fig.glaze_under > 0);            // 5: the yellow lies dried under the rose
  CHECK(fig.glaze_over > 0);
  CHECK(fig.glaze_mixed == 0);  //    and neither wash entered the other's layer
  CHECK(sim.absorption_policy().map().dried_layers() == 1);
  std::size_t drying = 0;  // the drop of panel 1 has dried completely: its figure is all on the paper
  for (const auto m : sim.particles().materials()) drying += m == scene_type::drying_rose ? 1 : 0;
  CHECK(drying == 0);
  // The drying drop's last stage (particles of very different masses) makes PCISPH hit its iteration cap in a few
  // sub-steps (2 frames of 35 at 0.5 mm); the run stays finite and conservative (above).
  CHECK(flagged <= 3);
}
