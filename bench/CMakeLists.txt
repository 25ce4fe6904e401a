# Benchmark programs: plain executables that print throughput and peak memory. Not run by the tests.
file(GLOB bench_cmake_parts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part IN LISTS bench_cmake_parts)
  include(${part})
endforeach()
