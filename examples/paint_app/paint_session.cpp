// paint_session: the three paints' simulations, the brush, the drag, undo and the Kubelka-Munk render.
#include "paint_session.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <numbers>
#include <string>
#include <utility>
#include <variant>

#include <fmt/format.h>

#include <paintsph/output.hpp>
#include "scenes/painting.hpp"
#include "scenes/scenes.hpp"

namespace paint_app {

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

using ink_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses>;
using watercolor_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian,
                                         ps::elasticity::none, ps::diffusion::fick, ps::absorption::lucas_washburn>;
using acrylic_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::implicit, ps::elasticity::von_mises>;

using ink_sim = ps::basic_simulation<ink_policies>;
using watercolor_sim = ps::basic_simulation<watercolor_policies>;
using acrylic_sim = ps::basic_simulation<acrylic_policies>;
using any_sim = std::variant<ink_sim, watercolor_sim, acrylic_sim>;

constexpr std::array<std::string_view, 4> pigment_list{"ultramarine", "alizarin crimson", "cadmium yellow", "ivory black"};
constexpr std::array<std::string_view, paint_kind_count> paint_list{"ink", "watercolor", "acrylic"};
constexpr std::size_t pigment_count = pigment_list.size();

// The canvas plate: three particle layers below y = 0 over [0, W] x [0, H].
ps::shape plate(const session_settings& st) {
  const real s = static_cast<real>(st.spacing);
  return ps::shapes::box(vec3(0, -3 * s, 0), vec3(static_cast<real>(st.canvas_width), 0, static_cast<real>(st.canvas_height)));
}

ps::simulation_settings scene_settings(const session_settings& st) {
  const real s = static_cast<real>(st.spacing);
  ps::simulation_settings out;
  out.spacing = s;
  out.gravity = vec3(0, real(-9.81), 0);
  out.domain = ps::aabb{vec3(-4 * s, -8 * s, -4 * s),
                        vec3(static_cast<real>(st.canvas_width) + 4 * s, real(0.03), static_cast<real>(st.canvas_height) + 4 * s)};
  out.remove_outside = true;  // paint pushed off the canvas edge is gone
  out.max_particles = st.max_particles + 4'000'000;
  return out;
}

// One material per pigment, with no particles yet: the brush brings them in (simulation_builder::add_material).
template <class P>
ps::basic_simulation<P> finish(ps::simulation_builder<P>& b, const session_settings& st, ps::fluid_material m) {
  const std::string base = m.name;
  for (std::size_t k = 0; k < pigment_count; ++k) {
    m.name = fmt::format("{} {}", base, pigment_list[k]);
    m.concentrations.assign(pigment_count, real(0));
    m.concentrations[k] = static_cast<real>(st.concentration);
    b.add_material(m);
  }
  return b.pigments(pigment_count).build();
}

any_sim make_sim(paint_kind k, const session_settings& st) {
  ps::simulation_settings ss = scene_settings(st);
  switch (k) {
    case paint_kind::ink: {
      // The seed program's ink (examples/ink_painting): Clavet relaxation and impulses, a draggy canvas.
      // Three fixed sub-steps per 1/60 s frame: Clavet's relaxation is position based and holds a 20k-particle block
      // together there (at 1/120 s a third of it flew off the canvas within a second), where the adaptive limits
      // took 15 sub-steps per frame.
      ss.fixed_dt = real(1) / 180;
      ps::simulation_builder<ink_policies> b;
      b.settings(ss)
          .add_wall(plate(st))
          .pressure({.stiffness = 10, .near_stiffness = 5})
          .viscosity({.sigma = 50, .beta = real(0.5), .wall_drag = 60});
      ps::fluid_material ink;
      ink.name = "ink";
      return any_sim(std::in_place_index<0>, finish(b, st, ink));
    }
    case paint_kind::watercolor: {
      // Water carrying pigment on absorbent paper (the C API's watercolor preset with r_c = 1e-5 m, as
      // examples/drop_on_paper): a stroke soaks in within about two seconds and leaves its pigment in the paper map;
      // pigments diffuse into each other while wet.
      ps::simulation_builder<watercolor_policies> b;
      ps::paper_material paper;
      paper.name = "watercolor paper";
      paper.capillary_radius = real(1e-5);
      paper.porosity = real(0.5);
      paper.thickness = real(0.02);  // scaled thick, so that the pores hold a few layers of paint
      ps::absorption::lucas_washburn::settings_type a;
      a.map_cell = static_cast<real>(st.pixel);
      // The paper steps once per 1/60 s frame instead of every sub-step (its fronts are exact for any step; a puddle's
      // soak times stay within 5% of Washburn's plus one interval, docs/validation.md "Paper interval"): absorption and
      // removal took 27 of 94 ms per frame, serially.
      a.interval = real(1) / 60;
      // Pigment diffusion too (D = 2e-6 m^2/s: over a frame the pigment spreads 0.3 mm, a fifth of a spacing).
      ps::diffusion::fick::settings_type df;
      df.interval = real(1) / 60;
      b.settings(ss).add_paper(paper, plate(st)).absorption(a).diffusion(df);
      // Sub-steps 2.4 times the library's default gravity limit (0.12 sqrt(h/g) = 2.1 ms) and twice its force limit
      // (0.2 sqrt(h/|a|)), and a local compression of up to 3% accepted (the mean stays under 1%): the paint is a film
      // two particles thick, far from the deep columns the defaults are for. paint_bench's frames ran unflagged at these
      // (300 frames) with 3.3 instead of 4.5 pressure corrections per sub-step; at the library's 1% three of 300 frames
      // reached the iteration cap.
      ps::pressure::pcisph::settings_type pc;
      pc.gravity_dt_factor = real(0.12);
      pc.max_tolerance = real(0.03);
      b.pressure(pc);
      ss.force_factor = real(0.2);
      b.settings(ss);
      ps::fluid_material w;
      w.name = "watercolor";
      w.kinematic_viscosity = real(3e-5);  // 30 x water's (gum arabic): at 1e-6 a thin film ran off the canvas before it soaked in
      w.dynamic_viscosity = real(1e-3);
      w.diffusivity = real(2e-6);
      w.absorbable_fraction = 1;
      return any_sim(std::in_place_index<1>, finish(b, st, w));
    }
    case paint_kind::acrylic: {
      // Thick acrylic: the paper's Pollock binder (Table 1: mu_v = 80 Pa s, mu_e = 1000 Pa) made 40 times less viscous
      // (2 Pa s) and 10 times less elastic (100 Pa): a stroke settles within a second instead of standing still, and
      // the elastic wave limit h / sqrt(mu_e) no longer takes 25 sub-steps per frame (0.7 s per frame at 4k particles).
      ps::simulation_builder<acrylic_policies> b;
      b.settings(ss).add_wall(plate(st));
      ps::fluid_material m = ps::scenes::pollock_binder();
      m.name = "acrylic";
      m.kinematic_viscosity = real(0.002);
      m.elasticity = real(0.1);
      // Sub-steps twice the library's default limits (PCISPH's gravity limit 0.1 sqrt(h/g) and the force limit
      // 0.2 sqrt(h/|a|)): 10 sub-steps per frame instead of 25, no flagged frame.
      ps::pressure::pcisph::settings_type pc;
      pc.gravity_dt_factor = real(0.1);
      b.pressure(pc);
      ss.force_factor = real(0.2);
      b.settings(ss);
      return any_sim(std::in_place_index<2>, finish(b, st, m));
    }
  }
  throw ps::config_error("paint", std::to_string(static_cast<int>(k)), "ink, watercolor or acrylic");
}

ps::render::km_settings km_of(const session_settings& st) {
  ps::render::km_settings km;
  km.pigments = {ps::render::pigments::ultramarine(), ps::render::pigments::alizarin_crimson(), ps::render::pigments::cadmium_yellow(),
                 ps::render::pigments::ivory_black()};
  km.paper = ps::render::rgb{real(0.94), real(0.92), real(0.86)};
  // One particle layer of paint carries rho0 * spacing * concentration kg/m^2 of its pigment.
  const double amount = 1000.0 * st.spacing * st.concentration;
  km.thickness_scale = static_cast<real>(st.km_thickness / amount);
  return km;
}

struct checkpoint {
  paint_kind kind;
  std::vector<std::byte> state;
  std::vector<real> dried;
};

}  // namespace

