#pragma once
/// @file
/// The shared scenes: the same builders feed the validation tests, the examples and the benchmarks, so
/// the scene that is validated is the scene that is benchmarked and shown.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "paintsph/builder.hpp"
#include "paintsph/core/table1.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

/// The paper's Jackson Pollock binder (Table 1: mu_v = 80, mu_e = 1000), table1::material() of
/// table1::pollock_binder at rest density `rest_density` (kg/m^3): nu = 80 / rho0 m^2/s, mu_e = 1000 / rho0 m^2/s^2
/// (0.08 and 1.0 for rho0 = 1000; core/table1.hpp gives the mapping). Check: the classic explicit viscous limit
/// 0.125 h^2 / nu at h = 1.13 cm equals the paper's dt = 2e-4 s. The paper gives no yield point or decay rate
/// (Table 1's gamma is a surface tension, 0.028 N/m); gamma = 0.1 and alpha = 1/s are this library's defaults.
[[nodiscard]] inline fluid_material pollock_binder(real rest_density = 1000) {
  fluid_material m = table1::material(table1::pollock_binder);
  m.name = "pollock_binder";
  m.rest_density = rest_density;
  m.kinematic_viscosity = table1::pollock_binder.mu_v / rest_density;
  m.elasticity = table1::pollock_binder.mu_e / rest_density;
  return m;
}

namespace detail {
/// Configures `b` with the particle spacing `spacing` (m), a container of wall particles
/// `wall_layers` spacings thick around the inner box `tank` (m), and water of kinematic viscosity
/// `viscosity` (m^2/s) filling the box from tank.lo to `water_hi` (m). Shared by the tank scenes.
template <class P>
simulation_builder<P>& water_in_tank(simulation_builder<P>& b, real spacing, const aabb& tank, real wall_layers, real viscosity,
                                     const vec3& water_hi) {
  fluid_material water;
  water.kinematic_viscosity = viscosity;
  b.spacing(spacing).add_wall(shapes::container(tank.lo, tank.hi, wall_layers * spacing)).add_fluid(water, shapes::box(tank.lo, water_hi));
  return b;
}
}  // namespace detail

/// Water at rest in a closed-bottom, open-top tank (validation: hydrostatic pressure).
struct hydrostatic_column {
  real spacing = real(0.01);  ///< m
  real width = real(0.1);     ///< tank inner width along x and z, m
  real height = real(0.2);    ///< fill height H, m
  real wall_layers = 3;       ///< wall thickness in spacings
  /// Kinematic viscosity, m^2/s. Water's 1e-6 is far below what a 1 cm particle resolves; a numerical
  /// viscosity of this size damps the lattice's settling so the column comes to rest within seconds.
  real viscosity = real(2e-3);

  /// Inner tank box, m.
  [[nodiscard]] aabb tank() const { return {vec3::Zero(), vec3(width, real(1.5) * height, width)}; }

  /// Configures a builder with the tank and the water column.
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) const {
    return detail::water_in_tank(b, spacing, tank(), wall_layers, viscosity, vec3(width, height, width));
  }

  /// The known-answer errors of a column (computed in double whatever the build's precision).
  struct errors {
    double pressure_rms = 0;      ///< RMS over particles of p - rho0 g max(0, H - y), relative to rho0 g H
    double mean_compression = 0;  ///< mean over particles of max(0, rho - rho0) / rho0
    double max_compression = 0;   ///< largest max(0, rho - rho0) / rho0 of any particle
    std::size_t outside = 0;      ///< fluid particles outside the inner tank
  };

  /// Time average, per particle (by id), of the deviation p - rho0 g max(0, H - y) from the hydrostatic
  /// line, Pa. A resting PCISPH column's pressure still jitters from sub-step to sub-step (the solve stops
  /// at a tolerance): one sub-step's RMS deviation moved between 3.9% and 13.7% of rho0 g H under
  /// round-off-sized changes of the code, so the validation averages over many sub-steps.
  class pressure_deviation {
   public:
    /// Adds one sample: the pressures the last sub-step of `p` solved, at its current positions.
    void add(const hydrostatic_column& scene, const particle_set& p) {
      const double g = 9.81, rho0 = 1000, h = static_cast<double>(scene.height);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const std::size_t id = p.ids()[i];
        if (id >= sum_.size()) {
          sum_.resize(id + 1, 0.0);
          count_.resize(id + 1, 0);
        }
        const double y = static_cast<double>(p.positions()[i].y());
        sum_[id] += static_cast<double>(p.pressures()[i]) - std::max(0.0, rho0 * g * (h - y));
        ++count_[id];
      }
      ++samples_;
    }
    /// Number of samples added.
    [[nodiscard]] std::size_t samples() const noexcept { return samples_; }
    /// Mean deviation of particle `id` over the samples that saw it, Pa (0 if none did).
    [[nodiscard]] double mean(std::size_t id) const noexcept {
      return id < sum_.size() && count_[id] ? sum_[id] / static_cast<double>(count_[id]) : 0.0;
    }

   private:
    std::vector<double> sum_;
    std::vector<std::size_t> count_;
    std::size_t samples_ = 0;
  };

  /// Measures the column against p = rho0 g (H - y) (rho0 = 1000 kg/m^3, g = 9.81 m/s^2). The pressure is
  /// the time average in `average` when it holds samples, else the one the last sub-step solved; the
  /// densities are recomputed (`sim.refresh()`) at the final positions, so `sim` is not const. Shared by
  /// the validation test and the sweeps.
  template <class Sim>
  [[nodiscard]] errors measure(Sim& sim, const pressure_deviation* average = nullptr) const {
    errors e;
    const double g = 9.81, rho0 = 1000, h = static_cast<double>(height);
    const aabb t = tank();
    const auto& p = sim.particles();
    const bool averaged = average != nullptr && average->samples() > 0;
    double sum2 = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double y = static_cast<double>(p.positions()[i].y());
      const double d = averaged ? average->mean(p.ids()[i]) : static_cast<double>(p.pressures()[i]) - std::max(0.0, rho0 * g * (h - y));
      sum2 += d * d;
      e.outside += t.contains(p.positions()[i]) ? 0 : 1;
    }
    sim.refresh();  // densities of the final positions
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double c = std::max(0.0, static_cast<double>(p.densities()[i]) - rho0) / rho0;
      e.mean_compression += c;
      e.max_compression = std::max(e.max_compression, c);
    }
    const double n = static_cast<double>(std::max<std::size_t>(p.size(), 1));
    e.mean_compression /= n;
    e.pressure_rms = std::sqrt(sum2 / n) / (rho0 * g * h);
    return e;
  }
};

