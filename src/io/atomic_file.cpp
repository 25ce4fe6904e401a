#include "io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <utility>

#include "delmesh/io/error.hpp"

namespace delmesh::io::detail {

namespace {

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  std::size_t slash = path.find_last_of('/');
  std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + name + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temp_(temporary_name(path_)) {
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) throw WriteError(path_, std::string("cannot create: ") + std::strerror(errno));
  buffer_.reserve(kFlushSize + (1 << 16));
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!published_) std::remove(temp_.c_str());
}

void AtomicFile::flush() {
  if (buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    throw WriteError(path_, std::string("cannot write: ") + std::strerror(errno));
  }
  buffer_.clear();
}

void AtomicFile::close() {
  if (!file_) return;
  flush();
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fflush(f) != 0 || std::ferror(f)) {
    int err = errno;
    std::fclose(f);
    throw WriteError(path_, std::string("cannot write: ") + std::strerror(err));
  }
  if (std::fclose(f) != 0) {
    throw WriteError(path_, std::string("cannot write: ") + std::strerror(errno));
  }
}

void AtomicFile::publish() {
  if (file_) close();
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    throw WriteError(
        path_, std::string("cannot rename the temporary file into place: ") + std::strerror(errno));
  }
  published_ = true;
}

void append_double(std::string& out, double value) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, end);
}

void append_uint(std::string& out, std::uint64_t value) {
  char buf[24];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, end);
}

void append_int(std::string& out, std::int64_t value) {
  char buf[24];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, end);
}

}  // namespace delmesh::io::detail
