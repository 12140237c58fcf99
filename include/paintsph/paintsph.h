/* paintsph C API: a few preset scenes behind opaque world ids, for C programs and for bindings from other
 * languages. Units are SI (m, s, kg). Every function is safe to call with a stale or null id: it does nothing and
 * returns 0 / false (an id carries a generation counter, as Box2D's do, so an id of a destroyed world never reaches
 * a newer world in the same slot). Errors (bad definitions, bad data) are reported by a 0 / false return and the
 * message of psph_last_error() for the calling thread; nothing is thrown across the C boundary.
 *
 * The C++ API (paintsph/paintsph.hpp) composes any policies; this layer offers the bundles below. */
#ifndef PAINTSPH_PAINTSPH_H
#define PAINTSPH_PAINTSPH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** A world: index + 1 into the world table (0 = none) and the slot's generation when it was created. */
typedef struct psph_world_id {
  uint32_t index;      /**< 1-based slot, 0 for no world */
  uint32_t generation; /**< the slot's generation at creation */
} psph_world_id;

/** The physics of a world. */
typedef enum psph_preset {
  PSPH_PRESET_FLUID = 0,        /**< water in a tank: PCISPH, explicit viscosity */
  PSPH_PRESET_VISCOELASTIC = 1, /**< thick paint in a tank: PCISPH, implicit viscosity, von Mises elasticity */
  PSPH_PRESET_WATERCOLOR = 2,   /**< pigmented water on absorbing paper: PCISPH, Fick diffusion, Lucas-Washburn */
  PSPH_PRESET_INK = 3           /**< ink on a plate: Clavet double density relaxation, viscosity impulses, springs */
} psph_preset;

/** A world definition; start from psph_default_world_def(). */
/** One range of a parallel loop: run blocks [begin, end) of the loop behind body_context. */
typedef void psph_task_body(void* body_context, size_t begin, size_t end);
/** A host's task system (as Box2D's task callbacks, folded into one call): call body(body_context, b, e) over
 * disjoint ranges that together cover [0, count) exactly once, on any threads, and return when every call has
 * returned. user_context is psph_world_def::user_task_context. The library's results do not depend on how the
 * ranges are split or which threads run them. */
typedef void psph_run_tasks_fn(size_t count, psph_task_body* body, void* body_context, void* user_context);

typedef struct psph_world_def {
  psph_preset preset;           /**< the physics */
  float spacing;                /**< particle spacing, m, in [1e-4, 1] */
  float gravity[3];             /**< m/s^2 */
  float tank_lo[3];             /**< inner corner of the open-top tank (or, for watercolor, of the paper sheet's top), m */
  float tank_hi[3];             /**< the opposite inner corner, m (the tank's walls are 3 spacings thick) */
  float fluid_lo[3];            /**< the block of fluid placed at creation, m (empty when lo == hi) */
  float fluid_hi[3];            /**< m */
  float kinematic_viscosity;    /**< nu of the fluid, m^2/s, in [0, 1e3] */
  float elasticity;             /**< shear modulus over density, m^2/s^2 (viscoelastic preset), in [0, 1e7] */
  float pigment;                /**< pigment concentration of the fluid (watercolor preset), in [0, 1] */
  uint32_t max_particles;       /**< most particles (fluid + walls) the world may hold */
  psph_run_tasks_fn* run_tasks; /**< the host's task system; NULL (the default) = the library's oneTBB pool */
  void* user_task_context;      /**< passed to run_tasks */
  uint32_t worker_count;        /**< threads run_tasks may use at once, the caller's included (informational; 0 reads as 1) */
  float slow_interval;          /**< watercolor preset: absorption and pigment diffusion step at most this often, s, in [0, 1];
                                     0 (the default) = every sub-step, 1/60 = once per frame of a 60 Hz game */
} psph_world_def;

