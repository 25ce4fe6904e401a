// The refiner's state built from a MeshResult: subsegment and surface-triangle indexes, the full
// tetrahedralization (handed over by mesh() or computed again), the facets' records, reserves.

#include <stdexcept>
#include <unordered_map>

#include "delmesh/delaunay/delaunay.hpp"
#include "refine/refiner.hpp"

namespace delmesh::refine_detail {

namespace {

struct TetKeyHash {
  std::size_t operator()(const std::array<VertexId, 4>& k) const {
    std::uint64_t h = 0x243F6A8885A308D3ull;
    for (VertexId v : k) h = (h ^ v) * 0x100000001B3ull + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

void Refiner::set_up() {
  if (opt_.radius_edge_bound != 0 && !(opt_.radius_edge_bound >= 1.1))
    throw std::invalid_argument("refine: radius_edge_bound must be 0 or at least 1.1 (got " +
                                std::to_string(opt_.radius_edge_bound) + ")");
  if (r_.face_marker.size() != 4 * m_.num_tet_slots())
    throw std::invalid_argument("refine: face_marker must have 4 entries per tet slot");
  if (m_.tet_region.empty()) m_.tet_region.assign(m_.num_tet_slots(), 0);
  st_.tets_before = m_.num_live_tets();
  initial_vertices_ = m_.num_vertices();
  init_sizes();
  build_maps();
  badness_needs_region_ = opt_.max_volume > 0 || !region_max_volume_.empty() || sized_;
  compute_floors();
  compute_input_angles();
  full_ = crossing_ && build_full_triangulation();
  if (!full_) crossing_ = false;  // lost faces are recovered only with the outside present
  st_.crossing = crossing_;
  build_surface();
  m_.vertex_tet.assign(m_.num_vertices(), kNone);
  for (TetId t = 0; t < m_.num_tet_slots(); ++t)
    if (!m_.is_deleted(t) && !m_.is_ghost(t))
      for (int i = 0; i < 4; ++i) m_.vertex_tet[m_.vertex(t, i)] = t;
  tet_bits_.assign(m_.num_tet_slots(), 0);
  tet_gen_.assign(m_.num_tet_slots(), 0);
  reserve_growth();
}

void Refiner::build_maps() {
  const std::size_t nt = sf_.size();
  sf_.build_index();
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      if (!is_surface(fid)) continue;
      const std::uint32_t facet = face_facet(fid);
      if (facet != kNone) sf_.marker[facet] = r_.face_marker[fid];
    }
  }
  // Feature edges implied by the surface: an edge of other than two surface triangles, or of
  // two triangles of different facets, is a polygon edge of the input and must stay an edge.
  // (MeshResult::segments lists the conforming surface's feature edges; this adds any it does
  // not list, so refinement never flips an input edge away.)
  {
    // Every (edge, facet) use by a surface triangle, sorted by edge: a run of other than two
    // uses, or of two facets, is a feature edge.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> uses;
    uses.reserve(3 * nt);
    for (std::uint32_t i = 0; i < nt; ++i) {
      const std::uint32_t* v = sf_.vertices(i);
      for (int k = 0; k < 3; ++k) uses.push_back({edge_key(v[k], v[(k + 1) % 3]), sf_.facet(i)});
    }
    std::sort(uses.begin(), uses.end());
    std::vector<std::uint64_t> listed;
    for (std::size_t i = 0; i + 1 < r_.segments.size(); i += 2)
      listed.push_back(edge_key(r_.segments[i], r_.segments[i + 1]));
    std::sort(listed.begin(), listed.end());
    std::vector<std::uint64_t> extra;  // increasing, as the runs are
    for (std::size_t i = 0; i < uses.size();) {
      std::size_t j = i + 1;
      while (j < uses.size() && uses[j].first == uses[i].first) ++j;
      const bool two_of_one_facet = j - i == 2 && uses[i].second == uses[i + 1].second;
      if (!two_of_one_facet && !std::binary_search(listed.begin(), listed.end(), uses[i].first))
        extra.push_back(uses[i].first);
      i = j;
    }
    for (std::uint64_t k : extra)
      r_.segments.insert(r_.segments.end(), {edge_key_lo(k), edge_key_hi(k)});
  }
  const std::size_t ns = r_.segments.size() / 2;
  segs_.dead.assign(ns, 0);
  segs_.missing.assign(ns, 0);
  segs_.ends.assign(m_.num_vertices(), {kNone, kNone});
  segs_.index.reserve(ns + ns / 2);
  for (std::uint32_t i = 0; i < ns; ++i) {
    const VertexId a = r_.segments[2 * i], b = r_.segments[2 * i + 1];
    if (segs_.index.try_emplace(edge_key(a, b), i).second) segs_.link_ends(a, b);
  }
  if (opt_.region_max_volume)
    for (const RegionSummary& g : r_.regions)
      if (g.max_volume > 0) region_max_volume_[g.id] = g.max_volume;
}

bool Refiner::take_full_triangulation(TetMesh& f) {
  const std::size_t slots = f.num_tet_slots();
  if (slots == 0 || !f.free_tets.empty() || f.tet_region.size() != slots ||
      f.tet_vertices.size() != 4 * slots || f.tet_adjacent.size() != 4 * slots ||
      f.coords != m_.coords)
    return false;
  const std::size_t n = m_.num_tet_slots();
  TetId next = 0;
  while (next < n && m_.is_deleted(next)) ++next;
  for (TetId t = 0; t < slots; ++t) {
    if (f.is_deleted(t)) return false;
    const std::int32_t region = f.tet_region[t];
    if (f.is_ghost(t)) {
      if (region != kOutsideRegion) return false;
      continue;
    }
    if (region == kOutsideRegion) continue;
    if (next >= n || region != m_.tet_region[next]) return false;
    for (int i = 0; i < 4; ++i)
      if (f.vertex(t, i) != m_.vertex(next, i)) return false;
    ++next;
    while (next < n && m_.is_deleted(next)) ++next;
  }
  if (next != n) return false;  // a domain tet is missing
  r_.mesh = std::move(f);
  f = TetMesh{};
  r_.face_marker.assign(4 * m_.num_tet_slots(), kNoFaceMarker);
  return true;
}

bool Refiner::build_full_triangulation() {
  if (handed_ != nullptr && handed_->num_tet_slots() != 0) {
    st_.handed_over = take_full_triangulation(*handed_);
    if (st_.handed_over) return true;
  }
  DelaunayResult dr;
  try {
    dr = delaunay(std::span<const double>(m_.coords));
  } catch (const std::exception&) {
    return false;
  }
  if (dr.stats.num_duplicates != 0) return false;
  TetMesh& f = dr.mesh;
  std::unordered_map<std::array<VertexId, 4>, std::int32_t, TetKeyHash> region_of;
  region_of.reserve(2 * m_.num_live_tets());
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    std::array<VertexId, 4> k{m_.vertex(t, 0), m_.vertex(t, 1), m_.vertex(t, 2), m_.vertex(t, 3)};
    std::sort(k.begin(), k.end());
    region_of.emplace(k, m_.tet_region[t]);
  }
  f.tet_region.assign(f.num_tet_slots(), kOutsideRegion);
  std::size_t matched = 0;
  for (TetId t = 0; t < f.num_tet_slots(); ++t) {
    if (f.is_deleted(t) || f.is_ghost(t)) continue;
    std::array<VertexId, 4> k{f.vertex(t, 0), f.vertex(t, 1), f.vertex(t, 2), f.vertex(t, 3)};
    std::sort(k.begin(), k.end());
    const auto it = region_of.find(k);
    if (it == region_of.end()) continue;
    f.tet_region[t] = it->second;
    ++matched;
  }
  if (matched != region_of.size()) return false;
  // The ghost tets closing the hull stay (tagged outside), so points on the hull, or beyond it
  // by rounding, are inserted like any other.
  f.compact();
  r_.mesh = std::move(dr.mesh);
  r_.face_marker.assign(4 * m_.num_tet_slots(), kNoFaceMarker);
  return true;
}

void Refiner::build_surface() {
  const std::size_t nt = sf_.size();
  sf_.sides.assign(nt, {kOutsideRegion, kOutsideRegion});
  sf_.build_edges();
  // Face markers of every tet face, and the regions on the sides of every surface triangle.
  // A face between two tets is looked up once, from the tet of the smaller slot. Most faces
  // are no surface triangle; a per-vertex mask of the (hashed) vertices sharing a surface
  // triangle with it tells most of them without the index (it never misses a triangle). On
  // the full tetrahedralization every marker is unset already, so such faces are not written.
  const std::size_t nv = m_.num_vertices();
  std::vector<std::uint64_t> tri_nb(nv, 0);
  auto bit = [](VertexId v) { return std::uint64_t{1} << ((v * 0x9E3779B97F4A7C15ull) >> 58); };
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = sf_.vertices(i);
    for (int k = 0; k < 3; ++k) tri_nb[v[k]] |= bit(v[(k + 1) % 3]) | bit(v[(k + 2) % 3]);
  }
  auto may_be_triangle = [&](FaceId fid) {
    const TetId t = fid >> 2;
    const auto& fv = kFaceVertex[fid & 3];
    const VertexId x = m_.vertex(t, fv[0]), y = m_.vertex(t, fv[1]), z = m_.vertex(t, fv[2]);
    if (x >= nv || y >= nv || z >= nv) return false;  // a ghost's face
    return (tri_nb[x] & bit(y)) && (tri_nb[x] & bit(z)) && (tri_nb[y] & bit(z));
  };
  const bool unmarked = full_;
  std::vector<std::uint8_t> found(nt, 0);
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = m_.adjacent(t, f);
      if (adj != kNone && (adj >> 2) < t) continue;
      const bool may = may_be_triangle(fid);
      if (!may && unmarked) continue;
      const std::uint32_t ti = may ? face_triangle(fid) : kNone;
      const int marker = ti == kNone ? kNoFaceMarker : sf_.marker[sf_.facet(ti)];
      r_.face_marker[fid] = marker;
      if (adj != kNone) r_.face_marker[adj] = marker;
      if (ti == kNone) continue;
      sf_.sides[ti][face_side(fid, ti)] = m_.tet_region[t];
      if (adj != kNone) sf_.sides[ti][face_side(adj, ti)] = m_.tet_region[adj >> 2];
      found[ti] = 1;
    }
  }
  for (std::uint32_t i = 0; i < nt; ++i)
    if (!found[i]) mark_missing(i);
  // Facets around each subsegment.
  segs_.facets.assign(r_.segments.size() / 2, {});
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = sf_.vertices(i);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t* it = segs_.index.find(edge_key(v[k], v[(k + 1) % 3]));
      if (!it) continue;
      auto& list = segs_.facets[*it];
      if (std::find(list.begin(), list.end(), sf_.facet(i)) == list.end())
        list.push_back(sf_.facet(i));
    }
  }
}

