/// check_plc: the input checks of DESIGN.md §7 (see surface/plc_check.hpp for the list), and
/// the exact-duplicate vertex merge.

#include "delmesh/surface/plc_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_set>

#include "delmesh/error.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/surface/facet_triangulation.hpp"
#include "plc_check_intersect.hpp"

namespace delmesh {

const char* to_string(PlcProblemKind kind) {
  switch (kind) {
    case PlcProblemKind::InvalidInput:
      return "invalid input";
    case PlcProblemKind::DuplicateVertex:
      return "duplicate vertex";
    case PlcProblemKind::DegenerateFacet:
      return "degenerate facet";
    case PlcProblemKind::DuplicateFacet:
      return "duplicate facet";
    case PlcProblemKind::NonPlanarFacet:
      return "non-planar facet";
    case PlcProblemKind::InvalidFacet:
      return "invalid facet";
    case PlcProblemKind::OpenEdge:
      return "open edge";
    case PlcProblemKind::NonManifoldEdge:
      return "non-manifold edge";
    case PlcProblemKind::InconsistentOrientation:
      return "inconsistent orientation";
    case PlcProblemKind::NonManifoldVertex:
      return "non-manifold vertex";
    case PlcProblemKind::IntersectingFacets:
      return "intersecting facets";
  }
  return "?";
}

bool is_error(PlcProblemKind kind) {
  return kind != PlcProblemKind::DuplicateVertex && kind != PlcProblemKind::DuplicateFacet &&
         kind != PlcProblemKind::NonManifoldEdge && kind != PlcProblemKind::NonManifoldVertex &&
         kind != PlcProblemKind::InconsistentOrientation;
}

bool PlcCheckReport::has_errors() const {
  return num_errors() > 0;
}

std::size_t PlcCheckReport::num_errors() const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < kNumPlcProblemKinds; ++k)
    if (is_error(static_cast<PlcProblemKind>(k))) n += counts[k];
  return n;
}

std::string PlcCheckReport::summary() const {
  std::string s;
  for (std::size_t k = 0; k < kNumPlcProblemKinds; ++k) {
    if (counts[k] == 0) continue;
    const auto kind = static_cast<PlcProblemKind>(k);
    std::string name = to_string(kind);
    if (counts[k] > 1) {  // "intersecting facets" is already plural
      if (kind == PlcProblemKind::IntersectingFacets)
        name = "pairs of intersecting facets";
      else
        name += 's';
    }
    s += std::to_string(counts[k]) + " " + name + (is_error(kind) ? " (error)" : " (warning)") +
         "\n";
  }
  for (const PlcProblem& p : problems)
    if (is_error(p.kind)) s += "  " + p.message + "\n";
  return s;
}

PlcError::PlcError(PlcCheckReport report)
    : Error(ErrorKind::InvalidInput, "invalid boundary description:\n" + report.summary()),
      report_(std::move(report)) {}

PlcCheckReport require_valid_plc(const Plc& plc, const PlcCheckOptions& options) {
  PlcCheckReport report = check_plc(plc, options);
  if (report.has_errors()) throw PlcError(std::move(report));
  return report;
}

namespace {

bool lex_less(const double* a, const double* b) {
  if (a[0] != b[0]) return a[0] < b[0];
  if (a[1] != b[1]) return a[1] < b[1];
  return a[2] < b[2];
}
bool same_point(const double* a, const double* b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/// For each point, the index of its first exact copy (itself when unique).
std::vector<std::uint32_t> first_copies(const Plc& plc) {
  const std::size_t n = plc.num_points();
  std::vector<std::uint32_t> order(n), first(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const double *pa = plc.point(a), *pb = plc.point(b);
    if (lex_less(pa, pb)) return true;
    if (lex_less(pb, pa)) return false;
    return a < b;
  });
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && same_point(plc.point(order[i]), plc.point(order[j]))) ++j;
    for (std::size_t k = i; k < j; ++k) first[order[k]] = order[i];
    i = j;
  }
  return first;
}

std::string fmt_point(const double* p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", p[0], p[1], p[2]);
  return buf;
}

std::string fmt_vertex(const Plc& in, std::uint32_t v) {
  return std::to_string(v) + " " + fmt_point(in.point(v));
}

