// check_mesh_conformity (check_mesh.hpp): a MeshResult against its Plc, sharing no code with
// the pipeline — its own face hashing, the input facets triangulated again, the enclosed
// volumes from the input polygons by the divergence theorem.

#include "delmesh/volume/check_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/surface/facet_triangulation.hpp"
#include "mesh/keys.hpp"

namespace delmesh {
namespace {

using Key = TriKey;

struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (h >> 29) ^ (k[1] * 0xBF58476D1CE4E5B9ull);
    h ^= (h >> 31) ^ (k[2] * 0x94D049BB133111EBull);
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
};

struct Errors {
  CheckResult& r;
  void add(const std::string& s) {
    if (r.errors.size() < kMaxCheckErrors) {
      r.errors.push_back(s);
    } else {
      r.truncated = true;
    }
  }
};

std::string tri_text(const std::uint32_t* t) {
  // Appended piece by piece (GCC 12 false -Wrestrict on `"(" + std::string`).
  std::string s = "(";
  s += std::to_string(t[0]);
  s += ", ";
  s += std::to_string(t[1]);
  s += ", ";
  s += std::to_string(t[2]);
  s += ")";
  return s;
}

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// Up to two tet sides of a face.
struct FaceSides {
  FaceId h[2] = {kNone, kNone};
  int n = 0;
};

double det3(const double* a, const double* b, const double* c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

}  // namespace

CheckResult check_mesh_conformity(const MeshResult& result, const Plc& plc,
                                  const ConformityCheckOptions& options) {
  const TetMesh& m = result.mesh;
  CheckResult out = check(m, options.check_delaunay ? CheckLevel::Delaunay : CheckLevel::Geometry);
  Errors err{out};
  const std::size_t slots = m.num_tet_slots();
  const std::size_t nv = m.num_vertices();
  if (!out.ok()) {
    for (const auto& e : out.errors)
      if (e.rfind("inverted tet:", 0) != 0 && e.rfind("not Delaunay:", 0) != 0) return out;
  }
  if (!m.free_tets.empty()) err.add("size: the mesh has free tet slots (not compacted)");
  if (result.face_marker.size() != 4 * slots) {
    err.add("size: face_marker has " + std::to_string(result.face_marker.size()) + " entries for " +
            std::to_string(slots) + " tet slots");
    return out;
  }
  if (m.tet_region.size() != slots) {
    err.add("size: tet_region has " + std::to_string(m.tet_region.size()) + " entries for " +
            std::to_string(slots) + " tet slots");
    return out;
  }
  const std::size_t ns = result.surface_triangles.size() / 3;
  if (result.surface_triangles.size() % 3 != 0 || result.surface_facet.size() != ns) {
    err.add("size: surface_triangles / surface_facet sizes do not match");
    return out;
  }
  for (std::size_t i = 0; i < ns; ++i) {
    const std::uint32_t* t = &result.surface_triangles[3 * i];
    if (t[0] >= nv || t[1] >= nv || t[2] >= nv || result.surface_facet[i] >= plc.num_facets()) {
      err.add("size: surface triangle " + std::to_string(i) + " " + tri_text(t) +
              " has a vertex or facet out of range");
      return out;
    }
  }

  // Faces of the mesh.
  std::unordered_map<Key, FaceSides, KeyHash> faces;
  faces.reserve(2 * slots + 16);
  for (TetId t = 0; t < slots; ++t) {
    if (m.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const auto& fv = kFaceVertex[f];
      FaceSides& s =
          faces[sorted_triple(m.vertex(t, fv[0]), m.vertex(t, fv[1]), m.vertex(t, fv[2]))];
      if (s.n < 2) s.h[s.n] = 4 * t + static_cast<FaceId>(f);
      ++s.n;
    }
  }
  std::unordered_map<Key, std::uint32_t, KeyHash> surface;
  surface.reserve(2 * ns + 16);
  for (std::size_t i = 0; i < ns; ++i) {
    const std::uint32_t* t = &result.surface_triangles[3 * i];
    auto [it, fresh] =
        surface.emplace(sorted_triple(t[0], t[1], t[2]), static_cast<std::uint32_t>(i));
    if (!fresh)
      err.add("surface face: triangle " + std::to_string(i) + " " + tri_text(t) +
              " repeats triangle " + std::to_string(it->second));
  }

  // "surface face:" every surface triangle is a face, with its facet's marker on every side.
  for (std::size_t i = 0; i < ns; ++i) {
    const std::uint32_t* t = &result.surface_triangles[3 * i];
    const std::uint32_t facet = result.surface_facet[i];
    auto it = faces.find(sorted_triple(t[0], t[1], t[2]));
    if (it == faces.end()) {
      err.add("surface face: triangle " + std::to_string(i) + " " + tri_text(t) + " of facet " +
              std::to_string(facet) + " is not a face of the mesh");
      continue;
    }
    const int marker = plc.facet_markers[facet];
    for (int k = 0; k < std::min(it->second.n, 2); ++k)
      if (result.face_marker[it->second.h[k]] != marker)
        err.add("surface face: face " + std::to_string(it->second.h[k]) + " on triangle " +
                std::to_string(i) + " of facet " + std::to_string(facet) + " has marker " +
                std::to_string(result.face_marker[it->second.h[k]]) + ", facet marker " +
                std::to_string(marker));
  }
  // Markers only on surface triangles; "interface:" open faces and region changes only there.
  for (TetId t = 0; t < slots; ++t) {
    for (int f = 0; f < 4; ++f) {
      const FaceId h = 4 * t + static_cast<FaceId>(f);
      const auto& fv = kFaceVertex[f];
      const Key k = sorted_triple(m.vertex(t, fv[0]), m.vertex(t, fv[1]), m.vertex(t, fv[2]));
      const bool on_surface = surface.count(k) != 0;
      if (on_surface) continue;
      if (result.face_marker[h] != kNoFaceMarker)
        err.add("surface face: face " + std::to_string(h) + " " + tri_text(k.data()) +
                " carries marker " + std::to_string(result.face_marker[h]) +
                " but is no surface triangle");
      const FaceId n = m.adjacent(t, f);
      if (n == kNone) {
        err.add("interface: face " + std::to_string(h) + " " + tri_text(k.data()) +
                " has no neighbour but is no surface triangle");
      } else if (m.tet_region[t] != m.tet_region[n >> 2]) {
        err.add("interface: tets " + std::to_string(t) + " (region " +
                std::to_string(m.tet_region[t]) + ") and " + std::to_string(n >> 2) + " (region " +
                std::to_string(m.tet_region[n >> 2]) +
                ") meet across a face that is no surface triangle");
      }
    }
  }

  // Regions on the two sides of a surface triangle, read off the mesh: the tet whose face
  // reads (a,b,c) in its outward order lies behind the triangle's normal. kNone: no tet.
  constexpr std::int64_t kNoRegion = INT64_MIN;
  auto sides_of = [&](std::size_t i) {
    const std::uint32_t* t = &result.surface_triangles[3 * i];
    std::array<std::int64_t, 2> r{kNoRegion, kNoRegion};
    auto it = faces.find(sorted_triple(t[0], t[1], t[2]));
    if (it == faces.end()) return r;
    for (int k = 0; k < std::min(it->second.n, 2); ++k) {
      const FaceId h = it->second.h[k];
      const TetId tt = h >> 2;
      const auto& fv = kFaceVertex[h & 3];
      int p = 0;
      while (p < 3 && m.vertex(tt, fv[p]) != t[0]) ++p;
      const bool same = p < 3 && m.vertex(tt, fv[(p + 1) % 3]) == t[1];
      r[same ? 0 : 1] = m.tet_region[tt];
    }
    return r;
  };

  // Points with equal coordinates count as one (the pipeline merges them).
  const std::size_t np = plc.num_points();
  std::vector<std::uint32_t> canon(np);
  {
    std::vector<std::uint32_t> order(np);
    for (std::uint32_t i = 0; i < np; ++i) order[i] = i;
    auto less = [&](std::uint32_t x, std::uint32_t y) {
      const double* p = plc.point(x);
      const double* q = plc.point(y);
      if (p[0] != q[0]) return p[0] < q[0];
      if (p[1] != q[1]) return p[1] < q[1];
      if (p[2] != q[2]) return p[2] < q[2];
      return x < y;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t i = 0; i < np; ++i) {
      const bool same = i > 0 && plc.point(order[i])[0] == plc.point(order[i - 1])[0] &&
                        plc.point(order[i])[1] == plc.point(order[i - 1])[1] &&
                        plc.point(order[i])[2] == plc.point(order[i - 1])[2];
      canon[order[i]] = same ? canon[order[i - 1]] : order[i];
    }
  }
  const std::size_t nf = plc.num_facets();

  // Facets repeating an earlier one (one polygon, no holes, the same points): one copy is kept.
  std::vector<std::uint32_t> repeat_of(nf, kNone);
  {
    std::map<std::vector<std::uint32_t>, std::uint32_t> seen;
    for (std::uint32_t f = 0; f < nf; ++f) {
      if (plc.facet_polygon_offsets[f + 1] - plc.facet_polygon_offsets[f] != 1) continue;
      if (plc.facet_hole_offsets[f + 1] != plc.facet_hole_offsets[f]) continue;
      std::vector<std::uint32_t> key;
      for (const std::uint32_t v : plc.polygon(plc.facet_polygon_offsets[f]))
        key.push_back(canon[v]);
      std::sort(key.begin(), key.end());
      key.erase(std::unique(key.begin(), key.end()), key.end());
      auto [it, fresh] = seen.emplace(std::move(key), f);
      if (!fresh) repeat_of[f] = it->second;
    }
  }

  std::vector<std::vector<std::uint32_t>> facet_tris(nf);
  for (std::size_t i = 0; i < ns; ++i)
    facet_tris[result.surface_facet[i]].push_back(static_cast<std::uint32_t>(i));

  // Every facet triangulated on its own, with its plane.
  struct FacetGeom {
    surface::FacetTriangulation ft;
    bool ok = false;
    double nu[3] = {0, 0, 0}, cen[3] = {0, 0, 0};
    double dev = 0, diam = 0, area = 0;
  };
  std::vector<FacetGeom> geo(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (repeat_of[f] != kNone) {
      if (!facet_tris[f].empty())
        err.add("facet coverage: facet " + std::to_string(f) + " repeats facet " +
                std::to_string(repeat_of[f]) + " but has surface triangles of its own");
      continue;
    }
    FacetGeom& g = geo[f];
    const std::uint32_t p0 = plc.facet_polygon_offsets[f], p1 = plc.facet_polygon_offsets[f + 1];
    const std::uint32_t h0 = plc.facet_hole_offsets[f], h1 = plc.facet_hole_offsets[f + 1];
    try {
      g.ft = surface::triangulate_facet(
          plc.points, plc.polygon_vertices,
          std::span<const std::uint32_t>(plc.polygon_offsets.data() + p0, p1 - p0 + 1),
          std::span<const double>(plc.facet_holes.data() + 3 * std::size_t(h0),
                                  3 * std::size_t(h1 - h0)));
    } catch (const surface::FacetError& e) {
      if (!facet_tris[f].empty())
        err.add("facet coverage: facet " + std::to_string(f) +
                " cannot be triangulated: " + e.what());
      continue;
    }
    if (g.ft.triangles.empty()) continue;
    g.ok = true;
    const double nlen =
        std::sqrt(g.ft.normal[0] * g.ft.normal[0] + g.ft.normal[1] * g.ft.normal[1] +
                  g.ft.normal[2] * g.ft.normal[2]);
    for (int k = 0; k < 3; ++k) g.nu[k] = g.ft.normal[k] / nlen;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const std::uint32_t v : g.ft.triangles)
      for (int k = 0; k < 3; ++k) {
        const double x = plc.point(v)[k];
        lo[k] = std::min(lo[k], x);
        hi[k] = std::max(hi[k], x);
        g.cen[k] += x / double(g.ft.triangles.size());
      }
    g.diam = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    for (std::size_t j = 0; j < g.ft.triangles.size(); j += 3)
      g.area += geom::triangle_area(plc.point(g.ft.triangles[j]), plc.point(g.ft.triangles[j + 1]),
                                    plc.point(g.ft.triangles[j + 2]));
  }
  auto plane_dist = [&](const FacetGeom& g, const double* p) {
    return std::fabs((p[0] - g.cen[0]) * g.nu[0] + (p[1] - g.cen[1]) * g.nu[1] +
                     (p[2] - g.cen[2]) * g.nu[2]);
  };
  for (std::uint32_t f = 0; f < nf; ++f)
    if (geo[f].ok)
      for (const std::uint32_t v : geo[f].ft.triangles)
        geo[f].dev = std::max(geo[f].dev, plane_dist(geo[f], plc.point(v)));

