#pragma once
/// @file
/// scenes::pollock: acrylic paint poured and dripped from moving nozzles onto a canvas, after Jackson
/// Pollock's action painting (Lee et al. 2013, §6, Figure 6, Table 1). Shared by examples/pollock and
/// tests/scenes/pollock_test.cpp.
///
/// Parameter mapping: table1::material(table1::pollock_binder) (core/table1.hpp, the one mapping every scene
/// uses; docs/architecture.md, "Table 1 mapping"): mu_v = 80 Pa s -> kinematic_viscosity 0.08 m^2/s and
/// dynamic_viscosity 80 Pa s (in the range of real acrylic paint, 10-100 Pa s); mu_e = 1000 Pa -> elasticity
/// 1.0 m^2/s^2; omega_D = 0.001 -> diffusivity_weight 0.001 x 1e-6 m^3/s = 1e-9 m^3/s, so D ~ 1e-7 m^2/s:
/// pigment moves about 0.3 mm per second and the colours stay apart, as in Figure 6.
/// max_diffusivity (the clamp of Eq. 8, which also sets the diffusion sub-cycles) is 1e-6 m^2/s;
/// gamma = 0.028 N/m (surface tension acts only with a surface_tension policy, not used here).
///  - r_c = 0 -> the canvas is a paper_material with capillary_radius 0 and the scene runs with
///    absorption::none. lucas_washburn with r_c = 0 would do exactly nothing (it skips sealed sheets before
///    any transfer) yet still search every particle's paper contacts each sub-step; a scene pays only for the
///    physics it uses. scenes/painting.hpp reads such a simulation (no paper map) as well.
///  - time step: the paper needed dt = 2e-4 s with explicit forces; here viscosity::implicit removes the viscous
///    limit and the step is set by CFL, force and the elastic limit 0.25 h / sqrt(mu_e).
///
/// Pour and drip: each colour has a nozzle (emitter.hpp) `nozzle_height` above the canvas, moving along its
/// own Lissajous path over the canvas; every `period` it pours at `pour_rate` for `pour_share` of the period
/// and drips (drip_fraction x the rate: separate layers, i.e. drops) for the rest. Pigment k belongs to
/// colour k; every colour is the same binder.

#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "paintsph/builder.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/emitter.hpp"
#include "paintsph/forces/elasticity.hpp"
#include "paintsph/forces/implicit_viscosity.hpp"
#include "paintsph/render/kubelka_munk.hpp"
#include "scenes/painting.hpp"
#include "scenes/scenes.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

/// The policies of the Pollock scene: implicit viscosity (no viscous step limit at nu = 0.08 m^2/s), von
/// Mises viscoelasticity, curvature-based diffusion (Eq. 8), no absorption (r_c = 0).
using pollock_policies = policies<neighbor::uniform_grid, pressure::pcisph, viscosity::implicit, elasticity::von_mises,
                                  diffusion::curvature_fick, absorption::none>;
/// The simulation type the Pollock scene is built for.
using pollock_simulation = basic_simulation<pollock_policies>;

/// Acrylic pour-and-drip painting (see the file comment). Defaults are the example's small size.
struct pollock {
  real spacing = real(0.0025);         ///< particle spacing, m, in [2e-4, 0.02]
  real canvas_width = real(0.16);      ///< canvas extent along x, m, in [10, 1000] spacings
  real canvas_depth = real(0.12);      ///< canvas extent along z, m, in [10, 1000] spacings
  int canvas_layers = 2;               ///< canvas thickness in particle layers, in [2, 6]
  real nozzle_height = real(0.05);     ///< nozzle exits above the canvas surface, m, in [5 spacings, 1]
  real nozzle_radius = real(0.00375);  ///< exit disc radius, m, in [0.5 spacing, 0.05]
  real exit_speed = real(0.4);         ///< speed of the paint leaving a nozzle, m/s, in [0.01, 5]
  real pour_rate = real(1.8e-5);       ///< volume rate of one nozzle while pouring, m^3/s, in [0, 1e-3]
  real drip_fraction = real(0.2);      ///< rate while dripping, as a fraction of pour_rate, in [0, 1]
  real period = real(1);               ///< pour-then-drip cycle, s, in [0.05, 100]
  real pour_share = real(0.65);        ///< pouring part of each cycle, in [0, 1]
  /// The nozzles close at this time, s, in [0, 1e6], and the painting settles; 0 (the default) pours as long as
  /// the run goes.
  real pour_duration = 0;
  real sweep = real(0.6);                   ///< path amplitude as a fraction of the canvas half-extent, in [0, 0.9]
  real path_frequency = real(6);            ///< angular frequency of the nozzle paths, rad/s, in [0, 100]
  real pigment_concentration = real(0.25);  ///< pigment mass fraction of each colour's paint, in (0, 1]
  real max_diffusivity = real(1e-6);        ///< clamp of Eq. 8's D, m^2/s, in [1e-15, 1]
  /// Colours, one nozzle and one pigment each: names of render::pigments presets (1 to 8 of them).
  std::vector<std::string> colours{"ivory black", "cadmium yellow", "alizarin crimson"};
  render::rgb canvas_colour{real(0.86), real(0.81), real(0.70)};  ///< canvas reflectance, linear RGB, each in [0, 1]
  real thickness_scale = real(4);                                 ///< K-M layer thickness per kg/m^2 of pigment, m^2/kg (finite, >= 0)

