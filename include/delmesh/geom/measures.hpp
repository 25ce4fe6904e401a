#pragma once
/// \file
/// Size and shape measures of triangles and tetrahedra in plain double arithmetic: signed
/// volume, areas, triangle angles, the six dihedral angles, radius-edge ratio, radius ratio,
/// and `tet_quality`, all of them at once for mesh statistics and refinement queues.
///
/// Points are `const double*` (three doubles) or `Vec3` through the inline overloads; see
/// constructions.hpp for the API conventions and the conditioning kappa used in the bounds.
/// Angles are in degrees. With u = 2^-53 and K = 64 (first order in u; the tests in
/// tests/geom/measures_test.cpp check these against GMP rational references):
///
///   tet_signed_volume   |V - V_exact|     <= K u kappa |V|          (kappa: tet_conditioning)
///   triangle_area       |A - A_exact|     <= K u kappa A            (kappa: triangle_conditioning)
///   triangle_angles     |t - t_exact|     <= K u  radians, whatever the shape (each angle is
///                                              atan2(|u x v|, u·v) at its own vertex)
///   tet_dihedral_angles |t - t_exact|     <= K u max(kappa_0, kappa_1) radians, where kappa_i is
///                                              the conditioning of vertex i (product of its three
///                                              edge lengths / |6V|)
///
/// Dihedral angles are orientation-independent: they are the angles in [0, 180] between the
/// planes of the two faces at an edge, measured inside the tet as if it were positively
/// oriented (a flat tet has angles 0 and 180). Check the sign of the volume to detect inversion.

#include <array>
#include <cstddef>

#include "delmesh/geom/constructions.hpp"

