#pragma once
// The shipped scenes of bench/scenes, built in one place for every program that runs them: scene_runner (steps
// per second and the committed state hashes) and soak (long runs: flags, energy, conservation, memory). Each
// scene is built and stepped exactly as scene_runner always did, so its hashes (scene_hashes.txt) hold for both.
//
// A scene is a scene_run: a simulation of whatever policy bundle the scene needs, behind a small virtual
// interface, stepped one display frame (frame_dt) at a time together with the scene's own per-frame work
// (emitting paint, releasing letters, dragging and stamping ink, removing liquid that fell off the sheet).
//
// Conservation. With track_conservation() a scene keeps a ledger (scene_ledger) of what its per-frame work put
// into the fluid and took out of it, summed in double: the initial contents and every emitted or released batch
// (added), and every particle the scene removed or the simulation removed for leaving the domain
// (settings.remove_outside; removed). What the simulation holds (measure(): fluid + paper map) plus `removed`
// must then equal `added`; the difference is the library's conservation drift. What remove_outside took comes from
// the simulation's own tally (basic_simulation::removed_outside(), summed as each particle goes), so tracking costs
// nothing per frame; the speed runs of scene_runner leave it off anyway.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include <paintsph/core/state_hash.hpp>
#include <paintsph/output.hpp>
#include "scenes/flower.hpp"
#include "scenes/logo.hpp"
#include "scenes/painting.hpp"
#include "scenes/pollock.hpp"
#include "scenes/scenes.hpp"
#include "scenes/viscoelastic_blobs.hpp"

#ifndef PAINTSPH_SOURCE_ROOT
#define PAINTSPH_SOURCE_ROOT "."
#endif

namespace paintsph_bench {

/// One frame of every scene: a display frame, s. Each advance() takes its own adaptive sub-steps inside it.
inline constexpr paintsph::real frame_dt = paintsph::real(1) / 60;

/// The source tree, whose examples/ hold the flower and logo masks: $PAINTSPH_SOURCE_DIR if set (as for the
/// tests), else PAINTSPH_SOURCE_ROOT, the tree the program was configured from (bench/CMakeLists.txt).
inline std::filesystem::path source_root() {
  const char* env = std::getenv("PAINTSPH_SOURCE_DIR");
  return env != nullptr && *env != 0 ? std::filesystem::path(env) : std::filesystem::path(PAINTSPH_SOURCE_ROOT);
}

/// What a scene's own work moved into and out of the fluid since track_conservation(), summed in double.
struct scene_ledger {
  paintsph::scenes::painting_totals added;    ///< the contents at track_conservation() plus every emitted or released batch
  paintsph::scenes::painting_totals removed;  ///< particles the scene removed (fallen off its sheet) or remove_outside removed
};

/// The whole state's contents and energy, in double.
struct scene_measure {
  paintsph::scenes::painting_totals totals;  ///< fluid + paper map (pigment, liquid volume, fluid mass)
  /// Pigment per component in the fluid plus boundary_set::deposited: the paper particles' copy of the map's
  /// deposits (each deposit goes to both), a second check of the pigment that left the fluid.
  std::vector<double> pigment_on_boundary;
  double kinetic = 0;        ///< sum of m v^2 / 2 over fluid particles, J
  double potential = 0;      ///< sum of -m g.x over fluid particles (zero at the origin), J
  std::size_t fluid = 0;     ///< fluid particles
  std::size_t boundary = 0;  ///< wall and paper particles
};

namespace detail {
/// Adds the contents of the fluid particles flagged in `gone` to `t` (m c_k, m / rho0, m).
template <class Sim>
void add_flagged(const Sim& sim, std::span<const std::uint8_t> gone, paintsph::scenes::painting_totals& t) {
  const auto& f = sim.particles();
  const std::size_t k = f.pigment_count();
  if (t.pigment.size() < k) t.pigment.resize(k, 0.0);
  for (std::size_t i = 0; i < f.size() && i < gone.size(); ++i) {
    if (gone[i] == 0) continue;
    const double m = static_cast<double>(f.masses()[i]);
    for (std::size_t q = 0; q < k; ++q) t.pigment[q] += m * static_cast<double>(f.concentration(i)[q]);
    t.liquid_volume += m / static_cast<double>(sim.materials()[f.materials()[i]].rest_density);
    t.liquid_mass += m;
  }
}

/// Removes the fluid particles lower than `floor` (m), adding their contents to `removed` when given.
template <class Sim>
void remove_below(Sim& sim, paintsph::real floor, paintsph::scenes::painting_totals* removed) {
  auto& p = sim.particles();
  std::vector<std::uint8_t> fallen(p.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.positions()[i].y() < floor) {
      fallen[i] = 1;
      any = true;
    }
  if (!any) return;
  if (removed != nullptr) add_flagged(sim, fallen, *removed);
  p.remove_if(fallen);
}
}  // namespace detail

/// A built scene, stepped frame by frame (see the file comment).
class scene_run {
 public:
  scene_run() = default;
  scene_run(const scene_run&) = delete;
  scene_run& operator=(const scene_run&) = delete;
  virtual ~scene_run() = default;

