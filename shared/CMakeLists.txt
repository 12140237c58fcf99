# paintsph_shared: the paper's scenes (shared/scenes) and the test cases (shared/cases) that the tests, the
# examples and the benchmarks share, so that the scene that is validated is the one that is benchmarked and
# shown (as Box2D's shared/). Header-only and not installed: the installed headers are the library alone.
add_library(paintsph_shared INTERFACE)
target_include_directories(paintsph_shared INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(paintsph_shared INTERFACE paintsph::output)
