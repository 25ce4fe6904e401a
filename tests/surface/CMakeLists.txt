file(GLOB surface_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET delmesh_surface)
  delmesh_add_test(surface_tests SOURCES ${surface_tests} LIBS delmesh::surface)
endif()
