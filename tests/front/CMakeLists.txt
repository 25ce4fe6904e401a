file(GLOB front_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
delmesh_add_test(front_tests SOURCES ${front_tests} LIBS delmesh::front)
# One million points: minutes, run with `ctest -L long`.
delmesh_add_test(front_long_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/long/million_test.cpp
                 LIBS delmesh::front LABELS long TIMEOUT 3600)
