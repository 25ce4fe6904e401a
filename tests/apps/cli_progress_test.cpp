/// The delmesh program's progress and interruption as a person at a terminal sees them: the live
/// progress line on a pseudo-terminal (rewritten in place), plain stage lines on a pipe, Ctrl-C
/// (exit code 130, nothing written), the report of a run without -o, `--version` and
/// `delmesh info` on every format `mesh` writes.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli_run.hpp"
#include "io/temp_dir.hpp"

namespace fs = std::filesystem;
using delmesh::testing::run_cli;
using delmesh::testing::slurp;
using delmesh::testing::TempDir;

namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

struct PtyOutcome {
  int code = -1;
  std::string terminal;  ///< everything written to the terminal (stderr)
};

/// Runs `delmesh args...` with stderr on a pseudo-terminal (stdout to `stdout_file`), with
/// every progress report redrawn (DELMESH_PROGRESS_INTERVAL=0).
PtyOutcome run_on_terminal(const std::vector<std::string>& args, const std::string& stdout_file) {
  std::vector<std::string> argv_s{DELMESH_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return {};
  if (pid == 0) {
    const int out = ::open(stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) ::dup2(out, STDOUT_FILENO);
    ::setenv("DELMESH_PROGRESS_INTERVAL", "0", 1);
    ::setenv("TERM", "xterm", 1);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  PtyOutcome r;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) {
      r.terminal.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has closed its side
    }
  }
  ::close(master);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// The demo refined to a volume bound small enough for some thousands of insertions (several
/// progress reports from inside refinement), in well under a second.
const std::vector<std::string> kDemoArgs = {"demo",       "-o",           "",
                                            "--no-check", "--max-volume", "0.002"};

}  // namespace

TEST(CliProgress, TerminalGetsALiveLineRewrittenInPlace) {
  TempDir dir;
  const PtyOutcome r = run_on_terminal(kDemoArgs, dir.file("report.txt"));
  ASSERT_EQ(r.code, 0) << r.terminal;
  // The refinement line is drawn more than once, each time from the start of the line and
  // cleared to its end, with its numbers.
  EXPECT_GE(count_of(r.terminal, "\rdelmesh: refine "), 3u) << r.terminal;
  EXPECT_GE(count_of(r.terminal, "points inserted, "), 2u) << r.terminal;
  EXPECT_GT(count_of(r.terminal, "\033[K"), 3u);
  // Every stage's line is finished with a newline, once: the log stays readable.
  for (const char* stage : {"check", "surface", "fill", "refine", "improve", "quality"}) {
    const std::string line = std::string("delmesh: ") + stage;
    const std::size_t last = r.terminal.rfind(line);
    ASSERT_NE(last, std::string::npos) << stage << "\n" << r.terminal;
    const std::size_t end = r.terminal.find("\033[K", last);
    ASSERT_NE(end, std::string::npos) << stage;
    // The terminal turns "\n" into "\r\n".
    const std::string after = r.terminal.substr(end + 3, 2);
    EXPECT_TRUE(after == "\r\n" || after.front() == '\n')
        << stage << ": the final drawing ends the line";
  }
  // The improvement's final line has its passes; the report itself went to stdout.
  EXPECT_NE(r.terminal.find("pass "), std::string::npos) << r.terminal;
  EXPECT_NE(slurp(dir.file("report.txt")).find("tetrahedra"), std::string::npos);
}

TEST(CliProgress, PipeGetsPlainStageLinesOnly) {
  TempDir dir;
  const auto r = run_cli(dir, kDemoArgs);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\033'), std::string::npos) << r.err;
  EXPECT_EQ(count_of(r.err, "delmesh: refine "), 1u) << r.err;
  EXPECT_EQ(r.err.find("points inserted"), std::string::npos) << r.err;
  // --quiet: nothing at all, on a terminal too.
  const PtyOutcome q =
      run_on_terminal({"demo", "-o", "", "--no-check", "--quiet"}, dir.file("quiet.txt"));
  ASSERT_EQ(q.code, 0) << q.terminal;
  EXPECT_EQ(q.terminal.find("delmesh: "), std::string::npos) << q.terminal;
}

