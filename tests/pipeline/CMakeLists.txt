file(GLOB pipeline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB pipeline_long_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_longtest.cpp)
delmesh_add_test(pipeline_tests SOURCES ${pipeline_tests} LIBS delmesh::pipeline TIMEOUT 600)
delmesh_add_test(pipeline_long_tests SOURCES ${pipeline_long_tests} LIBS delmesh::pipeline
                 LABELS long TIMEOUT 3600)