class Reporter {
 public:
  Reporter(PlcCheckReport& r, std::size_t cap) : r_(r), cap_(cap) {}
  /// Counts a problem; returns true when it should be listed (then fill the returned slot).
  bool count(PlcProblemKind k) { return ++r_.counts[static_cast<std::size_t>(k)] <= cap_; }
  void add(PlcProblem p) { r_.problems.push_back(std::move(p)); }

 private:
  PlcCheckReport& r_;
  std::size_t cap_;
};

/// Loop of a polygon with consecutive repeats (cyclically) removed, on merged indices.
void clean_loop(std::span<const std::uint32_t> poly, const std::vector<std::uint32_t>& first,
                std::vector<std::uint32_t>& out) {
  out.clear();
  for (std::uint32_t v : poly) {
    const std::uint32_t m = first[v];
    if (out.empty() || out.back() != m) out.push_back(m);
  }
  while (out.size() > 1 && out.back() == out.front()) out.pop_back();
}

/// Exactly: do all the points lie on one line? (All 2D projections collinear.)
bool all_collinear(const Plc& plc, const std::vector<std::uint32_t>& loop) {
  const double* a = plc.point(loop[0]);
  const double* b = nullptr;
  for (std::uint32_t v : loop)
    if (!same_point(plc.point(v), a)) {
      b = plc.point(v);
      break;
    }
  if (b == nullptr) return true;
  for (std::uint32_t v : loop) {
    const double* c = plc.point(v);
    for (int k = 0; k < 3; ++k) {
      const double pa[2] = {a[(k + 1) % 3], a[(k + 2) % 3]};
      const double pb[2] = {b[(k + 1) % 3], b[(k + 2) % 3]};
      const double pc[2] = {c[(k + 1) % 3], c[(k + 2) % 3]};
      if (geom::orient2d(pa, pb, pc) != Sign::Zero) return false;
    }
  }
  return true;
}

/// Newell normal of a loop, computed relative to its first vertex (not normalised).
std::array<double, 3> newell(const Plc& plc, const std::vector<std::uint32_t>& loop) {
  std::array<double, 3> n{0, 0, 0};
  const double* o = plc.point(loop[0]);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double* p = plc.point(loop[i]);
    const double* q = plc.point(loop[(i + 1) % loop.size()]);
    const double p0 = p[0] - o[0], p1 = p[1] - o[1], p2 = p[2] - o[2];
    const double q0 = q[0] - o[0], q1 = q[1] - o[1], q2 = q[2] - o[2];
    n[0] += (p1 - q1) * (p2 + q2);
    n[1] += (p2 - q2) * (p0 + q0);
    n[2] += (p0 - q0) * (p1 + q1);
  }
  return n;
}

struct EdgeUse {
  std::uint64_t key;  ///< (min << 32) | max, merged vertex indices
  std::uint32_t facet;
  /// +1 when the facet's (only) loop runs from the smaller index to the larger, -1 for the
  /// other way, 0 when the facet has several loops (their orientations are not comparable).
  int dir;
  bool operator<(const EdgeUse& o) const {
    return key < o.key || (key == o.key && facet < o.facet);
  }
};

/// True when two of the facets using one edge (edges[i, j), single-loop facets only) leave it
/// into the same half-plane: coplanar and on the same side, so the wedge between them is empty
/// and they cannot both bound a region there. The facets of a triple line of a multi-region
/// input (and of two solids sharing an edge) each leave it in their own direction, so that
/// every wedge between two consecutive facets around it is one cell. A facet's side is
/// n x e (n: its loop's Newell normal, e: the edge as the loop runs along it), which points
/// into the facet; two sides count as one direction within a relative 1e-9. Facets of several
/// loops (holes) have no known side and are taken to be consistent.
bool folded_at_edge(const Plc& plc, const std::vector<EdgeUse>& edges, std::size_t i, std::size_t j,
                    const std::vector<std::array<double, 3>>& loop_normal) {
  const auto a = static_cast<std::uint32_t>(edges[i].key >> 32);
  const auto b = static_cast<std::uint32_t>(edges[i].key & 0xFFFFFFFFu);
  const double* pa = plc.point(a);
  const double* pb = plc.point(b);
  std::vector<std::array<double, 3>> sides;
  for (std::size_t k = i; k < j; ++k) {
    const std::array<double, 3>& n = loop_normal[edges[k].facet];
    if (edges[k].dir == 0 || (n[0] == 0 && n[1] == 0 && n[2] == 0)) continue;
    const double s = edges[k].dir;
    const double e[3] = {s * (pb[0] - pa[0]), s * (pb[1] - pa[1]), s * (pb[2] - pa[2])};
    sides.push_back(
        {n[1] * e[2] - n[2] * e[1], n[2] * e[0] - n[0] * e[2], n[0] * e[1] - n[1] * e[0]});
  }
  for (std::size_t x = 0; x < sides.size(); ++x) {
    for (std::size_t y = x + 1; y < sides.size(); ++y) {
      const auto& u = sides[x];
      const auto& v = sides[y];
      const double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
      const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                           u[0] * v[1] - u[1] * v[0]};
      const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
      const double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
      if (dot > 0 &&
          std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) <= 1e-9 * std::sqrt(uu * vv))
        return true;
    }
  }
  return false;
}

