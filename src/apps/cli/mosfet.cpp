#include "apps/cli/mosfet.hpp"

#include <array>
#include <cstdint>
#include <initializer_list>

namespace delmesh::cli {

namespace {

// The dimensions of the file comment's picture, in micrometres.
constexpr double kLength = 3.0;       // substrate, x
constexpr double kWidth = 2.0;        // substrate, y
constexpr double kDepth = 1.0;        // substrate, -z
constexpr double kMargin = 0.25;      // substrate edge to well, x
constexpr double kWellLength = 0.75;  // each well, x
constexpr double kWellDepth = 0.3;
constexpr double kActiveY0 = 0.5;  // wells, oxide and gate span [kActiveY0, kActiveY1] in y
constexpr double kActiveY1 = 1.5;
constexpr double kGateLength = kLength - 2 * (kMargin + kWellLength);  // the channel, 1.0
constexpr double kOxideThickness = kGateLength / 50;
constexpr double kGateThickness = 0.4;

// Coordinates along each axis, each computed once so shared points are exactly equal.
constexpr double kX0 = 0, kX1 = kMargin, kX2 = kMargin + kWellLength,
                 kX3 = kMargin + kWellLength + kGateLength, kX4 = kX3 + kWellLength, kX5 = kLength;
constexpr double kY0 = 0, kY1 = kActiveY0, kY2 = kActiveY1, kY3 = kWidth;
constexpr double kZBottom = -kDepth, kZWell = -kWellDepth, kZSurface = 0, kZOxide = kOxideThickness,
                 kZGate = kOxideThickness + kGateThickness;

/// Builds the Plc from polygons given by coordinates: equal coordinates give one point.
class Builder {
 public:
  std::uint32_t point(double x, double y, double z) {
    for (std::uint32_t i = 0; i < plc_.num_points(); ++i) {
      const double* p = plc_.point(i);
      if (p[0] == x && p[1] == y && p[2] == z) return i;
    }
    return plc_.add_point(x, y, z);
  }
  using Corner = std::array<double, 3>;
  void polygon(std::initializer_list<Corner> corners) {
    std::vector<std::uint32_t> loop;
    for (const Corner& c : corners) loop.push_back(point(c[0], c[1], c[2]));
    plc_.add_polygon(loop);
  }
  /// A facet of one polygon.
  void facet(int marker, std::initializer_list<Corner> corners) {
    plc_.begin_facet(marker);
    polygon(corners);
  }
  /// The six faces of the box [x0,x1] x [y0,y1] x [z0,z1], each with the marker given (0: the
  /// face is added elsewhere), counterclockwise seen from outside the box.
  struct BoxMarkers {
    int bottom, top, xlow, xhigh, ylow, yhigh;
  };
  void box(double x0, double x1, double y0, double y1, double z0, double z1, const BoxMarkers& m) {
    if (m.bottom) facet(m.bottom, {{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}});
    if (m.top) facet(m.top, {{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}});
    if (m.xlow) facet(m.xlow, {{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}});
    if (m.xhigh) facet(m.xhigh, {{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}});
    if (m.ylow) facet(m.ylow, {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}});
    if (m.yhigh) facet(m.yhigh, {{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}});
  }
  /// A hole point of the last facet.
  void facet_hole(double x, double y, double z) { plc_.add_facet_hole(x, y, z); }
  void region(int id, double x, double y, double z) {
    PlcRegion r;
    r.point[0] = x;
    r.point[1] = y;
    r.point[2] = z;
    r.attribute = id;
    r.id = id;
    plc_.regions.push_back(r);
  }
  Plc take() { return std::move(plc_); }

 private:
  Plc plc_;
};

}  // namespace

std::vector<MosfetRegionInfo> mosfet_regions() {
  const double well = kWellLength * (kActiveY1 - kActiveY0) * kWellDepth;
  const double footprint = kGateLength * (kActiveY1 - kActiveY0);
  return {
      {kSubstrate, "substrate", kLength * kWidth * kDepth - 2 * well},
      {kSourceWell, "source", well},
      {kDrainWell, "drain", well},
      {kGateOxide, "gate oxide", footprint * kOxideThickness},
      {kGate, "gate", footprint * kGateThickness},
  };
}

