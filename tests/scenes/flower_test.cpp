// The watercolor flower (Lee et al. 2013, Figure 7; shared/scenes/flower.hpp) at a small size:
// the shipped mask, Table 1's materials, absorbent paper. Checks that the run is unflagged, that pigment
// and liquid are conserved (fluid + what the paper took), that the Kubelka-Munk image is neither blank nor
// saturated, and that the paint ends up flat: the standing height on paper is a small fraction of what the
// same paint leaves on a sealed canvas.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "scenes/flower.hpp"
#include "scenes/painting.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

std::filesystem::path flower_mask() {
  const char* src = std::getenv("PAINTSPH_SOURCE_DIR");
  const std::filesystem::path root = src != nullptr ? std::filesystem::path(src) : std::filesystem::path(__FILE__).parent_path() / "../..";
  return root / "examples/flower/flower_mask.png";
}

ps::scenes::flower small_flower(bool absorbent) {
  ps::scenes::flower f;
  f.mask = flower_mask();
  f.spacing = real(5e-4);
  f.size = real(0.02);
  f.margin = real(0.002);
  f.absorbent = absorbent;
  return f;
}

using flower_sim = ps::basic_simulation<ps::scenes::flower::policies_type>;

struct run_result {
  bool flagged = false;
  double pigment_error = 0, liquid_error = 0;  // worst relative error over frames
  std::size_t fluid0 = 0, fluid_left = 0, paper = 0;
  double max_height = 0;  // m
  ps::splat::map2 pigment;
  ps::render::km_settings km;
};

run_result run(const ps::scenes::flower& scene, double duration) {
  ps::simulation_builder<ps::scenes::flower::policies_type> b;
  scene.configure(b);
  flower_sim sim = b.build();
  run_result r;
  r.fluid0 = sim.particles().size();
  r.paper = sim.boundary().size();
  const ps::scenes::painting_totals initial = ps::scenes::measure_totals(sim);
  const real frame = real(0.1);
  while (sim.time() < duration - 1e-9) {
    const ps::step_report rep = sim.advance(frame);
    r.flagged = r.flagged || rep.any_flag();
    const auto e = ps::scenes::compare_totals(ps::scenes::measure_totals(sim), initial);
    r.pigment_error = std::max(r.pigment_error, e.pigment);
    r.liquid_error = std::max(r.liquid_error, e.liquid_volume);
  }
  r.fluid_left = sim.particles().size();
  const ps::scenes::painting_view view = ps::scenes::view_of_paper(sim);
  r.pigment = ps::scenes::pigment_map(sim, view);
  const ps::splat::map2 h = ps::scenes::height_map(sim, view);
  for (const real v : h.values()) r.max_height = std::max(r.max_height, static_cast<double>(v));
  r.km = scene.km_settings();
  return r;
}

}  // namespace

