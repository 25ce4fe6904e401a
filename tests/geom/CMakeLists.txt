find_library(GMP_LIBRARY gmp REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
file(GLOB geom_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
delmesh_add_test(geom_tests SOURCES ${geom_tests} LIBS delmesh::geom ${GMPXX_LIBRARY} ${GMP_LIBRARY})