/// For each facet, the earlier facet it repeats (single polygon, same set of merged vertices),
/// or kNone.
std::vector<std::uint32_t> repeated_facets(const Plc& plc,
                                           const std::vector<std::uint32_t>& first) {
  const std::size_t nf = plc.num_facets();
  std::vector<std::uint32_t> offs{0}, verts, order;
  std::vector<std::uint32_t> dup(nf, kNone);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::size_t q = plc.facet_first_polygon(f);
    if (plc.facet_num_polygons(f) == 1 && plc.polygon(q).size() >= 3) {
      const std::size_t start = verts.size();
      for (std::uint32_t v : plc.polygon(q)) verts.push_back(first[v]);
      std::sort(verts.begin() + static_cast<std::ptrdiff_t>(start), verts.end());
      verts.erase(std::unique(verts.begin() + static_cast<std::ptrdiff_t>(start), verts.end()),
                  verts.end());
      order.push_back(f);
    }
    offs.push_back(static_cast<std::uint32_t>(verts.size()));
  }
  auto key = [&](std::uint32_t f) {
    return std::span<const std::uint32_t>(verts.data() + offs[f], verts.data() + offs[f + 1]);
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    auto ka = key(a), kb = key(b);
    if (std::lexicographical_compare(ka.begin(), ka.end(), kb.begin(), kb.end())) return true;
    if (std::lexicographical_compare(kb.begin(), kb.end(), ka.begin(), ka.end())) return false;
    return a < b;
  });
  for (std::size_t i = 1; i < order.size(); ++i) {
    auto ka = key(order[i - 1]), kb = key(order[i]);
    if (ka.size() >= 3 && std::equal(ka.begin(), ka.end(), kb.begin(), kb.end()))
      dup[order[i]] = dup[order[i - 1]] == kNone ? order[i - 1] : dup[order[i - 1]];
  }
  return dup;
}

}  // namespace

Plc remove_duplicate_facets(const Plc& plc, std::vector<std::uint32_t>* kept) {
  plc.validate_indices();
  const std::vector<std::uint32_t> dup = repeated_facets(plc, first_copies(plc));
  Plc out = plc;
  out.polygon_vertices.clear();
  out.polygon_offsets = {0};
  out.facet_polygon_offsets = {0};
  out.facet_holes.clear();
  out.facet_hole_offsets = {0};
  out.facet_markers.clear();
  if (kept) kept->clear();
  for (std::uint32_t f = 0; f < plc.num_facets(); ++f) {
    if (dup[f] != kNone) continue;
    out.begin_facet(plc.facet_markers[f]);
    for (std::size_t q = plc.facet_first_polygon(f);
         q < plc.facet_first_polygon(f) + plc.facet_num_polygons(f); ++q)
      out.add_polygon(plc.polygon(q));
    for (std::size_t h = 0; h < plc.facet_num_holes(f); ++h) {
      const double* p = plc.facet_hole(f, h);
      out.add_facet_hole(p[0], p[1], p[2]);
    }
    if (kept) kept->push_back(f);
  }
  return out;
}

