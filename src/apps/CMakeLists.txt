# The `delmesh` command-line program (build/delmesh).
if(NOT TARGET delmesh_delaunay OR NOT TARGET delmesh_io)
  message(STATUS "delmesh: the delaunay and io layers are needed for the delmesh program; skipped")
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
# `mesh` and `demo` run the meshing pipeline of the volume layer; without it they are refused.
if(NOT TARGET delmesh_volume)
  list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/cli/mesh_command.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/cli/mesh_report.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/cli/demo_command.cpp)
endif()
add_executable(delmesh ${cli_sources})
target_include_directories(delmesh PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(delmesh PRIVATE delmesh::io delmesh::delaunay delmesh::mesh CLI11::CLI11
                      delmesh_flags)
target_compile_definitions(delmesh PRIVATE DELMESH_VERSION="${PROJECT_VERSION}")
# The advancing-front kernel is optional: `--algorithm front` is offered when its layer is built.
if(TARGET delmesh_front)
  target_link_libraries(delmesh PRIVATE delmesh::front)
  target_compile_definitions(delmesh PRIVATE DELMESH_HAVE_FRONT=1)
endif()
set_target_properties(delmesh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET delmesh_volume)
  target_link_libraries(delmesh PRIVATE delmesh::volume)
  target_compile_definitions(delmesh PRIVATE DELMESH_HAVE_VOLUME=1)
endif()
# Delaunay refinement (`--radius-edge`, `--max-volume`) when the refine layer is built.
if(TARGET delmesh_refine)
  target_link_libraries(delmesh PRIVATE delmesh::refine)
  target_compile_definitions(delmesh PRIVATE DELMESH_HAVE_REFINE=1)
endif()
# Mesh improvement after refinement (`--min-dihedral`, `--no-improve`) when the improve layer
# is built.
if(TARGET delmesh_improve)
  target_link_libraries(delmesh PRIVATE delmesh::improve)
  target_compile_definitions(delmesh PRIVATE DELMESH_HAVE_IMPROVE=1)
endif()
