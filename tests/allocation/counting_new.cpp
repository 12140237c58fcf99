// The counting global operator new / delete of test_allocation (see counting_new.hpp).

#include "counting_new.hpp"

#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

namespace {

std::atomic<std::size_t> calls{0};
std::atomic<std::size_t> requested{0};
std::atomic<bool> tracing{false};
std::atomic<long> trace_left{-1};  // -1: PAINTSPH_ALLOC_TRACE not read yet
thread_local bool in_trace = false;

void trace(std::size_t size) noexcept {
  if (!tracing.load(std::memory_order_relaxed) || in_trace) return;
  in_trace = true;  // backtrace() may allocate the first time it runs
  if (trace_left.load() < 0) {
    const char* e = std::getenv("PAINTSPH_ALLOC_TRACE");
    trace_left.store(e != nullptr ? std::atol(e) : 0);
  }
  if (trace_left.fetch_sub(1) > 0) {
    void* frames[32];
    const int n = backtrace(frames, 32);
    char line[64];
    const int len = std::snprintf(line, sizeof line, "--- operator new(%zu)\n", size);
    if (len > 0) (void)!write(2, line, static_cast<std::size_t>(len));
    backtrace_symbols_fd(frames, n, 2);
  }
  in_trace = false;
}

void* allocate(std::size_t size, std::size_t align, bool nothrow) {
  calls.fetch_add(1, std::memory_order_relaxed);
  requested.fetch_add(size, std::memory_order_relaxed);
  trace(size);
  if (size == 0) size = 1;
  void* p = nullptr;
  if (align <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else if (posix_memalign(&p, align, size) != 0) {
    p = nullptr;
  }
  if (p == nullptr && !nothrow) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace counting_new {
std::size_t count() noexcept { return calls.load(); }
std::size_t bytes() noexcept { return requested.load(); }
void arm_trace(bool on) noexcept { tracing.store(on); }
}  // namespace counting_new

// NOLINTBEGIN(misc-new-delete-overloads)
void* operator new(std::size_t n) { return allocate(n, 0, false); }
void* operator new[](std::size_t n) { return allocate(n, 0, false); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0, true); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0, true); }
void* operator new(std::size_t n, std::align_val_t a) { return allocate(n, static_cast<std::size_t>(a), false); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate(n, static_cast<std::size_t>(a), false); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a), true);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a), true);
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
// NOLINTEND(misc-new-delete-overloads)
