# The Python module `delmesh` (docs/python.md): the extension delmesh._delmesh (pybind11) and
# the pure-Python package around it. The build tree's python/ folder is importable
# (PYTHONPATH=build/python); `cmake --install` puts the package into the interpreter's
# site-packages (DELMESH_PYTHON_INSTALL_DIR, relative to the install prefix).

# NO_EXTRAS: no link-time optimisation (the library's static archives carry no LTO code, so it
# would only cover the binding files) and no stripping.
pybind11_add_module(delmesh_python MODULE NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  # The demo's Plc (delmesh.demo_plc()) is the CLI's, compiled in rather than copied.
  ${PROJECT_SOURCE_DIR}/src/apps/cli/mosfet.cpp)
target_include_directories(delmesh_python PRIVATE ${PROJECT_SOURCE_DIR}/src src)
target_link_libraries(delmesh_python PRIVATE delmesh::pipeline delmesh_flags)
target_compile_definitions(delmesh_python PRIVATE DELMESH_VERSION="${PROJECT_VERSION}")
set(delmesh_python_dir ${PROJECT_BINARY_DIR}/python/delmesh)
set_target_properties(delmesh_python PROPERTIES
  OUTPUT_NAME _delmesh
  LIBRARY_OUTPUT_DIRECTORY ${delmesh_python_dir})

# The pure-Python files, copied next to the extension whenever they change.
set(delmesh_python_files __init__.py __init__.pyi py.typed)
set(delmesh_python_copies)
foreach(f IN LISTS delmesh_python_files)
  add_custom_command(OUTPUT ${delmesh_python_dir}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/delmesh/${f}
            ${delmesh_python_dir}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/delmesh/${f})
  list(APPEND delmesh_python_copies ${delmesh_python_dir}/${f})
endforeach()
add_custom_target(delmesh_python_package ALL DEPENDS ${delmesh_python_copies})
add_dependencies(delmesh_python delmesh_python_package)

# Default: lib/pythonX.Y/<site-packages|dist-packages> under the prefix, the folder the
# interpreter searches for that prefix (Debian: /usr/local/lib/python3.11/dist-packages); in a
# wheel build (scikit-build-core, pyproject.toml) the wheel's root.
if(SKBUILD)
  set(delmesh_python_default_dir ".")
else()
  get_filename_component(delmesh_site_name "${Python_SITEARCH}" NAME)
  set(delmesh_python_default_dir
      "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${delmesh_site_name}")
endif()
set(DELMESH_PYTHON_INSTALL_DIR "${delmesh_python_default_dir}"
    CACHE STRING "Where `cmake --install` puts the Python package, relative to the prefix")
install(TARGETS delmesh_python LIBRARY DESTINATION ${DELMESH_PYTHON_INSTALL_DIR}/delmesh
        COMPONENT python)
foreach(f IN LISTS delmesh_python_files)
  install(FILES delmesh/${f} DESTINATION ${DELMESH_PYTHON_INSTALL_DIR}/delmesh COMPONENT python)
endforeach()
