file(GLOB pipeline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
delmesh_add_test(pipeline_tests SOURCES ${pipeline_tests} LIBS delmesh::pipeline TIMEOUT 600)
