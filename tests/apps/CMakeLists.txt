# Tests of the delmesh program itself: they run the built binary and check exit codes, messages
# and the files it writes.
if(NOT TARGET delmesh)
  return()
endif()
file(GLOB apps_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# mosfet_test builds the demo's PLC itself (and meshes it when the volume layer is built).
set(apps_test_libs delmesh::io)
if(TARGET delmesh_volume)
  list(APPEND apps_test_libs delmesh::volume)
endif()
if(TARGET delmesh_refine)
  list(APPEND apps_test_libs delmesh::refine)
endif()
delmesh_add_test(apps_tests SOURCES ${apps_tests} ${PROJECT_SOURCE_DIR}/src/apps/cli/mosfet.cpp
                 LIBS ${apps_test_libs})
if(TARGET delmesh_volume)
  target_compile_definitions(apps_tests PRIVATE DELMESH_HAVE_VOLUME=1)
endif()
if(TARGET delmesh_refine)
  target_compile_definitions(apps_tests PRIVATE DELMESH_HAVE_REFINE=1)
endif()
target_compile_definitions(apps_tests PRIVATE DELMESH_BINARY="$<TARGET_FILE:delmesh>")
add_dependencies(apps_tests delmesh)
