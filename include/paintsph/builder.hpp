#pragma once
/// @file
/// simulation_builder: describes a scene, validates all of it, and builds a basic_simulation.
///
///   auto sim = paintsph::simulation_builder<>{}.spacing(0.01f).add_wall(...).add_fluid(...).build();
///
/// build() throws config_error naming the field, the value and the valid range for any bad input:
/// NaN or out-of-range settings and materials, shapes thinner than the spacing, shapes that produce no
/// particles, fluid outside the domain, or more concentrations than pigments. try_build() returns the same
/// error as a value, for programs built without exceptions.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "paintsph/core/error.hpp"
#include "paintsph/core/shapes.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/simulation.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace detail {
template <class T>
concept has_validate = requires(const T t) {
  t.validate();
};
template <class T>
void validate_settings(const T& s) {
  if constexpr (has_validate<T>) s.validate();
}

/// Sets the volume of every boundary particle of `b` (m^3): Akinci's psi = 1 / sum_k W_bk over the boundary
/// particles within the support of `kernel` (found with the search Neighbor), capped at the volume of a full lattice
/// neighbourhood of `spacing` (m). Used by build() and testing::policy_harness.
template <class Neighbor, class Kernel>
void compute_boundary_volumes(boundary_set& b, const Kernel& kernel, real spacing, const aabb& domain,
                              const neighbor::periodic_box& periodic) {
  if (b.size() == 0) return;
  Neighbor g;  // the bundle's own search (periodic axes need one that supports them)
  if constexpr (requires { g.index(b.positions, kernel.support(), domain, periodic.axes); })
    g.index(b.positions, kernel.support(), domain, periodic.axes);
  else
    g.index(b.positions, kernel.support(), domain);
  neighbor::neighbor_lists l;
  g.build_self_lists(l);
  // Akinci's psi = 1 / sum_k W_bk, capped at the volume of a full lattice neighbourhood. Akinci's
  // formula is meant for a one-particle-thick boundary; on a lattice-sampled thick wall its surface
  // layer sees only half a neighbourhood and would get up to twice the volume, which makes the fluid
  // beside the wall read about 3% over rho0. The cap makes a resting fluid next to any lattice-aligned
  // wall read rho0 exactly (with h = 2 s only the first wall layer is within the support).
  const real lattice_sum = calibrated_mass(kernel, spacing, real(1));  // = 1 / sum_lattice W
  parallel_for_each(b.size(), [&](std::size_t i) {
    real sum = kernel.value(0);
    for (const std::uint32_t j : l.of(i)) sum += kernel.value(periodic.separation(b.positions[i], b.positions[j]).norm());
    b.volumes[i] = std::min(real(1) / sum, lattice_sum);
  });
}
}  // namespace detail

/// What simulation_builder::try_build() returns: the simulation, or the first error build() would have thrown.
template <class Sim>
struct build_result {
  std::optional<Sim> simulation;      ///< the simulation, when everything was valid
  std::optional<config_error> error;  ///< otherwise the first invalid input: error->field(), error->what()
  /// True when the build succeeded.
  explicit operator bool() const noexcept { return simulation.has_value(); }
};

/// Builder of basic_simulation<P>.
template <class P = policies<>>
class simulation_builder {
 public:
  using simulation_type = basic_simulation<P>;  ///< what build() returns

