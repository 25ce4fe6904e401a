/// The delmesh program: command-line parsing (CLI11) and the mapping of failures to one
/// `delmesh: error: ...` line and an exit code (docs/cli.md).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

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

}  // namespace

int main(int argc, char** argv) {
  using namespace delmesh::cli;
  CLI::App app{
      "delmesh: tetrahedral mesh generation (Delaunay, exact predicates).\n"
      "Run 'delmesh <command> --help' for a command's options."};
  app.set_version_flag("--version", std::string("delmesh ") + DELMESH_VERSION);
  // At most one command; "none" is reported after parsing, so that an unknown word is reported
  // as such ("not expected: frob") rather than as a missing command.
  app.require_subcommand(0, 1);

  DelaunayCommand del;
  CLI::App* del_cmd = app.add_subcommand(
      "delaunay", "Delaunay tetrahedralization of a point set (.node .xyz .txt .csv .pts .ply)");
  del_cmd->add_option("POINTS", del.input, "point file")->required();
  del_cmd->add_option("-o,--output", del.output,
                      "write the mesh: OUT.vtu, OUT.msh (Gmsh 4.1), OUT.mesh (Medit), OUT.node/OUT.ele "
                      "(both are written) or OUT.face (node, ele and boundary faces)");
  del_cmd->add_flag("--json", del.json, "print one JSON object instead of text");
  del_cmd
      ->add_option("--algorithm", del.algorithm,
                   have_front() ? "insert (Bowyer-Watson, default) or front (advancing front)"
                                : "insert (Bowyer-Watson, default); front is not in this build")
      ->check(CLI::IsMember({"insert", "front"}));
  del_cmd->add_flag("--check", del.check,
                    "run the validity checker (topology, orientation, Delaunay, hull)");

  DemoCommand demo;
  bool demo_no_check = false;
  CLI::App* demo_cmd = app.add_subcommand(
      "demo",
      "the built-in example: a graded point set of 200000 points, tetrahedralized, "
      "checked and reported");
  demo_cmd->add_option("-o,--output", demo.output_dir,
                       "directory for demo.vtu, demo.node and demo.ele (created if missing)");
  demo_cmd->add_option("--points", demo.points, "number of points (default 200000)")
      ->check(CLI::Range(std::size_t{4}, std::size_t{1} << 31));
  demo_cmd->add_flag("--json", demo.json, "print one JSON object instead of text");
  demo_cmd->add_flag("--no-check", demo_no_check, "skip the validity check");

  QualityCommand quality;
  CLI::App* quality_cmd =
      app.add_subcommand("quality", "quality report of a tetrahedral mesh (.node/.ele or .vtu)");
  quality_cmd->add_option("MESH", quality.input, "mesh file")->required();
  quality_cmd->add_flag("--json", quality.json, "print the report as one JSON object");

  ConvertCommand convert;
  CLI::App* convert_cmd = app.add_subcommand(
      "convert", "rewrite a tetrahedral mesh in another format (.node/.ele, .vtu; output also .face, "
      ".msh, .mesh)");
  convert_cmd->add_option("IN", convert.input, "mesh file")->required();
  convert_cmd->add_option("OUT", convert.output, "output file; its extension picks the format")
      ->required();

  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      throw CLI::RequiredError("A command (delaunay, demo, quality or convert)");
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*del_cmd) return run_delaunay(del);
    if (*demo_cmd) {
      demo.check = !demo_no_check;
      return run_demo(demo);
    }
    if (*quality_cmd) return run_quality(quality);
    if (*convert_cmd) return run_convert(convert);
  } catch (const Failure& f) {
    return fail(f.exit_code, f.message);
  } catch (const delmesh::io::ReadError& e) {
    return fail(kExitReadError, e.what());
  } catch (const delmesh::io::WriteError& e) {
    return fail(kExitWriteError, e.what());
  } catch (const delmesh::DegenerateInputError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitInternal, "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitInternal, std::string("internal error: ") + e.what());
  }
  return kExitOk;
}
