file(GLOB io_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The mesh-writer tests also triangulate point sets, so they link the Delaunay layer.
list(FILTER io_tests EXCLUDE REGEX "mesh_writers_test\\.cpp$")
delmesh_add_test(io_tests SOURCES ${io_tests} LIBS delmesh::io)
delmesh_add_test(io_mesh_writers_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_writers_test.cpp
                 LIBS delmesh::io delmesh::delaunay)
