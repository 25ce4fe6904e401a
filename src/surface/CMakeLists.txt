# The surface layer sits above `front` in DESIGN.md §2 (and through it delaunay, mesh, geom).
file(GLOB surface_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(surface SOURCES ${surface_sources} DEPENDS front delaunay mesh)