  /// Particle spacing, m.
  simulation_builder& spacing(real s) {
    settings_.spacing = s;
    return *this;
  }
  /// Kernel support over spacing, dimensionless.
  simulation_builder& smoothing_ratio(real r) {
    settings_.smoothing_ratio = r;
    return *this;
  }
  /// Gravity, m/s^2.
  simulation_builder& gravity(const vec3& g) {
    settings_.gravity = g;
    return *this;
  }
  /// Simulation box, m (default: fitted around all shapes with a margin).
  simulation_builder& domain(const aabb& d) {
    settings_.domain = d;
    domain_set_ = true;
    return *this;
  }
  /// Periodic axes (settings.periodic): a periodic axis needs domain() set with an extent of at least 3 kernel
  /// supports; shapes are wrapped into the domain on it.
  simulation_builder& periodic(bool x, bool y, bool z) {
    settings_.periodic = {x, y, z};
    return *this;
  }
  /// Replaces all scene settings (spacing, dt limits, ...). A domain in `s` with lo == hi (the default, empty box)
  /// is fitted around the shapes; any other domain is used as given, and build() rejects it unless it is finite
  /// with hi - lo >= the spacing on every axis.
  simulation_builder& settings(const simulation_settings& s) {
    settings_ = s;
    domain_set_ = !(s.domain.lo == s.domain.hi);
    return *this;
  }
  /// Number of pigments K carried by every fluid particle (default: the longest material concentration list).
  simulation_builder& pigments(std::size_t k) {
    pigments_ = k;
    pigments_set_ = true;
    return *this;
  }
  /// Lattice jitter as a fraction of the spacing, in [0, 0.5), and its random seed.
  simulation_builder& jitter(real j, std::uint32_t seed = 1) {
    jitter_ = j;
    seed_ = seed;
    return *this;
  }
  /// The task system the simulation's parallel loops run on (a host's job system; core/task_system.hpp), from
  /// build() on; it must outlive the simulation. Default: the calling thread's current one (oneTBB).
  simulation_builder& tasks(task_system& t) {
    tasks_ = &t;
    return *this;
  }
  /// Adds fluid of material m filling shape s, moving at velocity v (m/s).
  simulation_builder& add_fluid(fluid_material m, shape s, const vec3& v = vec3::Zero()) {
    fluids_.push_back({std::move(m), std::move(s), v});
    return *this;
  }
  /// Adds a fluid material with no particles yet, for paint that basic_simulation::add_particles() brings in later
  /// (a brush, a timed drop). Its index is its place among the add_fluid() and add_material() calls.
  simulation_builder& add_material(fluid_material m) {
    fluids_.push_back({std::move(m), shape{}, vec3::Zero(), false});
    return *this;
  }
  /// Adds a static wall filling shape s (use shapes::container for a tank). Give walls two or more
  /// spacings of thickness so that the fluid near them sees a full kernel support.
  simulation_builder& add_wall(shape s) {
    walls_.push_back(std::move(s));
    return *this;
  }
  /// Adds an absorbing sheet of paper material m filling shape s (it is also a wall).
  simulation_builder& add_paper(paper_material m, shape s) {
    papers_.push_back({std::move(m), std::move(s)});
    return *this;
  }
  /// Settings of the pressure policy.
  simulation_builder& pressure(const typename P::pressure_type::settings_type& s) {
    pressure_.settings = s;
    return *this;
  }
  /// Settings of the viscosity policy.
  simulation_builder& viscosity(const typename P::viscosity_type::settings_type& s) {
    viscosity_.settings = s;
    return *this;
  }
  /// Settings of the elasticity policy.
  simulation_builder& elasticity(const typename P::elasticity_type::settings_type& s) {
    elasticity_.settings = s;
    return *this;
  }
  /// Settings of the diffusion policy.
  simulation_builder& diffusion(const typename P::diffusion_type::settings_type& s) {
    diffusion_.settings = s;
    return *this;
  }
  /// Settings of the absorption policy.
  simulation_builder& absorption(const typename P::absorption_type::settings_type& s) {
    absorption_.settings = s;
    return *this;
  }

  /// Settings of the surface tension policy.
  simulation_builder& surface_tension(const typename P::surface_tension_type::settings_type& s) {
    surface_tension_.settings = s;
    return *this;
  }

  /// Validates everything and builds the simulation. Throws config_error (PAINTSPH_THROW: in a translation unit
  /// built without exceptions it goes to the error handler and aborts; try_build() returns it instead).
  [[nodiscard]] simulation_type build() const {
    build_result<simulation_type> r = try_build();
    if (!r) PAINTSPH_THROW config_error(*r.error);
    return std::move(*r.simulation);
  }

  /// Validates everything and builds the simulation, or returns the first error build() would throw (the same
  /// field, value and range) without raising it: for programs built with -fno-exceptions. The builder is not
  /// changed either way. A failed allocation is not caught.
  [[nodiscard]] build_result<simulation_type> try_build() const {
    build_result<simulation_type> r;
#if PAINTSPH_EXCEPTIONS
    try {  // where exceptions are on, also what a user policy's validate() throws
      r.simulation = make(r.error);
    } catch (const config_error& e) {
      r.error = e;
    }
#else
    r.simulation = make(r.error);
#endif
    return r;
  }

