# delmesh_add_layer(NAME SOURCES... DEPENDS layers...)
# One static library per layer of DESIGN.md §2, named delmesh_<NAME> (delmesh::<NAME>). Public
# headers in include/delmesh/<NAME>/, private ones in src/<NAME>/. The build's own flags
# (warnings, -march, sanitizers) reach the targets of this build only; users of an installed
# library get delmesh_usage.
function(delmesh_add_layer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(delmesh_${name} STATIC ${ARG_SOURCES})
  target_include_directories(delmesh_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(delmesh_${name} PUBLIC $<BUILD_INTERFACE:delmesh_flags> delmesh_usage)
  foreach(dep IN LISTS ARG_DEPENDS)
    target_link_libraries(delmesh_${name} PUBLIC delmesh_${dep})
  endforeach()
  set_target_properties(delmesh_${name} PROPERTIES EXPORT_NAME ${name}
                                                   POSITION_INDEPENDENT_CODE ON)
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
