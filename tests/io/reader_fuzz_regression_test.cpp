// Inputs the reader fuzzers (bench/fuzz) found, kept in tests/data/fuzz/ as regressions: each
// file is named <reader>-<what>.<ext> and must be refused with an io::ReadError whose message
// starts with `file:line: ` (line 0 for binary data), never crash, hang or throw anything else.

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/points.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/io/read_sizes.hpp"

namespace fs = std::filesystem;

TEST(ReaderFuzzRegressions, EachInputIsACleanReadError) {
  using Read = std::function<void(const std::string&)>;
  const std::map<std::string, Read> readers = {
      {"plc", [](const std::string& p) { (void)delmesh::io::read_plc(p); }},
      {"points", [](const std::string& p) { (void)delmesh::io::read_points(p); }},
      {"mesh", [](const std::string& p) { (void)delmesh::io::read_mesh(p); }},
      {"sizes", [](const std::string& p) { (void)delmesh::io::read_sizes(p); }},
  };
  // Where the fault was the message rather than a crash, the message that is right.
  const std::map<std::string, std::string> expected = {
      {"points-qhull-count-wraps.xyz", ":2: qhull format: 6148914691236517206 points announced"},
  };
  const fs::path dir = fs::path(DELMESH_TEST_DATA) / "fuzz";
  if (!fs::exists(dir)) GTEST_SKIP() << "no regression inputs in " << dir;
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name == "README.md") continue;
    const std::string kind = name.substr(0, name.find('-'));
    auto it = readers.find(kind);
    ASSERT_NE(it, readers.end()) << name << ": expected a name <plc|points|mesh|sizes>-...";
    ++files;
    const std::string path = entry.path().string();
    try {
      it->second(path);
      ADD_FAILURE() << name << ": read without an error";
    } catch (const delmesh::io::ReadError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
      // "path:LINE: ...": a colon, a line number, a colon and a space.
      const std::string rest = what.substr(path.size());
      std::size_t digits = 1;
      while (digits < rest.size() && std::isdigit(static_cast<unsigned char>(rest[digits])))
        ++digits;
      EXPECT_TRUE(rest.size() > digits + 1 && rest[0] == ':' && digits > 1 &&
                  rest.compare(digits, 2, ": ") == 0)
          << what;
      if (auto want = expected.find(name); want != expected.end()) {
        EXPECT_NE(what.find(want->second), std::string::npos) << what;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": " << typeid(e).name() << ": " << e.what();
    }
  }
}
