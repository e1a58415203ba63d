// NumPy .npy files (format version 1.0, little endian, C order), so that numpy.load reads
// frdp's arrays with no help and frdp reads the arrays users write.
//
//   WriteNpy("F.npy", {1001, 501}, F.data());            // float64
//   NpyArray a = ReadNpy("learned.npy");                 // any of f8 f4 i8 i4 i2 i1 u1 b1
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace frdp {

void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape, const double* data);
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int32_t* data);
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int8_t* data);
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int64_t* data);
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::uint8_t* data);

struct NpyArray {
  std::vector<std::int64_t> shape;
  std::string descr;         // as in the file, e.g. "<f8"
  std::vector<double> data;  // converted to double, C order
  std::int64_t size() const;
};

/// NumPy's limit on the header's length (numpy.lib.format, max_header_size).
inline constexpr std::uint32_t kMaxNpyHeaderBytes = 10000;

/// The header dict of a .npy file.
struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::int64_t> shape;
};
/// Parses the header text (the Python dict literal after the length field); throws
/// UserError naming `path`, the byte offset and the problem. Every header NumPy refuses is
/// refused here (unknown or missing keys, a shape that is not a tuple of non-negative
/// ints, fortran_order not a bool, text after the dict).
NpyHeader ParseNpyHeader(std::string_view text, const std::string& path);

/// Reads a .npy file; throws UserError naming the file and the problem (not a .npy file, a
/// malformed header, Fortran order, big endian, unsupported dtype, a shape whose size
/// overflows or exceeds the file). Sizes are checked before anything is allocated.
NpyArray ReadNpy(const std::string& path);
/// The same from a stream of `size` bytes; `path` names it in messages.
NpyArray ReadNpy(std::istream& in, std::uint64_t size, const std::string& path);

}  // namespace frdp
