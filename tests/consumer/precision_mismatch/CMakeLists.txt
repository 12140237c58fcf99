# Proves that a precision mismatch between a program and the installed library fails at build time.
# `matched` is the control (same source, library's precision) and must build; `mismatched` must not.
cmake_minimum_required(VERSION 3.21)
project(paintsph_consumer_precision_mismatch LANGUAGES CXX)

find_package(paintsph 0.1 REQUIRED)

add_executable(matched main.cpp)
target_link_libraries(matched PRIVATE paintsph::paintsph)

add_executable(mismatched main.cpp)
target_link_libraries(mismatched PRIVATE paintsph::paintsph)
target_compile_definitions(mismatched PRIVATE PAINTSPH_FLIP_PRECISION)
