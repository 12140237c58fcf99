#pragma once
/// @file
/// basic_simulation: one scene of fluid particles among wall and paper particles, advanced by the
/// policies it is composed of. Build it with simulation_builder (builder.hpp).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/core/state_archive.hpp"
#include "paintsph/core/task_system.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/forces/viscosity.hpp"
#include "paintsph/neighbor/pair_sums.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/policies.hpp"
#include "paintsph/pressure/pcisph.hpp"
#include "paintsph/step_context.hpp"
#include "paintsph/step_report.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// The policy bundle: one type per slot. The defaults are what simulation (the alias) uses.
template <class Neighbor = neighbor::uniform_grid, class Pressure = pressure::pcisph, class Viscosity = viscosity::explicit_laplacian,
          class Elasticity = elasticity::none, class Diffusion = diffusion::none, class Absorption = absorption::none,
          class Kernel = kernels::cubic_spline, class SurfaceTension = surface_tension::none>
struct policies {
  using neighbor_type = Neighbor;      ///< neighbour search
  using pressure_type = Pressure;      ///< pressure solver
  using viscosity_type = Viscosity;    ///< viscosity
  using elasticity_type = Elasticity;  ///< elastic strain and plasticity
  using diffusion_type = Diffusion;    ///< pigment diffusion
  using absorption_type = Absorption;  ///< paper absorption
  using kernel_type = Kernel;          ///< smoothing kernel
  /// surface tension (cohesion, curvature, adhesion)
  using surface_tension_type = SurfaceTension;

  /// This bundle with the neighbour search replaced (the other slots kept), e.g.
  /// `policies<>::with_pressure<pressure::dfsph>::with_absorption<absorption::lucas_washburn>`.
  template <class T>
  using with_neighbor = policies<T, Pressure, Viscosity, Elasticity, Diffusion, Absorption, Kernel, SurfaceTension>;
  /// This bundle with the pressure solver replaced.
  template <class T>
  using with_pressure = policies<Neighbor, T, Viscosity, Elasticity, Diffusion, Absorption, Kernel, SurfaceTension>;
  /// This bundle with the viscosity replaced.
  template <class T>
  using with_viscosity = policies<Neighbor, Pressure, T, Elasticity, Diffusion, Absorption, Kernel, SurfaceTension>;
  /// This bundle with the elasticity replaced.
  template <class T>
  using with_elasticity = policies<Neighbor, Pressure, Viscosity, T, Diffusion, Absorption, Kernel, SurfaceTension>;
  /// This bundle with the diffusion replaced.
  template <class T>
  using with_diffusion = policies<Neighbor, Pressure, Viscosity, Elasticity, T, Absorption, Kernel, SurfaceTension>;
  /// This bundle with the absorption replaced.
  template <class T>
  using with_absorption = policies<Neighbor, Pressure, Viscosity, Elasticity, Diffusion, T, Kernel, SurfaceTension>;
  /// This bundle with the kernel replaced.
  template <class T>
  using with_kernel = policies<Neighbor, Pressure, Viscosity, Elasticity, Diffusion, Absorption, T, SurfaceTension>;
  /// This bundle with the surface tension replaced.
  template <class T>
  using with_surface_tension = policies<Neighbor, Pressure, Viscosity, Elasticity, Diffusion, Absorption, Kernel, T>;
};

/// Scene-wide settings (units in each comment). The builder fills and validates them.
struct simulation_settings {
  real spacing = real(0.01);               ///< particle spacing s, m, in [1e-6, 10]
  real smoothing_ratio = 2;                ///< kernel support h / s, in [1.2, 4]
  vec3 gravity = vec3(0, real(-9.81), 0);  ///< m/s^2, each component finite
  aabb domain;                             ///< simulation box, m; left empty, the builder fits it around the shapes
  real cfl = real(0.2);                    ///< CFL limit dt <= cfl * h / v_max (h = support), in (0, 1]
  real force_factor = real(0.1);           ///< force limit dt <= force_factor * sqrt(h / |a|_max), in (0, 1]
  real min_dt = real(1e-6);                ///< smallest sub-step, s, in (0, max_dt]
  real max_dt = real(0.005);               ///< largest sub-step, s, in [min_dt, 1]
  real fixed_dt = 0;                       ///< if > 0, every sub-step is this long (no adaptivity), s, in [0, 1]
  /// No sub-step is shorter than this fraction of the step the limits allow (or of fixed_dt); a shorter frame or
  /// frame end is carried into the next advance() call (step_report::frame_carried), in [0.01, 1].
  real min_substep_fraction = real(0.5);
  std::size_t max_substeps = 20000;   ///< per advance() call; reaching it sets frame_incomplete, in [1, 1e7]
  std::size_t reorder_interval = 25;  ///< sort particles into cell order every this many sub-steps (0 = never)
  /// Most particles (fluid plus boundary) the scene may hold, in [1, 4294967295] (particle ids are 32-bit). build()
  /// checks each shape's lattice count against it before sampling (an inside-test shape counts every lattice point of
  /// its bounding box) and add_particles() checks the new total, so that a scene asking for 1e9 particles fails with a
  /// config_error naming this field instead of std::bad_alloc or the out-of-memory killer. Raise it for bigger scenes
  /// (about 0.5 to 1 kB of memory per particle).
  std::size_t max_particles = 100'000'000;
  /// What happens to a fluid particle that leaves `domain` (a splash over a tray wall, a stream off the canvas):
  /// false keeps it (it falls on, sets step_report::particles_left_domain, and its speed can shrink the CFL step);
  /// true removes it at the end of the sub-step it left in and counts it in step_report::removed_outside.
  bool remove_outside = false;
  /// Kinematic boundaries: when true, every sub-step moves each boundary particle by dt times its velocity
  /// (boundary_set::velocities), so a plate, a tray or a brush given a velocity moves and pushes the fluid. When
  /// false, boundary particles stay where they are unless the user moves them between advance() calls. Either
  /// way the boundary neighbour grid is re-indexed whenever boundary positions changed since it was last built.
  bool move_boundaries = false;
  /// Periodic axes (x, y, z): on a periodic axis a particle leaving the domain at one face re-enters at the opposite
  /// one, the neighbour search wraps, and every pair separation is the nearest image. Fluid positions (and boundary
  /// positions moved by move_boundaries) are wrapped into [domain.lo, domain.hi) after each sub-step; the builder
  /// wraps the sampled shapes. A periodic axis needs `domain` set explicitly with an extent of at least
  /// 3 kernel supports; shapes should span it in whole spacings (box [lo, hi] with hi - lo = n spacings) so that
  /// the lattice continues across the face. Default: none.
  neighbor::periodic_axes periodic{};

