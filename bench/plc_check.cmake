# plc_check_bench: time of check_plc (edge maps, AABB tree, exact triangle tests) on tori of
# 10^4 .. 10^6 triangles, and of reading + checking a file given on the command line.
if(TARGET delmesh_surface AND TARGET delmesh_io)
  add_executable(plc_check_bench ${CMAKE_CURRENT_SOURCE_DIR}/plc_check_bench.cpp)
  target_link_libraries(plc_check_bench PRIVATE delmesh::io delmesh::surface)
endif()
