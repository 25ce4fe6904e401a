#pragma once
/// \file
/// Everything a program needs to mesh with delmesh (docs/library.md):
///
///     #include <delmesh/delmesh.hpp>
///
///     delmesh::Plc plc = delmesh::io::read_plc("part.poly");   // or build a Plc in code
///     delmesh::GenerateOptions options;
///     options.radius_edge = 1.414;
///     delmesh::Mesh mesh = delmesh::generate(plc, options);
///     mesh.write("part.vtu");
///
/// 2D: delmesh::mesh2d::triangulate(delmesh::mesh2d::read_pslg("a.poly"), options)
/// (docs/mesh2d.md).
///
/// CMake: find_package(delmesh) and target_link_libraries(app PRIVATE delmesh::delmesh).

#include "delmesh/delaunay/delaunay.hpp"   // delaunay(points): Delaunay tetrahedralization
#include "delmesh/error.hpp"               // delmesh::Error, ErrorKind
#include "delmesh/io/error.hpp"            // io::ReadError, io::WriteError
#include "delmesh/io/mesh_io.hpp"          // read_mesh, write_mesh (tet meshes)
#include "delmesh/io/mesh_writers.hpp"     // boundary_faces, write_msh, write_medit
#include "delmesh/io/points.hpp"           // read_points
#include "delmesh/io/read_plc.hpp"         // read_plc: .poly .smesh .off .stl .ply .obj .mesh
#include "delmesh/io/read_sizes.hpp"       // read_sizes: TetGen .mtr
#include "delmesh/mesh/check.hpp"          // check(TetMesh): the validity checker
#include "delmesh/mesh/quality.hpp"        // quality_report
#include "delmesh/mesh2d/check.hpp"        // mesh2d::check_mesh2d
#include "delmesh/mesh2d/io.hpp"           // mesh2d::read_pslg, write_mesh2d (.poly/.node, 2D)
#include "delmesh/mesh2d/quality.hpp"      // mesh2d::quality2d
#include "delmesh/mesh2d/triangulate.hpp"  // mesh2d::triangulate: 2D quality triangulation
#include "delmesh/pipeline/generate.hpp"   // generate(), GenerateOptions, Mesh
#include "delmesh/progress.hpp"            // Progress, ProgressCallback
#include "delmesh/surface/plc.hpp"         // Plc: the boundary description
#include "delmesh/surface/plc_check.hpp"   // check_plc
#include "delmesh/volume/check_mesh.hpp"   // check_mesh_conformity