  /// Kernel support h, m.
  [[nodiscard]] real support() const noexcept { return smoothing_ratio * spacing; }
  /// Throws config_error for any field out of range.
  void validate() const {
    validate::in_range("settings.spacing", spacing, real(1e-6), real(10));
    validate::in_range("settings.smoothing_ratio", smoothing_ratio, real(1.2), real(4));
    validate::finite("settings.gravity", gravity);
    validate::in_range("settings.cfl", cfl, real(1e-4), real(1));
    validate::in_range("settings.force_factor", force_factor, real(1e-4), real(1));
    validate::in_range("settings.max_dt", max_dt, real(1e-9), real(1));
    validate::in_range("settings.min_dt", min_dt, real(1e-12), max_dt);
    validate::in_range("settings.fixed_dt", fixed_dt, real(0), real(1));
    validate::in_range("settings.min_substep_fraction", min_substep_fraction, real(0.01), real(1));
    validate::in_range("settings.max_substeps", max_substeps, std::size_t{1}, std::size_t{10000000});
    validate::in_range("settings.max_particles", max_particles, std::size_t{1}, std::size_t{4294967295});
    for (int a = 0; a < 3; ++a) {
      if (!periodic[static_cast<std::size_t>(a)]) continue;
      const std::string field = fmt::format("settings.periodic[{}] ({})", a, "xyz"[a]);
      const real extent = domain.hi[a] - domain.lo[a];
      if (!(std::isfinite(extent) && extent >= 3 * support()))
        validate::reject(
            config_error(field, fmt::format("true with a domain extent of {} m on that axis", extent),
                         fmt::format("settings.domain set explicitly with an extent of at least 3 kernel supports ({} m)", 3 * support())));
    }
  }
};

/// A simulation composed of the policies in P (a policies<...> bundle).
template <class P = policies<>>
requires neighbor::neighbor_search<typename P::neighbor_type> && sph_kernel<typename P::kernel_type> &&
    pressure_policy<typename P::pressure_type, step_context<typename P::kernel_type>> &&
    step_policy<typename P::viscosity_type, step_context<typename P::kernel_type>> &&
    step_policy<typename P::elasticity_type, step_context<typename P::kernel_type>> &&
    step_policy<typename P::diffusion_type, step_context<typename P::kernel_type>> &&
    step_policy<typename P::absorption_type, step_context<typename P::kernel_type>> &&
    step_policy<typename P::surface_tension_type, step_context<typename P::kernel_type>>
class basic_simulation {
 public:
  using policies_type = P;                              ///< the bundle
  using kernel_type = typename P::kernel_type;          ///< smoothing kernel
  using context_type = step_context<kernel_type>;       ///< what policies see
  using pressure_type = typename P::pressure_type;      ///< pressure slot
  using viscosity_type = typename P::viscosity_type;    ///< viscosity slot
  using elasticity_type = typename P::elasticity_type;  ///< elasticity slot
  using diffusion_type = typename P::diffusion_type;    ///< diffusion slot
  using absorption_type = typename P::absorption_type;  ///< absorption slot
  /// surface tension slot
  using surface_tension_type = typename P::surface_tension_type;
  /// True when the pressure slot solves a constraint (its acceleration holds the density at the chosen dt, as
  /// pcisph and dfsph do) rather than applying an explicit force (wcsph, clavet_relaxation).
  static constexpr bool constraint_pressure = requires { requires pressure_type::constraint_solver; };

