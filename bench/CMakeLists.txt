find_package(benchmark REQUIRED)

# Google Benchmark kernels: every bench/micro/*.cpp goes into one program.
file(GLOB _micro CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp")
if(_micro)
  add_executable(paintsph_bench_micro ${_micro})
  target_link_libraries(paintsph_bench_micro PRIVATE paintsph::paintsph benchmark::benchmark benchmark::benchmark_main)
  paintsph_configure_program(paintsph_bench_micro)
endif()

# Whole-scene runners and sweeps: one program per file.
foreach(_kind scenes sweeps)
  file(GLOB _progs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_kind}/*.cpp")
  foreach(_src IN LISTS _progs)
    get_filename_component(_name "${_src}" NAME_WE)
    add_executable(${_name} "${_src}")
    target_link_libraries(${_name} PRIVATE paintsph::paintsph)
    paintsph_configure_program(${_name})
  endforeach()
endforeach()
