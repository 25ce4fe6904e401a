#pragma once
/// \file
/// Upkeep of a MeshResult after a stage that deleted and made tets (refine, improve): the
/// deleted slots dropped with their face markers, the regions' counts and volumes again.
/// Not installed.

#include "delmesh/volume/mesh.hpp"

namespace delmesh::volume_detail {

/// Drops the deleted tet slots of result.mesh (TetMesh::compact: live slots in slot order),
/// the face markers following their tets.
void compact_tets(MeshResult& result);

/// Counts the tets and sums the volumes of every region of result.regions (sorted by id)
/// again; tets of a region not listed are not counted.
void recount_regions(MeshResult& result);

}  // namespace delmesh::volume_detail
