/* The C API from C99: create a world of each preset, step it, read its particles, add and remove some, drag,
 * save and restore, destroy; stale ids and bad input are refused. Exits non-zero on the first failed check. */
#include <math.h>
#include <paintsph/paintsph.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

static float lowest_y(psph_world_id w) {
  size_t n = psph_particle_count(w);
  float* x = malloc(3 * n * sizeof(float));
  float lo = 1e9f;
  size_t i;
  CHECK(psph_get_positions(w, x, n) == n);
  for (i = 0; i < n; ++i)
    if (x[3 * i + 1] < lo) lo = x[3 * i + 1];
  free(x);
  return lo;
}

/* A host task system: runs the ranges on the calling thread in two halves, the second half first (any order and
 * split must give the same result), and counts its calls. */
static int task_runs = 0;
static void run_tasks(size_t count, psph_task_body* body, void* body_context, void* user_context) {
  size_t half = count / 2;
  ++*(int*)user_context;
  if (half < count) body(body_context, half, count);
  if (half > 0) body(body_context, 0, half);
}

/* 1 when the two worlds hold the same number of particles at bitwise the same positions. */
static int same_positions(psph_world_id a, psph_world_id b) {
  size_t n = psph_particle_count(a), i;
  float *xa, *xb;
  int same = n == psph_particle_count(b);
  xa = malloc(3 * n * sizeof(float));
  xb = malloc(3 * n * sizeof(float));
  if (psph_get_positions(a, xa, n) != n || psph_get_positions(b, xb, n) != n) same = 0;
  for (i = 0; same && i < 3 * n; ++i)
    if (xa[i] != xb[i]) same = 0;
  free(xa);
  free(xb);
  return same;
}

