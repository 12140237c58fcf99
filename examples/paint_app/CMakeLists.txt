# The interactive paint app (issue 21). The session (simulation, brush, undo, render) and its benchmark need only
# the library; the window needs GLFW and OpenGL (Debian: libglfw3-dev, libgl-dev) and uses Dear ImGui for its panel
# when Debian's libimgui-dev is installed (its libimgui.a carries the GLFW and OpenGL3 backends).
add_library(paint_session STATIC paint_session.cpp script.cpp)
target_include_directories(paint_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(paint_session PUBLIC paintsph_shared)
paintsph_configure_program(paint_session)

add_executable(paint_bench paint_bench.cpp)
target_link_libraries(paint_bench PRIVATE paint_session)
paintsph_configure_program(paint_bench)

if(PAINTSPH_BUILD_TESTS AND TARGET paintsph_test_main)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_executable(test_paint_session paint_session_test.cpp)
  target_link_libraries(test_paint_session PRIVATE paintsph_test_main paint_session Catch2::Catch2)
  paintsph_configure_program(test_paint_session)
  catch_discover_tests(test_paint_session TEST_PREFIX "paint_app: " DISCOVERY_TIMEOUT 60)
endif()

find_package(glfw3 3.3 QUIET)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL QUIET)
if(NOT glfw3_FOUND OR NOT OpenGL_FOUND)
  message(STATUS "paint_app: not built (needs GLFW 3.3 and OpenGL: apt-get install libglfw3-dev libgl-dev, "
                 "or scripts/install_deps.sh --app); its session library, benchmark and session test are built")
  return()
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
endif()
add_executable(paint_app main.cpp)
target_link_libraries(paint_app PRIVATE paint_session glfw OpenGL::GL)
if(IMGUI_FOUND)
  target_link_libraries(paint_app PRIVATE PkgConfig::IMGUI ${CMAKE_DL_LIBS})
  target_compile_definitions(paint_app PRIVATE PAINT_APP_IMGUI=1)
  message(STATUS "paint_app: built with GLFW, OpenGL and Dear ImGui ${IMGUI_VERSION}")
else()
  target_compile_definitions(paint_app PRIVATE PAINT_APP_IMGUI=0)
  message(STATUS "paint_app: built with GLFW and OpenGL; no Dear ImGui (libimgui-dev), so the panel is the window title and the keys")
endif()
paintsph_configure_program(paint_app)

# The headless test: the app under Xvfb with Mesa's software OpenGL, driven by a committed script, and a checker of
# its screenshot. Exit code 77 (no X server can be started) is reported as skipped.
if(PAINTSPH_BUILD_TESTS)
  add_executable(check_screenshot check_screenshot.cpp)
  target_link_libraries(check_screenshot PRIVATE paint_session)
  paintsph_configure_program(check_screenshot)
  add_test(NAME "paint_app: strokes under Xvfb"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_xvfb_test.sh $<TARGET_FILE:paint_app> $<TARGET_FILE:check_screenshot>
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_strokes.txt ${CMAKE_CURRENT_BINARY_DIR}/xvfb_test)
  set_tests_properties("paint_app: strokes under Xvfb" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
