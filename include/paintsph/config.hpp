#pragma once
/// @file
/// Scalar type, inline versioned namespace and the assert hook.
///
/// The scalar type is chosen when the library is built (CMake option PAINTSPH_DOUBLE) and travels to
/// users through the `paintsph::paintsph` target's compile definitions. It is also part of the inline
/// namespace, so a program compiled with the other precision fails to link: the mismatch cannot reach
/// run time.

#include "paintsph/version.hpp"

#ifndef PAINTSPH_DOUBLE
#error "PAINTSPH_DOUBLE is not defined: link the paintsph::paintsph target (it sets the precision the library was built with)."
#endif

#if PAINTSPH_DOUBLE
#define PAINTSPH_ABI_NAMESPACE v0_double
#else
#define PAINTSPH_ABI_NAMESPACE v0_float
#endif

/// Opens the library namespace with its inline, versioned and precision-tagged inner namespace.
#define PAINTSPH_NAMESPACE_BEGIN \
  namespace paintsph {           \
  inline namespace PAINTSPH_ABI_NAMESPACE {
/// Closes what PAINTSPH_NAMESPACE_BEGIN opened.
#define PAINTSPH_NAMESPACE_END \
  }                            \
  }

PAINTSPH_NAMESPACE_BEGIN

#if PAINTSPH_DOUBLE
/// The scalar type of every physical quantity in the library.
using real = double;
#else
/// The scalar type of every physical quantity in the library.
using real = float;
#endif

/// True when the library was built in double precision.
inline constexpr bool is_double_precision = PAINTSPH_DOUBLE != 0;

/// Called when an internal invariant fails. The default prints the message and aborts.
using assert_handler = void (*)(const char* expression, const char* file, int line);

/// Replaces the assert handler; returns the previous one. Thread-safe; a null handler restores the default.
assert_handler set_assert_handler(assert_handler handler) noexcept;

/// Invokes the current assert handler (used by PAINTSPH_ASSERT).
void assert_failed(const char* expression, const char* file, int line);

PAINTSPH_NAMESPACE_END

#ifdef NDEBUG
#define PAINTSPH_ASSERT(expr) static_cast<void>(0)
#else
/// Checks an internal invariant in debug builds.
#define PAINTSPH_ASSERT(expr) ((expr) ? static_cast<void>(0) : ::paintsph::assert_failed(#expr, __FILE__, __LINE__))
#endif
