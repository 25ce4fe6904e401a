/// Writers of the 2D layer (io.hpp): Triangle's files, .vtu, .msh 2.2 and SVG.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/mesh2d/io.hpp"
#include "io/atomic_file.hpp"
#include "io/text.hpp"

namespace delmesh::mesh2d {

namespace {

using io::detail::append_double;
using io::detail::append_int;
using io::detail::append_uint;
using io::detail::AtomicFile;

bool has_regions(const Mesh2D& mesh) {
  return std::any_of(mesh.triangle_regions.begin(), mesh.triangle_regions.end(),
                     [](int r) { return r >= 0; });
}

std::string xml_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += (static_cast<unsigned char>(c) < 32 && c != '\n' && c != '\t') ? '?' : c;
    }
  }
  return out;
}

/// Every edge once, with its segment marker (0 when it is not a segment).
void collect_edges(const Mesh2D& mesh, std::vector<Index>& edges, std::vector<int>& markers) {
  std::unordered_map<std::uint64_t, int> seg;
  for (std::size_t s = 0; s < mesh.num_segments(); ++s) {
    Index a = mesh.segments[2 * s], b = mesh.segments[2 * s + 1];
    if (a > b) std::swap(a, b);
    seg[(std::uint64_t(a) << 32) | b] = mesh.segment_markers[s];
  }
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    for (int i = 0; i < 3; ++i) {
      const Index n = mesh.neighbors[3 * t + i];
      if (n != kNone && n < t) continue;
      Index a = mesh.triangles[3 * t + (i + 1) % 3], b = mesh.triangles[3 * t + (i + 2) % 3];
      edges.push_back(a);
      edges.push_back(b);
      if (a > b) std::swap(a, b);
      const auto it = seg.find((std::uint64_t(a) << 32) | b);
      markers.push_back(it == seg.end() ? 0 : it->second);
    }
  }
}

}  // namespace

void write_triangle_files(const Mesh2D& mesh, const std::string& base, bool edges) {
  const bool regions = has_regions(mesh);
  AtomicFile node(base + ".node");
  {
    std::string& b = node.buffer();
    append_uint(b, mesh.num_points());
    b += " 2 0 1\n";
    for (std::size_t v = 0; v < mesh.num_points(); ++v) {
      append_uint(b, v + 1);
      b += ' ';
      append_double(b, mesh.points[2 * v]);
      b += ' ';
      append_double(b, mesh.points[2 * v + 1]);
      b += ' ';
      append_int(b, mesh.point_markers[v]);
      b += '\n';
      node.maybe_flush();
    }
  }
  AtomicFile ele(base + ".ele");
  {
    std::string& b = ele.buffer();
    append_uint(b, mesh.num_triangles());
    b += regions ? " 3 1\n" : " 3 0\n";
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      append_uint(b, t + 1);
      for (int i = 0; i < 3; ++i) {
        b += ' ';
        append_uint(b, mesh.triangles[3 * t + i] + 1);
      }
      if (regions) {
        b += ' ';
        append_double(b, mesh.triangle_attributes[t]);
      }
      b += '\n';
      ele.maybe_flush();
    }
  }
  AtomicFile poly(base + ".poly");
  {
    std::string& b = poly.buffer();
    b += "0 2 0 1\n";
    append_uint(b, mesh.num_segments());
    b += " 1\n";
    for (std::size_t s = 0; s < mesh.num_segments(); ++s) {
      append_uint(b, s + 1);
      b += ' ';
      append_uint(b, mesh.segments[2 * s] + 1);
      b += ' ';
      append_uint(b, mesh.segments[2 * s + 1] + 1);
      b += ' ';
      append_int(b, mesh.segment_markers[s]);
      b += '\n';
      poly.maybe_flush();
    }
    append_uint(b, mesh.holes.size() / 2);
    b += '\n';
    for (std::size_t h = 0; h + 1 < mesh.holes.size(); h += 2) {
      append_uint(b, h / 2 + 1);
      b += ' ';
      append_double(b, mesh.holes[h]);
      b += ' ';
      append_double(b, mesh.holes[h + 1]);
      b += '\n';
    }
  }
  if (edges) {
    std::vector<Index> e;
    std::vector<int> m;
    collect_edges(mesh, e, m);
    AtomicFile edge(base + ".edge");
    std::string& b = edge.buffer();
    append_uint(b, m.size());
    b += " 1\n";
    for (std::size_t k = 0; k < m.size(); ++k) {
      append_uint(b, k + 1);
      b += ' ';
      append_uint(b, e[2 * k] + 1);
      b += ' ';
      append_uint(b, e[2 * k + 1] + 1);
      b += ' ';
      append_int(b, m[k]);
      b += '\n';
      edge.maybe_flush();
    }
    edge.close();
    node.close();
    ele.close();
    poly.close();
    node.publish();
    ele.publish();
    poly.publish();
    edge.publish();
    return;
  }
  node.commit();
  ele.commit();
  poly.commit();
}

