# ASan + UBSan (PAINTSPH_SANITIZE=ON) or ThreadSanitizer (PAINTSPH_TSAN=ON) for the library and everything built
# beside it.
# The link options are PUBLIC, so every program that links paintsph::paintsph (installed or not) links the
# sanitizer runtimes too.
function(paintsph_enable_sanitizers target)
  if(PAINTSPH_TSAN AND NOT MSVC)
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=thread)
  endif()
  if(PAINTSPH_SANITIZE AND NOT MSVC)
    set(_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    # GCC 12's ASan instrumentation makes -Wmaybe-uninitialized report false positives inside libstdc++
    # (std::function in <regex>, reached from Catch2); with -Werror they would stop the sanitizer build.
    # The Release build keeps the warning, so real cases are still caught there.
    target_compile_options(${target} PRIVATE ${_flags} $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
    target_link_options(${target} PUBLIC ${_flags})
  endif()
endfunction()

# PAINTSPH_FUZZ=ON: coverage instrumentation for libFuzzer plus ASan + UBSan on the library (fuzzer-no-link: the
# fuzz targets of tests/fuzz link libFuzzer's main themselves with -fsanitize=fuzzer). Clang only.
function(paintsph_enable_fuzzing target)
  if(PAINTSPH_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "PAINTSPH_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}; configure with "
                          "-DCMAKE_CXX_COMPILER=clang++-16 or run scripts/fuzz.sh")
    endif()
    set(_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_compile_options(${target} PRIVATE ${_flags})
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()
