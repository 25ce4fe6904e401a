# The improve layer: sliver removal and dihedral-angle improvement (DESIGN.md §10).
file(GLOB improve_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(improve SOURCES ${improve_sources} DEPENDS volume surface mesh)
