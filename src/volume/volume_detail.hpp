#pragma once
/// \file
/// Private interface of the volume layer: the classification of the cells of a conforming
/// Delaunay tetrahedralization and the two fills, split from `mesh()` so the tests can run them
/// on synthetic conforming surfaces (any set of faces of a Delaunay tetrahedralization).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"
#include "delmesh/surface/conforming_surface.hpp"
#include "delmesh/surface/plc.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh::volume_detail {

enum class CellKind : std::uint8_t { Outside, Hole, Region };

/// The cells of space bounded by the surface triangles, as sets of tets of the Delaunay
/// tetrahedralization (ghosts included: they all belong to the outside cell).
struct Classification {
  /// Per tet slot of the tetrahedralization: its cell, kNone for a deleted slot.
  std::vector<std::uint32_t> tet_cell;
  /// Per tet slot: bit f set when its face f lies on a surface triangle (a bit per face, not a
  /// triangle index per face handle: the fills list the faces they keep, see finish()).
  std::vector<std::uint8_t> surface_faces;
  /// Per surface triangle: the face 4t+f of the tetrahedralization it lies on, from the real
  /// tet of smaller id.
  std::vector<FaceId> triangle_face;
  /// Per surface triangle (a,b,c): {cell behind it, cell in front of it}; the front side is the
  /// one its right-hand normal (b-a)x(c-a) points into.
  std::vector<std::array<std::uint32_t, 2>> triangle_cells;
  std::vector<CellKind> cell_kind;      ///< per cell
  std::vector<int> cell_region;         ///< per cell: region id (Region cells)
  std::vector<double> cell_attribute;   ///< per cell: region attribute (Region cells)
  std::vector<double> cell_max_volume;  ///< per cell: PlcRegion::max_volume or -1
  std::uint32_t outside_cell = kNone;
  std::vector<std::string> warnings;
};

/// The face {a,b,c} of `mesh`, found in the star of a (BFS over the tets holding a, from its
/// vertex hint); kNone when absent. `stack` and `seen` are scratch; kTetMarked is cleared.
FaceId find_face(TetMesh& mesh, VertexId a, VertexId b, VertexId c, std::vector<TetId>& stack,
                 std::vector<TetId>& seen);

/// Classify the tets of `dt` (a Delaunay tetrahedralization closed by ghosts in which every
/// triangle of `triangles` is a face). `triangle_facet` gives each triangle's facet index in the
/// caller's Plc (used to number unseeded cells); `plc` supplies the volume holes and region
/// seeds. `triangle_face`, when it has one entry per triangle, gives each triangle's face 4t+f
/// seen from the real tet of smaller id on its sides (ConformingSurface::triangle_face); else
/// the faces are looked up. The scratch flag kTetMarked is used and cleared.
Classification classify(TetMesh& dt, std::span<const std::uint32_t> triangles,
                        std::span<const std::uint32_t> triangle_facet, const Plc& plc,
                        std::span<const std::uint32_t> triangle_face = {});

/// What mesh() knows about the input besides the conforming surface.
struct InputMaps {
  /// Per facet of the Plc the surface was made from: its index in the caller's Plc.
  std::vector<std::uint32_t> caller_facet;
  /// Per point of the caller's Plc: its index among the surface's input points.
  std::vector<std::uint32_t> caller_point;
  /// Facet marker per facet of the caller's Plc.
  std::vector<int> caller_facet_marker;
};

/// Stages 3 and 4 of mesh(): classify `surface.delaunay` (which is consumed) and fill with
/// options.fill. `plc` supplies holes and regions. Sets every field of `result` except
/// input_report and the check/surface statistics. Throws MeshError (Empty, Fill).
void classify_and_fill(ConformingSurface& surface, const Plc& plc, const InputMaps& maps,
                       const MeshOptions& options, MeshResult& result);

}  // namespace delmesh::volume_detail
