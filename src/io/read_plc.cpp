/// Boundary-description dispatch by file extension.

#include "delmesh/io/read_plc.hpp"

#include <string>
#include <vector>

#include "delmesh/io/points.hpp"
#include "io/text.hpp"

namespace delmesh::io {

PlcFormat plc_format_for(const std::string& path) {
  const std::string ext = detail::extension_of(path);
  if (ext == ".poly") return PlcFormat::Poly;
  if (ext == ".smesh") return PlcFormat::Smesh;
  if (ext == ".off") return PlcFormat::Off;
  if (ext == ".stl") return PlcFormat::Stl;
  if (ext == ".ply") return PlcFormat::Ply;
  if (ext == ".obj") return PlcFormat::Obj;
  if (ext == ".mesh") return PlcFormat::Medit;
  throw ReadError(path, 0,
                  "unknown boundary format " + (ext.empty() ? std::string("(no extension)") : ext) +
                      "; expected .poly, .smesh, .off, .stl, .ply, .obj or .mesh");
}

Plc read_plc(const std::string& path) {
  switch (plc_format_for(path)) {
    case PlcFormat::Poly:
      return read_poly(path);
    case PlcFormat::Smesh:
      return read_smesh(path);
    case PlcFormat::Off:
      return read_off(path);
    case PlcFormat::Stl:
      return read_stl(path);
    case PlcFormat::Ply:
      return read_ply_surface(path);
    case PlcFormat::Obj:
      return read_obj(path);
    case PlcFormat::Medit:
      return read_medit(path);
  }
  throw ReadError(path, 0, "unknown boundary format");
}

void read_extra_points(const std::string& node_path, Plc& plc) {
  const std::vector<double> pts = read_node_points(node_path);
  plc.extra_points.insert(plc.extra_points.end(), pts.begin(), pts.end());
}

}  // namespace delmesh::io