void write_vtu2d(const Mesh2D& mesh, const std::string& path) {
  AtomicFile f(path);
  std::string& b = f.buffer();
  const std::size_t nv = mesh.num_points(), nt = mesh.num_triangles();
  b += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"";
  append_uint(b, nv);
  b += "\" NumberOfCells=\"";
  append_uint(b, nt);
  b += "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t v = 0; v < nv; ++v) {
    append_double(b, mesh.points[2 * v]);
    b += ' ';
    append_double(b, mesh.points[2 * v + 1]);
    b += " 0\n";
    f.maybe_flush();
  }
  b += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) {
    for (int i = 0; i < 3; ++i) {
      append_uint(b, mesh.triangles[3 * t + i]);
      b += i == 2 ? '\n' : ' ';
    }
    f.maybe_flush();
  }
  b += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) {
    append_uint(b, 3 * (t + 1));
    b += '\n';
    f.maybe_flush();
  }
  b += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) {
    b += "5\n";
    f.maybe_flush();
  }
  b += "</DataArray>\n</Cells>\n<CellData Scalars=\"region\">\n"
       "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) {
    append_int(b, t < mesh.triangle_regions.size() ? mesh.triangle_regions[t] : -1);
    b += '\n';
    f.maybe_flush();
  }
  b += "</DataArray>\n<DataArray type=\"Float64\" Name=\"attribute\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) {
    append_double(b, t < mesh.triangle_attributes.size() ? mesh.triangle_attributes[t] : 0);
    b += '\n';
    f.maybe_flush();
  }
  b += "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  f.commit();
}

void write_msh2d(const Mesh2D& mesh, const std::string& path) {
  // Physical groups: segment markers (dimension 1) and regions (dimension 2), numbered from 1.
  std::map<int, int> marker_tag, region_tag;
  for (const int m : mesh.segment_markers) marker_tag.emplace(m, 0);
  for (const int r : mesh.triangle_regions) region_tag.emplace(r, 0);
  int next = 1;
  for (auto& [m, tag] : marker_tag) tag = next++;
  for (auto& [r, tag] : region_tag) tag = next++;
  AtomicFile f(path);
  std::string& b = f.buffer();
  b += "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n";
  append_uint(b, marker_tag.size() + region_tag.size());
  b += '\n';
  for (const auto& [m, tag] : marker_tag) {
    b += "1 ";
    append_int(b, tag);
    b += " \"marker_";
    append_int(b, m);
    b += "\"\n";
  }
  for (const auto& [r, tag] : region_tag) {
    b += "2 ";
    append_int(b, tag);
    if (r < 0) {
      b += " \"domain\"\n";
    } else {
      b += " \"region_";
      append_int(b, r);
      b += "\"\n";
    }
  }
  b += "$EndPhysicalNames\n$Nodes\n";
  append_uint(b, mesh.num_points());
  b += '\n';
  for (std::size_t v = 0; v < mesh.num_points(); ++v) {
    append_uint(b, v + 1);
    b += ' ';
    append_double(b, mesh.points[2 * v]);
    b += ' ';
    append_double(b, mesh.points[2 * v + 1]);
    b += " 0\n";
    f.maybe_flush();
  }
  b += "$EndNodes\n$Elements\n";
  append_uint(b, mesh.num_segments() + mesh.num_triangles());
  b += '\n';
  std::size_t id = 1;
  for (std::size_t s = 0; s < mesh.num_segments(); ++s) {
    const int tag = marker_tag[mesh.segment_markers[s]];
    append_uint(b, id++);
    b += " 1 2 ";
    append_int(b, tag);
    b += ' ';
    append_int(b, tag);
    b += ' ';
    append_uint(b, mesh.segments[2 * s] + 1);
    b += ' ';
    append_uint(b, mesh.segments[2 * s + 1] + 1);
    b += '\n';
    f.maybe_flush();
  }
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const int tag = region_tag[mesh.triangle_regions[t]];
    append_uint(b, id++);
    b += " 2 2 ";
    append_int(b, tag);
    b += ' ';
    append_int(b, tag);
    for (int i = 0; i < 3; ++i) {
      b += ' ';
      append_uint(b, mesh.triangles[3 * t + i] + 1);
    }
    b += '\n';
    f.maybe_flush();
  }
  b += "$EndElements\n";
  f.commit();
}

