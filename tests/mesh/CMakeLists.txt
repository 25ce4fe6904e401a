file(GLOB mesh_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
delmesh_add_test(mesh_tests SOURCES ${mesh_tests} LIBS delmesh::mesh)
