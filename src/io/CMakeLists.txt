# Readers and writers; boundary-description readers build the surface layer's Plc.
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(io SOURCES ${io_sources} DEPENDS surface mesh)
