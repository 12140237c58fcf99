// The C API (include/paintsph/paintsph.h): preset policy bundles behind a type-erased world, a table of worlds
// with generation counters, and every C++ exception turned into a false / 0 return and psph_last_error().
#include "paintsph/paintsph.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "paintsph/paintsph.hpp"

namespace {

namespace ps = paintsph;
using ps::real;
using ps::vec3;

thread_local std::string last_error;

vec3 v3(const float* p) { return vec3(static_cast<real>(p[0]), static_cast<real>(p[1]), static_cast<real>(p[2])); }

// One world behind the C ids, whatever its policy bundle.
class world_base {
 public:
  virtual ~world_base() = default;
  virtual psph_step_result step(double frame_dt, std::uint32_t max_substeps) = 0;
  virtual double time() const = 0;
  virtual ps::particle_set& particles() = 0;
  virtual std::size_t add(std::span<const vec3> x, const vec3& v) = 0;
  virtual void save(std::vector<std::byte>& out) const = 0;
  virtual void restore(std::span<const std::byte> data) = 0;
};

// psph_world_def::run_tasks as a task_system.
class host_tasks final : public ps::task_system {
 public:
  host_tasks(psph_run_tasks_fn* run_tasks, void* user, std::uint32_t workers) : run_(run_tasks), user_(user), workers_(workers) {}
  [[nodiscard]] std::size_t worker_count() const noexcept override { return std::max<std::uint32_t>(workers_, 1); }
  void run(std::size_t count, ps::task_body body, void* context) override { run_(count, body, context, user_); }

 private:
  psph_run_tasks_fn* run_;
  void* user_;
  std::uint32_t workers_;
};

template <class P>
class world final : public world_base {
 public:
  // `tasks` (may be null) is the host's task system the simulation was built with; the world keeps it alive.
  world(std::unique_ptr<host_tasks> tasks, ps::basic_simulation<P> sim) : tasks_(std::move(tasks)), sim_(std::move(sim)) {}
  psph_step_result step(double frame_dt, std::uint32_t max_substeps) override {
    ps::advance_limits limits;
    limits.max_substeps = max_substeps;
    const ps::step_report r = sim_.advance(frame_dt, limits);
    psph_step_result out{};
    out.substeps = static_cast<std::uint32_t>(r.substeps);
    const auto bit = [](bool on, unsigned flag) { return on ? static_cast<std::uint32_t>(flag) : 0u; };
    out.flags = bit(r.pressure_not_converged, PSPH_FLAG_PRESSURE_NOT_CONVERGED) | bit(r.non_finite_state, PSPH_FLAG_NON_FINITE_STATE) |
                bit(r.particles_left_domain, PSPH_FLAG_LEFT_DOMAIN) | bit(r.dt_at_minimum, PSPH_FLAG_DT_AT_MINIMUM) |
                bit(r.frame_incomplete, PSPH_FLAG_FRAME_INCOMPLETE) | bit(r.invalid_frame_dt, PSPH_FLAG_INVALID_FRAME_DT);
    out.simulated = static_cast<double>(r.simulated);
    out.seconds = r.times.total;
    out.absorbed = static_cast<std::uint32_t>(r.absorbed);
    out.particle_count = static_cast<std::uint32_t>(sim_.particles().size());
    return out;
  }
  double time() const override { return sim_.time(); }
  ps::particle_set& particles() override { return sim_.particles(); }
  std::size_t add(std::span<const vec3> x, const vec3& v) override { return sim_.add_particles(0, x, v); }
  void save(std::vector<std::byte>& out) const override { sim_.save_state(out); }
  void restore(std::span<const std::byte> data) override { sim_.restore_state(data); }

