file(GLOB delaunay_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(delaunay SOURCES ${delaunay_sources} DEPENDS mesh)
