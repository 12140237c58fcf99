# Consumer projects, built and run by ctest as a user would:
#   consumer: install                         cmake --install of this build into a prefix under the build tree
#   consumer: find_package                    a project using find_package(paintsph) on that prefix
#   consumer: precision mismatch fails to link  a program compiled with the other precision must not link
#   consumer: C API from C99                  a C program using paintsph/paintsph.h against that prefix
#   consumer: built with -fno-exceptions      a C++ program compiled without exceptions (try_build, error handler)
#   consumer: add_subdirectory (other precision)  a project using add_subdirectory on this source tree; it
#       builds the library in the precision this build does not use, so CI compiles both precisions.
# They configure separate CMake projects, so each takes some seconds; see run_consumer.cmake.

get_property(_multi GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(_multi)
  set(_config "$<CONFIG>")
else()
  set(_config "${CMAKE_BUILD_TYPE}")
endif()
set(_work "${CMAKE_CURRENT_BINARY_DIR}/work")
set(_common
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${_work} -DPREFIX=${_work}/prefix
  -DCONFIG=${_config} -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}")
set(_script "${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake")

if(PAINTSPH_INSTALL)
  add_test(NAME "consumer: install" COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=install -P ${_script})
  # COST: ctest -j starts costly tests first; these are slow (a CMake configure each), so they overlap the unit
# tests instead of running last, alone, on the critical path.
set_tests_properties("consumer: install" PROPERTIES FIXTURES_SETUP paintsph_installed TIMEOUT 120 COST 1000)
  add_test(NAME "consumer: find_package" COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=find_package -P ${_script})
  add_test(NAME "consumer: precision mismatch fails to link" COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=precision_mismatch -P ${_script})
  add_test(NAME "consumer: C API from C99" COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=c_api -P ${_script})
  add_test(NAME "consumer: built with -fno-exceptions" COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=no_exceptions -P ${_script})
  set_tests_properties("consumer: find_package" "consumer: precision mismatch fails to link" "consumer: C API from C99"
    "consumer: built with -fno-exceptions" PROPERTIES
    FIXTURES_REQUIRED paintsph_installed TIMEOUT 300 COST 500)
else()
  message(STATUS "paintsph: PAINTSPH_INSTALL is off, so the find_package consumer tests are not registered")
endif()

# The subproject gets this build's settings, except the precision, which it flips.
if(PAINTSPH_DOUBLE)
  set(_other_double OFF)
else()
  set(_other_double ON)
endif()
set(_sub_args -DPAINTSPH_DOUBLE=${_other_double} -DPAINTSPH_WERROR=${PAINTSPH_WERROR}
  -DPAINTSPH_SANITIZE=${PAINTSPH_SANITIZE} -DPAINTSPH_NATIVE=${PAINTSPH_NATIVE})
string(REPLACE ";" "|" _sub_args "${_sub_args}")  # a ; would split the add_test argument
# It compiles the whole library a second time, so the sanitizer pass (which follows a Release pass that
# runs it) leaves it out to keep CI short.
if(NOT PAINTSPH_SANITIZE)
  add_test(NAME "consumer: add_subdirectory (other precision)"
    COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=add_subdirectory "-DSUB_ARGS=${_sub_args}" -P ${_script})
  set_tests_properties("consumer: add_subdirectory (other precision)" PROPERTIES TIMEOUT 900 COST 2000)
endif()
