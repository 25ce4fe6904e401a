/// VTK XML UnstructuredGrid writer ("VTK File Formats", VTK User's Guide, XML formats), with
/// every array in one raw appended block: compact, fast to write, and read by ParaView/VTK and
/// meshio. Each array in the block is preceded by its byte count as a UInt64 (header_type).

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/atomic_file.hpp"

namespace delmesh::io {

namespace {

constexpr std::uint8_t kVtkTetra = 10;
constexpr std::uint8_t kVtkTriangle = 5;
/// "marker" of the tets when the boundary triangles are written.
constexpr std::int32_t kTetMarker = -1;

template <class T>
void append_raw(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace

void write_vtu(const TetMesh& mesh, const std::string& path, const BoundaryFaces* faces) {
  const std::uint64_t nv = mesh.num_vertices();
  const std::size_t slots = mesh.num_tet_slots();
  const bool regions = !mesh.tet_region.empty();
  if (regions && mesh.tet_region.size() != slots) {
    throw WriteError(path, "tet_region has " + std::to_string(mesh.tet_region.size()) +
                               " entries for " + std::to_string(slots) + " tet slots");
  }
  auto is_output = [&mesh](TetId t) { return !mesh.is_deleted(t) && !mesh.is_ghost(t); };
  std::uint64_t nt = 0;
  for (TetId t = 0; t < slots; ++t) {
    if (!is_output(t)) continue;
    ++nt;
    for (int i = 0; i < 4; ++i) {
      if (mesh.vertex(t, i) >= nv) {
        throw WriteError(path, "tet " + std::to_string(t) + " has vertex " +
                                   std::to_string(mesh.vertex(t, i)) + " out of range");
      }
    }
  }

  const std::uint64_t nf = faces ? faces->size() : 0;
  if (faces) {
    if (faces->tri.size() != 3 * nf) {
      throw WriteError(path, "boundary faces: " + std::to_string(faces->tri.size()) +
                                 " vertex ids for " + std::to_string(nf) + " triangles");
    }
    for (std::uint64_t i = 0; i < 3 * nf; ++i) {
      if (faces->tri[i] >= nv) {
        throw WriteError(path, "boundary triangle " + std::to_string(i / 3) + " has vertex " +
                                   std::to_string(faces->tri[i]) + " out of range");
      }
    }
  }
  const std::uint64_t nc = nt + nf;

  // Byte sizes of the arrays, in the order they are appended.
  const std::uint64_t points_bytes = 3 * nv * sizeof(double);
  const std::uint64_t conn_bytes = (4 * nt + 3 * nf) * sizeof(std::int64_t);
  const std::uint64_t offsets_bytes = nc * sizeof(std::int64_t);
  const std::uint64_t types_bytes = nc * sizeof(std::uint8_t);
  const std::uint64_t region_bytes = nc * sizeof(std::int32_t);
  const std::uint64_t marker_bytes = nc * sizeof(std::int32_t);
  const std::uint64_t h = sizeof(std::uint64_t);
  const std::uint64_t off_points = 0;
  const std::uint64_t off_conn = off_points + h + points_bytes;
  const std::uint64_t off_offsets = off_conn + h + conn_bytes;
  const std::uint64_t off_types = off_offsets + h + offsets_bytes;
  const std::uint64_t off_region = off_types + h + types_bytes;
  const std::uint64_t off_marker = off_region + (regions ? h + region_bytes : 0);

  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  std::string x;
  x += "<?xml version=\"1.0\"?>\n";
  x += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
  x += order;
  x += "\" header_type=\"UInt64\">\n";
  x += "  <UnstructuredGrid>\n";
  x += "    <Piece NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" +
       std::to_string(nc) + "\">\n";
  x += "      <Points>\n";
  x += "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
       "format=\"appended\" offset=\"" +
       std::to_string(off_points) + "\"/>\n";
  x += "      </Points>\n";
  x += "      <Cells>\n";
  x += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"" +
       std::to_string(off_conn) + "\"/>\n";
  x += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"" +
       std::to_string(off_offsets) + "\"/>\n";
  x += "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" +
       std::to_string(off_types) + "\"/>\n";
  x += "      </Cells>\n";
  if (regions || faces) {
    x +=
        regions ? "      <CellData Scalars=\"region\">\n" : "      <CellData Scalars=\"marker\">\n";
    if (regions) {
      x += "        <DataArray type=\"Int32\" Name=\"region\" format=\"appended\" offset=\"" +
           std::to_string(off_region) + "\"/>\n";
    }
    if (faces) {
      x += "        <DataArray type=\"Int32\" Name=\"marker\" format=\"appended\" offset=\"" +
           std::to_string(off_marker) + "\"/>\n";
    }
    x += "      </CellData>\n";
  }
  x += "    </Piece>\n";
  x += "  </UnstructuredGrid>\n";
  x += "  <AppendedData encoding=\"raw\">\n   _";

  detail::AtomicFile out(path);
  out.write(x);
  std::string& b = out.buffer();

  append_raw(b, points_bytes);
  for (std::uint64_t i = 0; i < 3 * nv; ++i) {
    append_raw(b, mesh.coords[i]);
    out.maybe_flush();
  }
  append_raw(b, conn_bytes);
  for (TetId t = 0; t < slots; ++t) {
    if (!is_output(t)) continue;
    for (int i = 0; i < 4; ++i) append_raw(b, static_cast<std::int64_t>(mesh.vertex(t, i)));
    out.maybe_flush();
  }
  for (std::uint64_t i = 0; i < 3 * nf; ++i) {
    append_raw(b, static_cast<std::int64_t>(faces->tri[i]));
    out.maybe_flush();
  }
  append_raw(b, offsets_bytes);
  for (std::uint64_t c = 1; c <= nt; ++c) {
    append_raw(b, static_cast<std::int64_t>(4 * c));
    out.maybe_flush();
  }
  for (std::uint64_t i = 1; i <= nf; ++i) {
    append_raw(b, static_cast<std::int64_t>(4 * nt + 3 * i));
    out.maybe_flush();
  }
  append_raw(b, types_bytes);
  b.append(nt, static_cast<char>(kVtkTetra));
  b.append(nf, static_cast<char>(kVtkTriangle));
  out.maybe_flush();
  if (regions) {
    append_raw(b, region_bytes);
    for (TetId t = 0; t < slots; ++t) {
      if (!is_output(t)) continue;
      append_raw(b, static_cast<std::int32_t>(mesh.tet_region[t]));
      out.maybe_flush();
    }
    for (std::uint64_t i = 0; i < nf; ++i) {
      append_raw(b, std::int32_t{0});
      out.maybe_flush();
    }
  }
  if (faces) {
    append_raw(b, marker_bytes);
    for (std::uint64_t c = 0; c < nt; ++c) {
      append_raw(b, kTetMarker);
      out.maybe_flush();
    }
    for (std::uint64_t i = 0; i < nf; ++i) {
      append_raw(b, static_cast<std::int32_t>(faces->marker[i]));
      out.maybe_flush();
    }
  }
  out.write("\n  </AppendedData>\n</VTKFile>\n");
  out.commit();
}

}  // namespace delmesh::io
