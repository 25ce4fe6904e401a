#pragma once
/// \file
/// The 2D demo: a MOS transistor's cross-section as a planar straight-line graph.

#include "delmesh/mesh2d/pslg.hpp"

namespace delmesh::cli {

/// Segment markers of the cross-section: contacts and the rest of its boundary.
enum Mosfet2dMarker : int {
  kMos2dInterface = 0,  ///< between two materials
  kMos2dBoundary = 1,   ///< free surface and sides
  kMos2dSource = 2,     ///< source contact
  kMos2dDrain = 3,      ///< drain contact
  kMos2dGate = 4,       ///< gate contact
  kMos2dBulk = 5,       ///< substrate (bulk) contact
};

/// Regions (attribute = index + 1): substrate, source well, drain well, gate oxide, gate.
/// Lengths in micrometres: a 10 x 5 substrate, wells 3 wide and 1 deep, a 0.1 oxide 4 wide,
/// a 3.6 x 0.9 polysilicon gate.
mesh2d::Pslg mosfet2d_pslg();

}  // namespace delmesh::cli