  /// Throws config_error naming the field ("pollock.spacing", ...), the value and the range.
  void validate() const {
    validate::in_range("pollock.spacing", spacing, real(2e-4), real(0.02));
    validate::in_range("pollock.canvas_width", canvas_width, 10 * spacing, 1000 * spacing);
    validate::in_range("pollock.canvas_depth", canvas_depth, 10 * spacing, 1000 * spacing);
    validate::in_range("pollock.canvas_layers", canvas_layers, 2, 6);
    validate::in_range("pollock.nozzle_height", nozzle_height, 5 * spacing, real(1));
    validate::in_range("pollock.nozzle_radius", nozzle_radius, real(0.5) * spacing, real(0.05));
    validate::in_range("pollock.exit_speed", exit_speed, real(0.01), real(5));
    validate::in_range("pollock.pour_rate", pour_rate, real(0), real(1e-3));
    validate::in_range("pollock.drip_fraction", drip_fraction, real(0), real(1));
    validate::in_range("pollock.period", period, real(0.05), real(100));
    validate::in_range("pollock.pour_share", pour_share, real(0), real(1));
    validate::in_range("pollock.pour_duration", pour_duration, real(0), real(1e6));
    validate::in_range("pollock.sweep", sweep, real(0), real(0.9));
    validate::in_range("pollock.path_frequency", path_frequency, real(0), real(100));
    validate::in_range("pollock.pigment_concentration", pigment_concentration, real(1e-6), real(1));
    validate::in_range("pollock.max_diffusivity", max_diffusivity, real(1e-15), real(1));
    validate::in_range("pollock.colours.size()", colours.size(), std::size_t{1}, std::size_t{8});
    for (std::size_t k = 0; k < colours.size(); ++k) (void)render::pigments::by_name(colours[k]);
    for (std::size_t c = 0; c < 3; ++c) validate::in_range("pollock.canvas_colour", canvas_colour[c], real(0), real(1));
    validate::in_range("pollock.thickness_scale", thickness_scale, real(0), real(1e6));
  }

  /// The paint of colour k: the Table 1 binder (see the file comment) carrying pigment k.
  [[nodiscard]] fluid_material paint(std::size_t k) const {
    fluid_material m = scenes::pollock_binder();
    m.name = colours.at(k);
    m.concentrations.assign(colours.size(), real(0));
    m.concentrations[k] = pigment_concentration;
    return m;
  }

  /// The canvas: a sheet that absorbs nothing (r_c = 0).
  [[nodiscard]] static paper_material canvas() {
    paper_material c;
    c.name = "canvas";
    c.capillary_radius = 0;
    return c;
  }

  /// Centre of nozzle k's exit at time t, m: a Lissajous path over the canvas, y = nozzle_height.
  [[nodiscard]] vec3 nozzle_position(std::size_t k, real t) const {
    const real fk = static_cast<real>(k), pi = std::numbers::pi_v<real>;
    const real wx = path_frequency * (real(1) + real(0.13) * fk), wz = path_frequency * real(0.71) * (real(1) + real(0.09) * fk);
    const real ax = sweep * real(0.5) * canvas_width, az = sweep * real(0.5) * canvas_depth;
    return vec3(ax * std::sin(wx * t + real(2) * pi * fk / real(3)), nozzle_height,
                az * std::sin(wz * t + real(0.5) * pi * fk + real(0.4)));
  }

  /// Volume rate of nozzle k at time t, m^3/s: pour_rate for the first pour_share of each period (shifted by
  /// k / colours of a period between nozzles), drip_fraction of it for the rest; 0 from pour_duration on (when set).
  [[nodiscard]] real nozzle_rate(std::size_t k, real t) const {
    if (pour_duration > 0 && t >= pour_duration) return 0;
    const real shift = period * static_cast<real>(k) / static_cast<real>(colours.size());
    const real phase = std::fmod(t + shift, period) / period;
    return phase < pour_share ? pour_rate : drip_fraction * pour_rate;
  }

  /// The nozzle of colour k at time t (material k, pointing down).
  [[nodiscard]] nozzle_settings nozzle_at(std::size_t k, real t) const {
    nozzle_settings n;
    n.position = nozzle_position(k, t);
    n.direction = vec3(0, -1, 0);
    n.exit_speed = exit_speed;
    n.radius = nozzle_radius;
    n.rate = nozzle_rate(k, t);
    n.material = static_cast<std::uint16_t>(k);
    return n;
  }