  /// Frame `index` (0, 1, ... in order): the scene's work before the advance, sim.advance(frame_dt), its work after.
  virtual paintsph::step_report frame(std::size_t index) = 0;
  /// The state hash scene_runner commits (ps::state_hash of the simulation; ink adds its canvas).
  [[nodiscard]] virtual std::uint64_t hash() const = 0;
  /// Fluid particles now.
  [[nodiscard]] virtual std::size_t fluid_particles() const = 0;
  /// Simulated time, s.
  [[nodiscard]] virtual double time() const = 0;
  /// Contents and energy now (O(N)).
  [[nodiscard]] virtual scene_measure measure() const = 0;
  /// Starts the ledger from the current contents; call it before the first frame.
  virtual void track_conservation() = 0;
  /// The ledger (empty unless track_conservation() was called).
  [[nodiscard]] const scene_ledger& ledger() const noexcept { return ledger_; }
  /// Sets the length of each frame's advance(), s (default frame_dt). For scenes without per-frame work only: the
  /// hooks of the others (emit, drag) assume frame_dt.
  void frame_length(double seconds) noexcept { frame_length_ = seconds; }

 protected:
  double frame_length_ = frame_dt;  ///< what frame() advances, s
  scene_ledger ledger_;             ///< kept by the frames while tracking
  bool tracking_ = false;           ///< track_conservation() was called
};

/// A scene_run of simulation type Sim whose per-frame work is `Hooks`: before(sim, frame index, ledger or nullptr)
/// ahead of each advance, after(sim, ledger or nullptr) behind it (the ledger is given while tracking, for the hooks
/// to record what they add or remove), and hash(sim).
template <class Sim, class Hooks>
class basic_scene_run final : public scene_run {
 public:
  /// Takes the built simulation and the scene's hooks.
  basic_scene_run(Sim sim, Hooks hooks) : sim_(std::move(sim)), hooks_(std::move(hooks)) {}

  paintsph::step_report frame(std::size_t index) override {
    scene_ledger* ledger = tracking_ ? &ledger_ : nullptr;
    hooks_.before(sim_, index, ledger);
    const paintsph::step_report r = sim_.advance(frame_length_);
    if (tracking_ && r.removed_outside > 0) account_removed();
    hooks_.after(sim_, ledger);
    return r;
  }
  [[nodiscard]] std::uint64_t hash() const override { return hooks_.hash(sim_); }
  [[nodiscard]] std::size_t fluid_particles() const override { return sim_.particles().size(); }
  [[nodiscard]] double time() const override { return sim_.time(); }

  [[nodiscard]] scene_measure measure() const override {
    scene_measure m;
    m.totals = paintsph::scenes::measure_totals(sim_);
    const auto& f = sim_.particles();
    const auto& b = sim_.boundary();
    const std::size_t k = f.pigment_count();
    m.pigment_on_boundary.assign(k, 0.0);
    const paintsph::vec3 g = sim_.settings().gravity;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double mi = static_cast<double>(f.masses()[i]);
      const paintsph::vec3& v = f.velocities()[i];
      const paintsph::vec3& x = f.positions()[i];
      m.kinetic += 0.5 * mi * static_cast<double>(v.squaredNorm());
      m.potential -=
          mi * (static_cast<double>(g.x()) * static_cast<double>(x.x()) + static_cast<double>(g.y()) * static_cast<double>(x.y()) +
                static_cast<double>(g.z()) * static_cast<double>(x.z()));
      for (std::size_t q = 0; q < k; ++q) m.pigment_on_boundary[q] += mi * static_cast<double>(f.concentration(i)[q]);
    }
    const std::size_t kb = b.pigment_count;
    for (std::size_t j = 0; j < b.size(); ++j)
      for (std::size_t q = 0; q < kb && q < k; ++q) m.pigment_on_boundary[q] += b.deposited[j * kb + q];
    m.fluid = f.size();
    m.boundary = b.size();
    return m;
  }

