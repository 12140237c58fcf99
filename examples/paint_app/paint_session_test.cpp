// The paint session without a window: a stroke lays pigment along its path, undo restores the state bitwise,
// clear empties the canvas, and switching paint keeps what was painted.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "paint_session.hpp"

using namespace paint_app;

namespace {
session_settings small_canvas() {
  session_settings s;
  s.canvas_width = 0.06;
  s.canvas_height = 0.04;
  s.brush_radius = 3e-3;
  return s;
}

// A horizontal stroke across the middle of the canvas: frames 0..29 move from u = 0.2 to 0.8 at v = 0.5.
void stroke(paint_session& p, double v = 0.5) {
  p.press_paint(0.2, v);
  for (int f = 0; f < 30; ++f) {
    p.move(0.2 + 0.6 * (f + 1) / 30.0, v);
    (void)p.step(1.0 / 60);
  }
  p.release();
}

bool is_paper(const paintsph::rgba8& c, const paintsph::rgba8& paper) {
  return std::abs(c.r - paper.r) <= 2 && std::abs(c.g - paper.g) <= 2 && std::abs(c.b - paper.b) <= 2;
}

// Share of the image pixels in column range [u0, u1] of row v that are not paper.
double painted_share(paint_session& p, double u0, double u1, double v) {
  const auto& img = p.render();
  const auto paper = p.paper_colour();
  const auto y = static_cast<std::size_t>(v * static_cast<double>(img.height()));
  std::size_t n = 0, painted = 0;
  for (auto x = static_cast<std::size_t>(u0 * static_cast<double>(img.width()));
       x < static_cast<std::size_t>(u1 * static_cast<double>(img.width())); ++x, ++n)
    painted += is_paper(img.at(x, y), paper) ? 0 : 1;
  return n > 0 ? static_cast<double>(painted) / static_cast<double>(n) : 0.0;
}
}  // namespace

TEST_CASE("an ink stroke lays its pigment along the path and nowhere else") {
  paint_session p(small_canvas());
  p.set_pigment(0);  // ultramarine
  stroke(p);
  for (int f = 0; f < 20; ++f) (void)p.step(1.0 / 60);
  CHECK(p.particle_count() > 100);
  const auto totals = p.pigment_totals();
  CHECK(totals[0] > 0);
  CHECK(totals[1] == 0);
  const double along = painted_share(p, 0.3, 0.7, 0.5);
  const double away = painted_share(p, 0.05, 0.95, 0.08);
  INFO("painted share along the stroke " << along << ", far from it " << away);
  CHECK(along > 0.95);
  CHECK(away == 0);
  // Ultramarine is blue: blue above red where the stroke is.
  const auto& img = p.render();
  const auto c = img.at(img.width() / 2, img.height() / 2);
  CHECK(c.b > c.r + 20);
}

TEST_CASE("undo restores the state before the stroke bitwise") {
  paint_session p(small_canvas());
  stroke(p, 0.3);
  for (int f = 0; f < 5; ++f) (void)p.step(1.0 / 60);
  const std::uint64_t before = p.state_hash();
  const std::size_t n_before = p.particle_count();
  p.set_pigment(1);
  stroke(p, 0.7);
  CHECK(p.state_hash() != before);
  CHECK(p.undo_levels() == 2);
  REQUIRE(p.undo());
  CHECK(p.state_hash() == before);
  CHECK(p.particle_count() == n_before);
  CHECK(p.pigment_totals()[1] == 0);
  // Across a change of paint: switching dries the ink into the layer below (the splat of the liquid onto the
  // image grid keeps its pigment to within its discretisation, 0.1% here); undoing the watercolor stroke
  // leaves the watercolor simulation empty over that layer, as it was before the stroke.
  const auto ink_totals = p.pigment_totals();
  p.set_paint(paint_kind::watercolor);
  const std::uint64_t switched = p.state_hash();
  stroke(p, 0.7);
  REQUIRE(p.undo());
  CHECK(p.paint() == paint_kind::watercolor);
  CHECK(p.state_hash() == switched);
  CHECK(p.particle_count() == 0);
  CHECK(p.pigment_totals()[0] == Approx(ink_totals[0]).epsilon(1e-2));
  // The first stroke's checkpoint: the ink simulation, empty.
  REQUIRE(p.undo());
  CHECK(p.paint() == paint_kind::ink);
  CHECK(p.particle_count() == 0);
  CHECK(p.pigment_totals()[0] == 0);
  CHECK(!p.undo());
}

TEST_CASE("clear empties the canvas and the undo history") {
  paint_session p(small_canvas());
  stroke(p);
  p.set_paint(paint_kind::acrylic);
  stroke(p, 0.2);
  p.clear();
  CHECK(p.particle_count() == 0);
  CHECK(p.undo_levels() == 0);
  for (const double t : p.pigment_totals()) CHECK(t == 0);
  CHECK(painted_share(p, 0, 1, 0.5) == 0);
  CHECK(p.paint() == paint_kind::acrylic);
}

TEST_CASE("a watercolor stroke soaks into the paper and keeps its pigment there") {
  paint_session p(small_canvas());
  p.set_paint(paint_kind::watercolor);
  p.set_pigment(2);
  stroke(p);
  const double laid = p.pigment_totals()[2];
  REQUIRE(laid > 0);
  std::size_t lost = 0;
  for (int f = 0; f < 120; ++f) lost += p.step(1.0 / 60).step.removed_outside;
  CHECK(lost <= 4);  // a splash off the canvas may take a particle or two
  INFO("particles left standing after 2.5 s: " << p.particle_count());
  CHECK(std::abs(p.pigment_totals()[2] - laid) <= 0.02 * laid);
  CHECK(painted_share(p, 0.3, 0.7, 0.5) > 0.95);
  // Switching paint dries it into the layer below.
  p.set_paint(paint_kind::ink);
  CHECK(std::abs(p.pigment_totals()[2] - laid) <= 0.02 * laid);
  CHECK(painted_share(p, 0.3, 0.7, 0.5) > 0.95);
}

TEST_CASE("bad settings and pigments are refused with the field's name") {
  session_settings s;
  s.spacing = 1;
  CHECK_THROWS_WITH(paint_session(s), Catch::Contains("session.spacing"));
  paint_session p(small_canvas());
  CHECK_THROWS_WITH(p.set_pigment(9), Catch::Contains("pigment"));
}
