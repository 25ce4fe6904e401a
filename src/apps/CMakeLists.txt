# The `delmesh` command-line program (build/delmesh): argument parsing, reports, and calls to
# the pipeline layer.
find_package(CLI11 CONFIG REQUIRED)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(delmesh ${cli_sources})
target_include_directories(delmesh PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(delmesh PRIVATE delmesh::pipeline delmesh::front delmesh::mesh2d CLI11::CLI11
                      delmesh_flags)
target_compile_definitions(delmesh PRIVATE DELMESH_VERSION="${PROJECT_VERSION}")
# What `delmesh --version` reports about the build.
target_compile_definitions(
  delmesh PRIVATE DELMESH_BUILD_TYPE="$<CONFIG>" DELMESH_BUILD_NATIVE=$<BOOL:${DELMESH_NATIVE}>
                  DELMESH_BUILD_SANITIZE=$<BOOL:${DELMESH_SANITIZE}>)
set_target_properties(delmesh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS delmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
