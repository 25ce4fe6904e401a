# libFuzzer harnesses for the readers (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DDELMESH_FUZZ=ON -DDELMESH_BUILD_TESTS=OFF \
#     -DDELMESH_BUILD_BENCH=OFF
# or run bench/fuzz/run.sh, which does that and runs every harness for a bounded time.
# The layers are compiled with coverage instrumentation (fuzzer-no-link), AddressSanitizer and
# UndefinedBehaviorSanitizer (not recoverable: undefined behaviour stops the run as a crash).
set(delmesh_fuzz_readers off obj stl ply ply_points poly smesh medit_plc node_points xyz mtr ele
    vtu msh medit_mesh)
foreach(reader IN LISTS delmesh_fuzz_readers)
  add_executable(fuzz_${reader} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_reader.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE DELMESH_FUZZ_READER="${reader}")
  target_link_libraries(fuzz_${reader} PRIVATE delmesh::io delmesh_flags)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
