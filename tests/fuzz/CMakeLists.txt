# libFuzzer targets (PAINTSPH_FUZZ=ON, clang only): one program per fuzz_<target>.cpp, each linked with
# -fsanitize=fuzzer,address,undefined against the instrumented library. Seed inputs are in corpus/<target>/.
# scripts/fuzz.sh configures, builds and runs them (scripts/test.sh runs it for a few seconds per target).
#
# The targets are linked against their own instrumented copy of the library sources they use, not the whole of
# libpaintsph: the renderer, splatter, ink canvas, VTK writer and interaction sources are left out, which saves
# about 40% of the library's compile time under clang with coverage and sanitizers.
set(_lib_dirs absorption core io neighbor)
set(_lib_srcs "${PROJECT_SOURCE_DIR}/src/simulation.cpp")
foreach(_d IN LISTS _lib_dirs)
  file(GLOB _s CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/${_d}/*.cpp")
  list(APPEND _lib_srcs ${_s})
endforeach()
list(FILTER _lib_srcs EXCLUDE REGEX "/io/vtk\\.cpp$")
add_library(paintsph_fuzz_lib STATIC ${_lib_srcs})
target_compile_features(paintsph_fuzz_lib PUBLIC cxx_std_20)
target_include_directories(paintsph_fuzz_lib PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(paintsph_fuzz_lib PUBLIC Eigen3::Eigen TBB::tbb fmt::fmt PRIVATE PNG::PNG)
target_compile_definitions(paintsph_fuzz_lib PUBLIC PAINTSPH_DOUBLE=$<BOOL:${PAINTSPH_DOUBLE}>)
paintsph_set_library_warnings(paintsph_fuzz_lib)
paintsph_set_fast_math_flags(paintsph_fuzz_lib)
paintsph_enable_fuzzing(paintsph_fuzz_lib)

file(GLOB _fuzz_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_custom_target(paintsph_fuzz_targets)
foreach(_src IN LISTS _fuzz_srcs)
  get_filename_component(_exe "${_src}" NAME_WE)
  add_executable(${_exe} "${_src}")
  target_link_libraries(${_exe} PRIVATE paintsph_fuzz_lib)
  paintsph_set_warnings(${_exe})
  paintsph_set_fast_math_flags(${_exe})
  target_compile_options(${_exe} PRIVATE ${_fuzz_flags})
  target_link_options(${_exe} PRIVATE ${_fuzz_flags})
  add_dependencies(paintsph_fuzz_targets ${_exe})
endforeach()
