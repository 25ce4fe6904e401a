/// libFuzzer harness for one delmesh reader, chosen at compile time by DELMESH_FUZZ_READER
/// (see CMakeLists.txt beside this file). The readers take a path, so each input is written to a
/// file with the reader's extension in a private temporary directory and read back.
///
/// A reader may only return or throw io::ReadError. Anything else is a finding: another
/// exception escapes (libFuzzer reports it as a crash, "deadly signal"), a sanitizer trips, an
/// input runs past the -timeout, or memory leaks at exit.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/points.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/io/read_sizes.hpp"

namespace {

struct Reader {
  const char* extension;
  void (*read)(const std::string& path);
};

// clang-format off
#define DELMESH_READERS(X)                                                                  \
  X(off,         ".off",   [](const std::string& p) { (void)delmesh::io::read_off(p); })     \
  X(obj,         ".obj",   [](const std::string& p) { (void)delmesh::io::read_obj(p); })     \
  X(stl,         ".stl",   [](const std::string& p) { (void)delmesh::io::read_stl(p); })     \
  X(ply,         ".ply",   [](const std::string& p) { (void)delmesh::io::read_ply_surface(p); }) \
  X(ply_points,  ".ply",   [](const std::string& p) { (void)delmesh::io::read_ply_points(p); })  \
  X(poly,        ".poly",  [](const std::string& p) { (void)delmesh::io::read_poly(p); })    \
  X(smesh,       ".smesh", [](const std::string& p) { (void)delmesh::io::read_smesh(p); })   \
  X(medit_plc,   ".mesh",  [](const std::string& p) { (void)delmesh::io::read_medit(p); })   \
  X(node_points, ".node",  [](const std::string& p) { (void)delmesh::io::read_node_points(p); }) \
  X(xyz,         ".xyz",   [](const std::string& p) { (void)delmesh::io::read_xyz_points(p); })  \
  X(mtr,         ".mtr",   [](const std::string& p) { (void)delmesh::io::read_sizes(p); })   \
  X(ele,         ".ele",   [](const std::string& p) { (void)delmesh::io::read_tetgen(p); })  \
  X(vtu,         ".vtu",   [](const std::string& p) { (void)delmesh::io::read_vtu(p); })     \
  X(msh,         ".msh",   [](const std::string& p) { (void)delmesh::io::read_mesh(p); })    \
  X(medit_mesh,  ".mesh",  [](const std::string& p) { (void)delmesh::io::read_mesh(p); })
// clang-format on

#define DELMESH_READER_ENTRY(name, ext, fn) \
  if (std::string(#name) == DELMESH_FUZZ_READER) return Reader{ext, fn};

Reader reader() {
  DELMESH_READERS(DELMESH_READER_ENTRY)
  std::fprintf(stderr, "unknown reader %s\n", DELMESH_FUZZ_READER);
  std::abort();
}

/// The directory and file the inputs go to; for .ele, a fixed .node of four points beside it.
struct Workspace {
  Reader r = reader();
  std::filesystem::path dir;
  std::string file;
  Workspace() {
    dir = std::filesystem::temp_directory_path() /
          ("delmesh-fuzz-" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(dir);
    file = (dir / "in").string() + r.extension;
    if (std::string(r.extension) == ".ele") {
      std::ofstream node((dir / "in.node").string());
      node << "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n";
    }
  }
  ~Workspace() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Workspace ws;
  {
    std::ofstream out(ws.file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    ws.r.read(ws.file);
  } catch (const delmesh::io::ReadError&) {
  }
  return 0;
}