namespace delmesh::geom {

/// The six edges of a tet in local vertex numbers (TetMesh numbering, tet_mesh.hpp). Edge e and
/// edge 5 - e are opposite (share no vertex). `tet_dihedral_angles` returns angles in this order.
inline constexpr std::array<std::array<int, 2>, 6> kTetEdges = {
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
/// The two faces (face f is opposite vertex f) that meet at edge e: the vertices not on e.
inline constexpr std::array<std::array<int, 2>, 6> kTetEdgeFaces = {
    {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}}};

/// Reference values for the regular tetrahedron.
inline constexpr double kRegularTetDihedral = 70.528779365509308630754;  ///< acos(1/3), degrees
inline constexpr double kRegularTetRadiusEdge = 0.61237243569579452455;  ///< sqrt(6)/4

// --- triangles ---------------------------------------------------------------------------------

/// Area of triangle abc in 3D: |u x v| / 2 with u, v from the vertex opposite the longest edge.
double triangle_area(const double* a, const double* b, const double* c);
/// The area vector (b - a) x (c - a) / 2: normal by the right-hand rule, length = area.
Vec3 triangle_area_vector(const double* a, const double* b, const double* c);
/// Interior angles at a, b, c in degrees (each from its own vertex; they sum to 180 up to
/// rounding). Degenerate: 0/180 for collinear distinct points, 0 for coincident edges.
std::array<double, 3> triangle_angles(const double* a, const double* b, const double* c);
double triangle_min_angle(const double* a, const double* b, const double* c);
double triangle_max_angle(const double* a, const double* b, const double* c);

// --- tetrahedra --------------------------------------------------------------------------------

/// Signed volume det[b-a, c-a, d-a] / 6: positive iff the tet is positively oriented (TetMesh
/// convention). Evaluated relative to the vertex with the smallest incident-edge length product
/// (an even permutation, so the sign is kept). Not exact: use orient3d for decisions.
double tet_signed_volume(const double* a, const double* b, const double* c, const double* d);
/// Area of the face opposite each vertex (face f is opposite vertex f).
std::array<double, 4> tet_face_areas(const double* a, const double* b, const double* c,
                                     const double* d);
/// The six dihedral angles in degrees, in `kTetEdges` order: angle i is at edge kTetEdges[i],
/// between the faces kTetEdgeFaces[i]. Regular tet: all acos(1/3) = 70.5288°.
std::array<double, 6> tet_dihedral_angles(const double* a, const double* b, const double* c,
                                          const double* d);
/// Smallest / largest of the six dihedral angles (two atan2 calls instead of six: the angles
/// are ordered by cos/|edge|, since sin(theta_e) = 3 V |e| / (2 A_k A_l)).
double tet_min_dihedral(const double* a, const double* b, const double* c, const double* d);
double tet_max_dihedral(const double* a, const double* b, const double* c, const double* d);
/// Lengths of the shortest and longest edge.
double tet_shortest_edge(const double* a, const double* b, const double* c, const double* d);
double tet_longest_edge(const double* a, const double* b, const double* c, const double* d);
/// Radius-edge ratio: circumradius / shortest edge (Miller et al. 1995; the refinement quality
/// measure of Shewchuk 1998). sqrt(6)/4 = 0.612 for the regular tet, its minimum; slivers can
/// have small values, so combine with a dihedral or radius-ratio test. +inf for a flat tet.
double tet_radius_edge_ratio(const double* a, const double* b, const double* c, const double* d);
/// Radius ratio 3 r_in / R_circ in [0, 1]: 1 exactly for the regular tet, 0 for a flat one;
/// small for every bad shape including slivers. Orientation-independent.
double tet_radius_ratio(const double* a, const double* b, const double* c, const double* d);

/// All the measures of one tet, sharing the work (one pass over the edges and faces).
/// Each field equals what the individual function returns for the same input.
struct TetQuality {
  double volume = 0;        ///< signed volume (tet_signed_volume)
  double circumradius = 0;  ///< tet_circumradius
  double inradius = 0;      ///< tet_inradius (>= 0)
  double shortest_edge = 0;
  double longest_edge = 0;
  double min_dihedral = 0;       ///< degrees
  double max_dihedral = 0;       ///< degrees
  double radius_edge_ratio = 0;  ///< circumradius / shortest_edge
  double radius_ratio = 0;       ///< 3 inradius / circumradius
};
TetQuality tet_quality(const double* a, const double* b, const double* c, const double* d);

// --- Vec3 overloads ----------------------------------------------------------------------------

inline double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_area(a.data(), b.data(), c.data());
}
inline Vec3 triangle_area_vector(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_area_vector(a.data(), b.data(), c.data());
}
inline std::array<double, 3> triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_angles(a.data(), b.data(), c.data());
}
inline double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_min_angle(a.data(), b.data(), c.data());
}
inline double triangle_max_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_max_angle(a.data(), b.data(), c.data());
}
inline double tet_signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_signed_volume(a.data(), b.data(), c.data(), d.data());
}
inline std::array<double, 4> tet_face_areas(const Vec3& a, const Vec3& b, const Vec3& c,
                                            const Vec3& d) {
  return tet_face_areas(a.data(), b.data(), c.data(), d.data());
}
inline std::array<double, 6> tet_dihedral_angles(const Vec3& a, const Vec3& b, const Vec3& c,
                                                 const Vec3& d) {
  return tet_dihedral_angles(a.data(), b.data(), c.data(), d.data());
}
inline double tet_min_dihedral(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_min_dihedral(a.data(), b.data(), c.data(), d.data());
}
inline double tet_max_dihedral(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_max_dihedral(a.data(), b.data(), c.data(), d.data());
}
inline double tet_shortest_edge(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_shortest_edge(a.data(), b.data(), c.data(), d.data());
}
inline double tet_longest_edge(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_longest_edge(a.data(), b.data(), c.data(), d.data());
}
inline double tet_radius_edge_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_radius_edge_ratio(a.data(), b.data(), c.data(), d.data());
}
inline double tet_radius_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_radius_ratio(a.data(), b.data(), c.data(), d.data());
}
inline TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_quality(a.data(), b.data(), c.data(), d.data());
}

}  // namespace delmesh::geom
