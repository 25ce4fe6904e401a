# bench_mesh2d: the 2D layer against CGAL's Delaunay_triangulation_2 and Mesh_2 when installed.
if(TARGET delmesh_mesh2d)
  add_executable(bench_mesh2d ${CMAKE_CURRENT_LIST_DIR}/mesh2d_bench.cpp)
  target_link_libraries(bench_mesh2d PRIVATE delmesh::mesh2d)
  target_compile_definitions(bench_mesh2d PRIVATE
    DELMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  find_package(CGAL QUIET)
  if(CGAL_FOUND)
    target_link_libraries(bench_mesh2d PRIVATE CGAL::CGAL)
    target_compile_definitions(bench_mesh2d PRIVATE DELMESH_BENCH_CGAL)
  endif()
endif()