MergedPlc merge_duplicate_vertices(const Plc& plc) {
  plc.validate_indices();
  for (double c : plc.points)
    if (!std::isfinite(c))
      throw Error(ErrorKind::InvalidInput, "invalid Plc: non-finite coordinate");
  MergedPlc m;
  const std::vector<std::uint32_t> first = first_copies(plc);
  const std::size_t n = plc.num_points();
  m.old_to_new.assign(n, kNone);
  Plc& out = m.plc;
  out = plc;
  out.points.clear();
  out.point_markers.clear();
  out.point_attributes.clear();
  const auto na = static_cast<std::size_t>(plc.num_point_attributes);
  for (std::size_t v = 0; v < n; ++v) {
    if (first[v] != v) continue;
    m.old_to_new[v] = static_cast<std::uint32_t>(out.num_points());
    out.add_point(plc.points[3 * v], plc.points[3 * v + 1], plc.points[3 * v + 2]);
    if (!plc.point_markers.empty()) out.point_markers.push_back(plc.point_markers[v]);
    out.point_attributes.insert(
        out.point_attributes.end(),
        plc.point_attributes.begin() + static_cast<std::ptrdiff_t>(v * na),
        plc.point_attributes.begin() + static_cast<std::ptrdiff_t>((v + 1) * na));
  }
  for (std::size_t v = 0; v < n; ++v) m.old_to_new[v] = m.old_to_new[first[v]];
  m.num_merged = n - out.num_points();
  for (std::uint32_t& v : out.polygon_vertices) v = m.old_to_new[v];
  for (std::uint32_t& v : out.segments) v = m.old_to_new[v];
  return m;
}