  /// Use simulation_builder; this constructor takes already validated parts.
  basic_simulation(simulation_settings s, std::vector<fluid_material> materials, std::vector<paper_material> papers, particle_set fluid,
                   boundary_set boundary)
      : settings_(s),
        materials_(std::move(materials)),
        papers_(std::move(papers)),
        fluid_(std::move(fluid)),
        boundary_(std::move(boundary)),
        kernel_(s.support()) {
    periodic_ = neighbor::periodic_box::make(settings_.domain, settings_.periodic);
    removed_.pigment.assign(fluid_.pigment_count(), 0.0);  // sized once: removing and rolling back then allocate nothing
    snapshot_removed_ = removed_;
    if (auto e = periodic_error(settings_)) PAINTSPH_THROW std::move(*e);
    if (boundary_.size() > 0) index_boundary();
  }

  /// Runs this simulation's parallel loops on `tasks` (a host's job system; core/task_system.hpp), which must
  /// outlive the simulation or the next call of this function; null (the default) uses the task system current
  /// on the calling thread (oneTBB unless a task_scope says otherwise). Results do not depend on the choice.
  void set_task_system(task_system* tasks) noexcept { tasks_ = tasks; }
  /// The task system set with set_task_system(), or null.
  [[nodiscard]] task_system* tasks() const noexcept { return tasks_; }

  /// Advances the simulation by frame_dt seconds in adaptive sub-steps (or settings.fixed_dt ones).
  /// Never throws on physics trouble: the report carries flags. If the state becomes non-finite, it is
  /// rolled back to where it was at the start of this call and non_finite_state is set. A frame_dt that is
  /// NaN, infinite, zero or negative steps nothing and sets invalid_frame_dt.
  ///
  /// Frames of any positive length are safe: no sub-step is shorter than settings.min_substep_fraction times the
  /// step the stability limits allow (a pressure solver asked to hold the density over a far shorter step kicks
  /// the particles: one 1e-8 s frame turned water at rest into particles at 2,880 m/s). A frame, or the end of
  /// one, shorter than that is carried into the next advance() call (frame_carried is set): time() includes the
  /// carried time, and the particles show the state carried_time() seconds before it.
  ///
  /// `limits` caps this call beside the settings (a game's frame budget): at most limits.max_substeps sub-steps,
  /// and no new sub-step once limits.max_seconds of wall time have passed (the first always runs). A frame cut
  /// short sets frame_incomplete and drops the rest of the frame (time() advances by step_report::simulated).
  /// Throws config_error, before changing anything, when limits.max_seconds is NaN, negative or above 1e6.
  step_report advance(double frame_dt, const advance_limits& limits = {}) {
    const auto start = std::chrono::steady_clock::now();
    const task_scope scope(tasks_);
    validate::in_range("advance_limits.max_seconds", limits.max_seconds, 0.0, 1e6);
    step_report r;
    if (!(std::isfinite(frame_dt) && frame_dt > 0)) {
      r.invalid_frame_dt = true;
      return r;
    }
    const std::size_t max_substeps =
        limits.max_substeps > 0 ? std::min(limits.max_substeps, settings_.max_substeps) : settings_.max_substeps;
    const auto finish = [&] { r.times.total = seconds_since(start); };
    // The roll-back state. Copy assignment reuses the snapshot's arrays, so after the first frame this allocates
    // nothing while the particle count does not grow. It is the whole state because a sub-step can change any
    // field and the particle count (absorption, remove_outside); it costs little next to the frame it guards: 19-41
    // us for the 2,000-particle dam break with its 20,508 wall particles, 0.03-0.04% of a 58-93 ms frame on a
    // 2-core Xeon (tests/allocation "[rollback_cost]"), of which copying positions and velocities alone is 0.6 us.
    snapshot_ = fluid_;
    snapshot_boundary_ = boundary_;
    snapshot_removed_ = removed_;
    snapshot_policies_.clear();
    state_writer policy_writer(snapshot_policies_);
    policy_state(policy_writer);
    const double carried = carried_;
    // Time is accumulated in double so that a frame of many sub-steps ends exactly, without a sliver
    // of a last step (a float clock at t = 2 s has 2e-7 s of rounding).
    const double t_end = time_ + carried_ + frame_dt;
    double t = time_;
    carried_ = 0;
    while (t_end - t > 1e-12 * std::max(1.0, t_end)) {
      if (r.substeps >= max_substeps || (limits.max_seconds > 0 && r.substeps > 0 && seconds_since(start) >= limits.max_seconds)) {
        r.frame_incomplete = true;
        break;
      }
      const double remaining = t_end - t;
      double dt = static_cast<double>(settings_.fixed_dt > 0 ? settings_.fixed_dt : choose_dt(r));
      if (remaining < static_cast<double>(settings_.min_substep_fraction) * dt) {
        carried_ = remaining;
        r.frame_carried = true;
        break;
      }
      // The rest of the frame in equal sub-steps: a constraint solver's cold-started pressure scales as 1 / dt^2,
      // so a frame of 3 x 2.26 + 2 x 1.61 ms kicked a resting column at every short step (docs/architecture.md).
      if (dt < remaining * (1 - 1e-6))
        dt = remaining / std::ceil(remaining / dt * (1 - 1e-6));
      else
        dt = remaining;
      substep(static_cast<real>(dt), static_cast<real>(t), r);
      if (!state_finite()) {
        fluid_ = snapshot_;
        boundary_ = snapshot_boundary_;
        removed_ = snapshot_removed_;
        state_reader policy_reader(snapshot_policies_);
        policy_state(policy_reader);
        carried_ = carried;
        r.non_finite_state = true;
        r.simulated = 0;
        finish();
        return r;
      }
      t += dt;
      r.simulated += static_cast<real>(dt);
    }
    time_ = t;
    r.particles_left_domain = r.particles_outside > 0;
    finish();
    return r;
  }

