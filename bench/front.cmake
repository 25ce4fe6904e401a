# bench_front: throughput of the advancing front against the Bowyer–Watson kernel on the same
# points (the kernel provides the hull; the front rebuilds the interior).
if(TARGET delmesh_front AND TARGET delmesh_delaunay)
  add_executable(bench_front ${CMAKE_CURRENT_LIST_DIR}/front.cpp)
  target_link_libraries(bench_front PRIVATE delmesh::front)
endif()