std::string mesh_svg(const Mesh2D& mesh, const std::string& title) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Index v = mesh.triangles[t];
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], mesh.points[2 * v + k]);
      hi[k] = std::max(hi[k], mesh.points[2 * v + k]);
    }
  }
  if (mesh.triangles.empty()) lo[0] = lo[1] = 0, hi[0] = hi[1] = 1;
  const double w = std::max(hi[0] - lo[0], 1e-300), h = std::max(hi[1] - lo[1], 1e-300);
  const double size = 1000;
  const double scale = size / std::max(w, h);
  const double margin = 20, top = 40;
  const double width = w * scale + 2 * margin, height = h * scale + margin + top;
  auto X = [&](double x) { return margin + (x - lo[0]) * scale; };
  auto Y = [&](double y) { return top + (hi[1] - y) * scale; };  // y up
  static const char* const kPalette[] = {"#a6cee3", "#b2df8a", "#fb9a99", "#fdbf6f", "#cab2d6",
                                         "#ffff99", "#8dd3c7", "#bebada", "#fccde5", "#d9d9d9"};
  static const char* const kMarkers[] = {"#1f78b4", "#e31a1c", "#33a02c",
                                         "#ff7f00", "#6a3d9a", "#b15928"};
  char buf[256];
  std::string s;
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                "viewBox=\"0 0 %.0f %.0f\">\n",
                width, height, width, height);
  s += buf;
  s += "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  s += "<text x=\"" + std::to_string(int(margin)) +
       "\" y=\"25\" font-family=\"sans-serif\" "
       "font-size=\"16\">" +
       xml_escape(title) + " (" + std::to_string(mesh.num_triangles()) + " triangles, " +
       std::to_string(mesh.num_points()) + " vertices)</text>\n";
  const double stroke = std::clamp(0.6 * std::sqrt(1000.0 / (mesh.num_triangles() + 1)), 0.05, 1.0);
  std::snprintf(buf, sizeof buf,
                "<g stroke=\"#333\" stroke-width=\"%.3f\" stroke-linejoin=\"round\">\n", stroke);
  s += buf;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const int r = mesh.triangle_regions.empty() ? -1 : mesh.triangle_regions[t];
    const char* fill = kPalette[(r + 1) % 10];
    const double* a = &mesh.points[2 * mesh.triangles[3 * t]];
    const double* b = &mesh.points[2 * mesh.triangles[3 * t + 1]];
    const double* c = &mesh.points[2 * mesh.triangles[3 * t + 2]];
    std::snprintf(buf, sizeof buf, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\" fill=\"%s\"/>\n",
                  X(a[0]), Y(a[1]), X(b[0]), Y(b[1]), X(c[0]), Y(c[1]), fill);
    s += buf;
  }
  s += "</g>\n<g stroke-width=\"2\" stroke-linecap=\"round\">\n";
  std::map<int, int> marker_colour;
  for (const int m : mesh.segment_markers) marker_colour.emplace(m, 0);
  int k = 0;
  for (auto& [m, c] : marker_colour) c = k++ % 6;
  for (std::size_t e = 0; e < mesh.num_segments(); ++e) {
    const double* a = &mesh.points[2 * mesh.segments[2 * e]];
    const double* b = &mesh.points[2 * mesh.segments[2 * e + 1]];
    std::snprintf(
        buf, sizeof buf, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\"/>\n",
        X(a[0]), Y(a[1]), X(b[0]), Y(b[1]), kMarkers[marker_colour[mesh.segment_markers[e]]]);
    s += buf;
  }
  s += "</g>\n</svg>\n";
  return s;
}

void write_svg2d(const Mesh2D& mesh, const std::string& path, const std::string& title) {
  AtomicFile f(path);
  f.write(mesh_svg(mesh, title));
  f.commit();
}

void write_mesh2d(const Mesh2D& mesh, const std::string& path) {
  const std::string ext = io::detail::extension_of(path);
  if (ext == ".node" || ext == ".ele" || ext == ".poly" || ext == ".edge") {
    write_triangle_files(mesh, path.substr(0, path.size() - ext.size()));
  } else if (ext == ".vtu") {
    write_vtu2d(mesh, path);
  } else if (ext == ".msh") {
    write_msh2d(mesh, path);
  } else if (ext == ".svg") {
    const std::size_t slash = path.find_last_of('/');
    write_svg2d(mesh, path, slash == std::string::npos ? path : path.substr(slash + 1));
  } else {
    throw io::WriteError(path, "unknown 2D mesh format '" + ext +
                                   "' (use .node/.ele/.poly/.edge, .vtu, .msh or .svg)");
  }
}

}  // namespace delmesh::mesh2d