  /// Simulated time, s: the double clock of the frames advanced so far, including a carried remainder.
  [[nodiscard]] double time() const noexcept { return time_ + carried_; }
  /// Time carried into the next advance() call because it was shorter than the shortest sub-step allowed, s
  /// (the particles show the state at time() - carried_time()).
  [[nodiscard]] double carried_time() const noexcept { return carried_; }
  /// What settings.remove_outside has removed since the simulation was built: particles, mass, volume and
  /// pigment (step_report::removed_outside counts one call's particles).
  [[nodiscard]] const removed_contents& removed_outside() const noexcept { return removed_; }
  /// Fluid particles (read every frame, zero copy; spans valid until the next advance()).
  [[nodiscard]] const particle_set& particles() const noexcept { return fluid_; }
  /// Fluid particles, writable between advance() calls (e.g. to set velocities).
  [[nodiscard]] particle_set& particles() noexcept { return fluid_; }
  /// Wall and paper particles.
  [[nodiscard]] const boundary_set& boundary() const noexcept { return boundary_; }
  /// Wall and paper particles, writable (e.g. to move a plate: set velocities).
  [[nodiscard]] boundary_set& boundary() noexcept { return boundary_; }
  /// Fluid materials, indexed by particle_set::materials().
  [[nodiscard]] std::span<const fluid_material> materials() const noexcept { return materials_; }
  /// Paper materials, indexed by boundary_set::papers.
  [[nodiscard]] std::span<const paper_material> papers() const noexcept { return papers_; }
  /// Settings in force.
  [[nodiscard]] const simulation_settings& settings() const noexcept { return settings_; }
  /// The kernel (support h = settings().support()).
  [[nodiscard]] const kernel_type& kernel() const noexcept { return kernel_; }
  /// Fluid -> fluid neighbour lists of the last sub-step.
  [[nodiscard]] const neighbor::neighbor_lists& fluid_neighbors() const noexcept { return ff_; }
  /// Policy objects, to read their state or change their settings between advance() calls.
  [[nodiscard]] pressure_type& pressure_policy() noexcept { return pressure_; }
  [[nodiscard]] viscosity_type& viscosity_policy() noexcept { return viscosity_; }                 ///< viscosity slot
  [[nodiscard]] elasticity_type& elasticity_policy() noexcept { return elasticity_; }              ///< elasticity slot
  [[nodiscard]] diffusion_type& diffusion_policy() noexcept { return diffusion_; }                 ///< diffusion slot
  [[nodiscard]] absorption_type& absorption_policy() noexcept { return absorption_; }              ///< absorption slot
  [[nodiscard]] const absorption_type& absorption_policy() const noexcept { return absorption_; }  ///< read-only
  [[nodiscard]] const diffusion_type& diffusion_policy() const noexcept { return diffusion_; }     ///< read-only
  /// surface tension slot
  [[nodiscard]] surface_tension_type& surface_tension_policy() noexcept { return surface_tension_; }
  /// surface tension slot, read-only
  [[nodiscard]] const surface_tension_type& surface_tension_policy() const noexcept { return surface_tension_; }

  /// Adds fluid particles of an existing material at run time (emitters, pours), between advance()
  /// calls. Each gets the material's calibrated mass and initial concentrations, velocity `v` (m/s), a
  /// new stable id, and zero strain and penetration. Throws config_error, leaving the particles as they
  /// were, when the material index is unknown, a position is non-finite or outside the domain, or the new
  /// total would exceed settings.max_particles.
  /// Returns the index of the first new particle.
  std::size_t add_particles(std::uint16_t material, std::span<const vec3> positions, const vec3& v = vec3::Zero()) {
    if (material >= materials_.size())
      PAINTSPH_THROW config_error("add_particles.material", std::to_string(material), fmt::format("an index below {}", materials_.size()));
    validate::finite("add_particles.velocity", v);
    if (positions.size() > settings_.max_particles - std::min(settings_.max_particles, fluid_.size() + boundary_.size()))
      PAINTSPH_THROW config_error(
          "add_particles.positions",
          fmt::format("{} new particles beside {} fluid and {} boundary ones", positions.size(), fluid_.size(), boundary_.size()),
          fmt::format("a total of at most settings.max_particles = {}", settings_.max_particles));
    for (const vec3& p : positions) {
      validate::finite("add_particles.positions", p);
      if (!settings_.domain.contains(p))
        PAINTSPH_THROW config_error("add_particles.positions", fmt::format("({}, {}, {}) m", p.x(), p.y(), p.z()),
                                    "a point inside settings.domain");
    }
    const fluid_material& m = materials_[material];
    const real mass = particle_mass(material);
    const std::size_t first = fluid_.size();
    fluid_.reserve(first + positions.size());
    for (const vec3& p : positions) {
      const std::size_t i = fluid_.add(p, mass, material);
      fluid_.velocities()[i] = v;
      const auto c = fluid_.concentration(i);
      for (std::size_t q = 0; q < m.concentrations.size() && q < c.size(); ++q) c[q] = m.concentrations[q];
    }
    return first;
  }

