file(GLOB improve_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB improve_long_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_longtest.cpp)
if(TARGET delmesh_improve AND TARGET delmesh_io AND improve_tests)
  delmesh_add_test(improve_tests SOURCES ${improve_tests} LIBS delmesh::improve delmesh::refine
                   delmesh::io TIMEOUT 600)
endif()
if(TARGET delmesh_improve AND TARGET delmesh_io AND improve_long_tests)
  delmesh_add_test(improve_long_tests SOURCES ${improve_long_tests} LIBS delmesh::improve
                   delmesh::refine delmesh::io LABELS long TIMEOUT 3600)
endif()
