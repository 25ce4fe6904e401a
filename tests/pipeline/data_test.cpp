/// generate() on files: every input of ../shared/data against the expected-outcome manifest
/// (meshing ones refined to -q1.414 and checked), the small inputs of tests/data against their
/// golden canonical meshes, and facet coverage by a check that shares no code with the mesher.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/expected_outcomes.hpp"
#include "delmesh/delmesh.hpp"
#include "delmesh/geom/predicates.hpp"
#include "pipeline/manifest_run.hpp"

namespace fs = std::filesystem;

namespace delmesh {
namespace {

const fs::path kShared = DELMESH_SHARED_DATA;
const fs::path kData = DELMESH_TEST_DATA;

std::array<double, 3> sub(const double* a, const double* b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
std::array<double, 3> cross(const std::array<double, 3>& u, const std::array<double, 3>& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
double norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/// Newell's vector of a loop: twice its vector area.
std::array<double, 3> newell(const Plc& plc, std::span<const std::uint32_t> loop) {
  std::array<double, 3> n{0, 0, 0};
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double* a = plc.point(loop[i]);
    const double* b = plc.point(loop[(i + 1) % loop.size()]);
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

/// Even-odd containment of `p` in the facet's loops, projected along the dominant axis of `n`.
bool inside_facet(const Plc& plc, std::size_t f, const double* p, const std::array<double, 3>& n) {
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(n[k]) > std::fabs(n[axis])) axis = k;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  bool in = false;
  for (std::size_t q = plc.facet_first_polygon(f);
       q < plc.facet_first_polygon(f) + plc.facet_num_polygons(f); ++q) {
    const auto loop = plc.polygon(q);
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
      const double* a = plc.point(loop[i]);
      const double* b = plc.point(loop[j]);
      if ((a[v] > p[v]) != (b[v] > p[v]) &&
          p[u] < (b[u] - a[u]) * (p[v] - a[v]) / (b[v] - a[v]) + a[u])
        in = !in;
    }
  }
  return in;
}

/// Every boundary triangle lies on exactly one input facet (its vertices exactly in the
/// facet's plane by orient3d, its centroid inside the facet's loops) and carries that facet's
/// marker; the triangles of each facet sum to the facet's area. Uses neither the mesher's
/// facet mapping nor its checker. For inputs whose facets are planar polygons with integer or
/// dyadic coordinates (exactly planar).
void expect_facets_covered(const Plc& plc, const Mesh& m) {
  const std::size_t nf = plc.num_facets();
  std::vector<std::array<double, 3>> normal(nf);
  std::vector<std::array<const double*, 3>> plane(nf);
  std::vector<double> area(nf, 0), covered(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    std::array<double, 3> n{0, 0, 0};
    const auto outer = plc.polygon(plc.facet_first_polygon(f));
    n = newell(plc, outer);
    normal[f] = n;
    // Three points of the outer loop spanning the plane.
    plane[f] = {plc.point(outer[0]), nullptr, nullptr};
    for (std::size_t i = 1; i < outer.size() && !plane[f][2]; ++i) {
      for (std::size_t j = i + 1; j < outer.size(); ++j) {
        if (norm(cross(sub(plc.point(outer[i]), plane[f][0]),
                       sub(plc.point(outer[j]), plane[f][0]))) > 0) {
          plane[f][1] = plc.point(outer[i]);
          plane[f][2] = plc.point(outer[j]);
          break;
        }
      }
    }
    // The facet's area: the outer loop's minus the hole loops' (the other polygons).
    area[f] = norm(n) / 2;
    for (std::size_t q = plc.facet_first_polygon(f) + 1;
         q < plc.facet_first_polygon(f) + plc.facet_num_polygons(f); ++q)
      area[f] -= norm(newell(plc, plc.polygon(q))) / 2;
  }
  const std::span<const double> xyz = m.points();
  for (std::size_t i = 0; i < m.num_boundary_faces(); ++i) {
    const double* p[3];
    for (int k = 0; k < 3; ++k) p[k] = xyz.data() + 3 * std::size_t(m.boundary_faces()[3 * i + k]);
    const double c[3] = {(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3,
                         (p[0][2] + p[1][2] + p[2][2]) / 3};
    std::vector<std::size_t> on;
    for (std::size_t f = 0; f < nf; ++f) {
      bool coplanar = true;
      for (int k = 0; k < 3 && coplanar; ++k)
        coplanar = geom::orient3d(plane[f][0], plane[f][1], plane[f][2], p[k]) == Sign::Zero;
      if (coplanar && inside_facet(plc, f, c, normal[f])) on.push_back(f);
    }
    ASSERT_EQ(on.size(), 1u) << "boundary triangle " << i << " lies on " << on.size()
                             << " input facets";
    EXPECT_EQ(m.face_markers()[i], plc.facet_markers[on[0]]) << "triangle " << i;
    covered[on[0]] += norm(cross(sub(p[1], p[0]), sub(p[2], p[0]))) / 2;
  }
  for (std::size_t f = 0; f < nf; ++f)
    EXPECT_NEAR(covered[f], area[f], 1e-12 * area[f]) << "facet " << f;
}

/// The canonical text of a mesh: one line per tet (its vertices' coordinates sorted, then its
/// region) and per boundary triangle (coordinates sorted, marker), all lines sorted.
std::string canonical_text(const Mesh& m) {
  auto coords = [&m](VertexId v) {
    char buf[96];
    const double* p = m.points().data() + 3 * std::size_t(v);
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", p[0], p[1], p[2]);
    return std::string(buf);
  };
  std::vector<std::string> lines;
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    std::vector<std::string> v;
    for (int k = 0; k < 4; ++k) v.push_back(coords(m.tets()[4 * t + k]));
    std::sort(v.begin(), v.end());
    lines.push_back("T " + v[0] + " | " + v[1] + " | " + v[2] + " | " + v[3] + " r " +
                    std::to_string(m.tet_regions()[t]));
  }
  for (std::size_t i = 0; i < m.num_boundary_faces(); ++i) {
    std::vector<std::string> v;
    for (int k = 0; k < 3; ++k) v.push_back(coords(m.boundary_faces()[3 * i + k]));
    std::sort(v.begin(), v.end());
    lines.push_back("F " + v[0] + " | " + v[1] + " | " + v[2] + " m " +
                    std::to_string(m.face_markers()[i]));
  }
  std::sort(lines.begin(), lines.end());
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

struct GoldenCase {
  const char* file;
  const char* setting;
  GenerateOptions options;
};

/// Without a bound and refined in Delaunay mode. The improvement is left out: it compares
/// thousands of angles from the C library's trigonometry, whose last bit may differ between
/// CPUs (glibc picks its implementation by CPU features), so its output is checked by its
/// properties (tests/improve, the manifest test) instead.
std::vector<GoldenCase> golden_cases() {
  std::vector<GoldenCase> cases;
  for (const char* f : {"two_boxes.poly", "holed_block.poly"}) {
    cases.push_back({f, "plain", {}});
    GenerateOptions q;
    q.radius_edge = 1.414;
    q.max_volume = 0.1;
    q.delaunay = true;
    cases.push_back({f, "q1.414a0.1-delaunay", q});
  }
  return cases;
}

/// The meshes of the small inputs in tests/data equal their golden files (tests/data/golden/):
/// any change of the output shows here. DELMESH_UPDATE_GOLDEN=1 rewrites them (after a change
/// meant to change the output, and said so in its commit).
TEST(GenerateData, SmallInputsMatchTheirGoldenMeshes) {
  const bool update = std::getenv("DELMESH_UPDATE_GOLDEN") != nullptr;
  for (const GoldenCase& c : golden_cases()) {
    SCOPED_TRACE(std::string(c.file) + " " + c.setting);
    const Plc plc = io::read_plc((kData / c.file).string());
    GenerateOptions o = c.options;
    o.check = true;
    const Mesh m = generate(plc, o);
    EXPECT_TRUE(m.report().valid()) << m.report().verdict.message();
    expect_facets_covered(plc, m);
    const std::string text = canonical_text(m);
    const fs::path golden =
        kData / "golden" / (fs::path(c.file).stem().string() + "." + c.setting + ".txt");
    if (update) {
      fs::create_directories(golden.parent_path());
      std::ofstream(golden) << text;
      continue;
    }
    std::ifstream in(golden);
    ASSERT_TRUE(in) << golden << " missing (DELMESH_UPDATE_GOLDEN=1 writes it)";
    std::stringstream want;
    want << in.rdbuf();
    EXPECT_TRUE(want.str() == text)
        << golden << " differs from the mesh made now (" << m.num_tets() << " tets)";
  }
}

TEST(GenerateData, EveryInputHasItsExpectedOutcome) {
  test::run_manifest(false);
}

}  // namespace
}  // namespace delmesh
