# The surface layer sits above `front` in DESIGN.md §2; it links `mesh` (and through it `geom`)
# until the front layer has a target of its own, then `DEPENDS front` takes its place.
file(GLOB surface_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(surface SOURCES ${surface_sources} DEPENDS mesh)
