# Tests of the delmesh program itself: they run the built binary and check exit codes, messages
# and the files it writes (cli_progress_test on a pseudo-terminal: forkpty from libutil);
# mosfet_test builds and meshes the demo's PLC itself.
file(GLOB apps_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
delmesh_add_test(apps_tests SOURCES ${apps_tests} ${PROJECT_SOURCE_DIR}/src/apps/cli/mosfet.cpp
                 LIBS delmesh::pipeline util)
target_compile_definitions(apps_tests PRIVATE DELMESH_BINARY="$<TARGET_FILE:delmesh>")
add_dependencies(apps_tests delmesh)