  void track_conservation() override {
    ledger_ = {};
    ledger_.added = paintsph::scenes::measure_totals(sim_);
    ledger_.removed.pigment.assign(ledger_.added.pigment.size(), 0.0);
    seen_ = sim_.removed_outside();
    tracking_ = true;
  }

 private:
  // Adds what remove_outside took in the last frame (the simulation's own tally, at the moment of removal).
  void account_removed() {
    const paintsph::removed_contents& now = sim_.removed_outside();
    auto& t = ledger_.removed;
    if (t.pigment.size() < now.pigment.size()) t.pigment.resize(now.pigment.size(), 0.0);
    t.liquid_mass += now.mass - seen_.mass;
    t.liquid_volume += now.volume - seen_.volume;
    for (std::size_t q = 0; q < now.pigment.size(); ++q)
      t.pigment[q] += now.pigment[q] - (q < seen_.pigment.size() ? seen_.pigment[q] : 0.0);
    seen_ = now;
  }

  Sim sim_;
  Hooks hooks_;
  paintsph::removed_contents seen_;  // sim_.removed_outside() at the last account_removed() or track_conservation()
};

/// Hooks of a scene without per-frame work: the plain state hash.
struct no_hooks {
  template <class Sim>
  void before(Sim&, std::size_t, scene_ledger*) {}
  template <class Sim>
  void after(Sim&, scene_ledger*) {}
  template <class Sim>
  [[nodiscard]] std::uint64_t hash(const Sim& sim) const {
    return paintsph::state_hash(sim);
  }
};

/// A scene_run owning `sim` and its hooks.
template <class Sim, class Hooks>
std::unique_ptr<scene_run> make_run(Sim sim, Hooks hooks) {
  return std::make_unique<basic_scene_run<Sim, Hooks>>(std::move(sim), std::move(hooks));
}

namespace detail {
/// ink: the scripted drag before frames 10 to 24; after every frame, ink below the plate is removed and the rest
/// stamped onto the canvas, which is hashed with the simulation.
struct ink_hooks {
  paintsph::ink::canvas paper;
  paintsph::real s;  // spacing, m
  paintsph::vec3 grab_at, drag_to;
  paintsph::drag_handle handle;
  template <class Sim>
  void before(Sim& sm, std::size_t step, scene_ledger*) {
    using paintsph::real;
    if (step == 10) handle = paintsph::grab(sm.particles(), grab_at, real(0.004));
    if (step >= 10 && step < 25) {
      const real u = static_cast<real>(step - 9) / 15;
      (void)paintsph::drag(sm.particles(), handle, grab_at + u * (drag_to - grab_at), real(30), frame_dt);
    }
  }
  template <class Sim>
  void after(Sim& sm, scene_ledger* ledger) {
    remove_below(sm, -3 * s, ledger != nullptr ? &ledger->removed : nullptr);
    (void)paper.stamp(sm.particles().positions());
  }
  template <class Sim>
  [[nodiscard]] std::uint64_t hash(const Sim& sm) const {
    paintsph::fnv1a_64 h;
    paintsph::hash_simulation(h, sm);
    h.text("ink canvas");
    paintsph::hash_append(h, std::span<const float>(paper.ink()));
    return h.value();
  }
};

/// drop_on_paper: liquid that ran off the sheet and fell below `floor` (m) is removed after every frame.
struct removal_hooks : no_hooks {
  paintsph::real floor;
  template <class Sim>
  void after(Sim& sm, scene_ledger* ledger) {
    remove_below(sm, floor, ledger != nullptr ? &ledger->removed : nullptr);
  }
};

/// pollock: the nozzles emit the coming frame's paint before it (the batch goes into the ledger).
struct pollock_hooks : no_hooks {
  paintsph::scenes::pollock scene;
  template <class Sim>
  void before(Sim& sm, std::size_t, scene_ledger* ledger) {
    const std::size_t first = sm.particles().size();
    (void)scene.emit(sm, frame_dt);
    if (ledger != nullptr) paintsph::scenes::add_particles_to(sm, first, sm.particles().size(), ledger->added);
  }
};

/// logo: the letters whose time has come are released before each frame.
struct logo_hooks : no_hooks {
  paintsph::scenes::logo_into_solvent scene;
  template <class Sim>
  void before(Sim& sm, std::size_t, scene_ledger* ledger) {
    (void)scene.release(sm, ledger != nullptr ? &ledger->added : nullptr);
  }
};
}  // namespace detail