std::string_view name(paint_kind k) noexcept { return paint_list[static_cast<std::size_t>(k)]; }

std::optional<paint_kind> parse_paint(std::string_view s) noexcept {
  for (std::size_t k = 0; k < paint_list.size(); ++k)
    if (paint_list[k] == s) return static_cast<paint_kind>(k);
  return std::nullopt;
}

std::span<const std::string_view> pigment_names() noexcept { return pigment_list; }

std::optional<std::size_t> parse_pigment(std::string_view s) noexcept {
  for (std::size_t k = 0; k < pigment_list.size(); ++k)
    if (pigment_list[k] == s) return k;
  return std::nullopt;
}

void session_settings::validate() const {
  ps::validate::in_range("session.canvas_width", canvas_width, 0.02, 2.0);
  ps::validate::in_range("session.canvas_height", canvas_height, 0.02, 2.0);
  ps::validate::in_range("session.spacing", spacing, 5e-4, 0.01);
  ps::validate::in_range("session.pixel", pixel, spacing / 4, spacing * 2);
  ps::validate::in_range("session.brush_radius", brush_radius, spacing, 0.05);
  ps::validate::in_range("session.flow_speed", flow_speed, 0.01, 2.0);
  if (!(concentration > 0 && concentration <= 1))
    throw ps::config_error("session.concentration", fmt::format("{}", concentration), "a mass fraction in (0, 1]");
  if (!(km_thickness > 0 && km_thickness <= 100))
    throw ps::config_error("session.km_thickness", fmt::format("{}", km_thickness), "a thickness in (0, 100]");
  ps::validate::in_range("session.undo_depth", undo_depth, std::size_t{1}, std::size_t{100});
  ps::validate::in_range("session.max_particles", max_particles, std::size_t{100}, std::size_t{10'000'000});
}

