# bench_delaunay: throughput and memory of the Delaunay kernel, against CGAL when it is installed.
add_executable(bench_delaunay ${CMAKE_CURRENT_LIST_DIR}/delaunay.cpp)
target_link_libraries(bench_delaunay PRIVATE delmesh::delaunay)
find_package(CGAL QUIET)
if(CGAL_FOUND)
  target_link_libraries(bench_delaunay PRIVATE CGAL::CGAL)
  target_compile_definitions(bench_delaunay PRIVATE DELMESH_BENCH_CGAL)
endif()
