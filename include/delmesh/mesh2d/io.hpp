#pragma once
/// \file
/// Files of the 2D layer: Triangle's .node/.poly readers (Shewchuk, Triangle's documentation
/// "File formats") and writers for .node/.ele/.poly/.edge, VTK .vtu, Gmsh .msh 2.2 with
/// physical groups (one per region and one per segment marker) and an SVG picture. Readers
/// throw io::ReadError with `file:line:`; writers write to a temporary name and rename it
/// (io::WriteError on failure), so an output is complete or absent.

#include <string>

#include "delmesh/mesh2d/pslg.hpp"
#include "delmesh/mesh2d/triangulate.hpp"

namespace delmesh::mesh2d {

/// A .poly file (vertices listed inline, or in the .node file beside it when its vertex count
/// is 0), or a .node file (vertices only). Vertex numbering may start at 0 or 1 (taken from
/// the first vertex, as Triangle does). Vertex attributes are read and dropped.
Pslg read_pslg(const std::string& path);

/// BASE.node, BASE.ele (with the regional attribute when the mesh has regions), BASE.poly
/// (the subsegments and holes; vertices in BASE.node) and BASE.edge (every edge, segments
/// with their marker, others 0). Numbering from 1.
void write_triangle_files(const Mesh2D& mesh, const std::string& base, bool edges = true);

/// VTK XML unstructured grid: triangles with cell data "region" and "attribute".
void write_vtu2d(const Mesh2D& mesh, const std::string& path);

/// Gmsh MSH 2.2 (ASCII): line elements for subsegments with a physical group per segment
/// marker ("marker_M"), triangles with a physical group per region ("region_R", "domain").
void write_msh2d(const Mesh2D& mesh, const std::string& path);

/// The mesh as an SVG picture: triangles filled by region, segments drawn over them.
std::string mesh_svg(const Mesh2D& mesh, const std::string& title);
void write_svg2d(const Mesh2D& mesh, const std::string& path, const std::string& title);

/// Writes `mesh` by the extension of `path`: .node/.ele/.poly/.edge (all four), .vtu, .msh,
/// .svg. Throws io::WriteError for an unknown extension.
void write_mesh2d(const Mesh2D& mesh, const std::string& path);

}  // namespace delmesh::mesh2d