struct paint_session::impl {
  session_settings st;
  paint_kind kind = paint_kind::ink;
  any_sim sim;
  ps::scenes::painting_view view;
  ps::render::km_settings km;
  std::vector<real> dried;  // pigment per area, kg/m^2, view.grid cells x pigment_count
  std::deque<checkpoint> undo;
  std::size_t pigment = 0;
  double brush = 0;
  // Stroke state.
  enum class tool { none, paint, drag } active = tool::none;
  ps::nozzle brush_nozzle;
  ps::drag_handle handle;
  vec3 cursor = vec3::Zero();
  ps::image picture;
  std::vector<real> layer, blurred;

  explicit impl(const session_settings& s) : st(s), sim(make_sim(paint_kind::ink, s)), km(km_of(s)), brush(s.brush_radius) {
    std::visit([&](const auto& sm) { view = ps::scenes::view_of_paper(sm, static_cast<real>(st.pixel)); }, sim);
    dried.assign(cells() * pigment_count, real(0));
    km.validate();
  }

  [[nodiscard]] std::size_t cells() const { return static_cast<std::size_t>(view.grid.columns) * static_cast<std::size_t>(view.grid.rows); }

  [[nodiscard]] vec3 world(double u, double v, real y) const {
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
    return vec3(static_cast<real>(u * st.canvas_width), y, static_cast<real>(v * st.canvas_height));
  }

  [[nodiscard]] real spacing() const { return static_cast<real>(st.spacing); }

  void push_checkpoint() {
    checkpoint c{kind, {}, dried};
    std::visit([&](const auto& sm) { sm.save_state(c.state); }, sim);
    undo.push_back(std::move(c));
    while (undo.size() > st.undo_depth) undo.pop_front();
  }

  void dry() {
    std::visit(
        [&](const auto& sm) {
          const ps::splat::map2 m = ps::scenes::pigment_map(sm, view);
          const auto v = m.values();
          for (std::size_t q = 0; q < dried.size(); ++q) dried[q] += v[q];
        },
        sim);
  }
};

paint_session::paint_session(const session_settings& s) {
  s.validate();
  impl_ = std::make_unique<impl>(s);
}

paint_session::~paint_session() = default;

const session_settings& paint_session::settings() const noexcept { return impl_->st; }

void paint_session::set_paint(paint_kind k) {
  if (k == impl_->kind) return;
  release();
  impl_->dry();
  impl_->sim = make_sim(k, impl_->st);
  impl_->kind = k;
}

paint_kind paint_session::paint() const noexcept { return impl_->kind; }

void paint_session::set_pigment(std::size_t k) {
  if (k >= pigment_count)
    throw ps::config_error("pigment", std::to_string(k), fmt::format("an index below {} (the palette's size)", pigment_count));
  impl_->pigment = k;
}

std::size_t paint_session::pigment() const noexcept { return impl_->pigment; }

void paint_session::set_brush_radius(double r) noexcept {
  impl_->brush = std::isfinite(r) ? std::clamp(r, impl_->st.spacing, 0.05) : impl_->st.brush_radius;
}

double paint_session::brush_radius() const noexcept { return impl_->brush; }

