// The arrays of a run directory: each .npy file with its entry in result.json's "arrays"
// ({"file", "dtype", "shape", "note"}).
//
//   RunArrays arrays(dir);
//   arrays.Write("F", NodeShape(grid), F, "F^pi of the final policy (eq. 4)");
//   j["arrays"] = arrays.info();
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/npy.h"
#include "io/run_dir.h"

namespace frdp::analysis {

class RunArrays {
 public:
  explicit RunArrays(const RunDir& dir) : dir_(dir) {}
  /// Writes NAME.npy (float64, int32 or int8 as T) and records it under "NAME".
  template <typename T>
  void Write(const std::string& name, const std::vector<std::int64_t>& shape,
             const std::vector<T>& data, const std::string& note) {
    WriteNpy(dir_.Path(name + ".npy"), shape, data.data());
    info_[name] = {
        {"file", name + ".npy"}, {"dtype", DType<T>()}, {"shape", shape}, {"note", note}};
  }
  nlohmann::json& info() { return info_; }

 private:
  template <typename T>
  static const char* DType() {
    if constexpr (std::is_same_v<T, double>) return "float64";
    if constexpr (std::is_same_v<T, std::int32_t>) return "int32";
    if constexpr (std::is_same_v<T, std::int8_t>) return "int8";
  }
  const RunDir& dir_;
  nlohmann::json info_;
};

}  // namespace frdp::analysis
