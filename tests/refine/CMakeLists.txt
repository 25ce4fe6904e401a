file(GLOB refine_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB refine_long_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_longtest.cpp)
delmesh_add_test(refine_tests SOURCES ${refine_tests} LIBS delmesh::refine delmesh::io TIMEOUT 600)
delmesh_add_test(refine_long_tests SOURCES ${refine_long_tests} LIBS delmesh::refine delmesh::io
                 LABELS long TIMEOUT 3600)
