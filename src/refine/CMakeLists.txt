# The refine layer: Delaunay refinement of a conforming mesh (DESIGN.md §9).
file(GLOB refine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(refine SOURCES ${refine_sources} DEPENDS volume surface front delaunay mesh)
