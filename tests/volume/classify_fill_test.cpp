// Classification and both fills on synthetic conforming surfaces: the Delaunay tetrahedralization
// of random points, its tets labelled by simple shapes (nested balls, boxes), and the faces
// between differently labelled tets (ghosts count as label 0) as the surface. Those are faces
// of the tetrahedralization by construction, and the cells are known: the test finds them with
// its own flood fill over labels.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/volume/check_mesh.hpp"
#include "volume/volume_detail.hpp"
#include "volume/volume_test_util.hpp"

namespace delmesh {
namespace {

using Label = std::function<int(const double*)>;

struct Synthetic {
  ConformingSurface surface;
  Plc plc;  ///< the surface triangles as facets (marker 100 + facet index % 7)
  std::vector<int> tet_label;
  std::vector<std::uint32_t> tet_comp;  ///< the test's own cells: components of equal label
  std::uint32_t outside = 0;
  std::vector<double> comp_volume;
  std::vector<std::uint32_t> comp_min_key;  ///< 2 * smallest facet + (0 behind, 1 in front)
};

Synthetic make_synthetic(std::size_t n, std::uint64_t seed, const Label& label) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xyz(3 * n);
  for (auto& x : xyz) x = u(rng);
  Synthetic s;
  s.surface.points = xyz;
  s.surface.num_input_points = n;
  s.surface.point_kind.assign(n, SurfacePointKind::Input);
  s.surface.delaunay = delaunay(xyz);
  const TetMesh& m = s.surface.delaunay.mesh;
  const std::size_t slots = m.num_tet_slots();
  s.tet_label.assign(slots, 0);
  for (TetId t = 0; t < slots; ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    double c[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) c[k] += m.point(m.vertex(t, i))[k] / 4;
    s.tet_label[t] = label(c);
  }
  // Surface: faces between different labels, oriented out of the smaller tet id or flipped at
  // random.
  s.plc.points = xyz;
  for (TetId t = 0; t < slots; ++t) {
    if (m.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const TetId nb = m.adjacent(t, f) >> 2;
      if (nb < t || s.tet_label[nb] == s.tet_label[t]) continue;
      if (m.is_ghost(t) && m.is_ghost(nb)) continue;
      if (m.is_ghost(t)) continue;  // taken from the real side
      const auto& fv = kFaceVertex[f];
      std::array<std::uint32_t, 3> tri{m.vertex(t, fv[0]), m.vertex(t, fv[1]), m.vertex(t, fv[2])};
      if (rng() & 1) std::swap(tri[1], tri[2]);
      s.surface.triangles.insert(s.surface.triangles.end(), tri.begin(), tri.end());
      const auto fi = static_cast<std::uint32_t>(s.surface.triangle_facet.size());
      s.surface.triangle_facet.push_back(fi);
      s.plc.add_triangle(tri[0], tri[1], tri[2], 100 + static_cast<int>(fi % 7));
    }
  }
  // Also the real tets facing a ghost with a non-zero label.
  for (TetId t = 0; t < slots; ++t) {
    if (m.is_deleted(t) || !m.is_ghost(t)) continue;
    const FaceId h = m.adjacent(t, 3);
    const TetId r = h >> 2;
    if (s.tet_label[r] == 0 || r < t) continue;  // r > t: not taken above (nb < t skipped it)
    const auto& fv = kFaceVertex[h & 3];
    std::array<std::uint32_t, 3> tri{m.vertex(r, fv[0]), m.vertex(r, fv[1]), m.vertex(r, fv[2])};
    s.surface.triangles.insert(s.surface.triangles.end(), tri.begin(), tri.end());
    const auto fi = static_cast<std::uint32_t>(s.surface.triangle_facet.size());
    s.surface.triangle_facet.push_back(fi);
    s.plc.add_triangle(tri[0], tri[1], tri[2], 100 + static_cast<int>(fi % 7));
  }
  // The test's own cells.
  s.tet_comp.assign(slots, kNone);
  std::uint32_t nc = 0;
  for (TetId t0 = 0; t0 < slots; ++t0) {
    if (m.is_deleted(t0) || s.tet_comp[t0] != kNone) continue;
    std::vector<TetId> st{t0};
    s.tet_comp[t0] = nc;
    while (!st.empty()) {
      const TetId t = st.back();
      st.pop_back();
      if (m.is_ghost(t)) s.outside = nc;
      for (int f = 0; f < 4; ++f) {
        const TetId nb = m.adjacent(t, f) >> 2;
        if (s.tet_comp[nb] == kNone && s.tet_label[nb] == s.tet_label[t]) {
          s.tet_comp[nb] = nc;
          st.push_back(nb);
        }
      }
    }
    ++nc;
  }
  s.comp_volume.assign(nc, 0);
  for (TetId t = 0; t < slots; ++t)
    if (!m.is_deleted(t) && !m.is_ghost(t))
      s.comp_volume[s.tet_comp[t]] +=
          geom::tet_signed_volume(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                  m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
  return s;
}

MeshResult run(const Synthetic& s, FillMethod fill, const Plc& seeds) {
  ConformingSurface surface = s.surface;
  Plc plc = s.plc;
  plc.holes = seeds.holes;
  plc.regions = seeds.regions;
  volume_detail::InputMaps maps;
  for (std::uint32_t f = 0; f < plc.num_facets(); ++f) maps.caller_facet.push_back(f);
  for (std::uint32_t p = 0; p < plc.num_points(); ++p) maps.caller_point.push_back(p);
  maps.caller_facet_marker = plc.facet_markers;
  MeshOptions opt;
  opt.fill = fill;
  MeshResult res;
  volume_detail::classify_and_fill(surface, plc, maps, opt, res);
  return res;
}

/// Both fills, the checkers, front == insert; returns the insert result.
MeshResult run_both(const Synthetic& s, const Plc& seeds) {
  MeshResult ins = run(s, FillMethod::Insert, seeds);
  MeshResult fr = run(s, FillMethod::Front, seeds);
  Plc plc = s.plc;
  plc.holes = seeds.holes;
  plc.regions = seeds.regions;
  for (const MeshResult* r : {&ins, &fr}) {
    const CheckResult c = check_mesh_conformity(*r, plc);
    EXPECT_TRUE(c.ok()) << c.message();
  }
  EXPECT_EQ(canonical_tets(ins.mesh), canonical_tets(fr.mesh));
  EXPECT_EQ(test::region_by_tet(ins), test::region_by_tet(fr));
  EXPECT_EQ(ins.face_marker.size(), fr.face_marker.size());
  EXPECT_EQ(ins.surface_triangles, fr.surface_triangles);
  EXPECT_EQ(ins.warnings, fr.warnings);
  return ins;
}

int nested_balls(const double* p) {
  const double r = std::hypot(p[0] - 0.5, p[1] - 0.5, p[2] - 0.5);
  return r < 0.2 ? 2 : r < 0.42 ? 1 : 0;
}

int two_boxes_and_ball(const double* p) {
  if (std::hypot(p[0] - 0.3, p[1] - 0.5, p[2] - 0.5) < 0.12) return 3;  // a hole later
  if (p[0] < 0.5 && p[1] > 0.1 && p[1] < 0.9 && p[2] > 0.1 && p[2] < 0.9 && p[0] > 0.05) return 1;
  if (p[0] >= 0.5 && p[0] < 0.95 && p[1] > 0.1 && p[1] < 0.9 && p[2] > 0.1 && p[2] < 0.9) return 2;
  return 0;
}

int everything(const double*) {
  return 1;
}

TEST(VolumeClassify, UnseededCellsAreNumberedAndMatchTheLabels) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Synthetic s = make_synthetic(600, seed, nested_balls);
    const MeshResult r = run_both(s, Plc{});
    // Every cell of the test's own flood fill except the outside one is a region.
    std::size_t expect_tets = 0;
    std::vector<double> expect;
    for (std::size_t k = 0; k < s.comp_volume.size(); ++k)
      if (k != s.outside) expect.push_back(s.comp_volume[k]);
    for (TetId t = 0; t < s.tet_comp.size(); ++t)
      if (!s.surface.delaunay.mesh.is_deleted(t) && !s.surface.delaunay.mesh.is_ghost(t) &&
          s.tet_comp[t] != s.outside)
        ++expect_tets;
    EXPECT_EQ(r.mesh.num_tet_slots(), expect_tets);
    ASSERT_EQ(r.regions.size(), expect.size()) << "seed " << seed;
    std::vector<double> got;
    for (std::size_t i = 0; i < r.regions.size(); ++i) {
      EXPECT_EQ(r.regions[i].id, static_cast<int>(i + 1));
      got.push_back(r.regions[i].volume);
    }
    std::sort(expect.begin(), expect.end());
    std::sort(got.begin(), got.end());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expect[i], 1e-12);
    EXPECT_TRUE(r.warnings.empty());
  }
}

