# ASan + UBSan for the library and everything built beside it (PAINTSPH_SANITIZE=ON).
# The link options are PUBLIC, so every program that links paintsph::paintsph (installed or not) links the
# sanitizer runtimes too.
function(paintsph_enable_sanitizers target)
  if(PAINTSPH_SANITIZE AND NOT MSVC)
    set(_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    # GCC 12's ASan instrumentation makes -Wmaybe-uninitialized report false positives inside libstdc++
    # (std::function in <regex>, reached from Catch2); with -Werror they would stop the sanitizer build.
    # The Release build keeps the warning, so real cases are still caught there.
    target_compile_options(${target} PRIVATE ${_flags} $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
    target_link_options(${target} PUBLIC ${_flags})
  endif()
endfunction()