 private:
  // Makes the simulation, or records the first error in `err` and returns nothing. While it validates, the
  // validate() functions record into `err` and go on (detail::error_capture(); they only read), and each stage
  // stops once an error is recorded; it builds only from valid input, with the capture off.
  std::optional<simulation_type> make(std::optional<config_error>& err) const {
    const task_scope scope(tasks_);
    const auto fail = [&](config_error e) -> std::optional<simulation_type> {
      detail::keep_first(err, std::move(e));
      return std::nullopt;
    };
    simulation_settings s = settings_;
    std::size_t k = pigments_;
    std::vector<fluid_material> materials;
    std::vector<paper_material> papers;
    std::vector<std::vector<vec3>> fluid_pts(fluids_.size()), wall_pts(walls_.size()), paper_pts(papers_.size());
    {
      capture_errors capture(err);
      s.validate();
      detail::validate_settings(pressure_.settings);
      detail::validate_settings(viscosity_.settings);
      detail::validate_settings(elasticity_.settings);
      detail::validate_settings(diffusion_.settings);
      detail::validate_settings(absorption_.settings);
      detail::validate_settings(surface_tension_.settings);
      std::vector<material_parameter_spec> specs;  // the per-material parameters the bundle's policies declare
      detail::collect_material_parameters<typename P::pressure_type>(specs);
      detail::collect_material_parameters<typename P::viscosity_type>(specs);
      detail::collect_material_parameters<typename P::elasticity_type>(specs);
      detail::collect_material_parameters<typename P::diffusion_type>(specs);
      detail::collect_material_parameters<typename P::absorption_type>(specs);
      detail::collect_material_parameters<typename P::surface_tension_type>(specs);
      detail::validate_parameter_specs(specs);
      validate::in_range("builder.jitter", jitter_, real(0), real(0.49));
      if (err) return std::nullopt;
      if (fluids_.empty()) return fail(config_error("builder.fluids", "none", "at least one add_fluid() or add_material() call"));
      if (auto e = simulation_type::periodic_error(s)) return fail(std::move(*e));

      if (!pigments_set_)
        for (const auto& f : fluids_) k = std::max(k, f.material.concentrations.size());
      validate::in_range("builder.pigments", k, std::size_t{0}, std::size_t{64});
      if (err) return std::nullopt;

      for (std::size_t i = 0; i < fluids_.size(); ++i) {
        const std::string where = "fluid[" + std::to_string(i) + "]";
        fluids_[i].material.validate(where);
        validate::finite(where + ".velocity", fluids_[i].velocity);
        if (err) return std::nullopt;
        if (fluids_[i].material.concentrations.size() > k)
          return fail(config_error(where + ".concentrations", fmt::format("{} values", fluids_[i].material.concentrations.size()),
                                   fmt::format("at most pigments = {} values", k)));
        materials.push_back(fluids_[i].material);
        detail::resolve_material_parameters(materials.back(), specs, where);
        if (err) return std::nullopt;
      }
      if (materials.size() > 65535)
        return fail(config_error("builder.fluids", std::to_string(materials.size()), "at most 65535 materials"));
      for (std::size_t i = 0; i < papers_.size(); ++i) {
        papers_[i].material.validate("paper[" + std::to_string(i) + "]");
        if (err) return std::nullopt;
        papers.push_back(papers_[i].material);
      }

      // Sample every shape (counting against settings.max_particles before and after each).
      std::size_t total = 0;
      std::optional<aabb> all;
      const auto cover = [&](const aabb& b) { all = all ? all->merged(b) : b; };
      for (std::size_t i = 0; i < fluids_.size(); ++i) {
        if (!fluids_[i].sampled) continue;
        if (!sample_checked("fluid[" + std::to_string(i) + "]", fluids_[i].region, s, jitter_, seed_ + static_cast<std::uint32_t>(i), total,
                            fluid_pts[i], err))
          return std::nullopt;
        cover(fluids_[i].region.bounds);
      }
      for (std::size_t i = 0; i < walls_.size(); ++i) {
        if (!sample_checked("wall[" + std::to_string(i) + "]", walls_[i], s, 0, 0, total, wall_pts[i], err)) return std::nullopt;
        cover(walls_[i].bounds);
      }
      for (std::size_t i = 0; i < papers_.size(); ++i) {
        if (!sample_checked("paper[" + std::to_string(i) + "].shape", papers_[i].region, s, 0, 0, total, paper_pts[i], err))
          return std::nullopt;
        cover(papers_[i].region.bounds);
      }
      if (!domain_set_ && !all)
        return fail(config_error("settings.domain", "not set, and no shape to size it from",
                                 "a domain (settings().domain) when every fluid comes from add_material()"));
      if (!domain_set_) {
        const real margin = std::max(real(4) * s.support(), real(0.25) * all->size().maxCoeff());
        s.domain = all->inflated(margin);
      }
      validate::finite("settings.domain.lo", s.domain.lo);
      validate::finite("settings.domain.hi", s.domain.hi);
      if (err) return std::nullopt;
      for (int a = 0; a < 3; ++a)
        if (!(s.domain.hi[a] - s.domain.lo[a] >= s.spacing))
          return fail(
              config_error(fmt::format("settings.domain ({} axis)", "xyz"[a]),
                           fmt::format("[{}, {}] m, an extent of {} m", s.domain.lo[a], s.domain.hi[a], s.domain.hi[a] - s.domain.lo[a]),
                           fmt::format("hi - lo >= the spacing {} m on every axis", s.spacing)));
      if constexpr (requires { P::neighbor_type::cells_needed(s.domain, s.support()); })
        if (P::neighbor_type::cells_needed(s.domain, s.support()) > neighbor::max_cells)
          return fail(config_error("settings.domain",
                                   fmt::format("extent ({}, {}, {}) m", s.domain.size().x(), s.domain.size().y(), s.domain.size().z()),
                                   fmt::format("at most {} grid cells of the support {} m", neighbor::max_cells, s.support())));
    }

    // On periodic axes the sampled shapes are wrapped into the domain (a shape may straddle a periodic face).
    const auto wrap = neighbor::periodic_box::make(s.domain, s.periodic);
    if (wrap.any)
      for (auto* group : {&fluid_pts, &wall_pts, &paper_pts})
        for (auto& pts : *group)
          for (vec3& p : pts) p = wrap.wrap(p);
    for (std::size_t i = 0; i < fluids_.size(); ++i)
      for (const vec3& p : fluid_pts[i])
        if (!s.domain.contains(p))
          return fail(config_error("fluid[" + std::to_string(i) + "].shape",
                                   fmt::format("a particle at ({}, {}, {}) m", p.x(), p.y(), p.z()),
                                   "every fluid particle inside settings.domain"));

    const typename P::kernel_type kernel(s.support());
    particle_set fluid(k);
    for (std::size_t i = 0; i < fluids_.size(); ++i) {
      const auto& f = fluids_[i];
      const real mass = calibrated_mass(kernel, s.spacing, f.material.rest_density);
      for (const vec3& p : fluid_pts[i]) {
        const std::size_t idx = fluid.add(p, mass, static_cast<std::uint16_t>(i));
        fluid.velocities()[idx] = f.velocity;
        const auto c = fluid.concentration(idx);
        for (std::size_t q = 0; q < f.material.concentrations.size(); ++q) c[q] = f.material.concentrations[q];
      }
    }
    boundary_set boundary;
    boundary.pigment_count = k;
    for (const auto& w : wall_pts)
      for (const vec3& p : w) boundary.add(p, boundary_kind::wall);
    for (std::size_t i = 0; i < paper_pts.size(); ++i)
      for (const vec3& p : paper_pts[i]) boundary.add(p, boundary_kind::paper, static_cast<std::uint16_t>(i));
    detail::compute_boundary_volumes<typename P::neighbor_type>(boundary, kernel, s.spacing, s.domain, wrap);

    std::optional<simulation_type> made(std::in_place, s, std::move(materials), std::move(papers), std::move(fluid), std::move(boundary));
    simulation_type& sim = *made;
    sim.pressure_ = pressure_;
    sim.viscosity_ = viscosity_;
    sim.elasticity_ = elasticity_;
    sim.diffusion_ = diffusion_;
    sim.absorption_ = absorption_;
    sim.surface_tension_ = surface_tension_;
    sim.set_task_system(tasks_);
    sim.add_policy_fields();
    sim.refresh();
    return made;
  }

