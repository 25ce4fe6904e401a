#include "delmesh/geom/measures.hpp"

#include <algorithm>
#include <cmath>

#include "geom/simplex_frame.hpp"

namespace delmesh::geom {

namespace {

using detail::kRadToDeg;

/// Angle between edge vectors u and v from a common vertex, in degrees: atan2 keeps full
/// relative accuracy for angles near 0 and 180, where acos of a cosine does not.
double vertex_angle(const Vec3& u, const Vec3& v) {
  return std::atan2(norm(cross(u, v)), dot(u, v)) * kRadToDeg;
}

/// Per-edge data of the dihedral angles: theta_e = atan2(s_e, c_e) with
/// c_e = -n_k·n_l (outward normals of the two faces at e, lengths 2A) and
/// s_e = |n_k x n_l| = |6V| |e|.
struct DihedralData {
  double c[6];
  double len[6];
  double abs_det;
};

DihedralData dihedral_data(const detail::TetFrame& f, const Vec3 n[4]) {
  DihedralData d;
  for (int e = 0; e < 6; ++e) {
    d.c[e] = -dot(n[kTetEdgeFaces[e][0]], n[kTetEdgeFaces[e][1]]);
    d.len[e] = std::sqrt(f.l2[e]);
  }
  d.abs_det = std::fabs(f.det);
  return d;
}

double dihedral(const DihedralData& d, int e) {
  return std::atan2(d.abs_det * d.len[e], d.c[e]) * kRadToDeg;
}

/// theta_a < theta_b iff cot theta_a > cot theta_b iff c_a / |e_a| > c_b / |e_b| (the common
/// factor |6V| cancels), compared without division.
bool smaller_dihedral(const DihedralData& d, int a, int b) {
  return d.c[a] * d.len[b] > d.c[b] * d.len[a];
}

int min_dihedral_edge(const DihedralData& d) {
  int best = 0;
  for (int e = 1; e < 6; ++e)
    if (smaller_dihedral(d, e, best)) best = e;
  return best;
}

int max_dihedral_edge(const DihedralData& d) {
  int best = 0;
  for (int e = 1; e < 6; ++e)
    if (smaller_dihedral(d, best, e)) best = e;
  return best;
}

DihedralData dihedral_data(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  Vec3 n[4];
  detail::tet_face_normals(f, n);
  return dihedral_data(f, n);
}

}  // namespace

// --- triangles ---------------------------------------------------------------------------------

double triangle_area(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  return 0.5 * norm(cross(f.u, f.v)) * f.inv_scale * f.inv_scale;
}

Vec3 triangle_area_vector(const double* a, const double* b, const double* c) {
  const auto f = detail::triangle_frame(a, b, c);
  const Vec3 n = cross(f.u, f.v);
  Vec3 r;
  for (int k = 0; k < 3; ++k) r[k] = 0.5 * n[k] * f.inv_scale * f.inv_scale;
  return r;
}

std::array<double, 3> triangle_angles(const double* a, const double* b, const double* c) {
  Vec3 ab = sub(b, a), bc = sub(c, b), ca = sub(a, c);
  const double s = detail::pow2_scale_for(
      std::max({detail::max_abs(ab), detail::max_abs(bc), detail::max_abs(ca)}));
  ab = scale(ab, s), bc = scale(bc, s), ca = scale(ca, s);
  // Reversed edges recomputed, not negated (see detail::triangle_frame).
  return {vertex_angle(ab, detail::scaled_sub(c, a, s)),
          vertex_angle(bc, detail::scaled_sub(a, b, s)),
          vertex_angle(ca, detail::scaled_sub(b, c, s))};
}

double triangle_min_angle(const double* a, const double* b, const double* c) {
  const auto t = triangle_angles(a, b, c);
  return std::min({t[0], t[1], t[2]});
}

double triangle_max_angle(const double* a, const double* b, const double* c) {
  const auto t = triangle_angles(a, b, c);
  return std::max({t[0], t[1], t[2]});
}

// --- tetrahedra --------------------------------------------------------------------------------

double tet_signed_volume(const double* a, const double* b, const double* c, const double* d) {
  return detail::tet_volume_of(detail::tet_frame(a, b, c, d));
}

std::array<double, 4> tet_face_areas(const double* a, const double* b, const double* c,
                                     const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  Vec3 n[4];
  detail::tet_face_normals(f, n);
  const double t = f.inv_scale;
  return {0.5 * norm(n[0]) * t * t, 0.5 * norm(n[1]) * t * t, 0.5 * norm(n[2]) * t * t,
          0.5 * norm(n[3]) * t * t};
}

std::array<double, 6> tet_dihedral_angles(const double* a, const double* b, const double* c,
                                          const double* d) {
  const auto dd = dihedral_data(a, b, c, d);
  std::array<double, 6> out;
  for (int e = 0; e < 6; ++e) out[e] = dihedral(dd, e);
  return out;
}

double tet_min_dihedral(const double* a, const double* b, const double* c, const double* d) {
  const auto dd = dihedral_data(a, b, c, d);
  return dihedral(dd, min_dihedral_edge(dd));
}

double tet_max_dihedral(const double* a, const double* b, const double* c, const double* d) {
  const auto dd = dihedral_data(a, b, c, d);
  return dihedral(dd, max_dihedral_edge(dd));
}

double tet_shortest_edge(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  return std::sqrt(*std::min_element(f.l2, f.l2 + 6)) * f.inv_scale;
}

double tet_longest_edge(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  return std::sqrt(*std::max_element(f.l2, f.l2 + 6)) * f.inv_scale;
}

double tet_radius_edge_ratio(const double* a, const double* b, const double* c, const double* d) {
  // tet_quality's operations for the ratio alone (no face normals, no angles): same value.
  const auto f = detail::tet_frame(a, b, c, d);
  const double l_min = std::sqrt(*std::min_element(f.l2, f.l2 + 6));
  if (f.det == 0 || l_min == 0) return HUGE_VAL;
  return norm(detail::tet_circumcenter_offset_scaled(f)) / l_min;
}

double tet_radius_ratio(const double* a, const double* b, const double* c, const double* d) {
  return tet_quality(a, b, c, d).radius_ratio;
}

TetQuality tet_quality(const double* a, const double* b, const double* c, const double* d) {
  const auto f = detail::tet_frame(a, b, c, d);
  Vec3 n[4];
  detail::tet_face_normals(f, n);
  const double nl[4] = {norm(n[0]), norm(n[1]), norm(n[2]), norm(n[3])};
  const auto dd = dihedral_data(f, n);

  // Ratios from the scaled lengths, so that they stay finite when the lengths themselves
  // overflow or underflow in input units.
  const double r_circ = f.det == 0 ? HUGE_VAL : norm(detail::tet_circumcenter_offset_scaled(f));
  const double nl_sum = nl[0] + nl[1] + nl[2] + nl[3];
  const double r_in = nl_sum == 0 ? 0.0 : std::fabs(f.det) / nl_sum;
  const double l_min = std::sqrt(*std::min_element(f.l2, f.l2 + 6));

  TetQuality q;
  q.volume = detail::tet_volume_of(f);
  q.circumradius = detail::tet_circumradius_of(f);
  q.inradius = detail::tet_inradius_of(f, nl);
  q.shortest_edge = l_min * f.inv_scale;
  q.longest_edge = std::sqrt(*std::max_element(f.l2, f.l2 + 6)) * f.inv_scale;
  q.min_dihedral = dihedral(dd, min_dihedral_edge(dd));
  q.max_dihedral = dihedral(dd, max_dihedral_edge(dd));
  q.radius_edge_ratio = (f.det == 0 || l_min == 0) ? HUGE_VAL : r_circ / l_min;
  q.radius_ratio = f.det == 0 ? 0.0 : 3.0 * r_in / r_circ;
  return q;
}

}  // namespace delmesh::geom