void paint_session::press_paint(double u, double v) {
  release();
  impl& m = *impl_;
  m.push_checkpoint();
  m.cursor = m.world(u, v, 3 * m.spacing());
  ps::nozzle_settings ns;
  ns.position = m.cursor;
  ns.direction = vec3(0, -1, 0);
  ns.radius = static_cast<real>(m.brush);
  ns.exit_speed = static_cast<real>(m.st.flow_speed);
  ns.rate = static_cast<real>(std::numbers::pi * m.brush * m.brush * m.st.flow_speed);
  ns.material = static_cast<std::uint16_t>(m.pigment);
  ns.inherit_velocity = false;  // the brush lays paint where it is; it does not fling it
  m.brush_nozzle = ps::nozzle(ns);
  m.active = impl::tool::paint;
}

void paint_session::press_drag(double u, double v) {
  release();
  impl& m = *impl_;
  m.push_checkpoint();
  m.cursor = m.world(u, v, m.spacing());
  const real r = static_cast<real>(1.5 * m.brush);
  std::visit([&](auto& sm) { m.handle = ps::grab(sm.particles(), m.cursor, r); }, m.sim);
  m.active = impl::tool::drag;
}

void paint_session::move(double u, double v) noexcept { impl_->cursor = impl_->world(u, v, impl_->cursor.y()); }

void paint_session::release() noexcept {
  impl_->active = impl::tool::none;
  impl_->handle = {};
}

bool paint_session::painting() const noexcept { return impl_->active == impl::tool::paint; }
bool paint_session::dragging() const noexcept { return impl_->active == impl::tool::drag; }

bool paint_session::undo() {
  impl& m = *impl_;
  if (m.undo.empty()) return false;
  release();
  checkpoint c = std::move(m.undo.back());
  m.undo.pop_back();
  // Always into a freshly built simulation: restore_state() into one that has advanced leaves the paper map it
  // built (lucas_washburn builds it on the first sub-step) when the saved state had none yet, and the hash differs.
  m.sim = make_sim(c.kind, m.st);
  m.kind = c.kind;
  std::visit([&](auto& sm) { sm.restore_state(c.state); }, m.sim);
  m.dried = std::move(c.dried);
  return true;
}

std::size_t paint_session::undo_levels() const noexcept { return impl_->undo.size(); }

void paint_session::clear() {
  impl& m = *impl_;
  release();
  m.undo.clear();
  m.sim = make_sim(m.kind, m.st);
  std::fill(m.dried.begin(), m.dried.end(), real(0));
}