  // Points validate::reject() at an error slot for the scope (the previous slot is put back after).
  class capture_errors {
   public:
    explicit capture_errors(std::optional<config_error>& slot) noexcept : outer_(detail::error_capture()) {
      detail::error_capture() = &slot;
    }
    capture_errors(const capture_errors&) = delete;
    capture_errors& operator=(const capture_errors&) = delete;
    ~capture_errors() { detail::error_capture() = outer_; }

   private:
    std::optional<config_error>* outer_;
  };

  struct fluid_entry {
    fluid_material material;
    paintsph::shape region;
    vec3 velocity;
    bool sampled = true;  // false: add_material(), no particles at build
  };
  struct paper_entry {
    paper_material material;
    paintsph::shape region;
  };

  // Samples a shape into `pts`, counting against settings.max_particles; false (the first error in `err`) when
  // the shape is invalid or too large. Sizes are checked before any point is made.
  static bool sample_checked(const std::string& where, const shape& sh, const simulation_settings& settings, real jitter,
                             std::uint32_t seed, std::size_t& total, std::vector<vec3>& pts, std::optional<config_error>& err) {
    const real spacing = settings.spacing;
    const std::size_t limit = settings.max_particles;
    const auto fail = [&](config_error e) {
      detail::keep_first(err, std::move(e));
      return false;
    };
    validate::finite(where + ".bounds.lo", sh.bounds.lo);
    validate::finite(where + ".bounds.hi", sh.bounds.hi);
    if (err) return false;
    const auto too_many = [&](const std::string& what) {
      return config_error(where + " (" + sh.name + ")", what + fmt::format(" beside {} particles of the shapes before it", total),
                          fmt::format("a scene of at most settings.max_particles = {} particles", limit));
    };
    if (sh.points.empty() && sh.inside && !sh.lattice) {  // sample() visits every lattice point of the bounds
      double n = 1;
      for (int a = 0; a < 3; ++a)
        n *= std::max(0.0, std::floor(static_cast<double>(sh.bounds.size()[a]) / static_cast<double>(spacing) + 1e-3));
      if (n + static_cast<double>(total) > static_cast<double>(limit))
        return fail(too_many(fmt::format("{:.3g} lattice points in its bounding box at spacing {} m", n, spacing)));
    }
    if (sh.points.size() > limit - std::min(limit, total)) return fail(too_many(fmt::format("{} points", sh.points.size())));
    if (sh.points.empty()) {
      const vec3 e = sh.bounds.size();
      if (e.minCoeff() < spacing)
        return fail(config_error(where + " (" + sh.name + ")", fmt::format("smallest extent {} m", e.minCoeff()),
                                 fmt::format("at least the spacing {} m on every axis", spacing)));
    }
    pts = shapes::sample(sh, spacing, jitter, seed);
    if (pts.empty())
      return fail(config_error(where + " (" + sh.name + ")", "0 particles", "a shape that holds at least one lattice point"));
    if (pts.size() > limit - std::min(limit, total)) return fail(too_many(fmt::format("{} particles", pts.size())));
    total += pts.size();
    for (const auto& p : pts) validate::finite(where + ".points", p);
    return !err;
  }

  simulation_settings settings_;
  bool domain_set_ = false, pigments_set_ = false;
  std::size_t pigments_ = 0;
  real jitter_ = 0;
  std::uint32_t seed_ = 1;
  task_system* tasks_ = nullptr;
  std::vector<fluid_entry> fluids_;
  std::vector<shape> walls_;
  std::vector<paper_entry> papers_;
  typename P::pressure_type pressure_;
  typename P::viscosity_type viscosity_;
  typename P::elasticity_type elasticity_;
  typename P::diffusion_type diffusion_;
  typename P::absorption_type absorption_;
  typename P::surface_tension_type surface_tension_;
};

PAINTSPH_NAMESPACE_END