PlcCheckReport check_plc(const Plc& plc, const PlcCheckOptions& options) {
  PlcCheckReport report;
  Reporter rep(report, options.max_listed_per_kind);
  try {
    plc.validate_indices();
    for (std::size_t i = 0; i < plc.points.size(); ++i)
      if (!std::isfinite(plc.points[i]))
        throw Error(ErrorKind::InvalidInput,
                    "invalid Plc: point " + std::to_string(i / 3) + " has a non-finite coordinate");
  } catch (const Error& e) {
    rep.count(PlcProblemKind::InvalidInput);
    PlcProblem p;
    p.kind = PlcProblemKind::InvalidInput;
    p.message = e.what();
    rep.add(std::move(p));
    return report;
  }

  // Problems are gathered per kind, then listed in enum order.
  std::array<std::vector<PlcProblem>, kNumPlcProblemKinds> found;
  auto add = [&](PlcProblem p) {
    if (rep.count(p.kind)) found[static_cast<std::size_t>(p.kind)].push_back(std::move(p));
  };

  // --- duplicate vertices ---------------------------------------------------------------------
  const std::vector<std::uint32_t> first = first_copies(plc);
  for (std::uint32_t v = 0; v < first.size(); ++v) {
    if (first[v] == v) continue;
    PlcProblem p;
    p.kind = PlcProblemKind::DuplicateVertex;
    p.vertices = {first[v], v};
    p.message = "vertex " + std::to_string(v) + " duplicates vertex " + fmt_vertex(plc, first[v]);
    add(std::move(p));
  }

  // --- duplicate facets -------------------------------------------------------------------------
  const std::vector<std::uint32_t> repeats = repeated_facets(plc, first);
  for (std::uint32_t f = 0; f < repeats.size(); ++f) {
    if (repeats[f] == kNone) continue;
    PlcProblem p;
    p.kind = PlcProblemKind::DuplicateFacet;
    p.facets = {repeats[f], f};
    p.message = "facet " + std::to_string(f) + " repeats facet " + std::to_string(repeats[f]) +
                " (same vertices)";
    add(std::move(p));
  }

  // --- per facet: degeneracy, planarity, edges ------------------------------------------------
  const std::size_t nf = plc.num_facets();
  std::vector<std::uint8_t> facet_ok(nf, 1);
  // Newell normal of each single-loop facet (zero for the others): with the loop's direction
  // along an edge it gives the side of the edge the facet lies on (triple lines below).
  std::vector<std::array<double, 3>> loop_normal(nf, std::array<double, 3>{0, 0, 0});
  std::vector<EdgeUse> edges, local;
  edges.reserve(3 * nf);
  std::vector<std::uint32_t> loop, all, distinct;
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::size_t q0 = plc.facet_first_polygon(f), q1 = q0 + plc.facet_num_polygons(f);
    std::size_t good_loops = 0, loops = 0;
    for (std::size_t q = q0; q < q1; ++q) loops += plc.polygon(q).size() >= 3;
    const bool single_loop = loops == 1;
    local.clear();
    all.clear();
    std::array<double, 3> ref_normal{0, 0, 0};
    double ref_norm2 = -1;
    for (std::size_t q = q0; q < q1; ++q) {
      if (plc.polygon(q).size() < 3) continue;  // an isolated point or a segment in the facet
      clean_loop(plc.polygon(q), first, loop);
      distinct.assign(loop.begin(), loop.end());
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      const bool few = distinct.size() < 3;
      // Edges count for closure even on a zero-area polygon: its neighbours are attached to it,
      // and the defect to report is the degenerate polygon, not open edges around it. (A
      // polygon folded onto one edge, a b a, contributes that edge twice: it cancels.)
      for (std::size_t i = 0; i < loop.size(); ++i) {
        std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()];
        if (a == b) continue;
        int dir = a < b ? 1 : -1;
        if (a > b) std::swap(a, b);
        local.push_back({(std::uint64_t(a) << 32) | b, f, single_loop ? dir : 0});
      }
      if (few || all_collinear(plc, loop)) {
        PlcProblem p;
        p.kind = PlcProblemKind::DegenerateFacet;
        p.facets[0] = f;
        p.message =
            "facet " + std::to_string(f) + ", polygon " + std::to_string(q - q0) + ": " +
            (few ? "fewer than 3 distinct vertices" : "all vertices on one line (zero area)") +
            ", vertices";
        for (std::uint32_t v : plc.polygon(q)) {
          p.message += ' ';
          p.message += std::to_string(v);
        }
        add(std::move(p));
        facet_ok[f] = 0;
        continue;
      }
      ++good_loops;
      if (single_loop) loop_normal[f] = newell(plc, loop);
      all.insert(all.end(), loop.begin(), loop.end());
      if (loop.size() > 3 || q1 - q0 > 1) {
        std::array<double, 3> n = newell(plc, loop);
        const double n2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (n2 > ref_norm2) ref_norm2 = n2, ref_normal = n;
      }
    }
    // Edges used an even number of times inside one facet are interior to it.
    std::sort(local.begin(), local.end());
    for (std::size_t i = 0; i < local.size();) {
      std::size_t j = i;
      while (j < local.size() && local[j].key == local[i].key) ++j;
      if ((j - i) % 2 == 1) edges.push_back(local[i]);
      i = j;
    }
    if (good_loops == 0) {
      if (facet_ok[f]) {
        PlcProblem p;
        p.kind = PlcProblemKind::DegenerateFacet;
        p.facets[0] = f;
        p.message = "facet " + std::to_string(f) + " has no polygon of 3 or more vertices";
        add(std::move(p));
      }
      facet_ok[f] = 0;
      continue;
    }
    // Planarity: distance of every vertex from the plane through the centroid with the
    // reference loop's normal, relative to the facet's bounding-box diagonal.
    if (ref_norm2 > 0) {
      double c[3] = {0, 0, 0}, lo[3], hi[3];
      for (int k = 0; k < 3; ++k) lo[k] = hi[k] = plc.point(all[0])[k];
      for (std::uint32_t v : all)
        for (int k = 0; k < 3; ++k) {
          c[k] += plc.point(v)[k];
          lo[k] = std::min(lo[k], plc.point(v)[k]);
          hi[k] = std::max(hi[k], plc.point(v)[k]);
        }
      for (double& x : c) x /= static_cast<double>(all.size());
      const double len = std::sqrt(ref_norm2);
      const double diam = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
      double worst = 0;
      std::uint32_t worst_v = all[0];
      for (std::uint32_t v : all) {
        const double* p = plc.point(v);
        const double d = std::fabs((p[0] - c[0]) * ref_normal[0] + (p[1] - c[1]) * ref_normal[1] +
                                   (p[2] - c[2]) * ref_normal[2]) /
                         len;
        if (d > worst) worst = d, worst_v = v;
      }
      if (worst > options.planarity_tolerance * diam) {
        PlcProblem p;
        p.kind = PlcProblemKind::NonPlanarFacet;
        p.facets[0] = f;
        p.vertices[0] = worst_v;
        p.value = worst / diam;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.3g", p.value);
        p.message = "facet " + std::to_string(f) + " is not planar: vertex " +
                    fmt_vertex(plc, worst_v) + " is " + buf + " facet diameters from its plane";
        add(std::move(p));
        facet_ok[f] = 0;
      }
    }
  }

  // --- edges: open (1 facet) and non-manifold (> 2 facets) ------------------------------------
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const std::size_t uses = j - i;
    const auto a = static_cast<std::uint32_t>(edges[i].key >> 32);
    const auto b = static_cast<std::uint32_t>(edges[i].key & 0xFFFFFFFFu);
    if (uses == 1 && options.require_closed) {
      PlcProblem p;
      p.kind = PlcProblemKind::OpenEdge;
      p.facets[0] = edges[i].facet;
      p.vertices = {a, b};
      p.message = "open edge " + fmt_vertex(plc, a) + " - " + fmt_vertex(plc, b) +
                  " is used only by facet " + std::to_string(edges[i].facet);
      add(std::move(p));
    } else if (uses == 2 && edges[i].dir != 0 && edges[i].dir == edges[i + 1].dir) {
      PlcProblem p;
      p.kind = PlcProblemKind::InconsistentOrientation;
      p.facets = {edges[i].facet, edges[i + 1].facet};
      p.vertices = {a, b};
      p.message = "facets " + std::to_string(edges[i].facet) + " and " +
                  std::to_string(edges[i + 1].facet) + " both run along edge " + std::to_string(a) +
                  " - " + std::to_string(b) + " in the same direction: one of them is flipped";
      add(std::move(p));
    } else if (uses > 2 && !folded_at_edge(plc, edges, i, j, loop_normal)) {
      ++report.triple_lines;
    } else if (uses > 2) {
      PlcProblem p;
      p.kind = PlcProblemKind::NonManifoldEdge;
      p.facets[0] = edges[i].facet;
      p.vertices = {a, b};
      p.value = static_cast<double>(uses);
      p.message = "edge " + fmt_vertex(plc, a) + " - " + fmt_vertex(plc, b) + " is used by " +
                  std::to_string(uses) + " facets, two of them on the same side of it:";
      for (std::size_t k = i; k < j && k < i + 8; ++k) {
        p.message += ' ';
        p.message += std::to_string(edges[k].facet);
      }
      if (uses > 8) p.message += " ...";
      add(std::move(p));
    }
    i = j;
  }

  // --- non-manifold vertices: the (vertex, facet) incidences around a vertex, joined when two
  // facets share an edge at it, must form one fan ----------------------------------------------
  {
    // Per vertex (CSR), the edge uses ending there (indices into edges); the uses of one edge
    // are consecutive in each list (edges is sorted by edge).
    const std::size_t np = plc.num_points();
    std::vector<std::uint32_t> start(np + 1, 0);
    for (const EdgeUse& e : edges) {
      ++start[(e.key >> 32) + 1];
      ++start[(e.key & 0xFFFFFFFFu) + 1];
    }
    for (std::size_t v = 0; v < np; ++v) start[v + 1] += start[v];
    std::vector<std::uint32_t> ends(start[np]);
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < edges.size(); ++i) {
        ends[fill[edges[i].key >> 32]++] = static_cast<std::uint32_t>(i);
        ends[fill[edges[i].key & 0xFFFFFFFFu]++] = static_cast<std::uint32_t>(i);
      }
    }
    // Per vertex: its distinct facets (sorted), joined by a small union-find when they share
    // an edge there; the fans are the roots.
    std::vector<std::uint32_t> facets, parent, roots;
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (std::uint32_t v = 0; v < np; ++v) {
      const std::uint32_t b0 = start[v], b1 = start[v + 1];
      if (b0 == b1) continue;
      facets.clear();
      for (std::uint32_t k = b0; k < b1; ++k) facets.push_back(edges[ends[k]].facet);
      std::sort(facets.begin(), facets.end());
      facets.erase(std::unique(facets.begin(), facets.end()), facets.end());
      if (facets.size() == 1) continue;  // one fan
      parent.resize(facets.size());
      std::iota(parent.begin(), parent.end(), 0u);
      auto local_id = [&](std::uint32_t f) {
        return static_cast<std::uint32_t>(std::lower_bound(facets.begin(), facets.end(), f) -
                                          facets.begin());
      };
      for (std::uint32_t k = b0; k < b1;) {
        std::uint32_t j = k + 1;
        const std::uint32_t head = local_id(edges[ends[k]].facet);
        for (; j < b1 && edges[ends[j]].key == edges[ends[k]].key; ++j)
          parent[find(local_id(edges[ends[j]].facet))] = find(head);
        k = j;
      }
      roots.clear();
      for (std::uint32_t x = 0; x < facets.size(); ++x) roots.push_back(find(x));
      std::sort(roots.begin(), roots.end());
      const auto fans =
          static_cast<std::size_t>(std::unique(roots.begin(), roots.end()) - roots.begin());
      if (fans > 1) {
        PlcProblem p;
        p.kind = PlcProblemKind::NonManifoldVertex;
        p.vertices[0] = v;
        p.facets[0] = facets[0];
        p.value = static_cast<double>(fans);
        p.message = "vertex " + fmt_vertex(plc, v) + " joins " + std::to_string(fans) +
                    " separate fans of facets";
        add(std::move(p));
      }
    }
  }

  // --- facet intersections --------------------------------------------------------------------
  if (options.check_intersections) {
    std::vector<std::uint32_t> tris, group;
    tris.reserve(3 * nf);
    group.reserve(nf);
    for (std::uint32_t f = 0; f < nf; ++f) {
      if (!facet_ok[f] || repeats[f] != kNone) continue;
      const std::size_t q0 = plc.facet_first_polygon(f), nq = plc.facet_num_polygons(f);
      if (nq == 1 && plc.polygon(q0).size() == 3) {
        for (std::uint32_t v : plc.polygon(q0)) tris.push_back(first[v]);
        group.push_back(f);
        continue;
      }
      try {
        // Merged indices, so the triangulator sees coincident copies as one vertex.
        std::vector<std::uint32_t> verts;
        std::vector<std::uint32_t> offs;
        offs.push_back(0);
        for (std::size_t q = q0; q < q0 + nq; ++q) {
          for (std::uint32_t v : plc.polygon(q)) verts.push_back(first[v]);
          offs.push_back(static_cast<std::uint32_t>(verts.size()));
        }
        const std::size_t h0 = plc.facet_hole_offsets[f], h1 = plc.facet_hole_offsets[f + 1];
        surface::FacetTriangulation ft = surface::triangulate_facet(
            plc.points, verts, offs,
            std::span<const double>(plc.facet_holes.data() + 3 * h0, 3 * (h1 - h0)));
        for (std::size_t t = 0; t < ft.triangles.size(); t += 3) {
          tris.insert(tris.end(), ft.triangles.begin() + static_cast<std::ptrdiff_t>(t),
                      ft.triangles.begin() + static_cast<std::ptrdiff_t>(t + 3));
          group.push_back(f);
        }
      } catch (const std::exception& e) {
        PlcProblem p;
        p.kind = PlcProblemKind::InvalidFacet;
        p.facets[0] = f;
        p.message =
            "facet " + std::to_string(f) + " cannot be triangulated in its plane: " + e.what();
        add(std::move(p));
      }
    }
    report.num_triangles_tested = group.size();
    std::unordered_set<std::uint64_t> pairs;
    report.num_pairs_tested = plc_check_detail::find_intersecting_triangles(
        plc.points.data(), tris, group, [&](std::uint32_t i, std::uint32_t j) {
          std::uint32_t fa = group[i], fb = group[j];
          if (fa > fb) std::swap(fa, fb);
          if (!pairs.insert((std::uint64_t(fa) << 32) | fb).second) return;
          PlcProblem p;
          p.kind = PlcProblemKind::IntersectingFacets;
          p.facets = {fa, fb};
          p.message = "facets " + std::to_string(fa) + " and " + std::to_string(fb) +
                      " intersect (not only along shared edges or vertices)";
          add(std::move(p));
        });
  }

  for (auto& list : found)
    for (PlcProblem& p : list) report.problems.push_back(std::move(p));
  return report;
}

}  // namespace delmesh
