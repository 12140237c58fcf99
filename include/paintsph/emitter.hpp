#pragma once
/// @file
/// nozzle: an emitter that adds fluid particles while a simulation runs (pours and drips, Lee et al. 2013
/// §6, Figure 6). It goes through basic_simulation::add_particles, so every new particle gets all its
/// fields (the material's calibrated mass and concentrations, a new id, zero strain and penetration).
///
/// Model. The nozzle is a disc of radius `radius` at `position`, facing `direction`. Liquid leaves it at
/// `rate` m^3/s as layers of lattice points across the disc (one particle per spacing^2 of the disc; a
/// layer of n points holds n spacing^3 of liquid). emit(sim, dt) is called before sim.advance(dt) and
/// emits what flows out during the coming dt:
///   - it adds rate dt / spacing^3 to the particles owed; each time the owed count reaches n a layer is due,
///     at time tau (0 <= tau <= dt) into the interval;
///   - the layer is placed speed * tau behind the exit (upstream, along -direction), moving at
///     speed * direction (+ the nozzle's own velocity with inherit_velocity), so that it crosses the exit at
///     the moment it is due and consecutive layers are speed * n spacing^3 / rate apart;
///   - speed = max(exit_speed, rate / (n spacing^2)): a disc cannot push its rate out slower than plug flow
///     at that speed, and at that speed consecutive layers are at least one spacing apart;
///   - a layer is placed only when its centre is at least one spacing from the previous layer's centre (the
///     one emitted before it, tracked by particle id through reorders). When the previous layer is held back
///     (the stream piles up at the exit) the layer waits: its particles stay owed and are emitted later, one
///     spacing behind each other, as many in one call as cross the exit during its dt (so a held stream
///     catches up at speed / spacing layers per second);
///   - a layer also waits while any fluid particle is closer than 0.9 spacings to one of its points (another
///     nozzle's stream crossing this one, paint piled up to the exit): a particle placed on top of liquid makes
///     a compression no pressure solve removes within its iteration cap (two of the Pollock scene's nozzles
///     passing 9 mm apart compressed a particle by 7%, and PCISPH stopped at its cap of 100 iterations).
/// Over any time T the emitted volume is rate T minus what is still owed, which is under one layer unless
/// layers had to wait. After emitting, the nozzle moves by velocity * dt (set velocity, or call aim()
/// every frame to follow a path).
///
/// Deterministic: no random numbers; the disc's lattice and the layer times depend only on the settings,
/// the spacing and the sequence of dt values, and add_particles appends in a fixed order.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "paintsph/core/error.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/core/shapes.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Settings of one nozzle (units in each comment).
struct nozzle_settings {
  vec3 position = vec3::Zero();     ///< centre of the exit disc now, m (finite)
  vec3 direction = vec3(0, -1, 0);  ///< outflow direction (normalised on use), finite and non-zero
  vec3 velocity = vec3::Zero();     ///< the nozzle's own motion, m/s (finite); emit() moves position by velocity dt
  real exit_speed = real(0.2);      ///< speed of the liquid leaving the disc, m/s, in [1e-4, 100]
  real radius = real(0.004);        ///< disc radius, m, in [1e-6, 10]; at least the centre point is emitted
  real rate = real(1e-6);           ///< volume rate, m^3/s, in [0, 10] (0 = closed)
  std::uint16_t material = 0;       ///< fluid material index of the simulation (checked by add_particles)
  bool inherit_velocity = true;     ///< emitted liquid also carries the nozzle's velocity

  /// Throws config_error naming the field ("nozzle.radius", ...), the value and the valid range.
  void validate() const {
    validate::finite("nozzle.position", position);
    validate::finite("nozzle.direction", direction);
    if (!(direction.norm() > real(1e-12)))
      validate::reject(
          config_error("nozzle.direction", fmt::format("({}, {}, {})", direction.x(), direction.y(), direction.z()), "a non-zero vector"));
    validate::finite("nozzle.velocity", velocity);
    validate::in_range("nozzle.exit_speed", exit_speed, real(1e-4), real(100));
    validate::in_range("nozzle.radius", radius, real(1e-6), real(10));
    validate::in_range("nozzle.rate", rate, real(0), real(10));
  }
};

/// An emitter of fluid particles (see the file comment for the model).
class nozzle {
 public:
  /// A nozzle with validated settings (throws config_error).
  explicit nozzle(const nozzle_settings& s = {}) : settings(s) { settings.validate(); }

  /// Settings; change them between calls (rate, position, velocity, ...). emit() validates them.
  nozzle_settings settings;