/// Builds `scene` (scene.configure) with policies P, for a scene without per-frame work.
template <class P, class Scene>
std::unique_ptr<scene_run> make_configured(Scene& scene) {
  paintsph::simulation_builder<P> b;
  scene.configure(b);
  return make_run(b.build(), no_hooks{});
}

/// hydrostatic / dam_break: a validated scene of scenes.hpp at its default 1 cm spacing with the default policies
/// (PCISPH, explicit viscosity): scenes::hydrostatic_column (2,000 water particles settling from the lattice),
/// scenes::dam_break (2,000 particles, a = 0.1 m).
template <class Scene>
std::unique_ptr<scene_run> make_default_scene() {
  Scene scene;
  return make_configured<paintsph::policies<>>(scene);
}

/// dam_break: as make_default_scene, with settings.remove_outside: a particle that splashes over the far wall
/// leaves the domain and would fall forever, flagging every later frame (measured in the soak: from t = 1.35 s).
inline std::unique_ptr<scene_run> make_dam_break() {
  paintsph::scenes::dam_break scene;
  paintsph::simulation_settings st;
  st.remove_outside = true;
  paintsph::simulation_builder<> b;
  b.settings(st);
  scene.configure(b);  // sets the spacing, keeps the rest
  return make_run(b.build(), no_hooks{});
}

/// ink: the Clavet ink system of examples/ink_painting and bench/scenes/ink_bench.cpp. A 40 x 40 sheet of ink, two
/// layers at 1 mm (3,200 particles), on a wall plate under the tilted-canvas gravity; double density relaxation and
/// viscosity impulses. Every frame stamps the particles onto an ink::canvas (hashed too), removes ink that ran off
/// the plate, and from frame 10 to 25 a scripted drag pulls a patch across.
inline std::unique_ptr<scene_run> make_ink() {
  namespace ps = paintsph;
  using ps::real;
  using ps::vec3;
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses>;
  const real s = real(1e-3);
  const std::size_t side = 40;
  std::vector<vec3> pts;
  for (std::size_t l = 0; l < 2; ++l)
    for (std::size_t z = 0; z < side; ++z)
      for (std::size_t x = 0; x < side; ++x)
        pts.emplace_back((static_cast<real>(x) + real(0.5)) * s, (static_cast<real>(l) + real(0.5)) * s,
                         (static_cast<real>(z) + real(0.5)) * s);
  const real w = static_cast<real>(side) * s, margin = 5 * s;
  const vec3 lo(-margin, -3 * s, -margin), hi(w + margin, 0, w + margin);
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3(0, -2, real(0.8));
  st.domain = ps::aabb{lo - vec3::Constant(4 * s), hi + vec3(4 * s, 20 * s, 4 * s)};
  st.max_dt = real(1) / 240;
  st.remove_outside = true;  // ink running off the downhill face mid-frame (the frame hook removes the rest)
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .add_wall(ps::shapes::box(lo, hi))
                 .add_fluid(ps::fluid_material{}, ps::shapes::points(std::move(pts), "ink sheet"))
                 .pressure({.stiffness = 10, .near_stiffness = 5})
                 .viscosity({.sigma = 50, .beta = real(0.5), .wall_drag = 60})
                 .build();
  ps::ink::canvas_settings cs;
  cs.pixel_size = s / 2;
  cs.origin = vec3(lo.x(), 0, lo.z());
  cs.width = static_cast<std::size_t>(std::lround((hi.x() - lo.x()) / cs.pixel_size));
  cs.height = static_cast<std::size_t>(std::lround((hi.z() - lo.z()) / cs.pixel_size));
  cs.stamp_distance = real(2.5) * s;
  cs.dab_radius = real(1.5) * s;
  cs.ink_per_dab = real(0.008);
  cs.texture_scale = 3 * s;
  return make_run(std::move(sim),
                  detail::ink_hooks{ps::ink::canvas(cs), s, vec3(real(0.02), s, real(0.02)), vec3(real(0.012), s, real(0.03)), {}});
}

