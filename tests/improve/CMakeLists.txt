file(GLOB improve_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB improve_long_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_longtest.cpp)
delmesh_add_test(improve_tests SOURCES ${improve_tests} LIBS delmesh::improve delmesh::refine
                 delmesh::io TIMEOUT 600)
delmesh_add_test(improve_long_tests SOURCES ${improve_long_tests} LIBS delmesh::improve
                 delmesh::refine delmesh::io LABELS long TIMEOUT 3600)