frame_report paint_session::step(double frame_dt, const ps::advance_limits& limits) {
  impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  frame_report out;
  const real dt = static_cast<real>(frame_dt);
  std::visit(
      [&](auto& sm) {
        if (m.active == impl::tool::paint && dt > 0) {
          m.brush_nozzle.aim(m.cursor, dt);
          // The brush runs dry at max_particles instead of throwing.
          if (sm.particles().size() + 4 * m.brush_nozzle.disc(m.spacing()).size() < m.st.max_particles)
            out.emitted = m.brush_nozzle.emit(sm, dt);
          else
            m.brush_nozzle.settings.position = m.cursor;
        } else if (m.active == impl::tool::drag && !m.handle.empty()) {
          ps::drag(sm.particles(), m.handle, m.cursor, real(30), dt);
        }
        out.step = sm.advance(frame_dt, limits);
      },
      m.sim);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

const ps::image& paint_session::render(bool particles) {
  impl& m = *impl_;
  std::visit(
      [&](const auto& sm) {
        const ps::splat::map2 live = ps::scenes::pigment_map(sm, m.view);
        const auto v = live.values();
        m.layer.resize(m.dried.size());
        for (std::size_t q = 0; q < m.layer.size(); ++q) m.layer[q] = m.dried[q] + v[q];
        // A [1 2 1] / 4 filter along both axes: particles one spacing (two pixels) apart deposit into the paper map
        // cell by cell, and this removes that lattice's checkerboard while keeping the pigment per stroke.
        const std::size_t w = width(), h = height();
        m.blurred.resize(m.layer.size());
        for (int pass = 0; pass < 2; ++pass) {
          const std::size_t step = pass == 0 ? pigment_count : w * pigment_count, n = pass == 0 ? w : h;
          for (std::size_t q = 0; q < m.layer.size(); ++q) {
            const std::size_t i = pass == 0 ? (q / pigment_count) % w : q / (w * pigment_count);
            const real c = m.layer[q], a = i > 0 ? m.layer[q - step] : c, b = i + 1 < n ? m.layer[q + step] : c;
            m.blurred[q] = real(0.25) * (a + b) + real(0.5) * c;
          }
          std::swap(m.layer, m.blurred);
        }
        ps::render::km_input in;
        in.width = width();
        in.height = height();
        in.layers.push_back(m.layer);
        m.picture = ps::render::kubelka_munk(in, m.km);
        if (particles) {
          const real cell = m.view.grid.cell;
          for (const vec3& x : sm.particles().positions()) {
            const auto iu = static_cast<long>(std::floor((x.x() - m.view.grid.origin.x()) / cell));
            const auto iv = static_cast<long>(std::floor((x.z() - m.view.grid.origin.y()) / cell));
            if (iu < 0 || iv < 0 || iu >= static_cast<long>(width()) || iv >= static_cast<long>(height())) continue;
            m.picture.at(static_cast<std::size_t>(iu), static_cast<std::size_t>(iv)) = ps::rgba8{30, 30, 40, 255};
          }
        }
      },
      m.sim);
  return m.picture;
}

std::size_t paint_session::width() const noexcept { return static_cast<std::size_t>(impl_->view.grid.columns); }
std::size_t paint_session::height() const noexcept { return static_cast<std::size_t>(impl_->view.grid.rows); }

ps::rgba8 paint_session::paper_colour() const {
  const std::vector<real> px{impl_->km.paper[0], impl_->km.paper[1], impl_->km.paper[2]};
  return ps::render::to_image(px, 1, 1, true).at(0, 0);
}

std::size_t paint_session::particle_count() const noexcept {
  return std::visit([](const auto& sm) { return sm.particles().size(); }, impl_->sim);
}

double paint_session::time() const noexcept {
  return std::visit([](const auto& sm) { return static_cast<double>(sm.time()); }, impl_->sim);
}

std::vector<double> paint_session::pigment_totals() const {
  const impl& m = *impl_;
  std::vector<double> out(pigment_count, 0.0);
  const double area = static_cast<double>(m.view.grid.cell) * static_cast<double>(m.view.grid.cell);
  for (std::size_t c = 0; c < m.cells(); ++c)
    for (std::size_t k = 0; k < pigment_count; ++k) out[k] += static_cast<double>(m.dried[c * pigment_count + k]) * area;
  std::visit(
      [&](const auto& sm) {
        const ps::scenes::painting_totals t = ps::scenes::measure_totals(sm);
        for (std::size_t k = 0; k < std::min(t.pigment.size(), out.size()); ++k) out[k] += t.pigment[k];
      },
      m.sim);
  return out;
}

std::uint64_t paint_session::state_hash() const {
  const impl& m = *impl_;
  ps::fnv1a_64 h;
  h.text("paint_session v1");
  ps::hash_append(h, static_cast<std::uint8_t>(m.kind));
  std::visit([&](const auto& sm) { ps::hash_simulation(h, sm); }, m.sim);
  ps::hash_append(h, m.dried);
  return h.value();
}

std::size_t paint_session::add_paint_block(double u0, double v0, double u1, double v1, std::size_t layers) {
  impl& m = *impl_;
  const real s = m.spacing();
  const vec3 lo = m.world(std::min(u0, u1), std::min(v0, v1), real(0.5) * s);
  const vec3 hi = m.world(std::max(u0, u1), std::max(v0, v1), real(0.5) * s);
  std::vector<vec3> pts;
  for (std::size_t l = 0; l < layers; ++l)
    for (real z = lo.z() + real(0.5) * s; z < hi.z(); z += s)
      for (real x = lo.x() + real(0.5) * s; x < hi.x(); x += s) pts.emplace_back(x, (static_cast<real>(l) + real(0.5)) * s, z);
  if (pts.empty())
    throw ps::config_error("add_paint_block", fmt::format("[{}, {}] x [{}, {}], {} layers", u0, u1, v0, v1, layers),
                           "a block at least one spacing wide, long and thick");
  return std::visit(
      [&](auto& sm) -> std::size_t {
        if (sm.particles().size() + pts.size() > m.st.max_particles)
          throw ps::config_error("add_paint_block", fmt::format("{} particles", pts.size()),
                                 fmt::format("at most session.max_particles = {} in all", m.st.max_particles));
        sm.add_particles(static_cast<std::uint16_t>(m.pigment), pts);
        return pts.size();
      },
      m.sim);
}

}  // namespace paint_app