/// viscoelastic: scenes::viscoelastic_blobs, the paper's Figure 5 (examples/viscoelastic_comparison) at 6 mm: a
/// Pollock-binder blob (mu_v = 80, mu_e = 1000, von Mises), a viscous-only blob and a thin one fall into a tray;
/// PCISPH, implicit viscosity, elasticity::von_mises (about 800 particles).
inline std::unique_ptr<scene_run> make_viscoelastic() {
  paintsph::scenes::viscoelastic_blobs scene;
  scene.spacing = paintsph::real(0.006);
  return make_configured<paintsph::scenes::viscoelastic_blobs_policies>(scene);
}

/// drop_on_paper: diffusion and absorption (after examples/drop_on_paper). A blue and a yellow watercolour drop
/// (r = 4 mm at 1 mm, about 530 particles) fall side by side onto absorbent paper with a grain texture, run
/// together, mix by Fick diffusion (D raised to 1e-6 m^2/s so the mixing shows within the run) and soak in
/// (Lucas-Washburn, pigment left on the paper map). Liquid that runs off the sheet and falls below it is removed.
inline std::unique_ptr<scene_run> make_drop_on_paper() {
  namespace ps = paintsph;
  using ps::real;
  using ps::vec3;
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, ps::elasticity::none,
                           ps::diffusion::fick, ps::absorption::lucas_washburn>;
  const real s = real(1e-3), r0 = real(0.004), half = real(0.02);
  ps::fluid_material blue;
  blue.name = "blue watercolour";
  blue.kinematic_viscosity = real(1e-4);
  blue.diffusivity = real(1e-6);
  blue.absorbable_fraction = real(0.95);
  blue.concentrations = {real(0.2), real(0)};
  ps::fluid_material yellow = blue;
  yellow.name = "yellow watercolour";
  yellow.concentrations = {real(0), real(0.2)};
  ps::paper_material paper;
  paper.capillary_radius = real(2e-7);
  paper.porosity = real(0.5);
  paper.thickness = real(0.003);  // its pores hold 1.5 mm of liquid: the middle of the stain saturates
  paper.absorbency_columns = 8;
  paper.absorbency_cell = real(1.5e-3);
  for (std::uint32_t k = 0; k < 64; ++k) {  // a fixed grain in [0.4, 1.6] (integer hash, the same everywhere)
    std::uint32_t x = k * 2654435761U;
    x ^= x >> 15;
    paper.absorbency.push_back(real(0.4) + real(1.2) * static_cast<real>(x % 1024U) / real(1023));
  }
  ps::simulation_settings st;
  st.spacing = s;
  st.max_dt = real(1e-3);
  st.domain = ps::aabb{vec3(-2 * half, -real(0.01), -2 * half), vec3(2 * half, real(0.03), 2 * half)};
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .add_paper(paper, ps::shapes::box(vec3(-half, -3 * s, -half), vec3(half, 0, half)))
                 .add_fluid(blue, ps::shapes::sphere(vec3(-r0, r0 + real(0.002), 0), r0), vec3(0, real(-0.1), 0))
                 .add_fluid(yellow, ps::shapes::sphere(vec3(r0 + s, r0 + real(0.002), 0), r0), vec3(0, real(-0.1), 0))
                 .build();
  return make_run(std::move(sim), detail::removal_hooks{{}, -3 * s});
}

