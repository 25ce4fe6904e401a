# cdt2d_bench: throughput of the 2D constrained Delaunay triangulation (surface layer).
if(TARGET delmesh_surface)
  add_executable(cdt2d_bench ${CMAKE_CURRENT_SOURCE_DIR}/cdt2d_bench.cpp)
  target_link_libraries(cdt2d_bench PRIVATE delmesh::surface)
endif()
