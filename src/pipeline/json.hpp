#pragma once
/// \file
/// A minimal JSON writer for the reports (report_json and the CLI's --json output): flat
/// objects built key by key, values numbers, strings, booleans or raw JSON.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace delmesh {

class JsonObject {
 public:
  JsonObject& add(std::string_view key, std::uint64_t value);
  /// Printed with %.6g; non-finite values as null.
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, std::string_view value);
  JsonObject& add(std::string_view key, const char* value) {
    return add(key, std::string_view(value));
  }
  JsonObject& add_bool(std::string_view key, bool value);
  JsonObject& add_raw(std::string_view key, std::string_view json);
  /// Appends the members of another object (its text without the braces).
  JsonObject& add_raw_members(std::string_view members);
  /// The members without the braces.
  const std::string& members() const { return body_; }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  void key(std::string_view k);
  std::string body_;
};

/// `s` as a JSON string literal.
std::string json_string(std::string_view s);
/// A JSON array of strings.
std::string json_array(const std::vector<std::string>& items);

}  // namespace delmesh