  /// The simulation box, m: the canvas plus a margin, from below the canvas to above the nozzles.
  [[nodiscard]] aabb domain() const {
    const real margin = real(0.25) * std::max(canvas_width, canvas_depth);
    return {vec3(-real(0.5) * canvas_width - margin, -static_cast<real>(canvas_layers) * spacing - real(0.05),
                 -real(0.5) * canvas_depth - margin),
            vec3(real(0.5) * canvas_width + margin, nozzle_height + real(0.05), real(0.5) * canvas_depth + margin)};
  }

  /// Configures a builder: spacing, domain, the canvas (top surface at y = 0), one material per colour
  /// (each primed with one disc layer just out of its nozzle, since the builder needs fluid for every
  /// material) and the policies' settings. Validates the parameters (config_error).
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) const {
    validate();
    simulation_settings s;
    s.spacing = spacing;
    s.domain = domain();
    // Paint that runs over the canvas edge drips off and would fall forever, flagging every frame and shrinking
    // the sub-step (measured in the soak from t = 1.68 s): it is removed once it leaves the domain.
    s.remove_outside = true;
    b.settings(s);
    const real depth = static_cast<real>(canvas_layers) * spacing;
    b.add_paper(canvas(), shapes::box(vec3(-real(0.5) * canvas_width, -depth, -real(0.5) * canvas_depth),
                                      vec3(real(0.5) * canvas_width, 0, real(0.5) * canvas_depth)));
    for (std::size_t k = 0; k < colours.size(); ++k) {
      const nozzle_settings ns = nozzle_at(k, 0);
      const nozzle nz(ns);
      std::vector<vec3> pts;
      const vec3 d = ns.direction.normalized();
      for (const vec3& q : nz.disc(spacing)) pts.push_back(ns.position + spacing * d + q);
      b.add_fluid(paint(k), shapes::points(std::move(pts), colours[k] + " nozzle prime"), exit_speed * d);
    }
    if constexpr (requires(typename P::diffusion_type::settings_type ds) { ds.max_diffusivity; }) {
      typename P::diffusion_type::settings_type ds;
      ds.max_diffusivity = max_diffusivity;
      b.diffusion(ds);
    }
    return b;
  }

  /// Moves every nozzle along its path and emits the paint of the coming frame_dt seconds (call before
  /// sim.advance(frame_dt)). The first call creates the nozzles and records the simulation's contents as
  /// the start of budget(). Returns the particles added. Throws config_error (emitter.hpp).
  template <class Sim>
  std::size_t emit(Sim& sim, real frame_dt) {
    if (nozzles_.empty()) {
      budget_ = measure_totals(sim);
      for (std::size_t k = 0; k < colours.size(); ++k) nozzles_.emplace_back(nozzle_at(k, static_cast<real>(sim.time())));
    }
    const real t = static_cast<real>(sim.time());
    std::size_t added = 0;
    for (std::size_t k = 0; k < nozzles_.size(); ++k) {
      nozzle& n = nozzles_[k];
      n.settings.rate = nozzle_rate(k, t);
      n.aim(nozzle_position(k, t + frame_dt), frame_dt);
      const std::size_t first = sim.particles().size();
      added += n.emit(sim, frame_dt);
      add_particles_to(sim, first, sim.particles().size(), budget_);
    }
    return added;
  }

  /// What was put into the simulation: its contents at the first emit() plus everything emitted since.
  [[nodiscard]] const painting_totals& budget() const noexcept { return budget_; }
  /// The nozzles (empty before the first emit()).
  [[nodiscard]] std::span<const nozzle> nozzles() const noexcept { return nozzles_; }

  /// The top-down view of the canvas: cells of half a spacing, splat support 1.5 spacings, liquid up to
  /// 0.4 nozzle_height above the canvas (paint still falling from the nozzles is left out).
  template <class Sim>
  [[nodiscard]] painting_view view(const Sim& sim) const {
    painting_view v = view_of_paper(sim, real(0.5) * spacing);
    v.support = real(1.5) * spacing;  // crisper than the simulation's h = 2 spacings, still smooth on half-spacing cells
    v.max_height = real(0.4) * nozzle_height;
    return v;
  }

  /// Kubelka–Munk settings: the colours' presets over the canvas colour.
  [[nodiscard]] render::km_settings km() const {
    render::km_settings s;
    for (const auto& c : colours) s.pigments.push_back(render::pigments::by_name(c));
    s.paper = canvas_colour;
    s.thickness_scale = thickness_scale;
    return s;
  }

 private:
  std::vector<nozzle> nozzles_;
  painting_totals budget_;
};

}  // namespace scenes

PAINTSPH_NAMESPACE_END
