// Granulation (dense pigment settles into the valleys of the paper's grain), lifting (water on a dried stain takes
// some of its pigment back) and glazing (a dried layer under a new wash) of absorption::lucas_washburn, on a hand-made step context: a 16 x
// 16 layer of liquid particles at rest on a 16 x 16 sheet of paper particles, one particle over each paper-map cell.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <tbb/global_control.h>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <paintsph/absorption/granulation.hpp>
#include <paintsph/absorption/lucas_washburn.hpp>
#include <paintsph/core/state_hash.hpp>
#include <paintsph/render/kubelka_munk.hpp>
#include <paintsph/testing/policy_harness.hpp>
#include "absorption/drop_scene.hpp"

namespace ps = paintsph;
namespace ab = paintsph::absorption;
using ps::real;
using ps::vec3;

namespace {

constexpr real wc_s = real(1e-3);  // spacing and map cell, m
constexpr int wc_n = 16;           // particles per side

// Liquid (absorbable_fraction 0: it neither soaks in nor leaves, only deposits and lifts) carrying two pigments, over
// paper particles at (x, z) = ((i + 1/2) s, (j + 1/2) s): the map cells are centred on the particles and on the
// cells of a height texture of cell s.
struct wash_scene : ps::testing::policy_harness<> {
  explicit wash_scene(const ps::paper_material& paper, real c0 = real(0.01), real c1 = real(0.01)) : policy_harness(wc_s, 2) {
    ps::fluid_material water;
    water.absorbable_fraction = 0;
    add_material(water);
    add_paper(paper);
    for (int z = 0; z < wc_n; ++z)
      for (int x = 0; x < wc_n; ++x) {
        const real px = (real(x) + real(0.5)) * wc_s, pz = (real(z) + real(0.5)) * wc_s;
        add_boundary(vec3(px, -real(0.5) * wc_s, pz), ps::boundary_kind::paper, 0);
        const std::size_t i = add_fluid(vec3(px, real(0.5) * wc_s, pz), 0);
        fluid.concentration(i)[0] = c0;
        fluid.concentration(i)[1] = c1;
      }
    refresh();
    for (real& m : fluid.masses()) m = 1000 * wc_s * wc_s * wc_s;  // V^(1/3) = s: the footprints tile the sheet
  }
  void run(ab::lucas_washburn& policy, int steps, real dt) {
    auto ctx = context(dt);
    for (int k = 0; k < steps; ++k) policy.apply(ctx);
  }
  double record(std::size_t k) const {
    double sum = 0;
    for (std::size_t q = 0; q < boundary.size(); ++q) sum += boundary.deposited[q * boundary.pigment_count + k];
    return sum;
  }
};

// Paper with stripes of valleys and peaks along x: height -a on texture columns 0, 1 and +a on 2, 3 (period 4 s).
ps::paper_material striped_paper(real a) {
  ps::paper_material p;
  p.capillary_radius = real(1e-6);
  p.height = {-a, -a, a, a};
  p.height_columns = 4;
  p.height_cell = wc_s;
  return p;
}

// Mean areal pigment k over the interior cells (3 cells off the border) whose height is below / above 0.
struct valley_peak {
  double valley = 0, peak = 0;
  double ratio() const { return valley / peak; }
};
valley_peak split(const ab::paper_map& map, const ps::paper_material& paper, std::size_t k) {
  double sv = 0, sp = 0;
  int nv = 0, np = 0;
  for (int iv = 3; iv < map.rows() - 3; ++iv)
    for (int iu = 3; iu < map.columns() - 3; ++iu) {
      const real x = map.origin().x() + (real(iu) + real(0.5)) * map.cell_size();
      const real z = map.origin().y() + (real(iv) + real(0.5)) * map.cell_size();
      const double h = static_cast<double>(paper.height_at(x, z));
      const double sigma = map.cell_pigment(map.index(iu, iv), k);
      if (h < 0) {
        sv += sigma;
        ++nv;
      } else if (h > 0) {
        sp += sigma;
        ++np;
      }
    }
  return {sv / nv, sp / np};
}

}  // namespace