/// Martin & Moyce (1952), n^2 = 2, a = 2.25 in (digitized): pairs of dimensionless time T = t sqrt(2 g / a)
/// and front position Z = z / a (reference/validation.md).
inline constexpr std::array<std::array<double, 2>, 9> martin_moyce{{{0.832, 1.217},
                                                                    {1.219, 1.474},
                                                                    {1.997, 2.292},
                                                                    {2.547, 2.995},
                                                                    {3.345, 4.134},
                                                                    {4.034, 4.944},
                                                                    {4.418, 5.881},
                                                                    {5.091, 6.980},
                                                                    {5.685, 7.945}}};

/// Martin & Moyce dam break: a water column a wide and 2a high (n^2 = 2) released at one end of a tank.
struct dam_break {
  /// m. Use a spacing that divides a, 2a, depth and tank_length (a / 10, a / 20, a / 30, ...): at 0.0033 m the
  /// column is 1% short of a x 2a and the fluid lattice sits off the wall lattice, and the run flagged
  /// pressure_not_converged and particles_left_domain (bench/sweeps/dam_break_sweep.cpp; a / 30 did not).
  real spacing = real(0.01);
  real a = real(0.1);            ///< column width, m (the column is 2a high)
  real tank_length = real(0.9);  ///< m, along x (9 a: the reference data reach z = 8 a)
  real depth = real(0.1);        ///< tank extent along z, m
  real wall_layers = 3;          ///< wall thickness in spacings
  real viscosity = real(1e-4);   ///< kinematic viscosity, m^2/s (numerical damping at this resolution)

  /// Inner tank box, m.
  [[nodiscard]] aabb tank() const { return {vec3::Zero(), vec3(tank_length, real(2.5) * a, depth)}; }

  /// Configures a builder with the tank and the water column.
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) const {
    return detail::water_in_tank(b, spacing, tank(), wall_layers, viscosity, vec3(a, 2 * a, depth));
  }

  /// Front position: the largest x of any fluid particle, plus half a spacing (the particle's extent), m.
  [[nodiscard]] real front(const particle_set& p) const {
    real xmax = 0;
    for (const auto& x : p.positions()) xmax = std::max(xmax, x.x());
    return xmax + spacing / 2;
  }

  /// Simulated time of the dimensionless time T = t sqrt(2 g / a) (g = 9.81 m/s^2), s.
  [[nodiscard]] double time_of(double T) const { return T / std::sqrt(2 * 9.81 / static_cast<double>(a)); }

  /// Relative deviation (Z_sim - Z_ref) / Z_ref of the front Z_sim = front(p) / a from a reference Z_ref.
  [[nodiscard]] double front_deviation(const particle_set& p, double z_ref) const {
    return (static_cast<double>(front(p)) / static_cast<double>(a) - z_ref) / z_ref;
  }

  /// Front error against Martin & Moyce: the mean and max |deviation| over the table's T values.
  struct front_errors {
    double mean_abs = 0;   ///< mean of |front_deviation| over the rows seen
    double max_abs = 0;    ///< largest |front_deviation|
    std::size_t rows = 0;  ///< table rows seen
    double sum_abs_ = 0;   ///< running sum (internal)
    /// Adds one row's deviation.
    void add(double deviation) {
      sum_abs_ += std::abs(deviation);
      max_abs = std::max(max_abs, std::abs(deviation));
      mean_abs = sum_abs_ / static_cast<double>(++rows);
    }
  };

  /// Runs `sim` (freshly built from this scene) through the Martin & Moyce times and returns the front
  /// errors; `at_row(T, Z_ref, deviation, report)` is called after each advance (for printing or checks).
  template <class Sim, class F>
  front_errors compare_martin_moyce(Sim& sim, F&& at_row) const {
    front_errors e;
    for (const auto& [T, Z] : martin_moyce) {
      const auto r = sim.advance(time_of(T) - sim.time());
      const double dev = front_deviation(sim.particles(), Z);
      e.add(dev);
      at_row(T, Z, dev, r);
    }
    return e;
  }
};

}  // namespace scenes

PAINTSPH_NAMESPACE_END
