/// The delmesh program: command-line parsing (CLI11) and the mapping of failures to one
/// `delmesh: error: ...` line and an exit code (docs/cli.md).

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/report.hpp"
#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/io/error.hpp"

namespace {

int fail(int code, const std::string& message) {
  std::fflush(stdout);
  std::fprintf(stderr, "delmesh: error: %s\n", message.c_str());
  return code;
}

/// Whether `word` is a whole number in floating-point syntax (a radius-edge ratio).
bool is_number(const std::string& word) {
  if (word.empty()) return false;
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  return end == word.c_str() + word.size() && std::isfinite(value);
}

/// The command line with `mesh`'s `-q [RATIO]` made unambiguous for CLI11: a `-q` followed by a
/// word that parses as a number takes that word as its ratio; any other `-q` (followed by an
/// input file, another option or nothing) gets TetGen's default 2.0. So `-q 1.414 IN`,
/// `-q1.414 IN`, `IN -q 1.414`, `IN -q` and `-q IN` all mean what they say. Words after `--`
/// are left alone. Returned in the reversed order CLI11's parse(vector) expects.
std::vector<std::string> mesh_q_normalized(int argc, char** argv) {
  std::vector<std::string> words(argv + 1, argv + argc), out;
  bool in_mesh = false, seen_command = false, after_dashes = false;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    // The command is the first word that is not an option (the program's own options take no
    // values).
    if (!in_mesh && !seen_command && !w.empty() && w[0] != '-') {
      seen_command = true;
      in_mesh = w == "mesh";
    }
    if (in_mesh && w == "--") after_dashes = true;
    if (in_mesh && !after_dashes && w == "-q") {
      out.push_back(w);
      if (i + 1 < words.size() && is_number(words[i + 1])) {
        out.push_back(words[++i]);
      } else {
        out.push_back("2");
      }
      continue;
    }
    out.push_back(w);
  }
  return {out.rbegin(), out.rend()};
}

/// `-q RATIO` (always with a value once mesh_q_normalized has run) against `--radius-edge`.
void apply_q(delmesh::cli::MeshCommand& mesh, double ratio) {
  if (mesh.radius_edge > 0 && mesh.radius_edge != ratio) {
    throw CLI::ValidationError("-q", "-q and --radius-edge give different ratios; give one");
  }
  if (!(ratio > 0)) throw CLI::ValidationError("-q", "the ratio must be positive");
  mesh.radius_edge = ratio;
}

