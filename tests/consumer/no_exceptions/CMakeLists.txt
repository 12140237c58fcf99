# A game's project: its code is compiled with -fno-exceptions against the installed paintsph (whose own sources are
# built with exceptions). It builds through try_build() and, with --abort, shows that an error raised elsewhere goes
# to the error handler and aborts.
cmake_minimum_required(VERSION 3.21)
project(paintsph_consumer_no_exceptions LANGUAGES CXX)

find_package(paintsph 0.1 REQUIRED)

add_executable(no_exceptions main.cpp)
target_link_libraries(no_exceptions PRIVATE paintsph::paintsph)
target_compile_options(no_exceptions PRIVATE -fno-exceptions)