TEST_CASE("granulation puts a dense pigment into the paper's valleys and conserves it", "[absorption][granulation]") {
  const real a = real(2e-5);  // 40 um from valley to peak, a cold-press grain
  const ps::paper_material paper = striped_paper(a);
  wash_scene sc(paper);
  const double initial0 = sc.pigment_total(0), initial1 = sc.pigment_total(1);
  ab::lucas_washburn policy;
  policy.settings.deposition_rate = 100;                       // 1/s: 99% settles in 50 ms
  policy.settings.pigment_density = {real(2650), real(1000)};  // a dense earth pigment; a pigment as light as water
  sc.attach(policy);
  sc.run(policy, 50, real(1e-3));
  const auto& map = policy.map();
  REQUIRE(map.columns() == wc_n);
  const valley_peak dense = split(map, paper, 0), light = split(map, paper, 1);
  const double err0 = std::abs(map.total_pigment(0) + sc.pigment_total(0) - initial0) / initial0;
  const double err1 = std::abs(map.total_pigment(1) + sc.pigment_total(1) - initial1) / initial1;
  const double rec0 = std::abs(sc.record(0) + sc.pigment_total(0) - initial0) / initial0;
  fmt::print(
      "granulation (stripes +-{:.0f} um, h_s {:.0f} um, g = {:.2f}): valley/peak dense {:.3f}, light {:.6f}; settled {:.4f}; "
      "conservation errors {:.1e} {:.1e} (record {:.1e})\n",
      static_cast<double>(a) * 1e6, static_cast<double>(policy.settings.granulation_height) * 1e6, ab::granulation_exponent(1, 2650, 1000),
      dense.ratio(), light.ratio(), map.total_pigment(0) / initial0, err0, err1, rec0);
  CHECK(dense.ratio() > 1.3);
  CHECK(std::abs(light.ratio() - 1) < 0.02);
  CHECK(map.total_pigment(0) / initial0 > 0.99);
  CHECK(err0 < 1e-6);
  CHECK(err1 < 1e-6);
  CHECK(rec0 < 1e-6);

  // Stronger granulation, stronger contrast; the light pigment's deposit does not depend on it.
  wash_scene strong(paper);
  ab::lucas_washburn p2;
  p2.settings = policy.settings;
  p2.settings.granulation = 3;
  strong.run(p2, 50, real(1e-3));
  const double strong_ratio = split(p2.map(), paper, 0).ratio();
  fmt::print("granulation strength 3: valley/peak dense {:.3f}\n", strong_ratio);
  CHECK(strong_ratio > dense.ratio() * 1.2);
  for (std::size_t c = 0; c < map.cell_count(); ++c) CHECK(p2.map().cell_pigment(c, 1) == map.cell_pigment(c, 1));

  // A tent of one cell is the 2 x 2 cloud-in-cell: a particle over a cell centre has all its weight there and no other
  // cell to tilt towards, so the grain barely shows (the reason for the default reach of 2 cells).
  wash_scene narrow(paper);
  ab::lucas_washburn p3;
  p3.settings = policy.settings;
  p3.settings.granulation_reach = 1;
  narrow.run(p3, 50, real(1e-3));
  const double narrow_ratio = split(p3.map(), paper, 0).ratio();
  fmt::print("granulation reach 1 cell: valley/peak dense {:.3f}\n", narrow_ratio);
  CHECK(narrow_ratio < 1.05);
}

TEST_CASE("granulation follows a cold-press grain", "[absorption][granulation]") {
  ps::paper_material paper;
  paper.capillary_radius = real(1e-6);
  ab::cold_press_height(paper, 16, wc_s, real(3e-5), 7);
  REQUIRE(paper.height.size() == 256);
  paper.validate("paper");
  double mean = 0, largest = 0;
  for (const real h : paper.height) {
    mean += static_cast<double>(h);
    largest = std::max(largest, std::abs(static_cast<double>(h)));
  }
  CHECK(std::abs(mean / 256) < 1e-12);
  CHECK(largest == Approx(3e-5).epsilon(1e-6));  // (stored in the library scalar)
  ps::paper_material again, other;
  ab::cold_press_height(again, 16, wc_s, real(3e-5), 7);
  ab::cold_press_height(other, 16, wc_s, real(3e-5), 8);
  CHECK(again.height == paper.height);
  CHECK(other.height != paper.height);
  CHECK_THROWS_AS(ab::cold_press_height(other, 1, wc_s, real(3e-5), 7), ps::config_error);
  CHECK_THROWS_AS(ab::cold_press_height(other, 16, wc_s, real(2e-3), 7), ps::config_error);

  wash_scene sc(paper);
  ab::lucas_washburn policy;
  policy.settings.deposition_rate = 100;
  policy.settings.pigment_density = {real(2650), real(1000)};
  sc.run(policy, 50, real(1e-3));
  const valley_peak dense = split(policy.map(), paper, 0), light = split(policy.map(), paper, 1);
  fmt::print("granulation on a cold-press grain (+-30 um): below/above the mean surface dense {:.3f}, light {:.6f}\n", dense.ratio(),
             light.ratio());
  CHECK(dense.ratio() > 1.1);
  CHECK(std::abs(light.ratio() - 1) < 0.02);
}

