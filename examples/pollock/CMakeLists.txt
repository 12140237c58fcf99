add_executable(pollock main.cpp)
target_include_directories(pollock PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(pollock PRIVATE paintsph_shared nlohmann_json::nlohmann_json)
paintsph_configure_program(pollock)