TEST(VolumeClassify, SeedsHolesAndWarnings) {
  for (std::uint64_t seed : {4u, 5u}) {
    const Synthetic s = make_synthetic(800, seed, two_boxes_and_ball);
    const TetMesh& dt = s.surface.delaunay.mesh;
    // Seeds at the centroids of tets of the largest cell of labels 1 and 2, a hole in the
    // largest cell of label 3, and one seed outside the unit cube.
    std::map<int, std::uint32_t> biggest;
    for (std::uint32_t k = 0; k < s.comp_volume.size(); ++k) {
      TetId any = kNone;
      for (TetId t = 0; t < dt.num_tet_slots() && any == kNone; ++t)
        if (s.tet_comp[t] == k && !dt.is_ghost(t) && !dt.is_deleted(t)) any = t;
      if (any == kNone || k == s.outside) continue;
      const int l = s.tet_label[any];
      if (!biggest.count(l) || s.comp_volume[k] > s.comp_volume[biggest[l]]) biggest[l] = k;
    }
    ASSERT_TRUE(biggest.count(1) && biggest.count(2) && biggest.count(3));
    auto centroid_of = [&](std::uint32_t k, double* c) {
      for (TetId t = 0; t < dt.num_tet_slots(); ++t)
        if (s.tet_comp[t] == k && !dt.is_ghost(t) && !dt.is_deleted(t)) {
          for (int j = 0; j < 3; ++j) {
            c[j] = 0;
            for (int i = 0; i < 4; ++i) c[j] += dt.point(dt.vertex(t, i))[j] / 4;
          }
          return;
        }
    };
    Plc seeds;
    PlcRegion r1, r2, r3;
    centroid_of(biggest[1], r1.point);
    r1.id = 11;
    r1.attribute = 11;
    centroid_of(biggest[2], r2.point);
    r2.id = 22;
    r2.attribute = 22.5;
    r2.max_volume = 0.01;
    r3.point[0] = 5;  // outside
    r3.id = 33;
    seeds.regions = {r1, r2, r3};
    double h[3] = {0, 0, 0};
    centroid_of(biggest[3], h);
    seeds.holes = {h[0], h[1], h[2]};
    const MeshResult r = run_both(s, seeds);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("region seed 2"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("outside the domain"), std::string::npos) << r.warnings[0];
    std::map<int, double> expect;
    for (std::uint32_t k = 0; k < s.comp_volume.size(); ++k) {
      if (k == s.outside || k == biggest[3]) continue;
      const int id = k == biggest[1] ? 11 : k == biggest[2] ? 22 : 0;
      expect[id] += s.comp_volume[k];
    }
    ASSERT_EQ(r.regions.size(), expect.size());
    for (const RegionSummary& g : r.regions) {
      EXPECT_NEAR(g.volume, expect[g.id], 1e-12) << "region " << g.id;
      if (g.id == 22) {
        EXPECT_EQ(g.attribute, 22.5);
        EXPECT_EQ(g.max_volume, 0.01);
      }
    }
  }
}