  /// Lattice points across the disc for particle spacing `spacing` (m), relative to the disc centre, m: the
  /// points s (i e1 + j e2) with |.| <= radius, e1, e2 an orthonormal basis of the plane normal to
  /// direction (the first point is the centre). One layer of the stream. Throws config_error ("nozzle.radius")
  /// for a spacing that is not > 0 or a disc of more than shapes::max_points lattice points.
  [[nodiscard]] std::vector<vec3> disc(real spacing) const {
    const vec3 d = settings.direction.normalized();
    const vec3 a = std::abs(d.x()) <= std::abs(d.y()) && std::abs(d.x()) <= std::abs(d.z()) ? vec3::UnitX()
                   : std::abs(d.y()) <= std::abs(d.z())                                     ? vec3::UnitY()
                                                                                            : vec3::UnitZ();
    const vec3 e1 = d.cross(a).normalized(), e2 = d.cross(e1);
    const double ratio = spacing > 0 ? std::ceil(static_cast<double>(settings.radius) / static_cast<double>(spacing)) : 0.0;
    if (!(spacing > 0) || !((2 * ratio + 1) * (2 * ratio + 1) <= static_cast<double>(shapes::max_points)))
      PAINTSPH_THROW config_error(
          "nozzle.radius", fmt::format("{} m at spacing {} m", settings.radius, spacing),
          fmt::format("a disc of at most shapes::max_points = {} lattice points (radius / spacing <= {})", shapes::max_points,
                      static_cast<int>(std::sqrt(static_cast<double>(shapes::max_points)) / 2 - 1)));
    const int m = static_cast<int>(ratio);
    const double r2 = static_cast<double>(settings.radius) * static_cast<double>(settings.radius) * (1 + 1e-6);
    std::vector<vec3> pts{vec3::Zero()};
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i) {
        if (i == 0 && j == 0) continue;
        const double ds = static_cast<double>(spacing);
        if ((i * i + j * j) * ds * ds > r2) continue;
        pts.push_back(spacing * (static_cast<real>(i) * e1 + static_cast<real>(j) * e2));
      }
    return pts;
  }

  /// Sets velocity so that the nozzle reaches `next` (m) after dt (s): call it before emit() each frame to
  /// follow a path. Throws config_error on a non-finite point or dt <= 0.
  void aim(const vec3& next, real dt) {
    validate::finite("nozzle.aim.next", next);
    validate::positive("nozzle.aim.dt", dt);
    settings.velocity = (next - settings.position) / dt;
  }

  /// Emits what flows out during the coming dt seconds (call it before sim.advance(dt)), then moves the
  /// nozzle by velocity dt. Returns the number of particles added (a multiple of the disc size). Throws
  /// config_error on bad settings, dt <= 0, a flow that would take the simulation past
  /// simulation_settings::max_particles ("nozzle.rate", checked before any point is made), or (from
  /// add_particles) an unknown material or a layer outside the domain. On any throw the simulation and the
  /// nozzle's counters (owed(), emitted(), layers(), elapsed()) and position are unchanged.
  template <class Sim>
  std::size_t emit(Sim& sim, real dt) {
    settings.validate();
    validate::positive("nozzle.emit.dt", dt);
    const real s = sim.settings().spacing;
    if (disc_spacing_ != s || disc_radius_ != settings.radius || disc_direction_ != settings.direction) {
      disc_ = disc(s);
      disc_spacing_ = s;
      disc_radius_ = settings.radius;
      disc_direction_ = settings.direction;
    }
    const double n = static_cast<double>(disc_.size());
    const double ds = static_cast<double>(s);
    const double rate_p = static_cast<double>(settings.rate) / (ds * ds * ds);  // particles per second
    const double before = owed_;
    // The particles due now must fit under settings.max_particles: checked before any point is made, leaving
    // the nozzle and the simulation unchanged.
    const double due = owed_ + rate_p * static_cast<double>(dt);
    const double room =
        static_cast<double>(sim.settings().max_particles) - static_cast<double>(sim.particles().size() + sim.boundary().size());
    if (!(std::floor(due / n) * n <= room))
      PAINTSPH_THROW config_error("nozzle.rate",
                                  fmt::format("{} m^3/s over dt = {} s at spacing {} m ({:.3g} particles due)", settings.rate, dt, s, due),
                                  fmt::format("a flow that keeps the simulation within settings.max_particles = {} particles ({} held now)",
                                              sim.settings().max_particles, sim.particles().size() + sim.boundary().size()));
    double owed_now = due;  // committed to owed_ only once add_particles succeeded
    const vec3 d = settings.direction.normalized();
    const real speed = std::max(settings.exit_speed, static_cast<real>(static_cast<double>(settings.rate) / (n * ds * ds)));

    // The previous layer's centre, if it is still in the simulation.
    const particle_set& p = sim.particles();
    bool have_prev = false;
    vec3 prev = vec3::Zero();
    if (tracking_) {
      if (hint_ >= p.size() || p.ids()[hint_] != last_id_) hint_ = p.find(last_id_);
      tracking_ = hint_ < p.size();
      if (tracking_) {
        prev = p.positions()[hint_];
        have_prev = true;
      }
    }

    points_.clear();
    std::size_t layers = 0;
    const real min_gap = real(0.999) * s;
    // A layer waits while liquid is closer than `clearance` to one of its points. It is below min_gap so that the
    // stream's own previous layer, one spacing downstream and slightly displaced by the flow, does not hold it.
    const real clearance = real(0.9) * s;
    // The fluid near where this call's layers can go (between the exit and speed dt upstream of it), in index order.
    near_.clear();
    if (rate_p > 0) {
      const vec3 mid = settings.position - real(0.5) * speed * dt * d;
      const real reach = real(0.5) * speed * dt + settings.radius + s;
      for (const vec3& x : p.positions())
        if ((x - mid).squaredNorm() < reach * reach) near_.push_back(x);
    }
    const auto occupied = [&](const vec3& centre) {
      for (const vec3& q : disc_)
        for (const vec3& x : near_)
          if ((centre + q - x).squaredNorm() < clearance * clearance) return true;
      return false;
    };
    double tau_prev = 0;
    while (rate_p > 0 && n * static_cast<double>(layers + 1) <= owed_now * (1 + 1e-12)) {
      double tau = std::max(0.0, (n * static_cast<double>(layers + 1) - before) / rate_p);
      // Layers owed from earlier calls (they had to wait) go one spacing behind each other, as many as reach
      // the exit during dt, so that a stream held back catches up instead of falling behind for good.
      if (layers > 0) tau = std::max(tau, tau_prev + ds / static_cast<double>(speed));
      if (tau > static_cast<double>(dt) * (1 + 1e-9)) break;
      tau_prev = tau;
      const vec3 centre = settings.position - speed * static_cast<real>(tau) * d;
      if (have_prev && (centre - prev).norm() < min_gap) break;  // the stream is held back: wait
      if (occupied(centre)) break;                               // liquid at the exit: wait
      for (const vec3& q : disc_) points_.push_back(centre + q);
      prev = centre;
      have_prev = true;
      ++layers;
    }
    std::size_t added = 0;
    if (layers > 0) {
      const vec3 v = speed * d + (settings.inherit_velocity ? settings.velocity : vec3::Zero());
      const std::size_t first = sim.add_particles(settings.material, points_, v);
      added = points_.size();
      owed_now = std::max(0.0, owed_now - n * static_cast<double>(layers));
      hint_ = first + (layers - 1) * disc_.size();  // centre of the newest layer
      last_id_ = sim.particles().ids()[hint_];
      tracking_ = true;
      emitted_ += added;
      layers_ += layers;
    }
    owed_ = owed_now;
    settings.position += dt * settings.velocity;
    elapsed_ += static_cast<double>(dt);
    requested_volume_ += static_cast<double>(settings.rate) * static_cast<double>(dt);
    return added;
  }

  /// Particles owed but not yet emitted (less than one layer unless layers had to wait).
  [[nodiscard]] double owed() const noexcept { return owed_; }
  /// Particles emitted so far.
  [[nodiscard]] std::size_t emitted() const noexcept { return emitted_; }
  /// Layers emitted so far.
  [[nodiscard]] std::size_t layers() const noexcept { return layers_; }
  /// Volume asked for so far, m^3: the sum of rate dt over every emit() call.
  [[nodiscard]] double requested_volume() const noexcept { return requested_volume_; }
  /// Time covered by emit() calls so far, s.
  [[nodiscard]] double elapsed() const noexcept { return elapsed_; }

 private:
  std::vector<vec3> disc_, points_, near_;
  real disc_spacing_ = 0, disc_radius_ = 0;
  vec3 disc_direction_ = vec3::Zero();
  double owed_ = 0, requested_volume_ = 0, elapsed_ = 0;
  std::size_t emitted_ = 0, layers_ = 0, hint_ = 0;
  particle_id last_id_ = 0;
  bool tracking_ = false;
};

PAINTSPH_NAMESPACE_END
