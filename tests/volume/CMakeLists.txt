# Unit tests link the volume layer; the data tests also read real input files through io.
file(GLOB volume_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER volume_tests EXCLUDE REGEX "_data_test\\.cpp$")
file(GLOB volume_data_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_data_test.cpp)
file(GLOB volume_long_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_longtest.cpp)
delmesh_add_test(volume_tests SOURCES ${volume_tests} LIBS delmesh::volume)
delmesh_add_test(volume_data_tests SOURCES ${volume_data_tests} LIBS delmesh::volume delmesh::io
                 TIMEOUT 600)
delmesh_add_test(volume_long_tests SOURCES ${volume_long_tests} LIBS delmesh::volume delmesh::io
                 LABELS long TIMEOUT 3600)
