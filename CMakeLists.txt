cmake_minimum_required(VERSION 3.20)
project(delmesh VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DELMESH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DELMESH_BUILD_BENCH "Build the benchmark programs in bench/" ON)
option(DELMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DELMESH_NATIVE "Optimise for the build machine (-march=native)" ON)
option(DELMESH_WERROR "Treat warnings as errors" ON)

# Compiler flags shared by every delmesh target.
add_library(delmesh_flags INTERFACE)
target_compile_options(delmesh_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  # The predicates rely on IEEE-754 double rounding of every operation: no fused contraction, no
  # fast-math. FMA is used only where written explicitly (std::fma in two-product).
  -ffp-contract=off -fno-fast-math)
if(DELMESH_WERROR)
  target_compile_options(delmesh_flags INTERFACE -Werror)
endif()
if(DELMESH_NATIVE)
  target_compile_options(delmesh_flags INTERFACE -march=native)
endif()
if(DELMESH_SANITIZE)
  target_compile_options(delmesh_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(delmesh_flags INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/delmesh_layer.cmake)

# Layers, in dependency order (DESIGN.md §2). A layer links only layers listed before it.
set(DELMESH_LAYERS geom mesh delaunay front surface volume refine improve io apps)
foreach(layer IN LISTS DELMESH_LAYERS)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()

if(DELMESH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(DELMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