/// pollock: scenes::pollock (Figure 6) on the canvas of tests/scenes/pollock_test.cpp at 2.5 mm: three moving
/// nozzles pour and drip acrylic onto a canvas (implicit viscosity, von Mises, curvature Fick); scene.emit() adds
/// the paint before every frame. They pour for 2 s (about 2,000 particles per simulated second; scene_runner's
/// 20 frames are all pouring), then the painting settles for as long as the run goes.
inline std::unique_ptr<scene_run> make_pollock() {
  namespace ps = paintsph;
  using ps::real;
  ps::scenes::pollock scene;  // the scene's own 2.5 mm spacing
  scene.canvas_width = real(0.1);
  scene.canvas_depth = real(0.08);
  scene.nozzle_height = real(0.04);
  scene.sweep = real(0.6);
  scene.path_frequency = real(8);
  scene.pour_duration = real(2);
  ps::simulation_builder<ps::scenes::pollock_policies> b;
  scene.configure(b);
  auto sim = b.build();
  return make_run(std::move(sim), detail::pollock_hooks{{}, std::move(scene)});
}

/// flower: scenes::flower (Figure 7) at the size of tests/scenes/flower_test.cpp: the shipped mask seeded as a wash
/// and watercolour binder on absorbent paper, 0.5 mm (curvature Fick, Lucas-Washburn).
inline std::unique_ptr<scene_run> make_flower() {
  paintsph::scenes::flower scene;
  scene.mask = source_root() / "examples/flower/flower_mask.png";
  scene.spacing = paintsph::real(5e-4);
  scene.size = paintsph::real(0.02);
  scene.margin = paintsph::real(0.002);
  return make_configured<paintsph::scenes::flower::policies_type>(scene);
}

/// logo: scenes::logo_into_solvent (Figure 8) at the size of tests/scenes/logo_test.cpp: the PSPH letters fall one
/// after another (every 0.05 s) into solvent over absorbent paper, 1.6 mm; scene.release() adds the letters
/// before each frame.
inline std::unique_ptr<scene_run> make_logo() {
  namespace ps = paintsph;
  ps::scenes::logo_into_solvent scene;
  scene.mask = source_root() / "examples/logo_into_solvent/logo.png";
  scene.spacing = ps::real(1.6e-3);
  scene.release_interval = ps::real(0.05);
  ps::simulation_builder<ps::scenes::logo_policies> b;
  scene.configure(b);
  auto sim = b.build();
  return make_run(std::move(sim), detail::logo_hooks{{}, std::move(scene)});
}

/// One scene of the catalog.
struct scene_entry {
  std::string_view name;                 ///< the --scene name
  std::size_t steps;                     ///< scene_runner's default frames (the committed hashes are for it)
  std::string_view about;                ///< one line for --list
  std::unique_ptr<scene_run> (*make)();  ///< builds the scene, ready for frame 0
};

/// Every shipped scene, in scene_runner's order.
inline const std::array<scene_entry, 8>& all_scenes() {
  namespace sc = paintsph::scenes;
  static const std::array<scene_entry, 8> scenes{{
      {"hydrostatic", 10, "water column settling in a tank, 1 cm, PCISPH (scenes::hydrostatic_column)",
       make_default_scene<sc::hydrostatic_column>},
      {"dam_break", 10, "Martin & Moyce dam break, a = 0.1 m at 1 cm, PCISPH (scenes::dam_break)", make_dam_break},
      {"ink", 30, "Clavet ink sheet on a tilted canvas with stamping and a drag, 1 mm", make_ink},
      {"viscoelastic", 15, "Figure 5 blobs: Pollock binder, viscous, thin; implicit viscosity + von Mises, 6 mm", make_viscoelastic},
      {"drop_on_paper", 30, "two watercolour drops on paper: Fick diffusion + Lucas-Washburn absorption, 1 mm", make_drop_on_paper},
      {"pollock", 20, "Figure 6: three nozzles pour and drip acrylic onto canvas, 2.5 mm (scenes::pollock)", make_pollock},
      {"flower", 10, "Figure 7: watercolour flower from its mask on absorbent paper, 0.5 mm (scenes::flower)", make_flower},
      {"logo", 10, "Figure 8: PSPH letters fall into solvent over paper, 1.6 mm (scenes::logo_into_solvent)", make_logo},
  }};
  return scenes;
}

}  // namespace paintsph_bench
