// TetGen .mtr size files: values, comments, and every malformed case naming the line.

#include "delmesh/io/read_sizes.hpp"

#include <gtest/gtest.h>

#include <string>

#include "delmesh/io/error.hpp"
#include "io/temp_dir.hpp"

namespace delmesh::io {
namespace {

TEST(ReadSizes, ValuesAndComments) {
  testing::TempDir dir;
  const auto sizes = read_sizes(dir.write("a.mtr", "# sizes\n3 1\n0.5\n  0.25 # fine\n\n-1\n"));
  ASSERT_EQ(sizes.size(), 3u);
  EXPECT_EQ(sizes[0], 0.5);
  EXPECT_EQ(sizes[1], 0.25);
  EXPECT_EQ(sizes[2], -1);
  EXPECT_EQ(read_sizes(dir.write("b.mtr", "1\n2e-3\n")).at(0), 2e-3);
}

TEST(ReadSizes, MalformedFilesNameTheLine) {
  testing::TempDir dir;
  struct Case {
    const char* text;
    std::size_t line;
    const char* what;
  };
  const Case cases[] = {
      {"", 0, "empty"},
      {"x\n", 1, "<count>"},
      {"2 3\n1\n1\n", 1, "columns"},
      {"2\n1\n", 2, "found 1"},
      {"2\n1\nabc\n", 3, "'abc'"},
      {"2\n1\n1 2\n", 3, "one finite size"},
      {"1\nnan\n", 2, "finite"},
      {"1\n1\n2\n", 3, "more lines"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = dir.write("bad" + std::to_string(i++) + ".mtr", c.text);
    try {
      read_sizes(path);
      ADD_FAILURE() << "no error for: " << c.text;
    } catch (const ReadError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), c.line) << c.text << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_sizes(dir.file("missing.mtr")), ReadError);
}

}  // namespace
}  // namespace delmesh::io