int main(void) {
  psph_world_def def = psph_default_world_def();
  psph_preset presets[4] = {PSPH_PRESET_FLUID, PSPH_PRESET_VISCOELASTIC, PSPH_PRESET_WATERCOLOR, PSPH_PRESET_INK};
  int p;
  for (p = 0; p < 4; ++p) {
    psph_world_id w, other;
    psph_step_result r;
    size_t n0, size, i;
    void* state;
    float point[3] = {0.05f, 0.05f, 0.05f}, target[3] = {0.15f, 0.05f, 0.05f}, add[6] = {0.15f, 0.2f, 0.05f, 0.16f, 0.2f, 0.05f};
    def = psph_default_world_def();
    def.preset = presets[p];
    def.spacing = 0.02f;
    if (def.preset == PSPH_PRESET_VISCOELASTIC) {
      def.kinematic_viscosity = 0.01f;
      def.elasticity = 1.0f;
    }
    w = psph_create_world(&def);
    CHECK(psph_world_is_valid(w));
    n0 = psph_particle_count(w);
    CHECK(n0 == 125); /* a 10 cm cube at 2 cm */
    r = psph_step(w, 1.0 / 60, 0);
    CHECK(r.substeps > 0);
    CHECK((r.flags & (PSPH_FLAG_NON_FINITE_STATE | PSPH_FLAG_INVALID_FRAME_DT)) == 0);
    CHECK(fabs(psph_time(w) - 1.0 / 60) < 1e-9);
    CHECK(lowest_y(w) > -0.03f);
    /* Checkpoint, step on, restore: the same positions as right after the save. */
    size = psph_save_state(w, NULL, 0);
    CHECK(size > 0);
    state = malloc(size);
    CHECK(psph_save_state(w, state, size) == size);
    {
      size_t n = psph_particle_count(w);
      float* before = malloc(3 * n * sizeof(float));
      float* after = malloc(3 * n * sizeof(float));
      psph_get_positions(w, before, n);
      for (i = 0; i < 3; ++i) psph_step(w, 1.0 / 60, 0);
      CHECK(psph_restore_state(w, state, size));
      CHECK(psph_get_positions(w, after, n) == n);
      CHECK(memcmp(before, after, 3 * n * sizeof(float)) == 0);
      free(before);
      free(after);
    }
    CHECK(!psph_restore_state(w, state, size / 2)); /* truncated */
    CHECK(strstr(psph_last_error(), "checkpoint") != NULL);
    free(state);
    /* Add, drag, remove. */
    CHECK(psph_add_particles(w, add, 2, NULL) == 2);
    CHECK(psph_particle_count(w) == n0 + 2);
    CHECK(psph_drag(w, point, 0.03f, target, 20.0f, 1.0f / 60) > 0);
    CHECK(psph_remove_particles(w, add, 0.001f) == 1);
    CHECK(psph_particle_count(w) == n0 + 1);
    r = psph_step(w, 1.0 / 60, 1);
    CHECK(r.substeps == 1);
    CHECK(r.particle_count == psph_particle_count(w));
    /* A point outside the domain is refused with a message naming the field. */
    {
      float far[3] = {100.0f, 0.0f, 0.0f};
      CHECK(psph_add_particles(w, far, 1, NULL) == 0);
      CHECK(strstr(psph_last_error(), "add_particles.positions") != NULL);
    }
    /* A destroyed world's id goes stale, and a new world in the same slot does not answer to it. */
    psph_destroy_world(w);
    CHECK(!psph_world_is_valid(w));
    CHECK(psph_particle_count(w) == 0);
    CHECK(psph_step(w, 0.01, 0).substeps == 0);
    other = psph_create_world(&def);
    CHECK(psph_world_is_valid(other));
    CHECK(other.index == w.index && other.generation != w.generation);
    CHECK(!psph_world_is_valid(w));
    psph_destroy_world(other);
  }
  /* A host task system gives the same particles as the default one. */
  {
    psph_world_id a, b;
    size_t i;
    def = psph_default_world_def();
    def.spacing = 0.01f;
    a = psph_create_world(&def);
    def.run_tasks = run_tasks;
    def.user_task_context = &task_runs;
    def.worker_count = 2;
    b = psph_create_world(&def);
    CHECK(psph_world_is_valid(a) && psph_world_is_valid(b));
    for (i = 0; i < 3; ++i) {
      psph_step(a, 1.0 / 60, 0);
      psph_step(b, 1.0 / 60, 0);
    }
    CHECK(task_runs > 0);
    CHECK(same_positions(a, b));
    psph_destroy_world(a);
    psph_destroy_world(b);
  }
  /* Watercolor with its paper and diffusion stepping once per frame: the same frames, unflagged, and the slow steps'
     clock survives a checkpoint (a world restored between two of them steps on as the original does). */
  {
    psph_world_id a, b;
    psph_step_result r;
    void* state;
    size_t size, i;
    def = psph_default_world_def();
    def.preset = PSPH_PRESET_WATERCOLOR;
    def.spacing = 0.02f;
    def.slow_interval = 1.0f / 30;
    a = psph_create_world(&def);
    b = psph_create_world(&def);
    CHECK(psph_world_is_valid(a) && psph_world_is_valid(b));
    for (i = 0; i < 5; ++i) {
      r = psph_step(a, 1.0 / 60, 0);
      CHECK((r.flags & (PSPH_FLAG_NON_FINITE_STATE | PSPH_FLAG_PRESSURE_NOT_CONVERGED)) == 0);
    }
    size = psph_save_state(a, NULL, 0);
    state = malloc(size);
    CHECK(psph_save_state(a, state, size) == size);
    CHECK(psph_restore_state(b, state, size));
    for (i = 0; i < 5; ++i) {
      psph_step(a, 1.0 / 60, 0);
      psph_step(b, 1.0 / 60, 0);
    }
    CHECK(same_positions(a, b));
    free(state);
    psph_destroy_world(a);
    psph_destroy_world(b);
  }
  /* Bad definitions. */
  def = psph_default_world_def();
  def.slow_interval = -1.0f;
  CHECK(!psph_world_is_valid(psph_create_world(&def)));
  CHECK(strstr(psph_last_error(), "psph_world_def.slow_interval") != NULL);
  def = psph_default_world_def();
  def.spacing = -1.0f;
  CHECK(!psph_world_is_valid(psph_create_world(&def)));
  CHECK(strstr(psph_last_error(), "psph_world_def.spacing") != NULL);
  CHECK(!psph_world_is_valid(psph_create_world(NULL)));
  def = psph_default_world_def();
  def.preset = (psph_preset)42;
  CHECK(!psph_world_is_valid(psph_create_world(&def)));
  CHECK(strstr(psph_last_error(), "psph_world_def.preset") != NULL);
  if (failures == 0) printf("c_api consumer: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
