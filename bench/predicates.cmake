# bench_predicates: ns/call of the filtered and exact predicates, against plain-double determinants.
add_executable(bench_predicates ${CMAKE_CURRENT_LIST_DIR}/predicates.cpp)
target_link_libraries(bench_predicates PRIVATE delmesh::geom)
