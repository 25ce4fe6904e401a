# A program outside the delmesh tree, built against an installed delmesh
# (tests/install/run.cmake installs it and builds this).
cmake_minimum_required(VERSION 3.20)
project(delmesh_outside LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(delmesh 0.1 REQUIRED)
add_executable(mesh_poly mesh_poly.cpp)
target_link_libraries(mesh_poly PRIVATE delmesh::delmesh)
