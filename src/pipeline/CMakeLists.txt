# The pipeline layer: generate(), the one entry point (check, surface, fill, refine, improve),
# and the Mesh result with its report.
file(GLOB pipeline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
delmesh_add_layer(pipeline SOURCES ${pipeline_sources} DEPENDS improve refine io volume surface mesh)
