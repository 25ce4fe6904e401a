file(GLOB surface_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Checks on real input files read through the io layer: a separate executable, since the surface
# layer itself must not depend on io.
list(FILTER surface_tests EXCLUDE REGEX "_data_test\\.cpp$")
if(TARGET delmesh_surface)
  delmesh_add_test(surface_tests SOURCES ${surface_tests} LIBS delmesh::surface)
endif()
if(TARGET delmesh_io AND TARGET delmesh_surface)
  delmesh_add_test(surface_data_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plc_check_data_test.cpp
                   LIBS delmesh::io delmesh::surface)
endif()
