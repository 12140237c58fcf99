add_executable(flower main.cpp)
target_link_libraries(flower PRIVATE paintsph_shared nlohmann_json::nlohmann_json)
target_include_directories(flower PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
# The mask ships beside the program; it is the default --mask.
target_compile_definitions(flower PRIVATE PAINTSPH_FLOWER_EXAMPLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
paintsph_configure_program(flower)
