/// \file
/// Conforming Delaunay surface: patches, their 2D triangulations, a local floating-point
/// encroachment pass, then exact rounds against the Delaunay tetrahedralization of all points.
/// See include/delmesh/surface/conforming_surface.hpp and docs/surface.md. The operations are in
/// conforming_*.cpp, their shared state (Conformer) in conforming_surface_impl.hpp.

#include "delmesh/surface/conforming_surface.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <string>

#include "delmesh/geom/predicates.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh {
namespace conforming {

std::string point_text(const double* p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", p[0], p[1], p[2]);
  return buf;
}

void Conformer::init_points() {
  xyz_ = plc_.points;
  const std::size_t n = plc_.num_points();
  out_.num_input_points = n;
  out_.point_kind.assign(n, SurfacePointKind::Input);
  const std::size_t ne = plc_.num_extra_points();
  out_.extra_vertex.assign(ne, kNo);
  if (ne > 0) {
    std::map<std::array<double, 3>, u32> seen;
    for (std::size_t i = 0; i < n; ++i) {
      seen.emplace(std::array<double, 3>{xyz_[3 * i], xyz_[3 * i + 1], xyz_[3 * i + 2]}, u32(i));
    }
    for (std::size_t e = 0; e < ne; ++e) {
      const double* p = &plc_.extra_points[3 * e];
      for (int k = 0; k < 3; ++k) {
        if (!geom::coordinate_in_range(p[k])) {
          throw ConformingError("conforming_surface: extra point " + std::to_string(e) + " " +
                                point_text(p) +
                                " is not finite or outside the exact range of the predicates");
        }
      }
      auto [it, inserted] =
          seen.emplace(std::array<double, 3>{p[0], p[1], p[2]}, u32(xyz_.size() / 3));
      if (inserted) {
        xyz_.insert(xyz_.end(), p, p + 3);
        out_.point_kind.push_back(SurfacePointKind::Extra);
        ++out_.num_extra_points;
      }
      out_.extra_vertex[e] = it->second;
    }
  }
  for (int k = 0; k < 3; ++k) lo_[k] = hi_[k] = xyz_.empty() ? 0 : xyz_[k];
  for (std::size_t i = 0; i < xyz_.size() / 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo_[k] = std::min(lo_[k], xyz_[3 * i + k]);
      hi_[k] = std::max(hi_[k], xyz_[3 * i + k]);
    }
  }
  // Room for the Steiner points (typically a fraction of the input's): reserved address space
  // is touched only when used, where growth by doubling would copy into fresh pages.
  const std::size_t room = 2 * (xyz_.size() / 3) + 4096;
  xyz_.reserve(3 * room);
  out_.point_kind.reserve(room);
  stamp_.reserve(room);
  local_.reserve(room);
  stamp_.assign(xyz_.size() / 3, 0);
  local_.assign(xyz_.size() / 3, 0);
  // The local pass rebuilds its grids as points are added (address space only: pages are
  // touched when used).
  grid_.reserve(room);
  new_grid_.reserve(room);
  new_xyz_.reserve(3 * room);
  adopted_.assign(out_.num_extra_points, 0);
}

void Conformer::write_output() {
  out_.triangles.clear();
  out_.triangle_facet.clear();
  out_.triangle_face.clear();
  std::size_t nt = 0;
  for (const Patch& p : patches_) nt += p.tri.size() / 3;
  out_.triangles.reserve(3 * nt);
  out_.triangle_facet.reserve(nt);
  out_.triangle_face.reserve(nt);
  for (const Patch& p : patches_) {
    for (std::size_t t = 0; 3 * t < p.tri.size(); ++t) {
      const u32* v = &p.tri[3 * t];
      // The last round's tetrahedralization (dt_) is out_.delaunay.mesh, where every triangle
      // was just found.
      out_.triangle_face.push_back(face_of(v[0], v[1], v[2]));
      if (p.proj.flip) {
        out_.triangles.insert(out_.triangles.end(), {v[0], v[2], v[1]});
      } else {
        out_.triangles.insert(out_.triangles.end(), {v[0], v[1], v[2]});
      }
      out_.triangle_facet.push_back(p.tri_facet[t]);
    }
  }
  std::vector<std::uint64_t> keys(subs_.size());
  for (std::size_t s = 0; s < subs_.size(); ++s) keys[s] = edge_key(subs_[s].u, subs_[s].v);
  std::sort(keys.begin(), keys.end());
  out_.segments.resize(2 * keys.size());
  for (std::size_t s = 0; s < keys.size(); ++s) {
    out_.segments[2 * s] = u32(keys[s] >> 32);
    out_.segments[2 * s + 1] = u32(keys[s] & 0xFFFFFFFFu);
  }
}

void Conformer::run() {
  const auto t0 = Clock::now();
  init_points();
  build_patches();
  local_pass();
  exact_rounds();
  write_output();
  // The local pass and the rounds re-triangulate patches and call the kernel: conform_seconds
  // is the rest.
  out_.stats.conform_seconds = std::max(
      0.0, seconds_since(t0) - out_.stats.triangulate_seconds - out_.stats.delaunay_seconds);
}

}  // namespace conforming

ConformingSurface conforming_surface(const Plc& plc, const ConformingOptions& options) {
  plc.validate_indices();
  ConformingSurface out;
  conforming::Conformer(plc, options, out).run();
  return out;
}

}  // namespace delmesh
