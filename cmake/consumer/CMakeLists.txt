# A program outside the carom tree that uses an installed carom (cmake/install_test.cmake
# builds it against a temporary prefix).
cmake_minimum_required(VERSION 3.20)
project(carom_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(carom 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE carom::io carom::physics)
