// NumPy .npy files (format version 1.0, little endian, C order), so that numpy.load reads
// frdp's arrays with no help and frdp reads the arrays users write.
//
//   WriteNpy("F.npy", {1001, 501}, F.data());            // float64
//   NpyArray a = ReadNpy("learned.npy");                 // any of f8 f4 i8 i4 i2 i1 u1 b1
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace frdp {

void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape, const double* data);
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int32_t* data);
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int8_t* data);

struct NpyArray {
  std::vector<std::int64_t> shape;
  std::string descr;          // as in the file, e.g. "<f8"
  std::vector<double> data;   // converted to double, C order
  std::int64_t size() const;
};

/// Reads a .npy file; throws UserError naming the file and the problem (not a .npy file,
/// Fortran order, big endian, unsupported dtype, truncated data).
NpyArray ReadNpy(const std::string& path);

}  // namespace frdp