TEST(VolumeClassify, SeedOnTheSurfaceGoesToARegion) {
  const Synthetic s = make_synthetic(400, 7, nested_balls);
  // A vertex of a surface triangle between the outer shell and the outside.
  const TetMesh& dt = s.surface.delaunay.mesh;
  VertexId v = kNone;
  for (TetId t = 0; t < dt.num_tet_slots() && v == kNone; ++t) {
    if (dt.is_deleted(t) || dt.is_ghost(t) || s.tet_label[t] != 1) continue;
    for (int f = 0; f < 4 && v == kNone; ++f) {
      const TetId nb = dt.adjacent(t, f) >> 2;
      if (s.tet_comp[nb] == s.outside) v = dt.vertex(t, kFaceVertex[f][0]);
    }
  }
  ASSERT_NE(v, kNone);
  Plc seeds;
  PlcRegion r;
  std::copy_n(dt.point(v), 3, r.point);
  r.id = 5;
  seeds.regions = {r};
  const MeshResult res = run_both(s, seeds);
  ASSERT_EQ(res.warnings.size(), 1u);
  EXPECT_NE(res.warnings[0].find("on the surface"), std::string::npos) << res.warnings[0];
  EXPECT_TRUE(std::any_of(res.regions.begin(), res.regions.end(),
                          [](const RegionSummary& g) { return g.id == 5 && g.tets > 0; }));
}

