/// `delmesh info MESH [--json]`: a quick look at any mesh file delmesh reads: counts, regions,
/// boundary markers, bounding box and a quality summary (what `meshio info` or `gmsh -check`
/// are used for).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include "apps/cli/commands.hpp"
#include "apps/cli/report.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "delmesh/mesh/quality.hpp"
#include "pipeline/json.hpp"

namespace delmesh::cli {

namespace {

/// The mesh, and in `faces` the boundary triangles with the markers the file carries. Where
/// io::read_mesh returns the file's boundary triangles (an overload taking BoundaryFaces*),
/// they are used; otherwise, and for a file without any, the boundary is computed from the
/// tets (hull and region interfaces) and `markers_from_file` is false.
TetMesh read_with_boundary(const std::string& path, io::BoundaryFaces& faces,
                           bool& markers_from_file) {
  markers_from_file = false;
  const auto read = [&path](auto* out) {
    if constexpr (requires { io::read_mesh(path, out); }) {
      return io::read_mesh(path, out);
    } else {
      return io::read_mesh(path);
    }
  };
  TetMesh mesh = read(&faces);
  if (faces.size() > 0) {
    markers_from_file = true;
  } else {
    faces = io::boundary_faces(mesh);
  }
  return mesh;
}

double triangle_area(const TetMesh& mesh, const VertexId* t) {
  const double* a = &mesh.coords[3 * static_cast<std::size_t>(t[0])];
  const double* b = &mesh.coords[3 * static_cast<std::size_t>(t[1])];
  const double* c = &mesh.coords[3 * static_cast<std::size_t>(t[2])];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

std::string num(double v, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

const char* format_name(const std::string& path) {
  switch (io::mesh_format_for(path).value_or(io::MeshFormat::TetGen)) {
    case io::MeshFormat::TetGen:
      return "TetGen .node/.ele";
    case io::MeshFormat::Vtu:
      return "VTK XML unstructured grid (.vtu)";
    case io::MeshFormat::Gmsh:
      return "Gmsh MSH (.msh)";
    case io::MeshFormat::Medit:
      return "Medit (.mesh)";
  }
  return "?";
}

}  // namespace

int run_info(const InfoCommand& command) {
  io::BoundaryFaces faces;
  bool markers_from_file = false;
  const TetMesh mesh = read_with_boundary(command.input, faces, markers_from_file);
  const QualityReport q = quality_report(mesh);

  // Bounding box of the vertices the tets use.
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t t = 0; t < mesh.num_tet_slots(); ++t) {
    if (mesh.is_deleted(static_cast<TetId>(t)) || mesh.is_ghost(static_cast<TetId>(t))) continue;
    for (int k = 0; k < 4; ++k) {
      const VertexId v = mesh.tet_vertices[4 * t + static_cast<std::size_t>(k)];
      if (v >= mesh.num_vertices()) continue;
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], mesh.coords[3 * static_cast<std::size_t>(v) + d]);
        hi[d] = std::max(hi[d], mesh.coords[3 * static_cast<std::size_t>(v) + d]);
      }
    }
  }
  const bool has_box = q.num_tets > 0;

  // Triangles and area per marker. Without markers in the file: hull faces and interfaces.
  struct MarkerSum {
    std::size_t triangles = 0;
    double area = 0;
  };
  std::map<int, MarkerSum> per_marker;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    MarkerSum& m = per_marker[faces.marker[i]];
    ++m.triangles;
    m.area += triangle_area(mesh, &faces.tri[3 * i]);
  }

  if (command.json) {
    JsonObject json;
    json.add("command", "info")
        .add("input", command.input)
        .add("format", format_name(command.input));
    json.add("vertices", std::uint64_t{mesh.num_vertices()})
        .add("used_vertices", std::uint64_t{q.num_used_vertices})
        .add("tets", std::uint64_t{q.num_tets})
        .add("boundary_triangles", std::uint64_t{faces.size()})
        .add_bool("markers_from_file", markers_from_file);
    std::string regions = "[";
    for (const RegionQuality& r : q.regions) {
      JsonObject o;
      o.add_raw("id", std::to_string(r.region))
          .add("tets", std::uint64_t{r.num_tets})
          .add("volume", r.volume);
      if (regions.size() > 1) regions += ',';
      regions += o.str();
    }
    json.add_raw("regions", regions + "]");
    std::string markers = "[";
    for (const auto& [marker, m] : per_marker) {
      JsonObject o;
      o.add_raw("marker", std::to_string(marker))
          .add("triangles", std::uint64_t{m.triangles})
          .add("area", m.area);
      if (markers.size() > 1) markers += ',';
      markers += o.str();
    }
    json.add_raw(markers_from_file ? "markers" : "computed_boundary", markers + "]");
    if (has_box) {
      json.add_raw("bounding_box", "[[" + num(lo[0], "%.17g") + "," + num(lo[1], "%.17g") + "," +
                                       num(lo[2], "%.17g") + "],[" + num(hi[0], "%.17g") + "," +
                                       num(hi[1], "%.17g") + "," + num(hi[2], "%.17g") + "]]");
    }
    json.add_raw("quality", quality_report_json(q));
    std::printf("%s\n", json.str().c_str());
    return kExitOk;
  }

  TextTable table;
  table.row("format", format_name(command.input));
  table.row("vertices", std::to_string(mesh.num_vertices()) +
                            (q.num_used_vertices != mesh.num_vertices()
                                 ? " (" + std::to_string(q.num_used_vertices) + " used by tets)"
                                 : std::string()));
  table.row("tetrahedra", std::to_string(q.num_tets));
  table.row("boundary", std::to_string(faces.size()) + " triangles");
  if (q.regions.empty()) {
    table.row("regions", "none in the file (" + num(q.total_volume) + " total volume)");
  }
  for (const RegionQuality& r : q.regions) {
    table.row("region " + std::to_string(r.region),
              std::to_string(r.num_tets) + " tets, volume " + num(r.volume));
  }
  if (markers_from_file) {
    for (const auto& [marker, m] : per_marker) {
      table.row("marker " + std::to_string(marker),
                std::to_string(m.triangles) + " triangles, area " + num(m.area));
    }
  } else {
    table.row("markers", "not read from this file; the boundary computed from the tets:");
    for (const auto& [marker, m] : per_marker) {
      table.row(marker == io::kInterfaceMarker ? "  interfaces" : "  hull",
                std::to_string(m.triangles) + " triangles, area " + num(m.area));
    }
  }
  if (has_box) {
    char box[256];
    std::snprintf(box, sizeof box, "[%.6g, %.6g] x [%.6g, %.6g] x [%.6g, %.6g]", lo[0], hi[0],
                  lo[1], hi[1], lo[2], hi[2]);
    table.row("bounding box", box);
    table.row("edge length", num(q.shortest_edge) + " .. " + num(q.longest_edge));
    table.row("dihedral",
              num(q.min_dihedral, "%.2f") + " .. " + num(q.max_dihedral, "%.2f") + " degrees");
    std::string below;
    for (std::size_t i = 0; i < q.num_min_dihedral_below.size(); ++i) {
      if (i) below += " / ";
      below += std::to_string(q.num_min_dihedral_below[i]);
    }
    table.row("", "tets below 5 / 10 / 15 degrees: " + below);
    table.row("radius-edge", "max " + num(q.max_radius_edge, "%.4g") + ", mean " +
                                 num(q.mean_radius_edge, "%.4g"));
    if (q.num_inverted + q.num_flat + q.num_invalid_tets > 0) {
      table.row("defects", std::to_string(q.num_inverted) + " inverted, " +
                               std::to_string(q.num_flat) + " flat, " +
                               std::to_string(q.num_invalid_tets) + " invalid tets");
    }
  }
  std::printf("delmesh info %s\n%s", command.input.c_str(), table.str().c_str());
  return kExitOk;
}

}  // namespace delmesh::cli
