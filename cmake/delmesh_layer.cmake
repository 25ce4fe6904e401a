# delmesh_add_layer(NAME SOURCES... DEPENDS layers...)
# One static library per layer of DESIGN.md §2, named delmesh_<NAME>.
function(delmesh_add_layer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(delmesh_${name} STATIC ${ARG_SOURCES})
  target_include_directories(delmesh_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                              PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(delmesh_${name} PUBLIC delmesh_flags)
  foreach(dep IN LISTS ARG_DEPENDS)
    target_link_libraries(delmesh_${name} PUBLIC delmesh_${dep})
  endforeach()
  add_library(delmesh::${name} ALIAS delmesh_${name})
endfunction()

# delmesh_add_test(NAME SOURCES... LIBS libs... [LABELS labels...])
# A GoogleTest executable registered with CTest, one test per TEST() case.
function(delmesh_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(STATUS "delmesh: ${name} has no sources yet; not built")
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main delmesh_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    DELMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    DELMESH_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
endfunction()
