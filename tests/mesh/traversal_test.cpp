/// Tests of the traversal helpers (traversal.hpp) on hand-built meshes: a ring of tets around
/// one edge, with and without a gap, and stale vertex hints.

#include "delmesh/mesh/traversal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/check.hpp"

namespace delmesh {
namespace {

/// n tets (a, b, p_i, p_{i+1}) around the edge a = (0,0,1), b = (0,0,-1); p_i on the unit
/// circle of z = 0. Vertex 0 is a, 1 is b, 2 + i is p_i. Faces with the same vertices are
/// linked; `gap` leaves out the tet of p_{n-1}, p_0 (the ring is open there).
TetMesh ring_mesh(int n, bool gap = false) {
  TetMesh m;
  const double a[3] = {0, 0, 1}, b[3] = {0, 0, -1};
  m.add_vertex(a);
  m.add_vertex(b);
  for (int i = 0; i < n; ++i) {
    const double angle = 2 * M_PI * i / n;
    const double p[3] = {std::cos(angle), std::sin(angle), 0};
    m.add_vertex(p);
  }
  for (int i = 0; i < n - (gap ? 1 : 0); ++i) {
    VertexId v[4] = {0, 1, VertexId(2 + i), VertexId(2 + (i + 1) % n)};
    if (geom::orient3d(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) !=
        Sign::Positive)
      std::swap(v[2], v[3]);
    m.new_tet(v[0], v[1], v[2], v[3]);
  }
  std::map<std::array<VertexId, 3>, FaceId> open;
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<VertexId, 3> k;
      for (int j = 0; j < 3; ++j) k[j] = m.vertex(t, kFaceVertex[f][j]);
      std::sort(k.begin(), k.end());
      const auto [it, fresh] = open.emplace(k, 4 * t + FaceId(f));
      if (!fresh) m.link(t, f, it->second >> 2, static_cast<int>(it->second & 3));
    }
  m.vertex_tet.assign(m.num_vertices(), kNone);
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    for (int i = 0; i < 4; ++i) m.vertex_tet[m.vertex(t, i)] = t;
  return m;
}

TEST(Traversal, LocalIndex) {
  const TetMesh m = ring_mesh(5);
  ASSERT_TRUE(check(m, CheckLevel::Geometry).ok());
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(local_index(m, t, m.vertex(t, i)), i);
    for (VertexId v = 0; v < m.num_vertices(); ++v) {
      const bool holds = std::find(&m.tet_vertices[4 * t], &m.tet_vertices[4 * t] + 4, v) !=
                         &m.tet_vertices[4 * t] + 4;
      if (!holds) {
        EXPECT_EQ(local_index(m, t, v), -1);
      }
    }
  }
}

TEST(Traversal, VertexStarHoldsExactlyTheIncidentTets) {
  const TetMesh m = ring_mesh(6);
  ASSERT_TRUE(check(m, CheckLevel::Geometry).ok());
  for (VertexId v = 0; v < m.num_vertices(); ++v) {
    std::vector<TetId> star = vertex_star(m, v);
    EXPECT_EQ(star.front(), m.vertex_tet[v]);  // the hint's tet first
    std::sort(star.begin(), star.end());
    std::vector<TetId> expect;
    for (TetId t = 0; t < m.num_tet_slots(); ++t)
      if (local_index(m, t, v) >= 0) expect.push_back(t);
    EXPECT_EQ(star, expect) << "vertex " << v;
  }
  EXPECT_EQ(vertex_star(m, 0).size(), 6u);
  EXPECT_EQ(vertex_star(m, 2).size(), 2u);
}

TEST(Traversal, VertexStarOfABadHintIsEmpty) {
  TetMesh m = ring_mesh(4);
  std::vector<TetId> star{7, 8};
  m.vertex_tet[2] = kNone;
  vertex_star(m, 2, star);
  EXPECT_TRUE(star.empty());
  // A hint at a live tet that does not hold the vertex (p_0 is in tets 0 and 3 only).
  m.vertex_tet[2] = 1;
  EXPECT_TRUE(vertex_star(m, 2).empty());
  m.vertex_tet[2] = 0;
  m.delete_tet(0);
  EXPECT_TRUE(vertex_star(m, 2).empty());
  EXPECT_TRUE(vertex_star(m, 99).empty());  // no such vertex
}

TEST(Traversal, FindEdgeTet) {
  const TetMesh m = ring_mesh(5);
  TetId t = kNone;
  int ia = -1, ib = -1;
  ASSERT_TRUE(find_edge_tet(m, 0, 1, t, ia, ib));
  EXPECT_EQ(m.vertex(t, ia), 0u);
  EXPECT_EQ(m.vertex(t, ib), 1u);
  ASSERT_TRUE(find_edge_tet(m, 3, 2, t, ia, ib));
  EXPECT_EQ(m.vertex(t, ia), 3u);
  EXPECT_EQ(m.vertex(t, ib), 2u);
  EXPECT_FALSE(find_edge_tet(m, 2, 4, t, ia, ib));  // p_0 p_2 is no edge
  EXPECT_FALSE(find_edge_tet(m, 2, 2, t, ia, ib));
  EXPECT_FALSE(find_edge_tet(m, 2, 50, t, ia, ib));
}

