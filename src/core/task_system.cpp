#include "paintsph/core/task_system.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

PAINTSPH_NAMESPACE_BEGIN

namespace {

class tbb_tasks final : public task_system {
 public:
  [[nodiscard]] std::size_t worker_count() const noexcept override {
    return static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  }
  void run(std::size_t count, task_body body, void* context) override {
    // One task per block (grain 1, simple partitioner): the blocks are the library's fixed partition.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, count, 1), [&](const tbb::blocked_range<std::size_t>& r) { body(context, r.begin(), r.end()); },
        tbb::simple_partitioner{});
  }
};

class serial_tasks final : public task_system {
 public:
  [[nodiscard]] std::size_t worker_count() const noexcept override { return 1; }
  void run(std::size_t count, task_body body, void* context) override { body(context, 0, count); }
};

thread_local task_system* current = nullptr;  // innermost task_scope of this thread
thread_local int block_depth = 0;             // > 0 while this thread runs a block

}  // namespace

task_system& tbb_task_system() noexcept {
  static tbb_tasks tasks;
  return tasks;
}

task_system& serial_task_system() noexcept {
  static serial_tasks tasks;
  return tasks;
}

task_system& current_task_system() noexcept {
  if (block_depth > 0) return serial_task_system();
  return current != nullptr ? *current : tbb_task_system();
}

task_scope::task_scope(task_system* tasks) noexcept : previous_(current), active_(tasks != nullptr) {
  if (active_) current = tasks;
}

task_scope::~task_scope() {
  if (active_) current = previous_;
}

namespace detail {
in_block::in_block() noexcept { ++block_depth; }
in_block::~in_block() { --block_depth; }
}  // namespace detail

PAINTSPH_NAMESPACE_END
