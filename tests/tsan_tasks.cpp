// The ThreadSanitizer build of the tests (PAINTSPH_TSAN): a Catch2 listener makes a std::thread pool the current
// task system of the test thread for the whole run, so every parallel loop of the library runs on threads whose
// hand-overs TSan sees (tests/thread_pool_tasks.hpp). Two workers beside the test thread: blocks next to each
// other in index order run at the same time, which is where a write to a neighbour's slot would race.
// Listeners need Catch2 v2's external interfaces.
#define CATCH_CONFIG_EXTERNAL_INTERFACES
#include <catch2/catch.hpp>

#include <memory>

#include "paintsph/core/task_system.hpp"
#include "thread_pool_tasks.hpp"

namespace {

class tsan_tasks final : public Catch::TestEventListenerBase {
 public:
  using TestEventListenerBase::TestEventListenerBase;

  void testRunStarting(const Catch::TestRunInfo&) override {
    pool_ = std::make_unique<test_support::thread_pool_tasks>(2);
    scope_ = std::make_unique<paintsph::task_scope>(*pool_);
  }
  void testRunEnded(const Catch::TestRunStats&) override {
    scope_.reset();
    pool_.reset();
  }

 private:
  std::unique_ptr<test_support::thread_pool_tasks> pool_;
  std::unique_ptr<paintsph::task_scope> scope_;
};

}  // namespace

CATCH_REGISTER_LISTENER(tsan_tasks)