TEST(Traversal, EdgeRingIsOrientedAndClosed) {
  for (int n = 3; n <= 8; ++n) {
    const TetMesh m = ring_mesh(n);
    ASSERT_TRUE(check(m, CheckLevel::Geometry).ok());
    std::vector<TetId> tets;
    std::vector<VertexId> ring;
    const TetId t = 1;
    const int ia = local_index(m, t, 0), ib = local_index(m, t, 1);
    ASSERT_TRUE(edge_ring(m, t, ia, ib, 16, tets, ring, [](TetId, int) { return true; }));
    ASSERT_EQ(tets.size(), std::size_t(n));
    ASSERT_EQ(ring.size(), std::size_t(n));
    EXPECT_EQ(tets.front(), t);
    for (int i = 0; i < n; ++i) {
      const VertexId r0 = ring[i], r1 = ring[(i + 1) % n];
      EXPECT_EQ(geom::orient3d(m.point(0), m.point(1), m.point(r0), m.point(r1)), Sign::Positive);
      for (VertexId v : {VertexId(0), VertexId(1), r0, r1})
        EXPECT_GE(local_index(m, tets[i], v), 0);
    }
    // The same ring with the edge reversed runs the other way.
    std::vector<TetId> back_tets;
    std::vector<VertexId> back_ring;
    ASSERT_TRUE(edge_ring(m, t, ib, ia, 16, back_tets, back_ring, [](TetId, int) { return true; }));
    EXPECT_EQ(back_tets.size(), std::size_t(n));
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(geom::orient3d(m.point(1), m.point(0), m.point(back_ring[i]),
                               m.point(back_ring[(i + 1) % n])),
                Sign::Positive);
    // Too many tets, or a face the caller does not let the walk cross.
    EXPECT_FALSE(
        edge_ring(m, t, ia, ib, std::size_t(n - 1), tets, ring, [](TetId, int) { return true; }));
    const TetId stop = TetId((t + 1) % n);
    EXPECT_FALSE(edge_ring(m, t, ia, ib, 16, tets, ring,
                           [&](TetId cur, int f) { return (m.adjacent(cur, f) >> 2) != stop; }));
  }
}

TEST(Traversal, EdgeRingWithAGapFails) {
  const TetMesh m = ring_mesh(6, /*gap=*/true);
  ASSERT_TRUE(check(m, CheckLevel::Geometry).ok());
  std::vector<TetId> tets;
  std::vector<VertexId> ring;
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    EXPECT_FALSE(edge_ring(m, t, local_index(m, t, 0), local_index(m, t, 1), 16, tets, ring,
                           [](TetId, int) { return true; }));
}

TEST(Traversal, MarkedSearchReachesTheStarAndClearsItsMarks) {
  TetMesh m = ring_mesh(7);
  ASSERT_TRUE(check(m, CheckLevel::Geometry).ok());
  std::vector<TetId> stack, seen;
  // Across the faces that hold vertex 2 (p_0): its two tets, nothing stops the search.
  const TetId none = marked_search(
      m, m.vertex_tet[2], [](TetId) { return false; },
      [&](TetId t, int f) { return m.vertex(t, f) == 2 ? SearchStep::Skip : SearchStep::Cross; },
      stack, seen);
  EXPECT_EQ(none, kNone);
  std::vector<TetId> star = vertex_star(m, 2);
  std::sort(star.begin(), star.end());
  std::vector<TetId> reached = seen;
  std::sort(reached.begin(), reached.end());
  EXPECT_EQ(reached, star);
  // Around a = 0: stops at the first tet holding p_3 (vertex 5).
  const TetId at = marked_search(
      m, 0, [&](TetId t) { return local_index(m, t, 5) >= 0; },
      [&](TetId t, int f) { return m.vertex(t, f) == 0 ? SearchStep::Skip : SearchStep::Cross; },
      stack, seen);
  ASSERT_NE(at, kNone);
  EXPECT_GE(local_index(m, at, 5), 0);
  EXPECT_EQ(seen.front(), 0u);
  // Stop at a face: the search ends at the start.
  EXPECT_EQ(marked_search(
                m, 3, [](TetId) { return false; }, [](TetId, int) { return SearchStep::Stop; },
                stack, seen),
            3u);
  for (TetId t = 0; t < m.num_tet_slots(); ++t) EXPECT_EQ(m.tet_flags[t] & kTetMarked, 0);
  EXPECT_TRUE(check(m, CheckLevel::Geometry).ok());
}

}  // namespace
}  // namespace delmesh
