file(GLOB front_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(front SOURCES ${front_sources} DEPENDS delaunay mesh)