TEST_CASE("granulation off leaves the paper map bitwise as before", "[absorption][granulation]") {
  ps::paper_material flat;
  flat.capillary_radius = real(1e-6);
  const auto map_of = [](const ps::paper_material& paper, const ab::lucas_washburn::settings_type& settings) {
    wash_scene sc(paper, real(0.01), real(0.003));
    // Jostle the particles off the cell centres, so that the cloud-in-cell weights are not trivial.
    for (std::size_t i = 0; i < sc.fluid.size(); ++i)
      sc.fluid.positions()[i] += vec3(real(0.31) * wc_s * std::sin(real(i)), 0, real(0.27) * wc_s * std::cos(real(3 * i)));
    sc.refresh();
    ab::lucas_washburn policy;
    policy.settings = settings;
    sc.run(policy, 20, real(1e-3));
    std::vector<double> out;
    for (std::size_t c = 0; c < policy.map().cell_count(); ++c)
      for (std::size_t k = 0; k < 2; ++k) out.push_back(policy.map().cell_pigment(c, k));
    return out;
  };
  const ab::lucas_washburn::settings_type base;
  const std::vector<double> today = map_of(flat, base);
  ab::lucas_washburn::settings_type zero_strength = base, light = base, dense = base;
  zero_strength.pigment_density = {real(5000), real(5000)};
  zero_strength.granulation = 0;
  light.pigment_density = {real(1000), real(900)};  // no denser than water
  dense.pigment_density = {real(5000)};
  const ps::paper_material grained = striped_paper(real(2e-5));
  CHECK(map_of(grained, base) == today);  // a height texture alone changes nothing
  CHECK(map_of(grained, zero_strength) == today);
  CHECK(map_of(grained, light) == today);
  CHECK(map_of(flat, dense) != today);  // on a flat sheet the granulation tent still spreads a dense pigment
  CHECK(map_of(grained, dense) != today);
}

