#pragma once
/// \file
/// Boundary-description readers: one function per format, each returning a Plc
/// (surface/plc.hpp), and `read_plc`, which picks the reader from the file extension.
/// docs/input-formats.md describes what each reader accepts.
///
/// Every reader throws io::ReadError (io/error.hpp) for a file it cannot read: the message names
/// the file, the line (text formats; 0 for binary data) and what was expected. Coordinates that
/// are not finite or outside the exact predicates' safe range (geom::coordinate_in_range) are
/// rejected. Indices are converted to 0-based; a face referring to a missing vertex is an error.
/// Readers never merge or drop anything except where stated (STL merges exactly equal vertices,
/// since the format has no shared vertices); the checks of surface/plc_check.hpp come after.

#include <string>

#include "delmesh/io/error.hpp"
#include "delmesh/surface/plc.hpp"

namespace delmesh::io {

enum class PlcFormat { Poly, Smesh, Off, Stl, Ply, Obj, Medit };

/// The format for a path's extension (case-insensitive): .poly .smesh .off .stl .ply .obj .mesh.
/// Throws ReadError for any other extension.
PlcFormat plc_format_for(const std::string& path);

/// Reads `path` with the reader its extension selects.
Plc read_plc(const std::string& path);

/// TetGen .poly: part 1 nodes (a count of 0 means "read the .node file of the same base name"),
/// part 2 facets (`#polygons [#holes] [marker]`, then the polygons `n v1 .. vn`, then the facet
/// holes `i x y z`), part 3 volume holes, part 4 regions (`i x y z attribute [max volume]`).
/// Indices are 0- or 1-based, as the first node's index says. `#` starts a comment.
Plc read_poly(const std::string& path);
/// TetGen .smesh: as .poly, but each facet is one line `n v1 .. vn [marker]` with no holes.
Plc read_smesh(const std::string& path);
/// OFF, COFF, NOFF, CNOFF (colours and normals ignored), polygon faces, `#` comments.
Plc read_off(const std::string& path);
/// STL, ASCII or binary. Each `solid` block of an ASCII file gives its facets the marker 1, 2,
/// ...; binary files give marker 1. Exactly equal vertices are merged.
Plc read_stl(const std::string& path);
/// PLY (ascii, binary_little_endian, binary_big_endian): vertex x, y, z and face vertex_indices
/// (or vertex_index); other elements and properties are skipped.
Plc read_ply_surface(const std::string& path);
/// Wavefront OBJ: `v x y z [w]` and `f` with `i`, `i/t`, `i//n`, `i/t/n` and negative
/// (relative) indices; every other statement is ignored.
Plc read_obj(const std::string& path);
/// Medit .mesh (ASCII): `Dimension 3`, `Vertices` (ref → point marker), `Triangles` and
/// `Quadrilaterals` (ref → facet marker); other sections (Tetrahedra, Edges, ...) are skipped.
/// Keywords are case-insensitive.
Plc read_medit(const std::string& path);

/// Appends the points of a TetGen .node file to plc.extra_points: points the mesh must contain
/// in addition to the boundary's (TetGen's -i switch, conventionally `<base>.a.node`).
void read_extra_points(const std::string& node_path, Plc& plc);

}  // namespace delmesh::io
