find_package(benchmark REQUIRED)

# Google Benchmark kernels: every bench/micro/*.cpp goes into one program.
file(GLOB _micro CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp")
if(_micro)
  add_executable(paintsph_bench_micro ${_micro})
  target_link_libraries(paintsph_bench_micro PRIVATE paintsph_shared benchmark::benchmark benchmark::benchmark_main)
  paintsph_configure_program(paintsph_bench_micro)
endif()

# Whole-scene runners and sweeps: one program per file.
foreach(_kind scenes sweeps)
  file(GLOB _progs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_kind}/*.cpp")
  foreach(_src IN LISTS _progs)
    get_filename_component(_name "${_src}" NAME_WE)
    add_executable(${_name} "${_src}")
    target_link_libraries(${_name} PRIVATE paintsph_shared)
    paintsph_configure_program(${_name})
  endforeach()
endforeach()

# scene_runner: steps per second and a state hash per scene (bench/scenes/scene_runner.cpp). Every line of
# scene_hashes.txt for this build's precision becomes a test that runs the scene at 1 and 2 threads and
# compares the hash with the committed one. The hashes are for g++ on x86-64 without -march=native. With
# PAINTSPH_NATIVE on a CPU with FMA, g++ contracts a*b+c into fused multiply-adds and every hash changes
# (measured; with -ffp-contract=off added to CMAKE_CXX_FLAGS the native build gives the committed bits), so
# native builds without that flag, and other compilers, do not register the tests.
if(TARGET scene_runner)
  set(_scene_hashes "${CMAKE_CURRENT_SOURCE_DIR}/scenes/scene_hashes.txt")
  target_compile_definitions(scene_runner PRIVATE PAINTSPH_SCENE_HASHES="${_scene_hashes}" PAINTSPH_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
  if(PAINTSPH_BUILD_TESTS AND EXISTS "${_scene_hashes}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_scene_hashes}")
    if((PAINTSPH_NATIVE AND NOT CMAKE_CXX_FLAGS MATCHES "-ffp-contract=off") OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      message(STATUS "paintsph: scene_runner hash tests skipped (the committed hashes are for g++ without FMA contraction: "
                     "PAINTSPH_NATIVE needs -ffp-contract=off in CMAKE_CXX_FLAGS)")
    else()
      if(PAINTSPH_DOUBLE)
        set(_precision double)
      else()
        set(_precision float)
      endif()
      file(STRINGS "${_scene_hashes}" _hash_lines REGEX "^[A-Za-z0-9_]+[ \t]+(float|double)[ \t]+[0-9]+[ \t]+0x[0-9a-fA-F]+")
      foreach(_line IN LISTS _hash_lines)
        string(REGEX REPLACE "[ \t]+" ";" _fields "${_line}")
        list(GET _fields 0 _scene)
        list(GET _fields 1 _prec)
        list(GET _fields 2 _steps)
        if(NOT _prec STREQUAL _precision)
          continue()
        endif()
        set(_test "scene_runner:hash:${_scene}")
        if(TEST "${_test}")
          set(_test "${_test}:${_steps}")
        endif()
        add_test(NAME "${_test}" COMMAND scene_runner --scene ${_scene} --steps ${_steps} --threads 1,2 --validate-hash)
        set_tests_properties("${_test}" PROPERTIES TIMEOUT 600 LABELS scene_runner)
      endforeach()
    endif()
  endif()
endif()