  // Patches: facets joined across a loop edge that exactly two facets use, when they are
  // exactly coplanar and carry the same marker. The surface may triangulate such facets
  // together (its triangles then straddle them), so coverage is checked per patch.
  std::vector<std::uint32_t> parent(nf);
  for (std::uint32_t f = 0; f < nf; ++f) parent[f] = f;
  auto root = [&](std::uint32_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  {
    std::vector<std::array<std::uint32_t, 3>> edges;
    for (std::uint32_t f = 0; f < nf; ++f) {
      if (!geo[f].ok) continue;
      for (std::uint32_t q = plc.facet_polygon_offsets[f]; q < plc.facet_polygon_offsets[f + 1];
           ++q) {
        const auto loop = plc.polygon(q);
        if (loop.size() < 3) continue;
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const std::uint32_t a = canon[loop[i]], b = canon[loop[(i + 1) % loop.size()]];
          if (a != b) edges.push_back({std::min(a, b), std::max(a, b), f});
        }
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    auto coplanar = [&](std::uint32_t f, std::uint32_t g) {
      const auto& t = geo[f].ft.triangles;
      for (const std::uint32_t v : geo[g].ft.triangles)
        if (geom::orient3d(plc.point(t[0]), plc.point(t[1]), plc.point(t[2]), plc.point(v)) !=
            Sign::Zero)
          return false;
      return true;
    };
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
      if (j - i == 2) {
        const std::uint32_t f = edges[i][2], g = edges[i + 1][2];
        if (plc.facet_markers[f] == plc.facet_markers[g] && root(f) != root(g) && coplanar(f, g))
          parent[root(f)] = root(g);
      }
      i = j;
    }
  }
  std::vector<std::vector<std::uint32_t>> patches(nf);
  for (std::uint32_t f = 0; f < nf; ++f)
    if (geo[f].ok) patches[root(f)].push_back(f);

  double origin[3] = {0, 0, 0};
  if (np > 0) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = plc.points[k];
    for (std::size_t p = 0; p < np; ++p)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], plc.points[3 * p + k]);
        hi[k] = std::max(hi[k], plc.points[3 * p + k]);
      }
    for (int k = 0; k < 3; ++k) origin[k] = 0.5 * (lo[k] + hi[k]);
  }
  std::map<std::int64_t, double> facet_volume, facet_abs;
  double total_enclosed = 0, total_abs = 0;
  constexpr double kEps = 2.220446049250313e-16;
  auto dot3 = [](const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };

  for (const auto& patch : patches) {
    if (patch.empty()) continue;
    std::vector<std::uint32_t> stris;
    for (const std::uint32_t f : patch)
      stris.insert(stris.end(), facet_tris[f].begin(), facet_tris[f].end());
    // A patch bounding no region has no surface triangles; a boundary facet lost by mistake
    // shows as a region volume mismatch below.
    if (stris.empty()) continue;
    const FacetGeom& g0 = geo[patch[0]];
    double area = 0, tol = 0;
    for (const std::uint32_t f : patch) {
      area += geo[f].area;
      tol = std::max(tol, 2 * geo[f].dev + 1e-9 * geo[f].diam);
    }
    int ax = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(g0.nu[k]) > std::fabs(g0.nu[ax])) ax = k;
    const int u = (ax + 1) % 3, w = (ax + 2) % 3;
    // The patch's input triangles: (facet, first index into its triangles).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> itris;
    for (const std::uint32_t f : patch)
      for (std::uint32_t j = 0; j < geo[f].ft.triangles.size(); j += 3) itris.emplace_back(f, j);
    std::vector<std::array<std::int64_t, 2>> tri_sides(itris.size(), {kNoRegion, kNoRegion});
    std::vector<std::uint8_t> tri_has(itris.size(), 0);
    std::array<std::int64_t, 2> first_sides{kNoRegion, kNoRegion};
    const double* first_normal = nullptr;
    double sarea = 0;
    for (const std::uint32_t i : stris) {
      const std::uint32_t* t = &result.surface_triangles[3 * i];
      const FacetGeom& gf = geo[result.surface_facet[i]];
      const double* a = m.point(t[0]);
      const double* b = m.point(t[1]);
      const double* c = m.point(t[2]);
      sarea += geom::triangle_area(a, b, c);
      for (const double* p : {a, b, c})
        if (plane_dist(g0, p) > tol) {
          err.add("facet coverage: vertex of surface triangle " + std::to_string(i) + " " +
                  tri_text(t) + " lies " + num(plane_dist(g0, p)) + " off the plane of facet " +
                  std::to_string(result.surface_facet[i]));
          break;
        }
      const auto av = geom::triangle_area_vector(a, b, c);
      if (dot3(av.data(), gf.nu) <= 0)
        err.add("facet coverage: surface triangle " + std::to_string(i) + " " + tri_text(t) +
                " is not oriented like facet " + std::to_string(result.surface_facet[i]));
      const double q[2] = {(a[u] + b[u] + c[u]) / 3, (a[w] + b[w] + c[w]) / 3};
      std::size_t hit = itris.size();
      for (std::size_t j = 0; j < itris.size() && hit == itris.size(); ++j) {
        const auto& ft = geo[itris[j].first].ft.triangles;
        const double* x = plc.point(ft[itris[j].second]);
        const double* y = plc.point(ft[itris[j].second + 1]);
        const double* z = plc.point(ft[itris[j].second + 2]);
        if (q[0] < std::min({x[u], y[u], z[u]}) || q[0] > std::max({x[u], y[u], z[u]}) ||
            q[1] < std::min({x[w], y[w], z[w]}) || q[1] > std::max({x[w], y[w], z[w]}))
          continue;
        const double x2[2] = {x[u], x[w]}, y2[2] = {y[u], y[w]}, z2[2] = {z[u], z[w]};
        const Sign s = geom::orient2d(x2, y2, z2);
        if (s == Sign::Zero) continue;
        const Sign bad = s == Sign::Positive ? Sign::Negative : Sign::Positive;
        if (geom::orient2d(x2, y2, q) == bad || geom::orient2d(y2, z2, q) == bad ||
            geom::orient2d(z2, x2, q) == bad)
          continue;
        hit = j;
      }
      auto sides = sides_of(i);
      if (!first_normal) {
        first_sides = sides;
        first_normal = gf.nu;
      }
      if (hit == itris.size()) {
        err.add("facet coverage: surface triangle " + std::to_string(i) + " " + tri_text(t) +
                " of facet " + std::to_string(result.surface_facet[i]) +
                " has its centroid outside its facets");
        continue;
      }
      // Sides relative to the orientation of the input triangle hit.
      if (dot3(gf.nu, geo[itris[hit].first].nu) < 0) std::swap(sides[0], sides[1]);
      if (!tri_has[hit]) {
        tri_has[hit] = 1;
        tri_sides[hit] = sides;
      } else if (tri_sides[hit] != sides) {
        err.add("region volume: surface triangles of facet " + std::to_string(itris[hit].first) +
                " inside one input triangle have different regions on their sides");
      }
    }
    if (std::fabs(sarea - area) > 1e-9 * area)
      err.add("facet coverage: facets " + std::to_string(patch[0]) +
              (patch.size() > 1 ? " (and " + std::to_string(patch.size() - 1) + " coplanar)" : "") +
              " have area " + num(area) + ", their surface triangles " + num(sarea));

    // Divergence theorem: each input triangle (a,b,c) adds det(a-o, b-o, c-o)/6 to the region
    // behind it (its normal points out of that region) and subtracts it from the one in front.
    for (std::size_t j = 0; j < itris.size(); ++j) {
      const FacetGeom& gf = geo[itris[j].first];
      double a[3], b[3], c[3];
      for (int k = 0; k < 3; ++k) {
        a[k] = plc.point(gf.ft.triangles[itris[j].second])[k] - origin[k];
        b[k] = plc.point(gf.ft.triangles[itris[j].second + 1])[k] - origin[k];
        c[k] = plc.point(gf.ft.triangles[itris[j].second + 2])[k] - origin[k];
      }
      const double v = det3(a, b, c) / 6;
      auto s = tri_has[j] ? tri_sides[j] : first_sides;
      if (!tri_has[j] && dot3(first_normal, gf.nu) < 0) std::swap(s[0], s[1]);
      if (s[0] != kNoRegion) {
        facet_volume[s[0]] += v;
        facet_abs[s[0]] += std::fabs(v);
      }
      if (s[1] != kNoRegion) {
        facet_volume[s[1]] -= v;
        facet_abs[s[1]] += std::fabs(v);
      }
      if ((s[0] == kNoRegion) != (s[1] == kNoRegion)) {
        total_enclosed += s[0] != kNoRegion ? v : -v;
        total_abs += std::fabs(v);
      }
    }
  }
  // "region volume:" tet volumes per region against the enclosed volumes.
  std::map<std::int64_t, double> mesh_volume;
  std::map<std::int64_t, std::size_t> mesh_tets;
  double total_mesh = 0;
  for (TetId t = 0; t < slots; ++t) {
    const double v = geom::tet_signed_volume(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                             m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
    mesh_volume[m.tet_region[t]] += v;
    ++mesh_tets[m.tet_region[t]];
    total_mesh += v;
  }
  auto close = [&](double x, double y, double abs_sum) {
    return std::fabs(x - y) <=
           options.volume_tolerance * std::max(std::fabs(x), std::fabs(y)) + 64 * kEps * abs_sum;
  };
  for (const auto& [id, v] : mesh_volume) {
    const double fv = facet_volume.count(id) ? facet_volume[id] : 0.0;
    if (!close(v, fv, facet_abs[id]))
      err.add("region volume: region " + std::to_string(id) + " has tet volume " + num(v) +
              ", its facets enclose " + num(fv));
  }
  for (const auto& [id, v] : facet_volume)
    if (!mesh_volume.count(id) && !close(0, v, facet_abs[id]))
      err.add("region volume: region " + std::to_string(id) + " has no tets, its facets enclose " +
              num(v));
  if (!close(total_mesh, total_enclosed, total_abs))
    err.add("region volume: the tets hold " + num(total_mesh) + ", the boundary encloses " +
            num(total_enclosed));
  // The summary agrees with the mesh.
  std::size_t listed = 0;
  for (const RegionSummary& r : result.regions) {
    listed += r.tets;
    if (mesh_tets[r.id] != r.tets || !close(r.volume, mesh_volume[r.id], 0))
      err.add("region volume: the summary of region " + std::to_string(r.id) + " (" +
              std::to_string(r.tets) + " tets, volume " + num(r.volume) +
              ") disagrees with the mesh");
  }
  if (listed != slots)
    err.add("region volume: the region summaries list " + std::to_string(listed) + " tets of " +
            std::to_string(slots));
  return out;
}

}  // namespace delmesh
