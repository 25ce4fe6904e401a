file(GLOB surface_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Checks on real input files read through the io layer: a separate executable, since the surface
# layer itself must not depend on io. Every *_data_test.cpp goes there.
file(GLOB surface_data_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_data_test.cpp)
list(FILTER surface_tests EXCLUDE REGEX "_data_test\\.cpp$")
delmesh_add_test(surface_tests SOURCES ${surface_tests} LIBS delmesh::surface)
delmesh_add_test(surface_data_tests SOURCES ${surface_data_tests} LIBS delmesh::io delmesh::surface)