 private:
  std::unique_ptr<host_tasks> tasks_;
  ps::basic_simulation<P> sim_;
};

using fluid_bundle = ps::policies<>;
using viscoelastic_bundle =
    ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::implicit, ps::elasticity::von_mises>;
using watercolor_bundle = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian,
                                       ps::elasticity::none, ps::diffusion::fick, ps::absorption::lucas_washburn>;
using ink_bundle = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses,
                                ps::elasticity::clavet_springs>;

template <class P>
std::unique_ptr<world_base> make_world(const psph_world_def& d) {
  const real s = static_cast<real>(d.spacing);
  ps::validate::in_range("psph_world_def.spacing", s, real(1e-4), real(1));
  ps::validate::in_range("psph_world_def.slow_interval", d.slow_interval, 0.0f, 1.0f);
  ps::simulation_settings settings;
  settings.spacing = s;
  settings.gravity = v3(d.gravity);
  settings.max_particles = d.max_particles;
  ps::fluid_material m;
  m.name = "fluid";
  m.kinematic_viscosity = static_cast<real>(d.kinematic_viscosity);
  ps::simulation_builder<P> b;
  std::unique_ptr<host_tasks> tasks;
  if (d.run_tasks != nullptr) {
    tasks = std::make_unique<host_tasks>(d.run_tasks, d.user_task_context, d.worker_count);
    b.tasks(*tasks);
  }
  const vec3 lo = v3(d.tank_lo), hi = v3(d.tank_hi);
  if (d.preset == PSPH_PRESET_WATERCOLOR) {
    m.diffusivity = real(1e-7);
    m.concentrations = {static_cast<real>(d.pigment)};
    m.dynamic_viscosity = real(1e-3);
    m.absorbable_fraction = 1;
    ps::paper_material paper;
    paper.capillary_radius = real(1e-6);
    b.add_paper(paper, ps::shapes::box(vec3(lo.x(), lo.y() - 3 * s, lo.z()), vec3(hi.x(), lo.y(), hi.z())));
    if constexpr (std::is_same_v<P, watercolor_bundle>) {
      ps::absorption::lucas_washburn::settings_type a;
      a.interval = static_cast<real>(d.slow_interval);
      b.absorption(a);
      ps::diffusion::fick::settings_type df;
      df.interval = static_cast<real>(d.slow_interval);
      b.diffusion(df);
    }
  } else {
    if (d.preset == PSPH_PRESET_VISCOELASTIC) m.elasticity = static_cast<real>(d.elasticity);
    b.add_wall(ps::shapes::container(lo, hi, 3 * s));
  }
  b.settings(settings);
  const vec3 flo = v3(d.fluid_lo), fhi = v3(d.fluid_hi);
  if ((fhi - flo).minCoeff() > 0) {
    b.add_fluid(m, ps::shapes::box(flo, fhi));
  } else {
    // The builder needs the material: one particle-free fluid entry is not possible, so a material-only world
    // gets one particle at the tank's centre.
    const vec3 c = real(0.5) * (lo + hi);
    b.add_fluid(m, ps::shapes::box(c - vec3::Constant(real(0.5) * s), c + vec3::Constant(real(0.5) * s)));
  }
  auto sim = b.build();
  return std::make_unique<world<P>>(std::move(tasks), std::move(sim));
}

struct slot {
  std::unique_ptr<world_base> w;
  std::uint32_t generation = 0;
};
std::mutex table_mutex;
std::vector<slot> table;

world_base* find(psph_world_id id) {
  const std::lock_guard lock(table_mutex);
  if (id.index == 0 || id.index > table.size()) return nullptr;
  slot& s = table[id.index - 1];
  return s.w && s.generation == id.generation ? s.w.get() : nullptr;
}

// Runs f, turning an exception into last_error and `fallback`.
template <class F, class R>
R guarded(F&& f, R fallback) {
  try {
    return f();
  } catch (const std::exception& e) {
    last_error = e.what();
  } catch (...) {
    last_error = "unknown error";
  }
  return fallback;
}

}  // namespace

extern "C" {

psph_world_def psph_default_world_def(void) {
  psph_world_def d{};
  d.preset = PSPH_PRESET_FLUID;
  d.spacing = 0.01f;
  d.gravity[1] = -9.81f;
  d.tank_hi[0] = 0.2f;
  d.tank_hi[1] = 0.3f;
  d.tank_hi[2] = 0.1f;
  d.fluid_hi[0] = 0.1f;
  d.fluid_hi[1] = 0.1f;
  d.fluid_hi[2] = 0.1f;
  d.kinematic_viscosity = 1e-6f;
  d.elasticity = 0;
  d.pigment = 0.1f;
  d.max_particles = 10'000'000;
  d.run_tasks = nullptr;
  d.user_task_context = nullptr;
  d.worker_count = 1;
  d.slow_interval = 0;
  return d;
}

psph_world_id psph_create_world(const psph_world_def* def) {
  return guarded(
      [&]() -> psph_world_id {
        if (def == nullptr) throw ps::config_error("psph_create_world.def", "null", "a definition (psph_default_world_def())");
        // The preset as the int a C caller stored: a C enum may hold any int, and loading a value outside the
        // enumerators as the C++ enum type would be undefined behaviour.
        static_assert(sizeof(def->preset) == sizeof(int));
        int preset = 0;
        std::memcpy(&preset, &def->preset, sizeof preset);
        std::unique_ptr<world_base> w;
        switch (preset) {
          case PSPH_PRESET_FLUID:
            w = make_world<fluid_bundle>(*def);
            break;
          case PSPH_PRESET_VISCOELASTIC:
            w = make_world<viscoelastic_bundle>(*def);
            break;
          case PSPH_PRESET_WATERCOLOR:
            w = make_world<watercolor_bundle>(*def);
            break;
          case PSPH_PRESET_INK:
            w = make_world<ink_bundle>(*def);
            break;
          default:
            throw ps::config_error("psph_world_def.preset", std::to_string(preset),
                                   "PSPH_PRESET_FLUID, _VISCOELASTIC, _WATERCOLOR or _INK");
        }
        const std::lock_guard lock(table_mutex);
        auto it = std::find_if(table.begin(), table.end(), [](const slot& s) { return !s.w; });
        if (it == table.end()) it = table.insert(table.end(), slot{});
        it->w = std::move(w);
        ++it->generation;
        last_error.clear();
        return psph_world_id{static_cast<std::uint32_t>(it - table.begin()) + 1, it->generation};
      },
      psph_world_id{0, 0});
}

void psph_destroy_world(psph_world_id world) {
  std::unique_ptr<world_base> doomed;
  {
    const std::lock_guard lock(table_mutex);
    if (world.index == 0 || world.index > table.size()) return;
    slot& s = table[world.index - 1];
    if (s.generation == world.generation) doomed = std::move(s.w);
  }
}

bool psph_world_is_valid(psph_world_id world) { return find(world) != nullptr; }

const char* psph_last_error(void) { return last_error.c_str(); }

psph_step_result psph_step(psph_world_id world, double frame_dt, uint32_t max_substeps) {
  world_base* w = find(world);
  if (w == nullptr) return psph_step_result{};
  return guarded([&] { return w->step(frame_dt, max_substeps); }, psph_step_result{});
}

double psph_time(psph_world_id world) {
  world_base* w = find(world);
  return w != nullptr ? w->time() : 0.0;
}

size_t psph_particle_count(psph_world_id world) {
  world_base* w = find(world);
  return w != nullptr ? w->particles().size() : 0;
}

namespace {
size_t copy_vectors(std::span<const vec3> from, float* xyz, size_t capacity) {
  if (xyz == nullptr) return 0;
  const size_t n = std::min(from.size(), capacity);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) xyz[3 * i + static_cast<size_t>(c)] = static_cast<float>(from[i][c]);
  return n;
}
}  // namespace

