file(GLOB io_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
delmesh_add_test(io_tests SOURCES ${io_tests} LIBS delmesh::io)
