# A downstream project: links QuadSAG's libraries through the installed CMake package.
cmake_minimum_required(VERSION 3.22)
project(quadsag_consumer C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(quadsag REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer quadsag::bus quadsag::model)
