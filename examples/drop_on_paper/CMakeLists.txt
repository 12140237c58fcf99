add_executable(drop_on_paper main.cpp)
target_link_libraries(drop_on_paper PRIVATE paintsph::output)
paintsph_configure_program(drop_on_paper)
