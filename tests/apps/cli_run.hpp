#pragma once
/// \file
/// Running the built `delmesh` binary from the CLI tests: shell quoting, reading files back,
/// exit code and captured output.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/temp_dir.hpp"

namespace delmesh::testing {

/// The whole file as a string (empty when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `s` in single quotes for /bin/sh.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

struct CliOutcome {
  int code = -1;  ///< exit code, -1 when the process did not exit normally
  std::string out, err;
};

/// Runs `delmesh args...` with stdin from `stdin_file`, in `cwd` when it is not empty; stdout
/// and stderr are captured in files beside `dir` and removed afterwards.
inline CliOutcome run_cli(const TempDir& dir, const std::vector<std::string>& args,
                          const std::string& stdin_file = "/dev/null",
                          const std::string& cwd = "") {
  std::string cmd = cwd.empty() ? "" : "cd " + shell_quote(cwd) + " && ";
  cmd += shell_quote(DELMESH_BINARY);
  for (const std::string& a : args) cmd.append(" ").append(shell_quote(a));
  const std::string base = dir.path().string();
  const std::string out = base + ".out", err = base + ".err";
  cmd.append(" <").append(shell_quote(stdin_file));
  cmd.append(" >").append(shell_quote(out));
  cmd.append(" 2>").append(shell_quote(err));
  const int status = std::system(cmd.c_str());
  CliOutcome r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

}  // namespace delmesh::testing
