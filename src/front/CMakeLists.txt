file(GLOB front_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(TARGET delmesh_delaunay)
  delmesh_add_layer(front SOURCES ${front_sources} DEPENDS delaunay mesh)
else()
  # Without the kernel only delaunay_front() (which calls it for the hull) is left out.
  list(FILTER front_sources EXCLUDE REGEX "/delaunay_front\\.cpp$")
  delmesh_add_layer(front SOURCES ${front_sources} DEPENDS mesh)
endif()