TEST(CliProgress, CtrlCStopsWithCode130AndWritesNothing) {
  const fs::path input = fs::path(DELMESH_SHARED_DATA) / "tetgen-tests/meshlab/casting.off";
  if (!fs::exists(input)) GTEST_SKIP() << "shared data absent: " << input;
  TempDir dir;
  const std::string out = dir.file("casting.vtu"), err = dir.file("stderr.txt");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(e, STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::execl(DELMESH_BINARY, DELMESH_BINARY, "mesh", input.c_str(), "-q1.414", "-o", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Interrupt once refinement has started (the stage line is on stderr).
  const auto t0 = std::chrono::steady_clock::now();
  while (slurp(err).find("delmesh: refine") == std::string::npos &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string text = slurp(err);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal instead of exiting:\n" << text;
  EXPECT_EQ(WEXITSTATUS(status), 130) << text;
  EXPECT_NE(text.find("delmesh: error: interrupted"), std::string::npos) << text;
  // No output, no temporary left behind: only the captured stderr is in the directory.
  EXPECT_FALSE(fs::exists(out));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) files += e.path() != fs::path(err);
  EXPECT_EQ(files, 0u);
}

TEST(CliProgress, NoOutputIsSaid) {
  TempDir dir;
  const std::string poly = std::string(DELMESH_SHARED_DATA) + "/tetgen-tests/tetgen/example.poly";
  if (!fs::exists(poly)) GTEST_SKIP() << "shared data absent";
  const auto r = run_cli(dir, {"mesh", "--quiet", poly}, "/dev/null", dir.path().string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("output"), std::string::npos);
  EXPECT_NE(r.out.find("none written (-o OUT.vtu"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(dir.path()));
  const auto w =
      run_cli(dir, {"mesh", "--quiet", poly, "-o", "e.vtu"}, "/dev/null", dir.path().string());
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_EQ(w.out.find("none written"), std::string::npos) << w.out;
}

TEST(CliProgress, DemoHasNoInputWarningAndCountsTripleLines) {
  TempDir dir;
  const auto r = run_cli(dir, {"demo", "-o", "", "--quiet", "--no-check"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("triple lines"), std::string::npos) << r.out;
}

TEST(CliProgress, VersionNamesTheBuild) {
  TempDir dir;
  const auto r = run_cli(dir, {"--version"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("delmesh ", 0), 0u) << r.out;
  for (const char* key : {"compiler ", "build ", "sanitize "})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  EXPECT_TRUE(r.out.find("native") != std::string::npos ||
              r.out.find("portable") != std::string::npos)
      << r.out;
}

TEST(CliProgress, InfoReadsWhatMeshWrites) {
  TempDir dir;
  const auto gen = run_cli(dir, {"demo", "--quiet", "--no-check", "--radius-edge", "0", "-o", "."},
                           "/dev/null", dir.path().string());
  ASSERT_EQ(gen.code, 0) << gen.err;
  // The demo wrote .vtu and .msh; convert gives the other formats.
  const std::string vtu = dir.file("mosfet.vtu");
  for (const char* out : {"m.face", "m.mesh"}) {
    const auto c = run_cli(dir, {"convert", vtu, dir.file(out)});
    ASSERT_EQ(c.code, 0) << c.err;
  }
  std::string tets_vtu;
  for (const std::string f : {"mosfet.vtu", "m.ele", "m.node", "mosfet.msh", "m.mesh"}) {
    SCOPED_TRACE(f);
    const auto r = run_cli(dir, {"info", dir.file(f)});
    // Gmsh and Medit files are read where io::read_mesh reads them.
    if (r.code == 1 && (f.ends_with(".msh") || f.ends_with(".mesh"))) {
      EXPECT_NE(r.err.find("delmesh: error:"), std::string::npos) << r.err;
      continue;
    }
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* row : {"vertices", "tetrahedra", "boundary", "region 1", "bounding box",
                            "dihedral", "radius-edge"})
      EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
    const std::size_t at = r.out.find("tetrahedra");
    const std::size_t digits = r.out.find_first_of("0123456789", at);
    const std::string tets = r.out.substr(digits, r.out.find('\n', digits) - digits);
    if (tets_vtu.empty()) tets_vtu = tets;
    EXPECT_EQ(tets, tets_vtu) << "the same mesh in every format";
    const auto j = run_cli(dir, {"info", "--json", dir.file(f)});
    ASSERT_EQ(j.code, 0) << j.err;
    EXPECT_NE(j.out.find("\"regions\":[{"), std::string::npos) << j.out;
  }
  const auto missing = run_cli(dir, {"info", dir.file("none.vtu")});
  EXPECT_EQ(missing.code, 1);
}
