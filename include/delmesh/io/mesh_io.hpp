#pragma once
/// \file
/// Tetrahedral mesh writers (TetGen .node/.ele, VTK .vtu) and readers for the same files.
///
/// Writers output every vertex of the mesh (duplicates and unused points included, as TetGen
/// does), so vertex numbers equal input point numbers, and every live real tet: ghost tets and
/// deleted slots are skipped. Tets keep delmesh's orientation (orient3d(v0,v1,v2,v3) > 0), which
/// is also TetGen's and VTK's. When `TetMesh::tet_region` is non-empty, the region of each tet is
/// written (.ele: one attribute per tet; .vtu: cell data "region").
///
/// Each file is written under a temporary name in its destination directory and renamed once
/// complete, so a failure never leaves a truncated file behind.

#include <optional>
#include <string>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh::io {

struct BoundaryFaces;  // mesh_writers.hpp

/// The mesh formats delmesh writes and reads.
enum class MeshFormat {
  TetGen,  ///< BASE.node + BASE.ele (+ BASE.face when the path ends in .face), 1-based
  Vtu,     ///< VTK XML UnstructuredGrid
  Gmsh,    ///< Gmsh MSH 4.1 ASCII (written; 4.1 and 2.2 ASCII read)
  Medit,   ///< Medit .mesh ASCII
};

/// The format for a path's extension (case-insensitive): .node, .ele or .face → TetGen, .vtu →
/// Vtu, .msh → Gmsh, .mesh → Medit; nullopt for any other extension.
std::optional<MeshFormat> mesh_format_for(const std::string& path);

/// Write `mesh` to `path` in the format its extension selects, with the boundary triangles and
/// their markers `faces` (mesh_writers.hpp; nullptr: boundary_faces(mesh) where the format
/// has boundary triangles, .vtu then has none). For TetGen, `out.node`, `out.ele` and `out.face`
/// all write `out.node` and `out.ele`, and `out.face` (write_tetgen_face) too when `faces` is
/// given or the path ends in .face. Returns the files written. Throws WriteError.
std::vector<std::string> write_mesh(const TetMesh& mesh, const std::string& path,
                                    const BoundaryFaces* faces = nullptr);

/// TetGen: `base.node` (`N 3 0 0`, then `i x y z`) and `base.ele` (`T 4 A`, then `t a b c d
/// [region]`), numbered from 1. Coordinates are printed in shortest round-trip form, so reading
/// them back gives the same doubles.
void write_tetgen(const TetMesh& mesh, const std::string& base);

/// VTK XML UnstructuredGrid, little-endian, with the arrays in one raw appended block (UInt64
/// block headers): Points (Float64), connectivity/offsets (Int64), types (UInt8, VTK_TETRA=10),
/// and cell data "region" (Int32) when present. Read by ParaView, VTK and meshio.
///
/// With `faces` (boundary_faces(), mesh_writers.hpp), the boundary triangles follow the tets in
/// the same grid as VTK_TRIANGLE (5) cells, in the order of `faces`, and the cell data are
///   - "region" (Int32): the tet's region; 0 for the triangles (written when the mesh has
///     regions);
///   - "marker" (Int32): the triangle's marker; -1 for the tets.
/// So cell c < #tets is a tet and cell #tets + i is faces->tri[3i..3i+2]. meshio returns the
/// two kinds as a "tetra" and a "triangle" cell block with one cell_data array per block;
/// in ParaView, "Extract Cells By Type" (or Threshold on region >= 1 / marker) separates them.
/// read_vtu skips the triangles.
void write_vtu(const TetMesh& mesh, const std::string& path, const BoundaryFaces* faces = nullptr);

/// Read a mesh written in one of the formats above (for `delmesh quality`, `delmesh convert` and
/// round trips): the vertices and real tets, with regions when the file has them; face
/// adjacency matched from the tets' vertices, faces on the boundary keep kNone, no ghosts.
/// With `faces`, the boundary triangles the file carries are returned there with their
/// markers (`face[i]`: the tet face they are, or kNone): TetGen's BASE.face when it exists
/// beside the .node/.ele, the triangle cells of a .vtu with its "marker" array, the triangles of
/// a .msh (marker from their physical group) or a .mesh (marker = ref); empty when the file has
/// none. Throws ReadError.
TetMesh read_mesh(const std::string& path, BoundaryFaces* faces = nullptr);

/// TetGen `.node` + `.ele` (+ `.face` when it exists and `faces` is given) given any of the file
/// names or the base. Indices may start at 0 or 1 (the .node file's first index decides, as in
/// TetGen); the first .ele attribute becomes the region.
TetMesh read_tetgen(const std::string& path, BoundaryFaces* faces = nullptr);

/// A .vtu holding tetrahedra, as write_vtu writes it: raw appended or ascii DataArrays
/// (base64 and compressed data are not supported). Triangle cells (a boundary block written by
/// write_vtu) are returned in `faces` when given (marker from the "marker" cell array, else
/// kHullMarker) and otherwise skipped; any other cell type is an error.
TetMesh read_vtu(const std::string& path, BoundaryFaces* faces = nullptr);

/// Gmsh MSH ASCII, version 4.1 (as write_msh writes it; Gmsh reference manual, "MSH file
/// format") or 2.2 (the legacy format many tools still write). Tetrahedra (element type 4; the
/// corners of type 11) are read with the region of their volume's physical group: the number N
/// of a group named `region_N` (write_msh's names), else the physical tag, else (no group) the
/// entity tag. Triangles (types 2 and 9) go to `faces` the same way (`boundary_N`). Points and
/// lines are skipped; other volume elements (hexahedra, prisms, ...) and binary files are
/// refused. Sections other than MeshFormat, PhysicalNames, Entities, Nodes and Elements are
/// skipped.
TetMesh read_msh(const std::string& path, BoundaryFaces* faces = nullptr);

/// Medit .mesh ASCII as a tetrahedral mesh: `Vertices`, `Tetrahedra` (ref → region),
/// `Triangles` (ref → marker, into `faces`); the other sections are skipped as read_medit
/// (read_plc.hpp) skips them. A file without `Tetrahedra` is a surface, and an error here.
TetMesh read_medit_mesh(const std::string& path, BoundaryFaces* faces = nullptr);

}  // namespace delmesh::io
