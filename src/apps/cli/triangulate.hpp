#pragma once
/// \file
/// The part shared by `delaunay` and `demo`: run a kernel on a point set, count the result,
/// write the outputs, run the checker, and report all of it as text or JSON.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "apps/cli/report.hpp"
#include "delmesh/delaunay/delaunay.hpp"

namespace delmesh::cli {

/// Named wall-clock phases in the order they ran.
struct Phases {
  std::vector<std::pair<std::string, double>> list;
  void add(std::string name, double seconds) { list.emplace_back(std::move(name), seconds); }
  double total() const {
    double t = 0;
    for (const auto& p : list) t += p.second;
    return t;
  }
};

struct Counts {
  std::size_t points = 0;
  std::size_t duplicates = 0;
  std::size_t tets = 0;        ///< real tets
  std::size_t hull_faces = 0;  ///< ghost tets = convex hull triangles
};

/// Delaunay tetrahedralization of `xyz` with "insert" or "front"; adds the kernel's phases.
/// `source` names the input in error messages (file name, or "demo").
DelaunayResult triangulate(const std::vector<double>& xyz, const std::string& algorithm,
                           const std::string& source, Phases& phases);

Counts count(const DelaunayResult& result);

/// Validity checker (topology, orientation, local Delaunay, hull): "" when valid, else the
/// first problems found.
std::string check_result(const DelaunayResult& result, Phases& phases);

/// Text rows for the counts, phases and peak memory.
void add_rows(TextTable& table, const Counts& counts, const Phases& phases);
/// The same as JSON members.
void add_json(JsonObject& json, const Counts& counts, const Phases& phases);

}  // namespace delmesh::cli