TEST_CASE("lifting takes pigment of a dried stain back into clean water", "[absorption][lifting]") {
  ps::paper_material paper;
  paper.capillary_radius = real(1e-6);
  const real dt = real(1e-4);
  // Lifts for `t` s at rate `rate` from the stain left by one wash; returns pigment 0 in the water / the stain.
  const auto lift = [&](real rate, double t, bool print) {
    wash_scene sc(paper, real(0.01), real(0.002));
    ab::lucas_washburn policy;
    policy.settings.deposition_rate = real(1e4);  // the wash settles completely: a stain
    sc.run(policy, 10, real(1e-3));
    for (std::size_t i = 0; i < sc.fluid.size(); ++i)  // the stain dries; clean water is placed on it
      for (real& c : sc.fluid.concentration(i)) c = 0;
    const double map0 = policy.map().total_pigment(0), map1 = policy.map().total_pigment(1), rec0 = sc.record(0), rec1 = sc.record(1);
    const std::vector<real> before(policy.map().pigment().begin(), policy.map().pigment().end());
    policy.settings.deposition_rate = 1;  // 1/s, the default
    policy.settings.lift_rate = rate;
    sc.run(policy, static_cast<int>(std::lround(t / static_cast<double>(dt))), dt);
    const double water0 = sc.pigment_total(0), water1 = sc.pigment_total(1);
    const double err_map = std::max(std::abs(map0 - policy.map().total_pigment(0) - water0) / map0,
                                    std::abs(map1 - policy.map().total_pigment(1) - water1) / map1);
    const double err_record = std::max(std::abs(rec0 - sc.record(0) - water0) / rec0, std::abs(rec1 - sc.record(1) - water1) / rec1);
    // Two well-mixed stores, stain sigma and water mu: sigma' = -L sigma + D mu, mu' = L sigma - D mu.
    const double l = static_cast<double>(rate), d = 1;
    const double expected = l / (l + d) * (1 - std::exp(-(l + d) * t));
    if (print)
      fmt::print(
          "lifting at {} 1/s for {} s: water holds {:.5f} of the stain (two-store model {:.5f}); conservation errors map {:.1e}, "
          "record {:.1e}; lifted statistic {:.3e} kg\n",
          rate, t, water0 / map0, expected, err_map, err_record, policy.statistics().lifted_pigment);
    CHECK(err_map < 1e-6);
    CHECK(err_record < 1e-6);
    if (rate > 0) CHECK(water0 / map0 == Approx(expected).epsilon(0.01));
    if (rate == 0) {
      CHECK(water0 == 0);
      CHECK(std::vector<real>(policy.map().pigment().begin(), policy.map().pigment().end()) == before);
      CHECK(policy.statistics().lifted_pigment == 0);
    }
    for (std::size_t q = 0; q < sc.boundary.deposited.size(); ++q) CHECK(sc.boundary.deposited[q] >= 0);
    return water0 / map0;
  };
  const double slow = lift(real(0.5), 0.2, true), fast = lift(real(2), 0.2, true);
  CHECK(slow > 0.05);
  CHECK(fast > 1.5 * slow);
  CHECK(lift(0, 0.2, true) == 0);
}

TEST_CASE("granulation and lifting settings and the height texture are validated", "[absorption][granulation][lifting]") {
  const auto rejects = [](auto change, const char* field) {
    ab::lucas_washburn::settings_type s;
    change(s);
    try {
      s.validate();
      FAIL("accepted a bad " << field);
    } catch (const ps::config_error& e) {
      CHECK_THAT(e.what(), Catch::Contains(field));
    }
  };
  rejects([](auto& s) { s.pigment_density = {real(2000), real(-1)}; }, "absorption.pigment_density[1]");
  rejects([](auto& s) { s.granulation = real(101); }, "absorption.granulation");
  rejects([](auto& s) { s.granulation_height = 0; }, "absorption.granulation_height");
  rejects([](auto& s) { s.granulation_reach = 0; }, "absorption.granulation_reach");
  rejects([](auto& s) { s.lift_rate = real(-1); }, "absorption.lift_rate");
  rejects([](auto& s) { s.lift_rate = real(NAN); }, "absorption.lift_rate");
  ab::lucas_washburn::settings_type ok;
  ok.pigment_density = {real(2650)};
  ok.lift_rate = real(0.5);
  CHECK_NOTHROW(ok.validate());

  ps::paper_material p;
  p.height = {real(1e-5), real(-2e-5), real(0), real(3e-5)};
  p.height_columns = 2;
  p.height_cell = real(1e-3);
  CHECK_NOTHROW(p.validate("paper[0]"));
  CHECK(p.height_at(real(0.0005), real(0.0005)) == real(1e-5));
  CHECK(p.height_at(real(0.0015), real(0.0015)) == real(3e-5));
  CHECK(p.height_at(real(-0.0005), real(0.0005)) == real(-2e-5));  // tiled: x = -0.5 mm is column 1
  CHECK(ps::paper_material{}.height_at(1, 2) == 0);                // no texture: flat
  const auto paper_rejects = [&](auto change, const char* field) {
    ps::paper_material q = p;
    change(q);
    CHECK_THROWS_WITH(q.validate("paper[0]"), Catch::Contains(field));
  };
  paper_rejects([](auto& q) { q.height[1] = real(2e-3); }, "paper[0].height[1]");
  paper_rejects([](auto& q) { q.height_columns = 3; }, "paper[0].height");
  paper_rejects([](auto& q) { q.height_columns = 0; }, "paper[0].height_columns");
  paper_rejects([](auto& q) { q.height_cell = 0; }, "paper[0].height_cell");
}

