# Warnings go on targets, never into global flags.
function(paintsph_set_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${PAINTSPH_WERROR}>:/WX>)
  else()
    target_compile_options(${target} PRIVATE
      -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
      -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
      -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough
      $<$<BOOL:${PAINTSPH_WERROR}>:-Werror>)
  endif()
endfunction()

# The library itself also refuses silent float-to-double promotion, which slows hot loops.
function(paintsph_set_library_warnings target)
  paintsph_set_warnings(${target})
  if(NOT MSVC)
    target_compile_options(${target} PRIVATE -Wdouble-promotion)
  endif()
endfunction()

# Hot loops call std::sqrt; without -fno-math-errno the errno branch blocks vectorisation.
function(paintsph_set_fast_math_flags target)
  if(NOT MSVC)
    target_compile_options(${target} PRIVATE -fno-math-errno $<$<BOOL:${PAINTSPH_NATIVE}>:-march=native>)
  endif()
endfunction()

# Tests, examples and benchmarks get the same treatment as the library.
function(paintsph_configure_program target)
  paintsph_set_warnings(${target})
  paintsph_set_fast_math_flags(${target})
  paintsph_enable_sanitizers(${target})
endfunction()