/// Triangle-style optional values (`-q`, `-q30`, `-q 30`; `-a`, `-a0.1`): the number when the
/// word is one; otherwise the word is the input file (CLI11 hands an optional value the next
/// word) and the switch stands alone.
bool optional_number(const std::vector<std::string>& values, double& number, std::string& input,
                     const char* name) {
  const std::string v = values.empty() ? std::string() : values.front();
  if (v.empty()) return false;
  std::size_t used = 0;
  try {
    number = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == v.size()) return true;
  if (!input.empty()) {
    throw CLI::ValidationError(name, std::string("expected a number, got '") + v + "'");
  }
  input = v;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace delmesh::cli;
  CLI::App app{
      "delmesh: tetrahedral mesh generation (Delaunay, exact predicates).\n"
      "Run 'delmesh <command> --help' for a command's options."};
  app.set_version_flag("--version", version_text());
  // At most one command; "none" is reported after parsing, so that an unknown word is reported
  // as such ("not expected: frob") rather than as a missing command.
  app.require_subcommand(0, 1);

  DelaunayCommand del;
  CLI::App* del_cmd = app.add_subcommand(
      "delaunay", "Delaunay tetrahedralization of a point set (.node .xyz .txt .csv .pts .ply)");
  del_cmd->add_option("POINTS", del.input, "point file")->required();
  del_cmd->add_option(
      "-o,--output", del.output,
      "write the mesh: OUT.vtu, OUT.msh (Gmsh 4.1), OUT.mesh (Medit), OUT.node/OUT.ele "
      "(both are written) or OUT.face (node, ele and boundary faces)");
  del_cmd->add_flag("--json", del.json, "print one JSON object instead of text");
  del_cmd
      ->add_option("--algorithm", del.algorithm,
                   "insert (Bowyer-Watson, default) or front (advancing front)")
      ->check(CLI::IsMember({"insert", "front"}));
  del_cmd->add_flag("--check", del.check,
                    "run the validity checker (topology, orientation, Delaunay, hull)");

  MeshCommand mesh;
  bool mesh_no_check_input = false;
  CLI::App* mesh_cmd = app.add_subcommand(
      "mesh",
      "boundary-conforming Delaunay tetrahedral mesh of a boundary description (.poly .smesh .off "
      ".stl .ply .obj .mesh); several files are meshed together");
  // IN is required, checked after parsing, so that a missing input is reported after -q's value.
  mesh_cmd->add_option("IN", mesh.inputs, "boundary description file(s)");
  mesh_cmd->add_option(
      "-o,--output", mesh.outputs,
      "write the mesh (may be repeated): OUT.vtu (with the boundary triangles), "
      "OUT.msh (Gmsh 4.1), OUT.mesh (Medit), OUT.node/OUT.ele/OUT.face (all three)");
  mesh_cmd
      ->add_option("--fill", mesh.fill,
                   "insert (keep the Delaunay tets, default) or front "
                   "(advancing front from the surface)")
      ->check(CLI::IsMember({"insert", "front"}));
  mesh_cmd
      ->add_option("--feature-angle", mesh.feature_angle,
                   "facets within DEG degrees of flat are treated as one patch (default 0: "
                   "only exactly coplanar facets)")
      ->check(CLI::Range(0.0, 90.0));
  mesh_cmd->add_option("--max-steiner", mesh.max_steiner,
                       "limit on Steiner points of the conforming surface (default 0: "
                       "automatic, max(20000, 20 x (points + facets)))");
  mesh_cmd->add_option("--extra", mesh.extra,
                       "TetGen .node file of extra points the mesh must "
                       "contain (TetGen -i; may be repeated)");
  mesh_cmd->add_flag("--json", mesh.json, "print one JSON object instead of text");
  mesh_cmd->add_flag("--check", mesh.check,
                     "run the conformity checker (Delaunay, surface, interfaces, facet coverage, "
                     "region volumes)");
  mesh_cmd->add_flag("--quiet", mesh.quiet, "no progress lines on standard error");
  mesh_cmd
      ->add_option("--radius-edge", mesh.radius_edge,
                   "Delaunay refinement until every tet's radius-edge ratio is at most R (TetGen "
                   "-q; R >= 1.1; default: no refinement)")
      ->check(CLI::NonNegativeNumber);
  double mesh_q = 0;
  CLI::Option* q_opt =
      mesh_cmd
          ->add_option("-q", mesh_q,
                       "TetGen's -q: the same as --radius-edge RATIO (default 2.0 when no number "
                       "follows: -q, -q1.414, -q 1.414, before or after the inputs)")
          ->type_name("[RATIO]");
  mesh_cmd->add_option("--max-volume", mesh.max_volume,
                       "Delaunay refinement until no tet is larger than V (TetGen -a)");
  mesh_cmd
      ->add_option("--min-dihedral", mesh.min_dihedral,
                   "target of the improvement after refinement: smallest dihedral angle, "
                   "degrees (default 15)")
      ->check(CLI::Range(0.0, 70.5));
  mesh_cmd->add_option("--improve-time", mesh.improve_time,
                       "time budget of the improvement, seconds (default: none)");
  bool mesh_no_improve = false;
  mesh_cmd->add_flag("--no-improve", mesh_no_improve,
                     "skip the improvement (flips, edge removal, smoothing, perturbation) that "
                     "follows refinement");
  mesh_cmd->add_flag("--delaunay", mesh.delaunay,
                     "keep the Delaunay property: refine, but do not improve");
  mesh_cmd
      ->add_option("--size", mesh.size_file,
                   "target edge length H everywhere (a positive number), or target edge lengths "
                   "one per input point (TetGen .mtr: '<count> 1', then one size per line; 0 = "
                   "none there); refines until every tet's longest edge is at most the mean "
                   "target of its vertices")
      ->type_name("H|FILE");
  mesh_cmd
      ->add_option("--sliver-angle", mesh.sliver_angle,
                   "sliver-aware refinement: also split tets whose smallest dihedral angle is "
                   "below DEG where their circumcentre goes in as it is (default 0: off)")
      ->check(CLI::Range(0.0, 70.5));
  mesh_cmd->add_flag("--strict-planar", mesh.strict_planar,
                     "refuse polygons of .off/.obj/.ply/.stl/.mesh files whose vertices are not "
                     "exactly coplanar (default: split them into triangles of their vertices, "
                     "with a warning)");
  mesh_cmd->add_flag("--no-check-input", mesh_no_check_input,
                     "skip the facet intersection test of the input check (faster; an input "
                     "whose facets cross then fails later, in the surface stage)");

  DemoCommand demo;
  bool demo_no_check = false;
  CLI::App* demo_cmd = app.add_subcommand(
      "demo",
      "the built-in example: a MOS transistor (substrate, source and drain wells, gate oxide, "
      "gate) meshed, checked and reported");
  demo_cmd->add_option("-o,--output", demo.output_dir,
                       "directory for mosfet.vtu and mosfet.msh (default out; created if missing)");
  demo_cmd->add_option("--fill", demo.fill, "insert (default) or front")
      ->check(CLI::IsMember({"insert", "front"}));
  demo_cmd->add_flag("--json", demo.json, "print one JSON object instead of text");
  demo_cmd->add_flag("--no-check", demo_no_check, "skip the conformity check");
  demo_cmd->add_flag("--quiet", demo.quiet, "no progress lines on standard error");
  demo_cmd
      ->add_option("--radius-edge", demo.radius_edge,
                   "refine until every tet's radius-edge ratio is at most R (default 1.414; "
                   "0: the unrefined conforming mesh)")
      ->check(CLI::NonNegativeNumber);
  bool demo_no_improve = false, demo_delaunay = false;
  demo_cmd->add_flag("--no-improve", demo_no_improve, "skip the improvement after refinement");
  demo_cmd->add_flag("--delaunay", demo_delaunay,
                     "keep the Delaunay property: refine, but do not improve");
  demo_cmd->add_option("--max-volume", demo.max_volume, "refine until no tet is larger than V");
  demo_cmd->add_option(
      "--poly", demo.poly,
      "also write the transistor as a TetGen .poly file (input for other meshers)");

  QualityCommand quality;
  CLI::App* quality_cmd = app.add_subcommand(
      "quality", "quality report of a tetrahedral mesh (.node/.ele/.face, .vtu, .msh, .mesh)");
  quality_cmd->add_option("MESH", quality.input, "mesh file")->required();
  quality_cmd->add_flag("--json", quality.json, "print the report as one JSON object");
  quality_cmd->add_option("--svg", quality.svg,
                          "also write the dihedral-angle and radius-edge histograms as an SVG");

  ConvertCommand convert;
  CLI::App* convert_cmd = app.add_subcommand(
      "convert",
      "rewrite a tetrahedral mesh in another format (.node/.ele/.face, .vtu, .msh, .mesh), "
      "keeping regions and boundary markers");
  convert_cmd->add_option("IN", convert.input, "mesh file")->required();
  convert_cmd->add_option("OUT", convert.output, "output file; its extension picks the format")
      ->required();

  InfoCommand info;
  CLI::App* info_cmd = app.add_subcommand(
      "info", "counts, regions, markers, bounding box and quality of a mesh file");
  info_cmd->add_option("MESH", info.input, "mesh file")->required();
  info_cmd->add_flag("--json", info.json, "print one JSON object instead of text");

  TriangulateCommand tri;
  std::vector<std::string> tri_q, tri_a;
  bool tri_no_offcenters = false;
  CLI::App* tri_cmd = app.add_subcommand(
      "triangulate",
      "2D quality triangulation of a planar straight-line graph (Triangle's .poly/.node; "
      "docs/mesh2d.md)");
  tri_cmd->add_option("IN", tri.input, "IN.poly or IN.node (2D)");
  tri_cmd->add_option("-o,--output", tri.outputs,
                      "write the mesh (may be repeated): OUT.node (with .ele, .poly, .edge), "
                      "OUT.vtu, OUT.msh (Gmsh 2.2, physical groups), OUT.svg (picture)");
  CLI::Option* tri_q_opt =
      tri_cmd
          ->add_option("-q", tri_q,
                       "quality: smallest angle ANGLE degrees (default 20.7; up to ~34)")
          ->expected(0, 1)
          ->type_name("[ANGLE]");
  CLI::Option* tri_a_opt =
      tri_cmd->add_option("-a", tri_a, "largest triangle area AREA; without AREA: the regions' own")
          ->expected(0, 1)
          ->type_name("[AREA]");
  tri_cmd->add_flag("-D", tri.conforming, "conforming Delaunay: every triangle Delaunay");
  tri_cmd->add_flag("-c", tri.convex_hull,
                    "keep the triangles between the segments and the convex hull");
  tri_cmd->add_option("-S", tri.max_steiner,
                      "at most N Steiner points (default: no practical limit)");
  tri_cmd->add_flag("--no-offcenters", tri_no_offcenters,
                    "insert circumcentres instead of Ungor's off-centres");
  tri_cmd->add_option("--quality-svg", tri.quality_svg, "write the angle histograms as an SVG");
  tri_cmd->add_flag("--demo", tri.demo,
                    "the built-in MOS transistor cross-section (substrate, wells, oxide, gate; "
                    "contacts as segment markers) instead of IN, refined to 30 degrees");
  tri_cmd->add_flag("--json", tri.json, "print one JSON object instead of text");
  tri_cmd->add_flag(
      "--check", tri.check,
      "run the validity checker (orientation, constrained Delaunay, segments covered, "
      "areas)");

  try {
    // As parse(argc, argv) would, so usage messages name the program as it was called.
    if (argc > 0) app.name(argv[0]);
    app.parse(mesh_q_normalized(argc, argv));
    if (app.get_subcommands().empty()) {
      throw CLI::RequiredError(
          "A command (mesh, demo, delaunay, triangulate, quality, convert or info)");
    }
    if (*mesh_cmd) {
      if (q_opt->count() > 0) apply_q(mesh, mesh_q);
      if (mesh.inputs.empty()) throw CLI::RequiredError("IN");
    }
    if (*tri_cmd) {
      if (tri.demo) tri.min_angle = 30;
      double value = 0;
      if (tri_q_opt->count() > 0) {
        tri.quality = true;
        if (optional_number(tri_q, value, tri.input, "-q")) tri.min_angle = value;
      }
      if (tri_a_opt->count() > 0) {
        tri.area = true;
        if (optional_number(tri_a, value, tri.input, "-a")) {
          if (!(value > 0)) throw CLI::ValidationError("-a", "the area must be positive");
          tri.max_area = value;
        }
      }
      tri.off_centers = !tri_no_offcenters;
      if (tri.input.empty() && !tri.demo) throw CLI::RequiredError("IN (or --demo)");
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*del_cmd) return run_delaunay(del);
    if (*mesh_cmd) {
      mesh.check_input_intersections = !mesh_no_check_input;
      mesh.improve = !mesh_no_improve && !mesh.delaunay;
      return run_mesh(mesh);
    }
    if (*demo_cmd) {
      demo.check = !demo_no_check;
      demo.improve = !demo_no_improve && !demo_delaunay;
      return run_demo(demo);
    }
    if (*quality_cmd) return run_quality(quality);
    if (*convert_cmd) return run_convert(convert);
    if (*info_cmd) return run_info(info);
    if (*tri_cmd) return run_triangulate(tri);
  } catch (const Failure& f) {
    return fail(f.exit_code, f.message);
  } catch (const delmesh::io::ReadError& e) {
    return fail(kExitReadError, e.what());
  } catch (const delmesh::io::WriteError& e) {
    return fail(kExitWriteError, e.what());
  } catch (const delmesh::DegenerateInputError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const delmesh::Error& e) {
    switch (e.kind()) {
      case delmesh::ErrorKind::Read:
        return fail(kExitReadError, e.what());
      case delmesh::ErrorKind::Write:
        return fail(kExitWriteError, e.what());
      case delmesh::ErrorKind::Cancelled:
        return fail(kExitInterrupted, "interrupted; no output written");
      case delmesh::ErrorKind::Internal:
        return fail(kExitInternal, std::string("internal error: ") + e.what());
      default:
        return fail(kExitBadInput, e.what());
    }
  } catch (const std::bad_alloc&) {
    return fail(kExitInternal, "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitInternal, std::string("internal error: ") + e.what());
  }
  return kExitOk;
}
