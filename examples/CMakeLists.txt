# Every folder with a CMakeLists.txt is one example program. examples/common/ holds the header the scene
# examples share (flags, progress line, summary.json); it needs nlohmann_json (Debian: nlohmann-json3-dev).
find_package(nlohmann_json 3 REQUIRED)
file(GLOB _example_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(_dir IN LISTS _example_dirs)
  if(EXISTS "${_dir}/CMakeLists.txt")
    add_subdirectory("${_dir}")
  endif()
endforeach()
