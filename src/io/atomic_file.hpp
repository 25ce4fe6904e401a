#pragma once
/// \file
/// Output files that appear complete or not at all: data goes to a hidden temporary file in the
/// destination's directory (same file system, so rename(2) is atomic) which is renamed onto the
/// destination once everything has been written and closed without error.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace delmesh::io::detail {

class AtomicFile {
 public:
  /// Creates the temporary file. Throws WriteError naming `path`.
  explicit AtomicFile(std::string path);
  /// Removes the temporary file unless publish() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends to an internal buffer, flushed in large blocks.
  void write(std::string_view bytes) {
    buffer_.append(bytes);
    if (buffer_.size() >= kFlushSize) flush();
  }
  /// The buffer, for formatting in place; call maybe_flush() after appending.
  std::string& buffer() { return buffer_; }
  void maybe_flush() {
    if (buffer_.size() >= kFlushSize) flush();
  }

  /// Flush and close the temporary file; throws WriteError on any I/O error.
  void close();
  /// Rename the closed temporary file onto the destination; throws WriteError.
  void publish();
  /// close() then publish().
  void commit() {
    close();
    publish();
  }

  const std::string& path() const { return path_; }

 private:
  static constexpr std::size_t kFlushSize = 1 << 20;
  void flush();

  std::string path_;
  std::string temp_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool published_ = false;
};

/// Shortest decimal form that reads back as the same double (std::to_chars).
void append_double(std::string& out, double value);
void append_uint(std::string& out, std::uint64_t value);
void append_int(std::string& out, std::int64_t value);

}  // namespace delmesh::io::detail