// A drop (912 particles, 2 pigments) on cold-press paper in a basic_simulation, granulation and lifting on: pigment is
// conserved, the dense pigment ends in the valleys more than the light one, and 1 and 2 threads agree bitwise.
TEST_CASE("granulation and lifting in a simulation conserve pigment and do not depend on the thread count",
          "[absorption][granulation][lifting]") {
  ps::paper_material paper = drop_scene::absorbent_paper();
  ab::cold_press_height(paper, 16, real(1e-3), real(3e-5), 11);
  ab::lucas_washburn::settings_type a;
  a.pigment_density = {real(2650), real(1000)};
  a.lift_rate = real(0.5);
  struct outcome {
    std::vector<double> state;
    double worst_map = 0, worst_record = 0, lifted = 0, dense = 0, light = 0;
    std::size_t absorbed = 0;
  };
  const auto once = [&](std::size_t threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    ps::fluid_material paint = drop_scene::watercolor();
    paint.absorbable_fraction = real(0.8);
    auto sim = drop_scene::build(paper, paint, real(0.006), real(0.009), a);
    const double pig0[2] = {drop_scene::fluid_pigment(sim, 0), drop_scene::fluid_pigment(sim, 1)};
    outcome o;
    for (int frame = 0; frame < 10; ++frame) {
      REQUIRE_FALSE(sim.advance(real(0.01)).non_finite_state);
      for (std::size_t k = 0; k < 2; ++k) {
        const double fluid = drop_scene::fluid_pigment(sim, k);
        o.worst_map = std::max(o.worst_map, std::abs(fluid + sim.absorption_policy().map().total_pigment(k) - pig0[k]) / pig0[k]);
        o.worst_record = std::max(o.worst_record, std::abs(fluid + drop_scene::boundary_pigment(sim, k) - pig0[k]) / pig0[k]);
      }
    }
    const auto& map = sim.absorption_policy().map();
    // Valley/peak of each pigment over the cells holding more than 5% of its peak (the stain).
    for (std::size_t k = 0; k < 2; ++k) {
      double peak = 0;
      for (std::size_t c = 0; c < map.cell_count(); ++c) peak = std::max(peak, map.cell_pigment(c, k));
      double sv = 0, sp = 0;
      int nv = 0, np = 0;
      for (int iv = 0; iv < map.rows(); ++iv)
        for (int iu = 0; iu < map.columns(); ++iu) {
          const std::size_t c = map.index(iu, iv);
          if (!(map.cell_pigment(c, k) > 0.05 * peak)) continue;
          const real x = map.origin().x() + (real(iu) + real(0.5)) * map.cell_size();
          const real z = map.origin().y() + (real(iv) + real(0.5)) * map.cell_size();
          (paper.height_at(x, z) < 0 ? sv : sp) += map.cell_pigment(c, k);
          ++(paper.height_at(x, z) < 0 ? nv : np);
        }
      (k == 0 ? o.dense : o.light) = (sv / nv) / (sp / np);
    }
    o.state.assign(map.pigment().begin(), map.pigment().end());
    o.state.insert(o.state.end(), sim.boundary().deposited.begin(), sim.boundary().deposited.end());
    for (const real c : sim.particles().concentrations()) o.state.push_back(static_cast<double>(c));
    o.lifted = sim.absorption_policy().statistics().lifted_pigment;
    o.absorbed = sim.absorption_policy().statistics().absorbed;
    return o;
  };
  const outcome one = once(1), two = once(2);
  fmt::print(
      "drop on cold-press paper, granulation + lifting, 0.1 s: {} absorbed, lifted {:.3e} kg; valley/peak dense {:.3f}, light {:.3f}; "
      "conservation map {:.1e}, record {:.1e}\n",
      one.absorbed, one.lifted, one.dense, one.light, one.worst_map, one.worst_record);
  CHECK(one.absorbed > 0);
  CHECK(one.lifted > 0);
  CHECK(one.worst_map < 1e-5);
  CHECK(one.worst_record < 1e-5);
  CHECK(one.dense > 1.1 * one.light);
  REQUIRE(one.state.size() == two.state.size());
  CHECK(one.state == two.state);
}