  /// Mass of one particle of a material: rho0 calibrated so a resting lattice reads rho0, kg. Throws config_error
  /// ("particle_mass.material") for an unknown material index.
  [[nodiscard]] real particle_mass(std::uint16_t material) const {
    if (material >= materials_.size())
      PAINTSPH_THROW config_error("particle_mass.material", std::to_string(material), fmt::format("an index below {}", materials_.size()));
    return calibrated_mass(kernel_, settings_.spacing, materials_[material].rest_density);
  }

  /// Recomputes neighbour lists and densities for the current positions (done by every sub-step; call it
  /// to read consistent densities after editing particles).
  void refresh() {
    const task_scope scope(tasks_);
    update_neighbors();
    compute_density();
  }

  /// Format of save_state(); restore_state() refuses data of another format.
  // 2: classes with padding are saved member by member; 3: removed_outside(); 4: absorption_statistics::lifted_pigment;
  // 5: the paper map's dried layers (glazing); 6: the interval clocks of the absorption and diffusion policies (settings.interval)
  static constexpr std::uint32_t state_format = 6;

  /// Appends the state to `out` (a kept buffer's capacity is reused): the fluid and boundary particles (every
  /// field), the clock, the carried time, the sub-step counter, and the state every policy carries from one
  /// sub-step to the next (warm starts, springs, the paper's Washburn fronts and deposits), after a header with the
  /// format, the precision and the policy bundle. Settings and materials are not saved: they come from the builder.
  /// Emitters (nozzle) and drag handles are the caller's objects and are not part of it.
  void save_state(std::vector<std::byte>& out) const {
    state_writer w(out);
    w(state_magic, state_format, std::uint32_t{sizeof(real)}, bundle_hash(), static_cast<std::uint64_t>(materials_.size()),
      static_cast<std::uint64_t>(papers_.size()));
    const_cast<basic_simulation&>(*this).state(w);  // state() lists the members; the writer only reads them
  }
  /// The state as a new buffer (see save_state(out)).
  [[nodiscard]] std::vector<std::byte> save_state() const {
    std::vector<std::byte> out;
    save_state(out);
    return out;
  }
  /// Writes the state to a binary stream: its length in bytes (8 bytes, little-endian on the usual platforms: the
  /// machine's std::uint64_t) and then the bytes of save_state(), so that a checkpoint can sit among other data
  /// in a file. Throws config_error ("checkpoint.stream") when the stream fails.
  void save_state(std::ostream& out) const {
    std::vector<std::byte> bytes;
    save_state(bytes);
    const std::uint64_t n = bytes.size();
    out.write(reinterpret_cast<const char*>(&n), sizeof n);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out)
      PAINTSPH_THROW config_error("checkpoint.stream", fmt::format("a stream that failed while writing {} bytes", n + sizeof n),
                                  "a writable stream");
  }
  /// Reads one checkpoint written by save_state(std::ostream&) (its length, then its bytes; the stream is left
  /// just after it) and restores it as restore_state(bytes) does. Throws config_error ("checkpoint.stream" for a
  /// stream that ends early or fails, the errors of restore_state() otherwise) and then leaves this simulation
  /// exactly as it was.
  void restore_state(std::istream& in) {
    std::uint64_t n = 0;
    in.read(reinterpret_cast<char*>(&n), sizeof n);
    if (!in)
      PAINTSPH_THROW config_error("checkpoint.stream", "a stream without a checkpoint length", "the output of save_state(std::ostream&)");
    // Read in pieces, so that a corrupt length fails at the end of the stream instead of asking for its size at once.
    std::vector<std::byte> bytes;
    constexpr std::uint64_t piece = std::uint64_t{1} << 20;
    while (bytes.size() < n) {
      const std::size_t at = bytes.size();
      const auto more = static_cast<std::size_t>(std::min<std::uint64_t>(piece, n - at));
      bytes.resize(at + more);
      in.read(reinterpret_cast<char*>(bytes.data() + at), static_cast<std::streamsize>(more));
      if (!in)
        PAINTSPH_THROW config_error(
            "checkpoint.stream",
            fmt::format("a stream that ended after {} of the {} bytes of its checkpoint", at + static_cast<std::size_t>(in.gcount()), n),
            "the output of save_state(std::ostream&)");
    }
    restore_state(std::span<const std::byte>(bytes));
  }
  /// Restores a state saved by save_state() of a simulation built the same way (same policies, precision and
  /// numbers of materials and papers): after it, advance() continues bitwise as the saved simulation did. Throws
  /// config_error naming "checkpoint..." for data of another format, precision or policy bundle, truncated or
  /// inconsistent data, and then leaves this simulation exactly as it was.
  void restore_state(std::span<const std::byte> data) {
    state_reader rd(data);
    std::uint64_t magic = 0, bundle = 0, materials = 0, papers = 0;
    std::uint32_t format = 0, precision = 0;
    rd(magic, format, precision, bundle, materials, papers);
    if (magic != state_magic)
      PAINTSPH_THROW config_error("checkpoint", "data without the paintsph state header", "the output of save_state()");
    if (format != state_format)
      PAINTSPH_THROW config_error("checkpoint.format", std::to_string(format), fmt::format("format {} (this build's)", state_format));
    if (precision != sizeof(real))
      PAINTSPH_THROW config_error("checkpoint.precision", fmt::format("{}-byte reals", precision),
                                  fmt::format("{}-byte reals (PAINTSPH_DOUBLE of this build)", sizeof(real)));
    if (bundle != bundle_hash())
      PAINTSPH_THROW config_error("checkpoint.policies", fmt::format("policy bundle {:#018x}", bundle),
                                  fmt::format("this simulation's bundle {:#018x} (the same policies in every slot)", bundle_hash()));
    if (materials != materials_.size() || papers != papers_.size())
      PAINTSPH_THROW config_error("checkpoint.materials", fmt::format("{} fluid materials and {} papers", materials, papers),
                                  fmt::format("this simulation's {} and {}", materials_.size(), papers_.size()));
    std::vector<std::byte> backup;  // the state as it is, without the header, put back if the data fails
    state_writer keep(backup);
    state(keep);
    const auto load = [&] {
      state(rd);
      if (rd.remaining() != 0)
        PAINTSPH_THROW config_error("checkpoint", fmt::format("{} bytes after the state", rd.remaining()), "data that ends with the state");
      if (!fluid_.consistent() || !boundary_.consistent() || fluid_.pigment_count() != boundary_.pigment_count)
        PAINTSPH_THROW config_error("checkpoint", "particle arrays of different lengths", "a state from save_state()");
      const auto mat = fluid_.materials();
      if (std::any_of(mat.begin(), mat.end(), [&](std::uint16_t m) { return m >= materials_.size(); }) ||
          std::any_of(boundary_.papers.begin(), boundary_.papers.end(),
                      [&](std::uint16_t q) { return q >= std::max<std::size_t>(papers_.size(), 1); }))
        PAINTSPH_THROW config_error("checkpoint", "a material or paper index out of range", "indices below this simulation's counts");
    };
#if PAINTSPH_EXCEPTIONS
    try {
      load();
    } catch (...) {
      state_reader back(backup);
      state(back);
      throw;
    }
#else
    load();  // without exceptions an error aborts (core/error.hpp), so there is nothing to put back
#endif
    index_boundary();
  }

 private:
  // A context for the current state (dt set by the caller).
  context_type make_context(real dt, real t, step_report& r) {
    return context_type{fluid_, boundary_,         ff_, fb_,      materials_, papers_, kernel_, accel_, remove_, dt, settings_.spacing,
                        t,      settings_.gravity, r,   periodic_};
  }

  real choose_dt(step_report& r) {
    const real h = kernel_.support();
    const auto v = fluid_.velocities();
    const real v2 = parallel_reduce_each(
        v.size(), real(0), [&](std::size_t i) { return v[i].squaredNorm(); }, [](real a, real b) { return std::max(a, b); });
    const real a2 = std::max(force_a2_, settings_.gravity.squaredNorm());
    real dt = settings_.max_dt;
    if (v2 > 0) dt = std::min(dt, settings_.cfl * h / std::sqrt(v2));
    if (a2 > 0) dt = std::min(dt, settings_.force_factor * std::sqrt(h / std::sqrt(a2)));
    step_report scratch;
    const context_type ctx = make_context(dt, static_cast<real>(time_), scratch);
    dt = std::min(dt, pressure_.max_dt(ctx));
    if constexpr (viscosity_type::enabled) dt = std::min(dt, viscosity_.max_dt(ctx));
    if constexpr (elasticity_type::enabled) dt = std::min(dt, elasticity_.max_dt(ctx));
    if constexpr (diffusion_type::enabled) dt = std::min(dt, diffusion_.max_dt(ctx));
    if constexpr (absorption_type::enabled) dt = std::min(dt, absorption_.max_dt(ctx));
    if constexpr (surface_tension_type::enabled) dt = std::min(dt, surface_tension_.max_dt(ctx));
    if (dt < settings_.min_dt) {
      r.dt_at_minimum = true;
      dt = settings_.min_dt;
    }
    return dt;
  }

  void update_neighbors() {
    auto& grid = grid_;
    // A neighbour search without cell_order() leaves the particles in their order (settings.reorder_interval has
    // no effect).
    if constexpr (neighbor::orders_cells<typename P::neighbor_type>) {
      if (settings_.reorder_interval > 0 && (steps_ % settings_.reorder_interval) == 0 && fluid_.size() > 0) {
        index_points(grid, fluid_.positions());
        fluid_.reorder(grid.cell_order(), reorder_scratch_);
      }
    }
    const auto stats = index_points(grid, fluid_.positions());
    outside_ = stats.outside;
    grid.build_self_lists(ff_);
    if (boundary_.size() > 0) {
      // Boundary particles moved by the user or by settings.move_boundaries are searched where they are now.
      if (!std::equal(boundary_.positions.begin(), boundary_.positions.end(), indexed_boundary_.begin(), indexed_boundary_.end()))
        index_boundary();
      boundary_grid_.build_query_lists(fluid_.positions(), fb_);
    } else {
      fb_.offsets.assign(fluid_.size() + 1, 0);
      fb_.indices.clear();
    }
  }

  // rho_i = m_i W(0) + sum_j m_j W_ij + sum_b rho0_i V_b W_ib: the library's compiled loop for the cubic spline
  // without periodic axes (neighbor/pair_sums.hpp), the generic one otherwise.
  void compute_density() {
    const neighbor::density_inputs in{fluid_.positions(), fluid_.masses(), &ff_, boundary_.positions, boundary_.volumes, &fb_,
                                      fluid_.materials(), materials_};
    neighbor::sph_density(kernel_, periodic_, in, fluid_.densities());
  }

  // Largest |a|^2 of the accelerations in `accel_`, m^2/s^4.
  [[nodiscard]] real max_acceleration2() const {
    return parallel_reduce_each(
        accel_.size(), real(0), [&](std::size_t i) { return accel_[i].squaredNorm(); }, [](real a, real b) { return std::max(a, b); });
  }

  static constexpr std::uint64_t state_magic = 0x5441545348505350ull;  // "PSPHSTAT" in little-endian bytes

  // FNV-1a of the policy bundle's type name (from the compiler's signature of this function, so without RTTI).
  static std::uint64_t bundle_hash() noexcept {
#if defined(_MSC_VER)
    const std::string_view name = __FUNCSIG__;
#else
    const std::string_view name = __PRETTY_FUNCTION__;
#endif
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    return h;
  }

  // The state save_state() writes and restore_state() reads (core/state_archive.hpp), header excluded.
  template <class Archive>
  void state(Archive& a) {
    a(time_, carried_, steps_, outside_, force_a2_, fluid_, boundary_, removed_);
    policy_state(a);
  }
  // Calls f(policy) for each slot's policy object, in slot order.
  template <class F>
  void for_each_policy(F&& f) {
    f(pressure_);
    f(viscosity_);
    f(elasticity_);
    f(diffusion_);
    f(absorption_);
    f(surface_tension_);
  }

  // The policies' part of it (also the NaN roll-back's).
  template <class Archive>
  void policy_state(Archive& a) {
    for_each_policy([&](auto& policy) {
      if constexpr (requires { policy.state(a); }) policy.state(a);
    });
  }

  // Lets each policy add its per-particle fields (a member add_fields(particle_set&), optional); the builder calls
  // it once, after copying the policies in.
  void add_policy_fields() {
    for_each_policy([&](auto& policy) {
      if constexpr (requires { policy.add_fields(fluid_); }) policy.add_fields(fluid_);
    });
  }

  // Wall-clock seconds since `start`.
  static double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void substep(real dt, real t, step_report& r) {
    // Each stage's wall time goes to its slot of r.times (the stages of a disabled policy take no reading).
    auto mark = std::chrono::steady_clock::now();
    const auto lap = [&](double& slot) {
      const auto now = std::chrono::steady_clock::now();
      slot += std::chrono::duration<double>(now - mark).count();
      mark = now;
    };
    if (settings_.move_boundaries) {
      parallel_for_each(boundary_.size(), [&](std::size_t k) {
        boundary_.positions[k] += dt * boundary_.velocities[k];
        if (periodic_.any) boundary_.positions[k] = periodic_.wrap(boundary_.positions[k]);
      });
    }
    update_neighbors();
    lap(r.times.neighbors);
    compute_density();
    const std::size_t n = fluid_.size();
    accel_.assign(n, settings_.gravity);
    remove_.assign(n, 0);
    context_type ctx = make_context(dt, t, r);
    lap(r.times.density);
    // Runs an enabled step policy and books its time to `slot`.
    const auto run = [&](auto& policy, double& slot) {
      if constexpr (std::remove_reference_t<decltype(policy)>::enabled) {
        policy.apply(ctx);
        lap(slot);
      }
    };
    run(viscosity_, r.times.viscosity);
    run(elasticity_, r.times.elasticity);
    run(surface_tension_, r.times.surface_tension);
    // The force limit dt <= force_factor sqrt(h / |a|) is for the explicit forces. A constraint solver's
    // pressure acceleration is whatever holds the density at this dt (it scales with 1 / dt), so it is left
    // out: counting it made the limit shrink with the step it chose (the 100k dam break ran at 0.16 ms).
    if constexpr (constraint_pressure) force_a2_ = max_acceleration2();
    if constexpr (pressure_type::enabled) {
      const pressure_result pr = pressure_.solve(ctx);
      r.pressure_iterations += pr.iterations;
      r.max_pressure_iterations = std::max(r.max_pressure_iterations, pr.iterations);
      r.max_density_error = std::max(r.max_density_error, pr.max_error);
      r.mean_density_error = std::max(r.mean_density_error, pr.mean_error);
      if (!pr.converged) r.pressure_not_converged = true;
      lap(r.times.pressure);
    }
    if constexpr (!constraint_pressure) force_a2_ = max_acceleration2();
    const auto x = fluid_.positions();
    const auto v = fluid_.velocities();
    parallel_for_each(n, [&](std::size_t i) {
      v[i] += dt * accel_[i];
      x[i] += dt * v[i];
    });
    if (periodic_.any) parallel_for_each(n, [&](std::size_t i) { x[i] = periodic_.wrap(x[i]); });
    lap(r.times.integrate);
    run(diffusion_, r.times.diffusion);
    run(absorption_, r.times.absorption);
    if (std::find(remove_.begin(), remove_.end(), std::uint8_t{1}) != remove_.end()) {
      r.absorbed += fluid_.remove_if(remove_);
    }
    if (settings_.remove_outside) remove_outside(r);
    lap(r.times.removal);
    r.particles_outside = outside_;
    ++r.substeps;
    ++steps_;
    r.dt = dt;
    r.dt_min = std::min(r.dt_min, dt);
    r.dt_max = std::max(r.dt_max, dt);
  }

  // Removes the fluid particles outside the domain (settings.remove_outside). Positions are read after
  // absorption, so a particle absorbed this sub-step is not counted twice.
  void remove_outside(step_report& r) {
    const auto x = fluid_.positions();
    remove_.assign(x.size(), 0);
    const bool any = parallel_reduce_each(
        x.size(), false,
        [&](std::size_t i) {
          remove_[i] = settings_.domain.contains(x[i]) ? 0 : 1;
          return remove_[i] != 0;
        },
        [](bool a, bool b) { return a || b; });
    if (!any) return;
    const std::size_t k = fluid_.pigment_count();
    if (removed_.pigment.size() < k) removed_.pigment.resize(k, 0.0);
    const auto m = fluid_.masses();
    const auto mat = fluid_.materials();
    for (std::size_t i = 0; i < x.size(); ++i) {  // in index order: the same sums for any thread count
      if (remove_[i] == 0) continue;
      const double mi = static_cast<double>(m[i]);
      ++removed_.particles;
      removed_.mass += mi;
      removed_.volume += mi / static_cast<double>(materials_[mat[i]].rest_density);
      const auto c = fluid_.concentration(i);
      for (std::size_t q = 0; q < k; ++q) removed_.pigment[q] += mi * static_cast<double>(c[q]);
    }
    r.removed_outside += fluid_.remove_if(remove_);
  }

  // The error of a periodic axis when the neighbour policy cannot search one (the builder reports it first).
  static std::optional<config_error> periodic_error(const simulation_settings& s) {
    if (periodic_search || !(s.periodic[0] || s.periodic[1] || s.periodic[2])) return std::nullopt;
    return config_error("settings.periodic", "a periodic axis",
                        "no periodic axis with a neighbour policy without index(x, h, domain, periodic)");
  }

  // Whether the neighbour policy can search periodic axes.
  static constexpr bool periodic_search =
      requires(typename P::neighbor_type g, std::span<const vec3> x, real h, const aabb& d, const neighbor::periodic_axes& p) {
    g.index(x, h, d, p);
  };

  // Indexes points in a neighbour grid, with the periodic axes when there are any.
  template <class G>
  neighbor::index_stats index_points(G& g, std::span<const vec3> points) {
    if constexpr (periodic_search) {
      if (periodic_.any) return g.index(points, kernel_.support(), settings_.domain, settings_.periodic);
    }
    return g.index(points, kernel_.support(), settings_.domain);
  }

  void index_boundary() {
    index_points(boundary_grid_, boundary_.positions);
    indexed_boundary_ = boundary_.positions;
  }

  bool state_finite() const {
    const auto x = fluid_.positions();
    const auto v = fluid_.velocities();
    return parallel_reduce_each(
        x.size(), true, [&](std::size_t i) { return all_finite(x[i]) && all_finite(v[i]); }, [](bool a, bool b) { return a && b; });
  }

  simulation_settings settings_;
  std::vector<fluid_material> materials_;
  std::vector<paper_material> papers_;
  particle_set fluid_, snapshot_;
  particle_set reorder_scratch_;  // the arrays fluid_.reorder() permutes into (swapped in; kept between calls)
  boundary_set boundary_, snapshot_boundary_;
  removed_contents removed_, snapshot_removed_;  // what remove_outside took (removed_outside())
  std::vector<std::byte> snapshot_policies_;     // the policies' state at the start of advance() (the NaN roll-back)
  kernel_type kernel_;
  typename P::neighbor_type grid_, boundary_grid_;
  std::vector<vec3> indexed_boundary_;  // boundary positions when boundary_grid_ was built
  neighbor::neighbor_lists ff_, fb_;
  std::vector<vec3> accel_;
  std::vector<std::uint8_t> remove_;
  task_system* tasks_ = nullptr;  // set_task_system(); null: the calling thread's current one
  pressure_type pressure_;
  viscosity_type viscosity_;
  elasticity_type elasticity_;
  diffusion_type diffusion_;
  absorption_type absorption_;
  surface_tension_type surface_tension_;
  double time_ = 0;     // the clock of the state, s
  double carried_ = 0;  // frame time carried into the next advance() call, s
  std::size_t steps_ = 0, outside_ = 0;
  neighbor::periodic_box periodic_;  // settings_.periodic on settings_.domain
  real force_a2_ = 0;                // largest |a|^2 of the explicit accelerations of the last sub-step, m^2/s^4

  template <class>
  friend class simulation_builder;
};

/// The default simulation: uniform grid, PCISPH, explicit viscosity, nothing else.
using simulation = basic_simulation<>;

/// The default simulation is compiled once inside the library.
extern template class basic_simulation<>;

PAINTSPH_NAMESPACE_END
