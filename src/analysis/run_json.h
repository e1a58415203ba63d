// Checked reads of a run directory's JSON (result.json): a missing key, a wrong type or an
// integer out of range is a UserError naming the file and the key's path
// ("runs/x/result.json: grid.axes[0].n must be an integer in [1, 2147483647], got 1e+12").
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace frdp::analysis {

/// A JSON value together with where it came from (file and key path), read with checks.
class JsonField {
 public:
  JsonField(const nlohmann::json& j, std::string file, std::string path = "")
      : j_(&j), file_(std::move(file)), path_(std::move(path)) {}

  bool contains(const std::string& key) const;
  /// The member `key`; throws UserError unless this is an object holding it.
  JsonField at(const std::string& key) const;
  /// Element `i` of an array.
  JsonField at(size_t i) const;
  /// Number of elements; throws UserError unless this is an array.
  size_t size() const;

  double number() const;  // any JSON number, finite
  std::int64_t integer(std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const;
  std::string string() const;
  bool boolean() const;
  const nlohmann::json& json() const { return *j_; }
  const std::string& file() const { return file_; }

 private:
  [[noreturn]] void Fail(const std::string& what) const;
  const nlohmann::json* j_;
  std::string file_, path_;
};

/// Parses a JSON file; throws UserError naming it if it is missing or malformed.
nlohmann::json ReadJsonFile(const std::filesystem::path& file);

}  // namespace frdp::analysis
