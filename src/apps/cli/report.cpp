#include "apps/cli/report.hpp"

#include <algorithm>
#include <cstdio>

namespace delmesh::cli {

std::string TextTable::str() const {
  std::size_t width = 0;
  for (const auto& r : rows_) width = std::max(width, r.first.size());
  std::string out;
  for (const auto& [label, value] : rows_) {
    out += "  ";
    out += label;
    out.append(width + 2 - label.size(), ' ');
    out += value;
    out += '\n';
  }
  return out;
}

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", s);
  return buf;
}

std::string format_bytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace delmesh::cli
