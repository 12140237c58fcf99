# ASan + UBSan for the library and everything built beside it (PAINTSPH_SANITIZE=ON).
function(paintsph_enable_sanitizers target)
  if(PAINTSPH_SANITIZE AND NOT MSVC)
    set(_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_compile_options(${target} PRIVATE ${_flags})
    target_link_options(${target} PUBLIC ${_flags})
  endif()
endfunction()
