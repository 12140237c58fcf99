add_executable(dam_break main.cpp)
target_link_libraries(dam_break PRIVATE paintsph::paintsph)
paintsph_configure_program(dam_break)
