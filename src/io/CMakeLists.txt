file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Boundary-description readers build the surface layer's Plc; point and mesh I/O need only mesh.
set(io_depends mesh)
if(TARGET delmesh_surface)
  list(APPEND io_depends surface)
endif()
delmesh_add_layer(io SOURCES ${io_sources} DEPENDS ${io_depends})
