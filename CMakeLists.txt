cmake_minimum_required(VERSION 3.21)

# The version lives in one header; CMake reads it from there.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/paintsph/version.hpp" _paintsph_version_hpp)
foreach(_part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define PAINTSPH_VERSION_${_part} ([0-9]+)" _ "${_paintsph_version_hpp}")
  set(_paintsph_${_part} "${CMAKE_MATCH_1}")
endforeach()

project(paintsph
  VERSION ${_paintsph_MAJOR}.${_paintsph_MINOR}.${_paintsph_PATCH}
  DESCRIPTION "SPH physics of real paint: fluidity, pigment diffusion, paper absorption"
  LANGUAGES CXX)

option(PAINTSPH_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(PAINTSPH_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(PAINTSPH_BUILD_BENCH "Build the benchmarks and sweeps" ${PROJECT_IS_TOP_LEVEL})
option(PAINTSPH_WERROR "Treat compiler warnings as errors" OFF)
option(PAINTSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# ThreadSanitizer: the library and the test programs that hold [threads] test cases, which run on a task system
# on std::thread (tests/thread_pool_tasks.hpp) since TSan cannot see oneTBB's uninstrumented synchronisation.
option(PAINTSPH_TSAN "Build with ThreadSanitizer (the [threads] tests only)" OFF)
option(PAINTSPH_DOUBLE "Use double instead of float as the scalar type" OFF)
option(PAINTSPH_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
option(PAINTSPH_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
# libFuzzer targets of tests/fuzz (clang only; scripts/fuzz.sh configures and runs them): they are compiled with
# -fsanitize=fuzzer,address,undefined against an instrumented copy of the library sources they need.
option(PAINTSPH_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
# Unity builds of the test programs: the files of one program (tests/<folder>/) are compiled as one translation
# unit, so Catch2, Eigen and the simulation templates they share are parsed and instantiated once per program
# instead of once per file. The examples and benchmarks are one file per program, except bench/micro, whose
# files still share helper names (spacing, scene, make_scene) and so are compiled one by one.
option(PAINTSPH_UNITY_BUILD "Compile each test program as one translation unit (faster clean builds)" ON)

if(PAINTSPH_TSAN AND PAINTSPH_SANITIZE)
  message(FATAL_ERROR "PAINTSPH_TSAN and PAINTSPH_SANITIZE cannot be combined (ThreadSanitizer excludes AddressSanitizer)")
endif()

# Only a top-level build picks a default build type; a parent project keeps its own choice.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(paintsph_warnings)
include(paintsph_sanitizers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)

# Two libraries. paintsph (paintsph::paintsph) is the simulation: every module a scene is built from, with no
# image or file-format dependency, so a game can link it alone. paintsph_output (paintsph::output) is what turns a
# simulation into pictures and files: the splatter, the renderer and mesher, PNG/PLY/OBJ/VTK, the ink canvas; it
# links libpng. Sources are globbed so that each module folder owns its files without a shared list to edit.
set(_paintsph_output_dirs splat render io ink)
file(GLOB_RECURSE _paintsph_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
set(_paintsph_output_sources)
foreach(_dir IN LISTS _paintsph_output_dirs)
  list(FILTER _paintsph_sources EXCLUDE REGEX "/src/${_dir}/")
  file(GLOB_RECURSE _s CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${_dir}/*.cpp")
  list(APPEND _paintsph_output_sources ${_s})
endforeach()
# While the major version is 0 a minor release may break the ABI, so the soname carries major.minor (0.x);
# from 1.0 on it is the major version alone.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_paintsph_soversion ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(_paintsph_soversion ${PROJECT_VERSION_MAJOR})
endif()

add_library(paintsph ${_paintsph_sources})
add_library(paintsph::paintsph ALIAS paintsph)
target_compile_features(paintsph PUBLIC cxx_std_20)
target_include_directories(paintsph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(paintsph PUBLIC Eigen3::Eigen TBB::tbb fmt::fmt)
# The precision is part of the public interface: it selects the scalar type and the inline namespace,
# so a program built with the other precision fails to link against this library.
target_compile_definitions(paintsph PUBLIC PAINTSPH_DOUBLE=$<BOOL:${PAINTSPH_DOUBLE}>)

add_library(paintsph_output ${_paintsph_output_sources})
add_library(paintsph::output ALIAS paintsph_output)
target_link_libraries(paintsph_output PUBLIC paintsph PRIVATE PNG::PNG)

foreach(_lib paintsph paintsph_output)
  set_target_properties(${_lib} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${_paintsph_soversion} POSITION_INDEPENDENT_CODE ON)
  paintsph_set_library_warnings(${_lib})
  paintsph_set_fast_math_flags(${_lib})
  paintsph_enable_sanitizers(${_lib})
endforeach()
set_target_properties(paintsph PROPERTIES EXPORT_NAME paintsph)
set_target_properties(paintsph_output PROPERTIES EXPORT_NAME output)
# src/neighbor/pair_sums.cpp compiles its neighbour loops for AVX2 and AVX-512 besides the baseline and picks one
# at run time; g++'s generic tuning emulates gathers with scalar loads, which those loops need in hardware. Tuning
# changes only the choice of instructions, never a result.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT PAINTSPH_NATIVE)
  set_source_files_properties(src/neighbor/pair_sums.cpp PROPERTIES COMPILE_OPTIONS -mtune-ctrl=use_gather)
endif()
# The hot loops are header templates compiled in the user's own files, so the flag they need travels with the
# target: without -fno-math-errno, GCC keeps a scalar call path around every sqrt for errno (issue 17 measured the
# benchmark's density loop at 6.2 ns per pair without it, at -march=native). It only drops errno writes from math
# functions; results are unchanged.
if(NOT MSVC)
  target_compile_options(paintsph INTERFACE -fno-math-errno)
endif()

# shared/: the scenes and test cases that the tests, examples and benchmarks share (not installed).
if(PAINTSPH_BUILD_TESTS OR PAINTSPH_BUILD_EXAMPLES OR PAINTSPH_BUILD_BENCH)
  add_subdirectory(shared)
endif()
if(PAINTSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PAINTSPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(PAINTSPH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PAINTSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PAINTSPH_INSTALL)
  include(paintsph_install)
endif()
