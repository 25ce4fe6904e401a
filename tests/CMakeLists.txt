foreach(layer IN LISTS DELMESH_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# The library installed and used from a project outside this tree (find_package(delmesh)).
add_test(NAME Install.OutsideProject
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
set_tests_properties(Install.OutsideProject PROPERTIES TIMEOUT 600)

# The Python module's pytest suite (tests/python), against the module and the delmesh program
# of this build.
if(DELMESH_PYTHON_ENABLED)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE delmesh_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(delmesh_pytest_missing)
    message(STATUS "delmesh: Python tests not registered (python3-pytest or python3-numpy missing)")
  else()
    add_test(NAME Python.pytest
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(Python.pytest PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DELMESH_CLI=$<TARGET_FILE:delmesh>")
  endif()
endif()