size_t psph_get_positions(psph_world_id world, float* xyz, size_t capacity) {
  world_base* w = find(world);
  return w != nullptr ? copy_vectors(w->particles().positions(), xyz, capacity) : 0;
}

size_t psph_get_velocities(psph_world_id world, float* xyz, size_t capacity) {
  world_base* w = find(world);
  return w != nullptr ? copy_vectors(w->particles().velocities(), xyz, capacity) : 0;
}

size_t psph_get_ids(psph_world_id world, uint32_t* ids, size_t capacity) {
  world_base* w = find(world);
  if (w == nullptr || ids == nullptr) return 0;
  const auto from = w->particles().ids();
  const size_t n = std::min(from.size(), capacity);
  std::copy_n(from.begin(), n, ids);
  return n;
}

size_t psph_add_particles(psph_world_id world, const float* xyz, size_t count, const float* v) {
  world_base* w = find(world);
  if (w == nullptr || xyz == nullptr || count == 0) return 0;
  return guarded(
      [&]() -> size_t {
        std::vector<vec3> x(count);
        for (size_t i = 0; i < count; ++i) x[i] = v3(xyz + 3 * i);
        const size_t before = w->particles().size();
        w->add(x, v != nullptr ? v3(v) : vec3::Zero());
        return w->particles().size() - before;
      },
      size_t{0});
}

size_t psph_remove_particles(psph_world_id world, const float center[3], float radius) {
  world_base* w = find(world);
  if (w == nullptr || center == nullptr || !(radius >= 0)) return 0;
  auto& p = w->particles();
  const vec3 c = v3(center);
  const real r2 = static_cast<real>(radius) * static_cast<real>(radius);
  std::vector<std::uint8_t> flags(p.size(), 0);
  for (size_t i = 0; i < p.size(); ++i) flags[i] = (p.positions()[i] - c).squaredNorm() <= r2 ? 1 : 0;
  return p.remove_if(flags);
}

size_t psph_drag(psph_world_id world, const float point[3], float radius, const float target[3], float stiffness, float dt) {
  world_base* w = find(world);
  if (w == nullptr || point == nullptr || target == nullptr) return 0;
  return guarded(
      [&]() -> size_t {
        auto handle = ps::grab(w->particles(), v3(point), static_cast<real>(radius));
        return ps::drag(w->particles(), handle, v3(target), static_cast<real>(stiffness), static_cast<real>(dt));
      },
      size_t{0});
}

size_t psph_save_state(psph_world_id world, void* buffer, size_t capacity) {
  world_base* w = find(world);
  if (w == nullptr) return 0;
  return guarded(
      [&]() -> size_t {
        std::vector<std::byte> out;
        w->save(out);
        if (buffer != nullptr && capacity >= out.size()) std::memcpy(buffer, out.data(), out.size());
        return out.size();
      },
      size_t{0});
}

bool psph_restore_state(psph_world_id world, const void* data, size_t size) {
  world_base* w = find(world);
  if (w == nullptr) return false;
  if (data == nullptr && size > 0) {
    last_error = "psph_restore_state.data = null is invalid; expected a state from psph_save_state()";
    return false;
  }
  return guarded(
      [&] {
        w->restore(std::span<const std::byte>(static_cast<const std::byte*>(data), size));
        return true;
      },
      false);
}

}  // extern "C"