// Glazing: a first wash settles, the paper dries (dry_paper seals the stain as a dried layer), a second wash of another
// pigment lifts nothing from the dried layer and deposits over it; the layers composite with Kubelka-Munk as a glaze,
// which is not the mix of the two pigments. Without the drying, the same second wash lifts the first stain.
TEST_CASE("glazing: a dried layer stays under a new wash and composites as a glaze", "[absorption][glazing]") {
  ps::paper_material paper;
  paper.capillary_radius = real(1e-6);
  const auto paint = [&](bool dry, double& lifted_first) {
    wash_scene sc(paper, real(0.01), real(0));
    ab::lucas_washburn policy;
    policy.settings.deposition_rate = real(1e4);  // the first wash settles completely
    sc.run(policy, 10, real(1e-3));
    const double stain = policy.map().total_pigment(0);
    if (dry) {
      policy.dry_paper();
      REQUIRE(policy.map().dried_layers() == 1);
      CHECK(policy.map().active_pigment(0) == 0);
      CHECK(policy.map().total_pigment(0) == Approx(stain).epsilon(1e-12));
    }
    const std::vector<real> dried(policy.map().dried_layer(0).begin(), policy.map().dried_layer(0).end());
    for (std::size_t i = 0; i < sc.fluid.size(); ++i) {  // the second wash: pigment 1 only
      sc.fluid.concentration(i)[0] = 0;
      sc.fluid.concentration(i)[1] = real(0.01);
    }
    const double second = sc.pigment_total(1);
    policy.settings.deposition_rate = 1;
    policy.settings.lift_rate = 2;
    sc.run(policy, 2000, real(1e-4));
    lifted_first = sc.pigment_total(0) / stain;
    CHECK(std::abs(sc.pigment_total(0) + policy.map().total_pigment(0) - stain) / stain < 1e-6);
    CHECK(std::abs(sc.pigment_total(1) + policy.map().total_pigment(1) - second) / second < 1e-6);
    if (dry) {
      CHECK(std::vector<real>(policy.map().dried_layer(0).begin(), policy.map().dried_layer(0).end()) == dried);
      CHECK(policy.map().active_pigment(1) > 0.1 * second);
    }
    return std::vector<real>(policy.map().pigment().begin(), policy.map().pigment().end());
  };
  double lifted_dry = 0, lifted_wet = 0;
  paint(false, lifted_wet);
  const std::vector<real> top = paint(true, lifted_dry);
  fmt::print("glazing: the second wash lifted {:.4f} of the first stain after the paper dried, {:.4f} without drying\n", lifted_dry,
             lifted_wet);
  CHECK(lifted_dry == 0);
  CHECK(lifted_wet > 0.1);

  // The two layers of one cell as Kubelka-Munk sees them: ultramarine glazed over cadmium yellow, its reverse, and the mix.
  ps::render::km_settings km;
  km.pigments = {ps::render::pigments::cadmium_yellow(), ps::render::pigments::ultramarine()};
  km.thickness_scale = real(1e3);  // 1 g/m^2 of pigment: a unit layer
  const std::vector<real> yellow = {real(1e-3), 0}, blue = {0, real(1e-3)}, both = {real(1e-3), real(1e-3)};
  const auto colour = [&](std::vector<std::span<const real>> layers) {
    ps::render::km_input in;
    in.width = in.height = 1;
    in.layers = std::move(layers);
    return ps::render::kubelka_munk_reflectance(in, km);
  };
  const std::vector<real> glaze = colour({blue, yellow}), reverse = colour({yellow, blue}), mix = colour({both});
  double d_mix = 0, d_order = 0;
  for (std::size_t ch = 0; ch < 3; ++ch) {
    d_mix = std::max(d_mix, static_cast<double>(std::abs(glaze[ch] - mix[ch])));
    d_order = std::max(d_order, static_cast<double>(std::abs(glaze[ch] - reverse[ch])));
  }
  fmt::print("blue over yellow ({:.3f} {:.3f} {:.3f}), yellow over blue ({:.3f} {:.3f} {:.3f}), mixed ({:.3f} {:.3f} {:.3f})\n", glaze[0],
             glaze[1], glaze[2], reverse[0], reverse[1], reverse[2], mix[0], mix[1], mix[2]);
  CHECK(d_mix > 0.01);
  CHECK(d_order > 0.01);
  CHECK(top.size() == 2 * wc_n * wc_n);  // the active layer feeds km_input as it is (pixel-major, K per cell)
}

