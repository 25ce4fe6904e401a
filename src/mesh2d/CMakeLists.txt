file(GLOB mesh2d_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Its own stack on geom's predicates; the .poly/.node readers and the writers use io's text
# helpers and atomic files.
delmesh_add_layer(mesh2d SOURCES ${mesh2d_sources} DEPENDS geom io)