void Refiner::reserve_growth() {
  // Reserved memory that is never used is never touched either (it costs address space, not
  // pages), so the estimate errs on the large side: four times the start, but at most 8 Mi tet
  // slots (about 0.5 GiB) and 2 Mi vertices more, so that a large input does not reserve
  // gigabytes of address space (which `ulimit -v` or strict overcommit would refuse); beyond the
  // estimate the arrays double as usual.
  auto grown = [](std::size_t n, std::size_t most_extra) {
    return n + std::min(3 * n, most_extra);
  };
  const std::size_t slots = grown(m_.num_tet_slots(), std::size_t{8} << 20) + 4096;
  m_.tet_vertices.reserve(4 * slots);
  m_.tet_adjacent.reserve(4 * slots);
  m_.tet_flags.reserve(slots);
  m_.tet_region.reserve(slots);
  r_.face_marker.reserve(4 * slots);
  tet_bits_.reserve(slots);
  tet_gen_.reserve(slots);
  const std::size_t verts = grown(m_.num_vertices(), std::size_t{2} << 20) + 1024;
  m_.coords.reserve(3 * verts);
  m_.vertex_tet.reserve(verts);
  h_.reserve(verts);
  apex_.reserve(verts);
  size_.reserve(verts);
  input_angle_.reserve(verts);
  segs_.ends.reserve(verts);
  std::vector<QueueItem> queue;
  queue.reserve(slots / 2);
  tets_ = std::priority_queue<QueueItem>(std::less<QueueItem>(), std::move(queue));
}

}  // namespace delmesh::refine_detail