TEST_CASE("the paper map seals at most max_dried_layers and keeps what it has when refused", "[absorption][glazing]") {
  ab::paper_map map(ab::paper_map_spec::covering(vec3(0, 0, 0), vec3(real(0.004), 0, real(0.004)), real(1e-3), 0), 2);
  for (std::size_t i = 0; i < ab::paper_map::max_dried_layers; ++i) {
    map.deposit_pigment(real(0.002), real(0.002), i % 2, 1e-6 * static_cast<double>(i + 1));
    map.seal_layer();
  }
  CHECK(map.dried_layers() == ab::paper_map::max_dried_layers);
  CHECK(map.dried_pigment(0, map.cell_of(real(0.0021), real(0.0021)), 1) > 0);  // the last sealed (i = 15, pigment 1) is on top
  map.deposit_pigment(real(0.002), real(0.002), 0, 1e-6);
  const double before0 = map.total_pigment(0), before1 = map.total_pigment(1), active = map.active_pigment(0);
  CHECK(before0 == Approx(1e-6 * (1 + 3 + 5 + 7 + 9 + 11 + 13 + 15 + 1)).epsilon(1e-6));  // (float cell area)
  try {
    map.seal_layer();
    FAIL("sealed a 17th layer");
  } catch (const ps::config_error& e) {
    CHECK(std::string(e.what()).find("paper_map.dried_layers") != std::string::npos);
  }
  CHECK(map.dried_layers() == ab::paper_map::max_dried_layers);
  CHECK(map.total_pigment(0) == before0);
  CHECK(map.total_pigment(1) == before1);
  CHECK(map.active_pigment(0) == active);
  map.clear();
  CHECK(map.dried_layers() == 0);
  CHECK(map.dried_layer(0).empty());
}

// dry_paper in a simulation: the wetness goes into the evaporated volume (liquid conserved), and a checkpoint carries
// the dried layer (restored state hashes equal).
TEST_CASE("dry_paper conserves the liquid and the checkpoint keeps the dried layer", "[absorption][glazing]") {
  const auto make = [] {
    ps::fluid_material paint = drop_scene::watercolor();
    return drop_scene::build(drop_scene::absorbent_paper(), paint, real(0.004), real(0.006));
  };
  auto sim = make();
  const double v0 = drop_scene::fluid_volume(sim);
  for (int frame = 0; frame < 5; ++frame) REQUIRE_FALSE(sim.advance(real(0.01)).non_finite_state);
  const auto& map = sim.absorption_policy().map();
  const double wet = map.total_wetness_volume(), pigment = map.total_pigment(0);
  REQUIRE(wet > 0);
  sim.absorption_policy().dry_paper();
  const auto& st = sim.absorption_policy().statistics();
  const double err =
      std::abs(drop_scene::fluid_volume(sim) + map.total_wetness_volume() + map.total_residue_volume() + st.evaporated_volume - v0) / v0;
  fmt::print("dry_paper after 0.05 s: {:.3e} m^3 of the sheet's liquid into the air; liquid rel. error {:.1e}\n", wet, err);
  CHECK(map.total_wetness_volume() == 0);
  CHECK(st.evaporated_volume == Approx(wet).epsilon(1e-12));
  CHECK(err < 1e-5);
  CHECK(map.dried_layers() == 1);
  CHECK(map.total_pigment(0) == Approx(pigment).epsilon(1e-12));
  std::vector<std::byte> saved;
  sim.save_state(saved);
  auto copy = make();
  copy.restore_state(std::span<const std::byte>(saved));
  CHECK(copy.absorption_policy().map().dried_layers() == 1);
  CHECK(ps::state_hash(copy) == ps::state_hash(sim));
  for (int frame = 0; frame < 3; ++frame) {
    REQUIRE_FALSE(sim.advance(real(0.01)).non_finite_state);
    REQUIRE_FALSE(copy.advance(real(0.01)).non_finite_state);
  }
  CHECK(ps::state_hash(copy) == ps::state_hash(sim));
}
