# A user's project that builds paintsph from its source tree beside the user's code.
cmake_minimum_required(VERSION 3.21)
project(paintsph_consumer_add_subdirectory LANGUAGES CXX)

set(PAINTSPH_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../../.." CACHE PATH "The paintsph source tree")
# As a subproject paintsph builds only the library: tests, examples, benchmarks and install default to off.
add_subdirectory("${PAINTSPH_SOURCE_DIR}" paintsph)

add_executable(consumer ../src/main.cpp)
target_link_libraries(consumer PRIVATE paintsph::paintsph)

foreach(_opt PAINTSPH_BUILD_TESTS PAINTSPH_BUILD_EXAMPLES PAINTSPH_BUILD_BENCH PAINTSPH_INSTALL)
  if(${_opt})
    message(FATAL_ERROR "${_opt} is on in a subproject build; it must default to PROJECT_IS_TOP_LEVEL")
  endif()
endforeach()