TEST_CASE("flower", "[scenes]") {
  const ps::scenes::flower paper_scene = small_flower(true);
  const run_result paper = run(paper_scene, 3.0);
  const run_result canvas = run(small_flower(false), 0.5);
  const double s = static_cast<double>(paper_scene.spacing);

  fmt::print("flower: {} liquid particles on {} paper particles; {} left standing after 3 s\n", paper.fluid0, paper.paper,
             paper.fluid_left);
  fmt::print("flower: conservation (worst frame, relative): pigment {:.2e}, liquid volume {:.2e}\n", paper.pigment_error,
             paper.liquid_error);
  fmt::print("flower: max standing height {:.4f} mm on paper (3 s) vs {:.4f} mm on a sealed canvas (0.5 s), ratio {:.1f}\n",
             paper.max_height * 1e3, canvas.max_height * 1e3, canvas.max_height / std::max(paper.max_height, 1e-12));

  CHECK_FALSE(paper.flagged);
  CHECK_FALSE(canvas.flagged);
  CHECK(paper.pigment_error < 1e-5);
  CHECK(paper.liquid_error < 1e-6);
  CHECK(canvas.pigment_error < 1e-5);
  CHECK(canvas.liquid_error < 1e-6);

  // The image: painted pixels differ visibly from the paper; none is crushed to black.
  const ps::image img = ps::scenes::render_painting(paper.pigment, paper.km);
  const ps::image blank = ps::scenes::render_painting(ps::splat::map2(paper.pigment.spec(), paper.pigment.components()), paper.km);
  const ps::rgba8 paper_px = blank.at(0, 0);
  std::size_t painted = 0, black = 0;
  for (const ps::rgba8& p : img.pixels()) {
    const int d =
        std::max({std::abs(int{p.r} - int{paper_px.r}), std::abs(int{p.g} - int{paper_px.g}), std::abs(int{p.b} - int{paper_px.b})});
    painted += d > 12 ? 1 : 0;
    black += (p.r < 24 && p.g < 24 && p.b < 24) ? 1 : 0;
  }
  const double painted_share = static_cast<double>(painted) / static_cast<double>(img.pixels().size());
  fmt::print("flower: {:.1f}% of the {} x {} image painted, {} near-black pixels\n", 100 * painted_share, img.width(), img.height(), black);
  CHECK(painted_share > 0.1);
  CHECK(painted_share < 0.8);
  CHECK(black == 0);

  // Wet-in-wet: the petals' rose pigment diffused into the wash around them; the dry paper stayed clean.
  std::size_t n = 0;
  const auto cls = paper_scene.lattice_classes(n);
  const real half = paper_scene.size / 2;
  double rose[ps::scenes::flower_class_count] = {}, all_pigment = 0, on_dry = 0;
  std::size_t cells[ps::scenes::flower_class_count] = {};
  const std::size_t k = paper.pigment.components();
  for (int iv = 0; iv < paper.pigment.height(); ++iv)
    for (int iu = 0; iu < paper.pigment.width(); ++iu) {
      const ps::vec3 x = paper.pigment.node_position(iu, iv);
      double sum = 0;
      for (std::size_t q = 0; q < k; ++q) sum += static_cast<double>(paper.pigment.at(iu, iv, q));
      all_pigment += sum;
      const auto i = static_cast<long>(std::floor((x.x() + half) / paper_scene.spacing));
      const auto j = static_cast<long>(std::floor((x.z() + half) / paper_scene.spacing));
      const auto c = i >= 0 && j >= 0 && i < static_cast<long>(n) && j < static_cast<long>(n)
                         ? cls[static_cast<std::size_t>(j) * n + static_cast<std::size_t>(i)]
                         : ps::scenes::flower_class::paper;
      const auto ci = static_cast<std::size_t>(c);
      rose[ci] += static_cast<double>(paper.pigment.at(iu, iv, 0));
      ++cells[ci];
      if (c == ps::scenes::flower_class::paper) on_dry += sum;
    }
  const auto mean = [&](ps::scenes::flower_class c) {
    const auto ci = static_cast<std::size_t>(c);
    return cells[ci] > 0 ? rose[ci] / static_cast<double>(cells[ci]) : 0.0;
  };
  const double petal_rose = mean(ps::scenes::flower_class::petal), wash_rose = mean(ps::scenes::flower_class::wash);
  fmt::print("flower: rose pigment per cell {:.3e} kg/m^2 on petals, {:.3e} on the wash ({:.0f}%); {:.2f}% of all pigment on dry paper\n",
             petal_rose, wash_rose, 100 * wash_rose / petal_rose, 100 * on_dry / all_pigment);
  CHECK(wash_rose > 0.1 * petal_rose);
  CHECK(on_dry < 0.05 * all_pigment);

  // Flat: almost everything soaked in; what stands is a small fraction of a spacing and of the canvas's paint.
  CHECK(paper.fluid_left * 20 < paper.fluid0);
  CHECK(paper.max_height < 0.5 * s);
  CHECK(canvas.max_height > 1.5 * s);
  CHECK(canvas.max_height > 5 * paper.max_height);
}
