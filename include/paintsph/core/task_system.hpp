#pragma once
/// @file
/// The scheduler the library's parallel loops run on, which a host (a game with its own job system, a renderer)
/// can supply. Modelled on Box2D v3's task callbacks: the library cuts every loop into a fixed set of blocks and
/// hands the task system a range of block indices to cover; the task system only decides which thread runs
/// which blocks. The partition, and the order in which block results are combined, never depend on it, so
/// every result is bitwise identical with any task system and any number of threads.
///
/// oneTBB is the default (tbb_task_system()); serial_task_system() runs everything on the calling thread.
/// A simulation uses the one set with simulation_builder::tasks() or basic_simulation::set_task_system();
/// free functions (splatter, renderer, canvas) use the one of the innermost task_scope on the calling thread.

#include <cstddef>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// A range of work the library hands to a task system: body(context, begin, end) runs blocks [begin, end).
/// It never throws (the library catches inside and rethrows on the calling thread after run() returns).
using task_body = void (*)(void* context, std::size_t begin, std::size_t end) noexcept;

/// The interface a host implements to run the library's parallel loops on its own threads.
class task_system {
 public:
  virtual ~task_system() = default;

  /// Threads that may run blocks at the same time, the calling thread included, >= 1. For information (the
  /// library's partition does not depend on it).
  [[nodiscard]] virtual std::size_t worker_count() const noexcept = 0;

  /// Calls body(context, b, e) for disjoint ranges [b, e) that together cover [0, count) exactly once, on any
  /// threads (the calling one included) and in any order, and returns when every call has returned. A range may
  /// be as small as one block; count >= 1. The calls of one run() may proceed at the same time: they write
  /// disjoint data. A simulation calls run() from the thread that steps it, so simulations sharing a task system
  /// and stepped on different threads call it concurrently; a body never calls run() (a loop inside a block runs
  /// serially).
  virtual void run(std::size_t count, task_body body, void* context) = 0;

 protected:
  task_system() = default;
  task_system(const task_system&) = default;
  task_system& operator=(const task_system&) = default;
};

/// The default task system: oneTBB's work-stealing pool (its thread count follows tbb::global_control and the
/// enclosing tbb::task_arena). One object for the process.
[[nodiscard]] task_system& tbb_task_system() noexcept;

/// Runs every loop on the calling thread, in block order. One object for the process.
[[nodiscard]] task_system& serial_task_system() noexcept;

/// The task system the library's loops use on this thread now: that of the innermost task_scope, or
/// tbb_task_system() when there is none. Inside a block (a body called by run()) it is serial_task_system().
[[nodiscard]] task_system& current_task_system() noexcept;

/// Makes a task system the current one on this thread for the scope's lifetime (a null pointer changes
/// nothing). Scopes nest; each must end on the thread that made it, in reverse order.
class task_scope {
 public:
  /// Makes `*tasks` current (no effect when null); the task system must outlive the scope.
  explicit task_scope(task_system* tasks) noexcept;
  /// Makes `tasks` current; it must outlive the scope.
  explicit task_scope(task_system& tasks) noexcept : task_scope(&tasks) {}
  ~task_scope();
  task_scope(const task_scope&) = delete;             ///< not copyable
  task_scope& operator=(const task_scope&) = delete;  ///< not copyable

 private:
  task_system* previous_ = nullptr;
  bool active_ = false;
};

namespace detail {
/// Marks the calling thread as running a block (nested parallel loops then run serially). Library internal.
class in_block {
 public:
  in_block() noexcept;
  ~in_block();
  in_block(const in_block&) = delete;
  in_block& operator=(const in_block&) = delete;
};
}  // namespace detail

PAINTSPH_NAMESPACE_END
