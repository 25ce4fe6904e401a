file(GLOB delaunay_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
delmesh_add_test(delaunay_tests SOURCES ${delaunay_tests} LIBS delmesh::delaunay)

# Long tests (CTest label `long`): a separate executable so the default suite stays fast.
file(GLOB delaunay_long_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_longtest.cpp)
delmesh_add_test(delaunay_long_tests SOURCES ${delaunay_long_tests} LIBS delmesh::delaunay
                 LABELS long TIMEOUT 1800)
