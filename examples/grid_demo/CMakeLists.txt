add_executable(grid_demo main.cpp)
target_link_libraries(grid_demo PRIVATE paintsph::output)
paintsph_configure_program(grid_demo)
