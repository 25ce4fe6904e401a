# The volume layer: region classification, the front and insert fills, the mesh() stage.
file(GLOB volume_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(volume SOURCES ${volume_sources} DEPENDS surface front delaunay mesh)
