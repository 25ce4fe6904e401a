file(GLOB mesh_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(mesh SOURCES ${mesh_sources} DEPENDS geom)
