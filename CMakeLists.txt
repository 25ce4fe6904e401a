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
option(DELMESH_PYTHON "Build the Python module (needs pybind11 and the Python headers)" ON)
option(DELMESH_FUZZ "Build the libFuzzer harnesses of the readers in bench/fuzz (clang)" OFF)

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

if(DELMESH_FUZZ)
  target_compile_options(delmesh_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(delmesh_flags INTERFACE -fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/delmesh_layer.cmake)

# What every user of the library must compile with (exported): the predicates' inline parts
# rely on IEEE-754 rounding of every operation, so no fused contraction and no fast-math in
# the code that includes the headers either.
add_library(delmesh_usage INTERFACE)
target_compile_options(delmesh_usage INTERFACE -ffp-contract=off -fno-fast-math)
if(DELMESH_SANITIZE)
  target_link_options(delmesh_usage INTERFACE -fsanitize=address,undefined)
endif()
set_target_properties(delmesh_usage PROPERTIES EXPORT_NAME usage)

# Layers, in dependency order (DESIGN.md §2). A layer links only layers listed before it.
set(DELMESH_LAYERS geom mesh delaunay front surface volume refine improve io pipeline mesh2d apps)
foreach(layer IN LISTS DELMESH_LAYERS)
  add_subdirectory(src/${layer})
endforeach()

# delmesh::delmesh: the whole library (every layer), for programs that use it.
add_library(delmesh_library INTERFACE)
target_link_libraries(delmesh_library INTERFACE delmesh_pipeline delmesh_mesh2d)
set_target_properties(delmesh_library PROPERTIES EXPORT_NAME delmesh)
add_library(delmesh::delmesh ALIAS delmesh_library)

# `cmake --install build --prefix P` installs the static libraries, the public headers, the
# delmesh program and a CMake package: find_package(delmesh) and delmesh::delmesh.
include(CMakePackageConfigHelpers)
set(delmesh_layer_targets)
foreach(layer IN LISTS DELMESH_LAYERS)
  if(TARGET delmesh_${layer})
    list(APPEND delmesh_layer_targets delmesh_${layer})
  endif()
endforeach()
install(TARGETS ${delmesh_layer_targets} delmesh_usage delmesh_library EXPORT delmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/delmesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT delmeshTargets NAMESPACE delmesh::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delmesh)
configure_package_config_file(cmake/delmeshConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/delmeshConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delmesh)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/delmeshConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/delmeshConfig.cmake
              ${PROJECT_BINARY_DIR}/delmeshConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delmesh)

# The Python module, for Python_EXECUTABLE (default: the system's /usr/bin/python3 where it
# exists). An ASan-instrumented extension does not load into an interpreter built without it,
# so sanitized builds leave it out.
set(DELMESH_PYTHON_ENABLED OFF)
if(DELMESH_PYTHON AND NOT DELMESH_SANITIZE)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(DELMESH_PYTHON_ENABLED ON)
    add_subdirectory(python)
  else()
    message(STATUS "delmesh: Python module not built (needs Python 3 headers and pybind11)")
  endif()
endif()

if(DELMESH_FUZZ)
  add_subdirectory(bench/fuzz)
endif()

if(DELMESH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(DELMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