/** Flags of psph_step (bits of psph_step_result::flags). */
enum {
  PSPH_FLAG_PRESSURE_NOT_CONVERGED = 1u << 0, /**< a sub-step hit the pressure iteration cap */
  PSPH_FLAG_NON_FINITE_STATE = 1u << 1,       /**< a NaN/inf appeared; the frame was rolled back */
  PSPH_FLAG_LEFT_DOMAIN = 1u << 2,            /**< some particle is outside the domain */
  PSPH_FLAG_DT_AT_MINIMUM = 1u << 3,          /**< a sub-step wanted a step below the minimum */
  PSPH_FLAG_FRAME_INCOMPLETE = 1u << 4,       /**< the frame stopped at a sub-step or time limit */
  PSPH_FLAG_INVALID_FRAME_DT = 1u << 5        /**< the frame time was NaN, infinite, zero or negative */
};

/** What one psph_step did. */
typedef struct psph_step_result {
  uint32_t substeps;       /**< sub-steps taken */
  uint32_t flags;          /**< PSPH_FLAG_* bits */
  double simulated;        /**< simulated time advanced, s */
  double seconds;          /**< wall time of the call, s */
  uint32_t absorbed;       /**< particles absorbed into paper in this call */
  uint32_t particle_count; /**< fluid particles after the call */
} psph_step_result;

/** A definition with defaults: 1 cm water in a 20 x 30 x 10 cm tank, a 10 x 10 x 10 cm block of fluid. */
psph_world_def psph_default_world_def(void);
/** Creates a world; returns a null id (index 0) and sets psph_last_error() on a bad definition. */
psph_world_id psph_create_world(const psph_world_def* def);
/** Destroys a world (a stale id is ignored). */
void psph_destroy_world(psph_world_id world);
/** True while the world exists. */
bool psph_world_is_valid(psph_world_id world);
/** The last error of this thread (empty when none), valid until its next failing call. */
const char* psph_last_error(void);

/** Advances by frame_dt seconds in adaptive sub-steps, at most max_substeps of them (0 = the library's cap). */
psph_step_result psph_step(psph_world_id world, double frame_dt, uint32_t max_substeps);
/** Simulated time, s. */
double psph_time(psph_world_id world);
/** Number of fluid particles. */
size_t psph_particle_count(psph_world_id world);
/** Copies up to `capacity` fluid positions (x, y, z floats each, m) into xyz; returns how many it copied. */
size_t psph_get_positions(psph_world_id world, float* xyz, size_t capacity);
/** Copies up to `capacity` fluid velocities (m/s); returns how many it copied. */
size_t psph_get_velocities(psph_world_id world, float* xyz, size_t capacity);
/** Copies up to `capacity` stable particle ids; returns how many it copied. */
size_t psph_get_ids(psph_world_id world, uint32_t* ids, size_t capacity);
/** Adds `count` particles of the world's fluid at xyz (m) with velocity v (m/s, may be null); returns the number
 *  added (0 and psph_last_error() on a bad point). */
size_t psph_add_particles(psph_world_id world, const float* xyz, size_t count, const float* v);
/** Removes the fluid particles within `radius` (m) of `center`; returns how many. */
size_t psph_remove_particles(psph_world_id world, const float center[3], float radius);
/** Drives the particles within `radius` of `point` toward `target` (m) for a frame of dt seconds, as a user
 *  dragging paint with a stiffness (1/s); returns how many it drove. */
size_t psph_drag(psph_world_id world, const float point[3], float radius, const float target[3], float stiffness, float dt);

/** Writes the world's state (a checkpoint) into buffer if it has `capacity` bytes; returns the size of the state in
 *  bytes either way (call with a null buffer to ask), 0 for a stale id. */
size_t psph_save_state(psph_world_id world, void* buffer, size_t capacity);
/** Restores a state saved from a world of the same preset and definition; false (and psph_last_error()) for bad
 *  data, which leaves the world as it was. */
bool psph_restore_state(psph_world_id world, const void* data, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* PAINTSPH_PAINTSPH_H */
