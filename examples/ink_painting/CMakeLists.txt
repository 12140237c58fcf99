add_executable(ink_painting main.cpp)
target_include_directories(ink_painting PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(ink_painting PRIVATE paintsph::output nlohmann_json::nlohmann_json)
# The seed image ships beside the program; its folder is the default --image location.
target_compile_definitions(ink_painting PRIVATE PAINTSPH_INK_EXAMPLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
paintsph_configure_program(ink_painting)
