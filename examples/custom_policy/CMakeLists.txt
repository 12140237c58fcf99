add_executable(custom_policy main.cpp)
target_link_libraries(custom_policy PRIVATE paintsph::paintsph)
paintsph_configure_program(custom_policy)
# The example checks its own results (pigment conserved, the wind moved the paint) and exits non-zero otherwise.
if(PAINTSPH_BUILD_TESTS)
  add_test(NAME "example: custom_policy" COMMAND custom_policy)
  set_tests_properties("example: custom_policy" PROPERTIES TIMEOUT 300)
endif()
