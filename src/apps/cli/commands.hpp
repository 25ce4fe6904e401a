#pragma once
/// \file
/// The subcommands of the delmesh program. Each returns the exit code or throws Failure (or
/// io::ReadError / io::WriteError, which main() maps to exit codes).

#include <cstddef>
#include <string>

namespace delmesh::cli {

struct DelaunayCommand {
  std::string input;                 ///< point file (.node .xyz .txt .csv .pts .ply)
  std::string output;                ///< mesh file (.node/.ele/.face, .vtu, .msh, .mesh); empty: write nothing
  std::string algorithm = "insert";  ///< "insert" (Bowyer–Watson) or "front"
  bool json = false;                 ///< one JSON object instead of text
  bool check = false;                ///< run the validity checker on the result
};
int run_delaunay(const DelaunayCommand& command);

struct DemoCommand {
  std::string output_dir;  ///< empty: write nothing
  std::size_t points = 200000;
  bool json = false;
  bool check = true;
};
int run_demo(const DemoCommand& command);

struct QualityCommand {
  std::string input;  ///< .node/.ele or .vtu
  bool json = false;
};
int run_quality(const QualityCommand& command);

struct ConvertCommand {
  std::string input;   ///< .node/.ele or .vtu
  std::string output;  ///< .node/.ele or .vtu
};
int run_convert(const ConvertCommand& command);

/// Whether `--algorithm front` is available in this build.
bool have_front();

}  // namespace delmesh::cli
