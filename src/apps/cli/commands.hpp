#pragma once
/// \file
/// The subcommands of the delmesh program. Each returns the exit code or throws Failure (or
/// io::ReadError / io::WriteError, which main() maps to exit codes).

#include <cstddef>
#include <string>
#include <vector>

namespace delmesh::cli {

struct DelaunayCommand {
  std::string input;   ///< point file (.node .xyz .txt .csv .pts .ply)
  std::string output;  ///< mesh file (.node/.ele/.face, .vtu, .msh, .mesh); empty: write nothing
  std::string algorithm = "insert";  ///< "insert" (Bowyer–Watson) or "front"
  bool json = false;                 ///< one JSON object instead of text
  bool check = false;                ///< run the validity checker on the result
};
int run_delaunay(const DelaunayCommand& command);

struct MeshCommand {
  std::vector<std::string> inputs;        ///< boundary descriptions, appended into one Plc
  std::vector<std::string> outputs;       ///< mesh files (.vtu, .msh, .mesh, .node/.ele/.face)
  std::string fill = "insert";            ///< "insert" or "front"
  double feature_angle = 0;               ///< MeshOptions::feature_angle_degrees
  std::size_t max_steiner = 0;            ///< MeshOptions::max_steiner_points (0: automatic)
  std::vector<std::string> extra;         ///< TetGen .node files of extra points (-i)
  bool json = false;                      ///< one JSON object instead of text
  bool check = false;                     ///< run check_mesh_conformity on the result
  bool quiet = false;                     ///< no progress lines on stderr
  bool check_input_intersections = true;  ///< PlcCheckOptions::check_intersections
  double radius_edge = 0;                 ///< refinement bound (RefineOptions); 0: no refinement
  double max_volume = -1;                 ///< refinement volume bound; negative: none
  bool improve = true;                    ///< improvement after refinement (--no-improve)
  bool delaunay = false;                  ///< keep the Delaunay property: no improvement
  double min_dihedral = 15;               ///< improvement target, degrees (--min-dihedral)
  double improve_time = -1;               ///< improvement budget, seconds; negative: none
  std::string size_file;                  ///< TetGen .mtr: target edge length per input point
  double sliver_angle = 0;                ///< RefineOptions::sliver_dihedral_degrees
  /// Refuse non-planar polygons of surface formats rather than split them into triangles.
  bool strict_planar = false;
};
int run_mesh(const MeshCommand& command);

struct DemoCommand {
  std::string output_dir = "out";  ///< empty: write nothing
  std::string fill = "insert";
  bool json = false;
  bool check = true;
  bool quiet = false;
  std::string poly;            ///< also write the transistor's PLC as a TetGen .poly file here
  double radius_edge = 1.414;  ///< refinement bound (TetGen's -q1.414); 0: no refinement
  double max_volume = -1;      ///< refinement volume bound; negative: none
  bool improve = true;         ///< improvement after refinement (--no-improve / --delaunay)
};
int run_demo(const DemoCommand& command);

struct QualityCommand {
  std::string input;  ///< .node/.ele/.face, .vtu, .msh or .mesh
  bool json = false;
  std::string svg;  ///< also draw the histograms into this SVG file; empty: none
};
int run_quality(const QualityCommand& command);

struct ConvertCommand {
  std::string input;   ///< .node/.ele/.face, .vtu, .msh or .mesh
  std::string output;  ///< .node/.ele/.face, .vtu, .msh or .mesh
};
int run_convert(const ConvertCommand& command);

struct InfoCommand {
  std::string input;  ///< any mesh file io::read_mesh reads
  bool json = false;
};
int run_info(const InfoCommand& command);

/// `delmesh --version`: version, compiler, build type, native or portable, sanitizers.
std::string version_text();

struct TriangulateCommand {
  std::string input;                 ///< .poly or .node (2D); empty with demo
  std::vector<std::string> outputs;  ///< .node/.ele/.poly/.edge, .vtu, .msh, .svg
  bool demo = false;                 ///< the MOS transistor's cross-section instead of input
  bool quality = false;              ///< -q
  double min_angle = 20.7;           ///< -q ANGLE, degrees
  bool area = false;                 ///< -a given
  double max_area = -1;              ///< -a AREA; -a alone: the regions' own bounds
  bool conforming = false;           ///< -D
  bool convex_hull = false;          ///< -c
  std::size_t max_steiner = 0;       ///< -S
  bool off_centers = true;           ///< --no-offcenters clears it
  std::string quality_svg;           ///< angle histograms as SVG
  bool json = false;
  bool check = false;
};
int run_triangulate(const TriangulateCommand& command);

}  // namespace delmesh::cli
