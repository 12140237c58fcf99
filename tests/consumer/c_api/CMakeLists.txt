# A C99 program that uses the C API (paintsph/paintsph.h) of an installed paintsph. The library is C++, so the
# project enables CXX too: the link needs the C++ runtime, which CMake adds for the imported static library.
cmake_minimum_required(VERSION 3.21)
project(paintsph_consumer_c_api LANGUAGES C CXX)

find_package(paintsph 0.1 REQUIRED)

add_executable(c_consumer main.c)
set_target_properties(c_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(c_consumer PRIVATE paintsph::paintsph)