const char* mosfet_marker_name(int marker) {
  switch (marker) {
    case kSourceContact:
      return "source contact";
    case kDrainContact:
      return "drain contact";
    case kGateContact:
      return "gate contact";
    case kBulkContact:
      return "bulk contact";
    case kSiliconSurface:
      return "silicon surface";
    case kSubstrateSide:
      return "substrate side";
    case kOxideSide:
      return "oxide side";
    case kGateSide:
      return "gate side";
    case kSourceJunction:
      return "source junction";
    case kDrainJunction:
      return "drain junction";
    case kChannelInterface:
      return "channel interface";
    case kGateOxideInterface:
      return "gate/oxide interface";
    default:
      return "";
  }
}

Plc mosfet_plc() {
  Builder b;
  // Substrate: bottom (bulk contact) and sides; its top is added below, with a hole.
  b.box(kX0, kX5, kY0, kY3, kZBottom, kZSurface,
        {kBulkContact, 0, kSubstrateSide, kSubstrateSide, kSubstrateSide, kSubstrateSide});
  // The free silicon surface: the top of the substrate minus the wells and the channel, i.e.
  // the outer rectangle with the active area [kX1, kX4] x [kY1, kY2] cut out. The inner loop
  // runs through every corner on its edges (the wells' and the oxide's), and a hole point marks
  // the part it encloses as not part of this facet.
  b.facet(
      kSiliconSurface,
      {{kX0, kY0, kZSurface}, {kX5, kY0, kZSurface}, {kX5, kY3, kZSurface}, {kX0, kY3, kZSurface}});
  b.polygon({{kX1, kY1, kZSurface},
             {kX2, kY1, kZSurface},
             {kX3, kY1, kZSurface},
             {kX4, kY1, kZSurface},
             {kX4, kY2, kZSurface},
             {kX3, kY2, kZSurface},
             {kX2, kY2, kZSurface},
             {kX1, kY2, kZSurface}});
  b.facet_hole((kX1 + kX4) / 2, (kY1 + kY2) / 2, kZSurface);
  // Wells: the top is the contact, the other five faces the junction with the substrate.
  b.box(kX1, kX2, kY1, kY2, kZWell, kZSurface,
        {kSourceJunction, kSourceContact, kSourceJunction, kSourceJunction, kSourceJunction,
         kSourceJunction});
  b.box(kX3, kX4, kY1, kY2, kZWell, kZSurface,
        {kDrainJunction, kDrainContact, kDrainJunction, kDrainJunction, kDrainJunction,
         kDrainJunction});
  // Gate oxide on the channel, then the gate on the oxide (its bottom is the oxide's top).
  b.box(kX2, kX3, kY1, kY2, kZSurface, kZOxide,
        {kChannelInterface, kGateOxideInterface, kOxideSide, kOxideSide, kOxideSide, kOxideSide});
  b.box(kX2, kX3, kY1, kY2, kZOxide, kZGate,
        {0, kGateContact, kGateSide, kGateSide, kGateSide, kGateSide});

  const double ymid = (kY1 + kY2) / 2;
  b.region(kSubstrate, (kX0 + kX5) / 2, ymid, (kZBottom + kZWell) / 2);
  b.region(kSourceWell, (kX1 + kX2) / 2, ymid, kZWell / 2);
  b.region(kDrainWell, (kX3 + kX4) / 2, ymid, kZWell / 2);
  b.region(kGateOxide, (kX2 + kX3) / 2, ymid, kZOxide / 2);
  b.region(kGate, (kX2 + kX3) / 2, ymid, (kZOxide + kZGate) / 2);

  Plc plc = b.take();
  plc.validate_indices();
  return plc;
}

}  // namespace delmesh::cli