TEST(VolumeClassify, WholeHullIsOneRegion) {
  const Synthetic s = make_synthetic(300, 9, everything);
  const MeshResult r = run_both(s, Plc{});
  ASSERT_EQ(r.regions.size(), 1u);
  EXPECT_EQ(r.mesh.num_tet_slots(), s.surface.delaunay.mesh.num_real_tets());
  EXPECT_NEAR(r.regions[0].volume, convex_hull_volume(s.surface.points), 1e-12);
  // Every hull face is a surface face: the checker must reject a lost marker.
  MeshResult bad = r;
  for (auto& mk : bad.face_marker)
    if (mk != kNoFaceMarker) {
      mk = kNoFaceMarker;
      break;
    }
  EXPECT_FALSE(check_mesh_conformity(bad, s.plc).ok());
}

TEST(VolumeClassify, HoleEverywhereIsEmpty) {
  const Synthetic s = make_synthetic(200, 10, everything);
  Plc seeds;
  seeds.holes = {0.5, 0.5, 0.5};
  EXPECT_THROW(run(s, FillMethod::Insert, seeds), MeshError);
}

TEST(VolumeCheck, RejectsAWrongRegionOrAMissingTet) {
  const Synthetic s = make_synthetic(500, 11, nested_balls);
  const MeshResult r = run(s, FillMethod::Insert, Plc{});
  ASSERT_TRUE(check_mesh_conformity(r, s.plc).ok());
  MeshResult bad = r;
  // A tet of region 2 (inner ball) relabelled: interface and volume errors.
  for (auto& g : bad.mesh.tet_region)
    if (g == 2) {
      g = 1;
      break;
    }
  const CheckResult c = check_mesh_conformity(bad, s.plc);
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.message().find("interface:"), std::string::npos) << c.message();
  // The last tet removed: its neighbours' faces open off the surface, and volume is lost.
  MeshResult bad3 = r;
  {
    TetMesh& m = bad3.mesh;
    const TetId last = static_cast<TetId>(m.num_tet_slots() - 1);
    for (int f = 0; f < 4; ++f) {
      const FaceId n = m.adjacent(last, f);
      if (n != kNone) m.tet_adjacent[n] = kNone;
    }
    m.tet_vertices.resize(4 * std::size_t(last));
    m.tet_adjacent.resize(4 * std::size_t(last));
    m.tet_flags.resize(last);
    m.tet_region.resize(last);
    bad3.face_marker.resize(4 * std::size_t(last));
    for (TetId& h : m.vertex_tet)
      if (h == last) h = kNone;
    for (TetId t = 0; t < last; ++t)
      for (int i = 0; i < 4; ++i) m.vertex_tet[m.vertex(t, i)] = t;
  }
  const CheckResult c3 = check_mesh_conformity(bad3, s.plc);
  EXPECT_FALSE(c3.ok());
  EXPECT_NE(c3.message().find("region volume:"), std::string::npos) << c3.message();
  // A surface triangle's facet changed: coverage fails.
  MeshResult bad2 = r;
  std::swap(bad2.surface_facet[0], bad2.surface_facet[1]);
  EXPECT_FALSE(check_mesh_conformity(bad2, s.plc).ok());
}

}  // namespace
}  // namespace delmesh
