#pragma once
/// \file
/// Writers for meshes with their boundary: Gmsh MSH 4.1 (ASCII), Medit .mesh and TetGen .face,
/// and the boundary-face extractor they share.
///
/// The boundary of a tet mesh, as written here, is made of
///   - hull faces: faces of a real tet whose neighbour is a ghost tet, a deleted slot or kNone
///     (or, when the mesh has no adjacency at all, as read_mesh returns it, faces that belong to
///     only one tet);
///   - interface faces: faces between two real tets of different regions (`TetMesh::tet_region`).
/// Each face is written once, counterclockwise seen from outside the tet it is taken from
/// (kFaceVertex order): for hull faces the normal points out of the mesh; for interfaces it
/// points from the lower region into the higher one.
///
/// Every file is written atomically (temporary name, then rename), as in mesh_io.hpp.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh::io {

/// Marker of hull faces when no per-face markers are given.
inline constexpr int kHullMarker = 0;
/// Marker of faces between two regions when no per-face markers are given.
inline constexpr int kInterfaceMarker = -1;

/// Boundary triangles of a tet mesh: face i is `tri[3i..3i+2]` (0-based vertex ids) with marker
/// `marker[i]`, taken from face `face[i]` (4t+f) of a real tet.
struct BoundaryFaces {
  std::vector<VertexId> tri;
  std::vector<int> marker;
  std::vector<FaceId> face;
  std::size_t size() const { return marker.size(); }
};

/// The hull faces and region interfaces of `mesh`, in tet-slot order (see the file comment).
/// Markers are kHullMarker / kInterfaceMarker unless `face_marker` is given: then it holds one
/// marker per face handle (4 × num_tet_slots() entries) and face 4t+f gets face_marker[4t+f].
/// Adjacency is used when the mesh has any; otherwise faces are matched by their vertices.
/// Throws delmesh::Error (InvalidArgument) when tet_region or face_marker has the wrong size, or a
/// face is shared by more than two tets.
BoundaryFaces boundary_faces(const TetMesh& mesh, std::span<const int> face_marker = {});

/// Gmsh MSH 4.1 ASCII (`$MeshFormat 4.1 0 8`), as specified in the Gmsh reference manual,
/// section "MSH file format":
///   - one volume entity per region (the sorted distinct values of tet_region, or a single
///     region 1 when tet_region is empty) holding its tets (element type 4);
///   - one surface entity per boundary marker holding its triangles (element type 2);
///   - one physical group per entity, named `region_<value>` (dimension 3) and
///     `boundary_<marker>` (dimension 2). The physical tag is the value itself when all values of
///     that dimension are positive (Gmsh tags must be > 0), else the entity's index 1, 2, ...;
///   - all vertices (used or not, e.g. duplicate points) in one node block on the first volume
///     entity, with node tag = vertex id + 1, so the numbering is the one of the .node file;
///   - element tags 1.. numbered triangles first, then tets.
/// `faces` defaults to boundary_faces(mesh). Throws WriteError.
void write_msh(const TetMesh& mesh, const std::string& path, const BoundaryFaces* faces = nullptr);

/// Medit .mesh ASCII: `MeshVersionFormatted 2`, `Dimension 3`, `Vertices` (all vertices, ref 0),
/// `Triangles` (boundary faces, ref = marker), `Tetrahedra` (ref = region, 1 without regions),
/// `End`; indices 1-based. Tets keep delmesh's positive orientation. Throws WriteError.
void write_medit(const TetMesh& mesh, const std::string& path,
                 const BoundaryFaces* faces = nullptr);

/// TetGen .face (TetGen 1.5 manual §5.2.5): `F 1`, then `i a b c marker`, 1-based, matching the
/// .node file write_tetgen writes. Throws WriteError.
void write_tetgen_face(const TetMesh& mesh, const std::string& path,
                       const BoundaryFaces* faces = nullptr);

}  // namespace delmesh::io
