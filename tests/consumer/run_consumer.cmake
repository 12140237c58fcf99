# Driver for the consumer tests (cmake -P). Each MODE is one ctest test:
#   install             installs the main build into PREFIX (fixture setup for the next two)
#   find_package        configures, builds and runs tests/consumer/find_package against PREFIX: the simulation
#                       library alone (no libpng), then the output component
#   precision_mismatch  against PREFIX: `matched` must build and run, `mismatched` must fail to link
#   c_api               configures, builds and runs the C99 program tests/consumer/c_api against PREFIX
#   no_exceptions       against PREFIX: tests/consumer/no_exceptions, compiled with -fno-exceptions, must run, and
#                       with --abort must stop through the error handler
#   add_subdirectory    configures, builds and runs tests/consumer/add_subdirectory on the source tree
# Inputs (-D): MODE SOURCE_DIR BINARY_DIR WORK_DIR PREFIX CONFIG GENERATOR MAKE_PROGRAM CXX_COMPILER CXX_FLAGS
#              and for add_subdirectory: SUB_ARGS (-D options for the paintsph subproject, separated by |)
cmake_minimum_required(VERSION 3.21)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  set(run_rc "${rc}" PARENT_SCOPE)
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

function(must)
  string(REPLACE ";" " " _cmd "${ARGN}")
  message(STATUS "$ ${_cmd}")
  run(${ARGN})
  message("${run_out}")
  if(NOT run_rc EQUAL 0)
    message(FATAL_ERROR "failed (${run_rc}): ${_cmd}")
  endif()
endfunction()

set(_config_args -DCMAKE_BUILD_TYPE=${CONFIG})
if(MAKE_PROGRAM)
  list(APPEND _config_args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()

# Configures project SRC in build folder DIR with the main build's compiler, generator and flags.
function(configure src dir)
  # $<0:> keeps multi-config generators from adding a per-config subfolder, so the program is at bin/.
  must("${CMAKE_COMMAND}" -S "${src}" -B "${dir}" -G "${GENERATOR}" ${_config_args}
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_RUNTIME_OUTPUT_DIRECTORY=${dir}/bin$<0:>" ${ARGN})
endfunction()

set(_installed_args "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
  -DCMAKE_FIND_PACKAGE_NO_SYSTEM_PACKAGE_REGISTRY=ON)

# Configures tests/consumer/NAME against PREFIX in a fresh folder (nothing cached can hide a broken package) and
# builds it; extra arguments go to the configure. Sets _dir to the folder.
function(build_installed name)
  set(_dir "${WORK_DIR}/${name}")
  file(REMOVE_RECURSE "${_dir}")
  configure("${SOURCE_DIR}/tests/consumer/${name}" "${_dir}" ${_installed_args} ${ARGN})
  must("${CMAKE_COMMAND}" --build "${_dir}" --config "${CONFIG}")
  set(_dir "${_dir}" PARENT_SCOPE)
endfunction()

if(MODE STREQUAL "install")
  file(REMOVE_RECURSE "${PREFIX}")
  must("${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${PREFIX}" --config "${CONFIG}")
  file(GLOB_RECURSE _cfg "${PREFIX}/*/paintsphConfig.cmake")
  if(NOT _cfg OR NOT EXISTS "${PREFIX}/include/paintsph/paintsph.hpp" OR NOT EXISTS "${PREFIX}/include/paintsph/output.hpp")
    message(FATAL_ERROR "the install tree at ${PREFIX} lacks paintsphConfig.cmake or the headers")
  endif()
  # The installed headers are the library alone: the demo scenes (shared/) stay in the source tree.
  file(GLOB_RECURSE _scenes "${PREFIX}/include/paintsph/scenes/*" "${PREFIX}/include/scenes/*" "${PREFIX}/include/cases/*")
  if(_scenes)
    message(FATAL_ERROR "the install tree holds the shared scenes or test cases: ${_scenes}")
  endif()

elseif(MODE STREQUAL "find_package")
  build_installed(find_package "-DPAINTSPH_EXPECTED_PREFIX=${PREFIX}")
  must("${_dir}/bin/consumer")
  must("${_dir}/bin/output_consumer" "${_dir}")

elseif(MODE STREQUAL "precision_mismatch")
  set(_dir "${WORK_DIR}/precision_mismatch")
  file(REMOVE_RECURSE "${_dir}")
  configure("${SOURCE_DIR}/tests/consumer/precision_mismatch" "${_dir}" ${_installed_args})
  must("${CMAKE_COMMAND}" --build "${_dir}" --config "${CONFIG}" --target matched)
  must("${_dir}/bin/matched")
  message(STATUS "building `mismatched`, which must fail to link")
  run("${CMAKE_COMMAND}" --build "${_dir}" --config "${CONFIG}" --target mismatched)
  message("${run_out}")
  if(run_rc EQUAL 0)
    message(FATAL_ERROR "a program built with the other precision linked against the library: the mismatch would reach run time")
  endif()
  # The failure must be the precision tag, not something unrelated (a missing header, a syntax error).
  if(NOT run_out MATCHES "paintsph::v0_(float|double)::" OR NOT run_out MATCHES "undefined reference|unresolved external|Undefined symbols")
    message(FATAL_ERROR "`mismatched` failed to build, but not with an undefined paintsph::v0_<precision> symbol")
  endif()
  message(STATUS "OK: the precision mismatch failed at link time")

elseif(MODE STREQUAL "c_api")
  build_installed(c_api)
  must("${_dir}/bin/c_consumer")

elseif(MODE STREQUAL "no_exceptions")
  build_installed(no_exceptions)
  must("${_dir}/bin/no_exceptions")
  run("${_dir}/bin/no_exceptions" --abort)
  message("${run_out}")
  if(run_rc EQUAL 0 OR NOT run_out MATCHES "handler: settings.spacing = -1 is invalid")
    message(FATAL_ERROR "build() of a bad scene without exceptions did not reach the error handler and abort (exit ${run_rc})")
  endif()
  message(STATUS "OK: the error reached the handler and the program stopped (${run_rc})")

elseif(MODE STREQUAL "add_subdirectory")
  # The build folder is kept between runs so that re-running ctest rebuilds the library incrementally.
  set(_dir "${WORK_DIR}/add_subdirectory")
  string(REPLACE "|" ";" SUB_ARGS "${SUB_ARGS}")
  configure("${SOURCE_DIR}/tests/consumer/add_subdirectory" "${_dir}" "-DPAINTSPH_SOURCE_DIR=${SOURCE_DIR}" ${SUB_ARGS})
  must("${CMAKE_COMMAND}" --build "${_dir}" --config "${CONFIG}" --target consumer)
  must("${_dir}/bin/consumer")

else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
