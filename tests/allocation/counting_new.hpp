#pragma once
// A counting replacement of the global operator new and delete (every form: plain, array, nothrow, sized,
// aligned), for the test program of this folder only: it is defined in counting_new.cpp, which only
// test_allocation links, so no other test sees it.
//
// Every call of any operator new form, on any thread (oneTBB workers included), adds one to count() and its
// size to bytes(). Under AddressSanitizer the replacement takes precedence over the sanitizer's own operator
// new (the allocation still goes through the sanitizer's malloc, so leaks and overflows are still caught).
//
// Set PAINTSPH_ALLOC_TRACE=n in the environment to print the call stack of the first n allocations made while
// tracing is armed (arm_trace()) to stderr: the frames are "binary(+offset)" and `addr2line -f -C -e binary
// offset` names them.

#include <cstddef>

namespace counting_new {

/// Number of operator new calls since the program started (all threads).
[[nodiscard]] std::size_t count() noexcept;
/// Bytes requested by those calls.
[[nodiscard]] std::size_t bytes() noexcept;
/// Starts (true) or stops (false) printing the stacks of allocations (see PAINTSPH_ALLOC_TRACE).
void arm_trace(bool on) noexcept;

}  // namespace counting_new
