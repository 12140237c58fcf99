# A user's project that finds an installed paintsph. This file is what the README shows.
cmake_minimum_required(VERSION 3.21)
project(paintsph_consumer_find_package LANGUAGES CXX)

find_package(paintsph 0.1 REQUIRED)

add_executable(consumer ../src/main.cpp)
target_link_libraries(consumer PRIVATE paintsph::paintsph)

# The simulation library alone needs no libpng and defines no output target; the output component brings both.
if(TARGET paintsph::output OR TARGET PNG::PNG)
  message(FATAL_ERROR "find_package(paintsph) without components loaded paintsph::output or libpng")
endif()
find_package(paintsph 0.1 REQUIRED COMPONENTS output)
add_executable(output_consumer ../src/output_main.cpp)
target_link_libraries(output_consumer PRIVATE paintsph::output)

# The test passes the prefix it installed into, to prove the package came from there and not from a build tree.
if(DEFINED PAINTSPH_EXPECTED_PREFIX)
  file(REAL_PATH "${PAINTSPH_EXPECTED_PREFIX}" _expected)
  file(REAL_PATH "${paintsph_DIR}" _found)
  string(FIND "${_found}" "${_expected}/" _at)
  if(NOT _at EQUAL 0)
    message(FATAL_ERROR "paintsph was found at ${_found}, not under the installed prefix ${_expected}")
  endif()
endif()
message(STATUS "paintsph ${paintsph_VERSION} from ${paintsph_DIR} (double precision: ${paintsph_DOUBLE})")
