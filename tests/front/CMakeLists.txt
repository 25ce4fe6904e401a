file(GLOB front_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT TARGET delmesh_delaunay)
  # The comparisons with the Bowyer–Watson kernel need it.
  list(FILTER front_tests EXCLUDE REGEX "/kernel_compare_test\\.cpp$")
endif()
delmesh_add_test(front_tests SOURCES ${front_tests} LIBS delmesh::front)
if(TARGET delmesh_delaunay)
  # One million points: minutes, run with `ctest -L long`.
  delmesh_add_test(front_long_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/long/million_test.cpp
                   LIBS delmesh::front LABELS long TIMEOUT 3600)
endif()
