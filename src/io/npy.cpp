#include "io/npy.h"

#include <cstring>
#include <fstream>
#include <regex>

#include "common/error.h"

namespace frdp {
namespace {

std::string Header(const std::string& descr, const std::vector<std::int64_t>& shape) {
  std::string s = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + ", ";
  if (shape.size() > 1) s.resize(s.size() - 2);  // (n,) keeps its comma
  else if (shape.size() == 1) s.resize(s.size() - 1);
  s += "), }";
  // magic(6) + version(2) + len(2) + header + '\n' padded to a multiple of 64.
  const size_t total = 10 + s.size() + 1;
  s.append((64 - total % 64) % 64, ' ');
  s += '\n';
  return s;
}

template <typename T>
void Write(const std::string& path, const std::vector<std::int64_t>& shape, const T* data,
           const std::string& descr) {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  std::ofstream out(path, std::ios::binary);
  FRDP_THROW_UNLESS(out.good(), Str("cannot write ", path));
  const std::string h = Header(descr, shape);
  const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.write(reinterpret_cast<const char*>(magic), 8);
  const std::uint16_t len = static_cast<std::uint16_t>(h.size());
  const unsigned char l[2] = {static_cast<unsigned char>(len & 0xff),
                              static_cast<unsigned char>(len >> 8)};
  out.write(reinterpret_cast<const char*>(l), 2);
  out.write(h.data(), h.size());
  out.write(reinterpret_cast<const char*>(data), sizeof(T) * n);
  FRDP_THROW_UNLESS(out.good(), Str("error writing ", path));
}

}  // namespace

void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape, const double* d) {
  Write(path, shape, d, "<f8");
}
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int32_t* d) {
  Write(path, shape, d, "<i4");
}
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int8_t* d) {
  Write(path, shape, d, "|i1");
}

std::int64_t NpyArray::size() const {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

NpyArray ReadNpy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  FRDP_THROW_UNLESS(in.good(), Str(path, ": cannot open file"));
  char magic[8] = {};
  in.read(magic, 8);
  FRDP_THROW_UNLESS(in.gcount() == 8 && std::memcmp(magic, "\x93NUMPY", 6) == 0,
                    Str(path, ": not a .npy file (bad magic)"));
  const int major = static_cast<unsigned char>(magic[6]);
  std::uint32_t hlen = 0;
  if (major == 1) {
    unsigned char l[2];
    in.read(reinterpret_cast<char*>(l), 2);
    hlen = l[0] | (l[1] << 8);
  } else if (major == 2 || major == 3) {
    unsigned char l[4];
    in.read(reinterpret_cast<char*>(l), 4);
    hlen = l[0] | (l[1] << 8) | (l[2] << 16) | (std::uint32_t(l[3]) << 24);
  } else {
    throw UserError(Str(path, ": unsupported .npy version ", major));
  }
  FRDP_THROW_UNLESS(in.good() && hlen < (1u << 20), Str(path, ": truncated .npy header"));
  std::string header(hlen, '\0');
  in.read(header.data(), hlen);
  FRDP_THROW_UNLESS(in.gcount() == static_cast<std::streamsize>(hlen),
                    Str(path, ": truncated .npy header"));
  NpyArray a;
  std::smatch m;
  FRDP_THROW_UNLESS(std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']*)'")),
                    Str(path, ": .npy header has no descr"));
  a.descr = m[1];
  FRDP_THROW_UNLESS(!std::regex_search(header, std::regex("'fortran_order'\\s*:\\s*True")),
                    Str(path, ": Fortran-order arrays are not supported (save with C order)"));
  FRDP_THROW_UNLESS(std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)")),
                    Str(path, ": .npy header has no shape"));
  {
    const std::string dims = m[1];
    std::regex num("\\d+");
    for (auto it = std::sregex_iterator(dims.begin(), dims.end(), num); it != std::sregex_iterator();
         ++it)
      a.shape.push_back(std::stoll(it->str()));
  }
  const std::string& d = a.descr;
  FRDP_THROW_UNLESS(d.size() >= 3 && d[0] != '>',
                    Str(path, ": dtype '", d, "' is big endian or malformed; use little endian"));
  const std::string code = d.substr(1);
  const std::int64_t n = a.size();
  a.data.resize(n);
  auto read_as = [&](auto tag) {
    using T = decltype(tag);
    std::vector<T> buf(n);
    in.read(reinterpret_cast<char*>(buf.data()), sizeof(T) * n);
    FRDP_THROW_UNLESS(in.gcount() == static_cast<std::streamsize>(sizeof(T) * n),
                      Str(path, ": truncated data (expected ", n, " values of ", d, ")"));
    for (std::int64_t i = 0; i < n; ++i) a.data[i] = static_cast<double>(buf[i]);
  };
  if (code == "f8") read_as(double{});
  else if (code == "f4") read_as(float{});
  else if (code == "i8") read_as(std::int64_t{});
  else if (code == "i4") read_as(std::int32_t{});
  else if (code == "i2") read_as(std::int16_t{});
  else if (code == "i1") read_as(std::int8_t{});
  else if (code == "u1" || code == "b1") read_as(std::uint8_t{});
  else throw UserError(Str(path, ": unsupported dtype '", d, "' (use float64, float32 or an integer type)"));
  return a;
}

}  // namespace frdp
