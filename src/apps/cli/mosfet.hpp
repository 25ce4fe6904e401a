#pragma once
/// \file
/// The built-in example of `delmesh demo`: a MOS transistor as a piecewise linear complex, in
/// the spirit of Fleischmann & Selberherr's Figure 3 ("MOS Transistor as polygonal input"): a
/// substrate box, source and drain wells let into its top, a thin gate oxide on the channel
/// between them and a polysilicon gate on the oxide. Five regions sharing interfaces, with the
/// four contacts (source, drain, gate, bulk) as facet markers.
///
/// Cross-section at y = 1 (x to the right, z up; lengths in micrometres):
///
///                        gate contact (3)
///                      +-----------------+ z = 0.42
///                      |      gate (5)   |
///       source (1)     +=================+ z = 0.02   oxide (4), thickness = gate length / 50
///   +---+----------+---+-----------------+---+----------+---+ z = 0
///   |   | source(2)|      channel            | drain (3)|   |
///   |   +----------+                         +----------+   | z = -0.3
///   |                   substrate (1)                       |
///   +-------------------------------------------------------+ z = -1
///   0  0.25       1.0                       2.0        2.75  3.0
///                           bulk contact (4)
///
/// In y the substrate spans [0, 2]; the wells, the oxide and the gate span [0.5, 1.5]. Region
/// ids (in parentheses inside the boxes) are 1..5; facet markers (in parentheses outside) are
/// listed in MosfetMarker.
///
/// Every interface is one facet shared by the two regions (no duplicate facets), and the
/// substrate's free top surface is one facet with a hole (the footprint of the wells and the
/// channel), so no two facets overlap: check_plc reports no errors.

#include <string>
#include <vector>

#include "delmesh/surface/plc.hpp"

namespace delmesh::cli {

/// Facet markers of the MOS transistor.
enum MosfetMarker : int {
  kSourceContact = 1,       ///< top of the source well
  kDrainContact = 2,        ///< top of the drain well
  kGateContact = 3,         ///< top of the gate
  kBulkContact = 4,         ///< bottom of the substrate
  kSiliconSurface = 10,     ///< the free top surface of the substrate
  kSubstrateSide = 11,      ///< the four sides of the substrate
  kOxideSide = 12,          ///< the four sides of the oxide
  kGateSide = 13,           ///< the four sides of the gate
  kSourceJunction = 20,     ///< source well / substrate
  kDrainJunction = 21,      ///< drain well / substrate
  kChannelInterface = 22,   ///< oxide / substrate
  kGateOxideInterface = 23  ///< gate / oxide
};

/// Region ids (PlcRegion::id, also the attributes).
enum MosfetRegion : int {
  kSubstrate = 1,
  kSourceWell = 2,
  kDrainWell = 3,
  kGateOxide = 4,
  kGate = 5
};

struct MosfetRegionInfo {
  int id;
  const char* name;
  double volume;  ///< exact volume of the box(es), for checking a mesh of it
};

/// The five regions, by id, with their names and volumes.
std::vector<MosfetRegionInfo> mosfet_regions();

/// Name of a facet marker ("source contact", ...), "" for other values.
const char* mosfet_marker_name(int marker);

/// The transistor as a Plc (see the file comment): 32 points, 29 facets, 5 regions.
Plc mosfet_plc();

}  // namespace delmesh::cli
