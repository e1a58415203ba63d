#include "io/npy.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>

#include "common/error.h"

namespace frdp {
namespace {

std::string Header(const std::string& descr, const std::vector<std::int64_t>& shape) {
  std::string s = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + ", ";
  if (shape.size() > 1)
    s.resize(s.size() - 2);  // (n,) keeps its comma
  else if (shape.size() == 1)
    s.resize(s.size() - 1);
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

// The header dict as a Python literal (numpy.lib.format): exactly the keys 'descr' (a
// string), 'fortran_order' (True/False) and 'shape' (a tuple of non-negative ints), single-
// or double-quoted keys and strings, optional trailing commas, white space anywhere, nothing
// but white space after the closing brace. Stricter than Python where NumPy files never
// go (no escapes, comments, hex or signed ints, duplicate keys), never looser.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& path) : s_(text), path_(path) {}

  NpyHeader Parse() {
    NpyHeader h;
    bool has_descr = false, has_order = false, has_shape = false;
    Expect('{');
    while (!Peek('}')) {
      const std::string key = String();
      Expect(':');
      if (key == "descr") {
        Once(has_descr, key);
        h.descr = String();
      } else if (key == "fortran_order") {
        Once(has_order, key);
        h.fortran_order = Bool();
      } else if (key == "shape") {
        Once(has_shape, key);
        h.shape = Shape();
      } else {
        Fail(Str("unknown key '", key, "' (a .npy header has descr, fortran_order and shape)"));
      }
      if (!Peek(',')) break;
      Expect(',');
    }
    Expect('}');
    SkipSpace();
    if (pos_ != s_.size()) Fail("text after the header's closing brace");
    if (!has_descr || !has_order || !has_shape)
      Fail(Str("missing key '",
               !has_descr   ? "descr"
               : !has_order ? "fortran_order"
                            : "shape",
               "'"));
    return h;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw UserError(Str(path_, ": malformed .npy header at byte ", pos_, ": ", what));
  }
  void SkipSpace() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  bool Peek(char c) {
    SkipSpace();
    return pos_ < s_.size() && s_[pos_] == c;
  }
  void Expect(char c) {
    if (!Peek(c)) Fail(Str("expected '", c, "'"));
    ++pos_;
  }
  void Once(bool& seen, const std::string& key) {
    if (seen) Fail(Str("key '", key, "' given twice"));
    seen = true;
  }
  std::string String() {
    SkipSpace();
    if (pos_ >= s_.size() || (s_[pos_] != '\'' && s_[pos_] != '"')) Fail("expected a string");
    const char q = s_[pos_++];
    const std::size_t end = s_.find(q, pos_);
    if (end == std::string_view::npos) Fail("unterminated string");
    std::string v(s_.substr(pos_, end - pos_));
    if (v.find('\\') != std::string::npos || v.find('\n') != std::string::npos)
      Fail("escapes and line breaks in strings are not supported");
    pos_ = end + 1;
    return v;
  }
  bool Word(std::string_view w) {
    SkipSpace();
    if (s_.substr(pos_, w.size()) != w) return false;
    const std::size_t after = pos_ + w.size();
    if (after < s_.size() &&
        (std::isalnum(static_cast<unsigned char>(s_[after])) || s_[after] == '_'))
      return false;
    pos_ = after;
    return true;
  }
  bool Bool() {
    if (Word("True")) return true;
    if (Word("False")) return false;
    Fail("fortran_order must be True or False");
  }
  std::int64_t Int() {
    SkipSpace();
    const std::size_t start = pos_;
    std::int64_t v = 0;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
      const int d = s_[pos_] - '0';
      if (v > (std::numeric_limits<std::int64_t>::max() - d) / 10)
        Fail("a dimension does not fit in 64 bits");
      v = v * 10 + d;
      ++pos_;
    }
    if (pos_ == start) Fail("a dimension must be a non-negative integer");
    if (s_[start] == '0' && pos_ - start > 1) Fail("a dimension has a leading zero");
    if (pos_ < s_.size() && s_[pos_] == 'L') ++pos_;  // Python 2's long suffix
    return v;
  }
  std::vector<std::int64_t> Shape() {
    std::vector<std::int64_t> shape;
    Expect('(');
    if (Peek(')')) {
      ++pos_;
      return shape;
    }
    shape.push_back(Int());
    if (!Peek(',')) Fail("shape must be a tuple, e.g. (3,) or (2, 3)");
    while (Peek(',')) {
      ++pos_;
      if (Peek(')')) break;
      shape.push_back(Int());
    }
    Expect(')');
    return shape;
  }

  std::string_view s_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

// Bytes per element of a supported dtype code ("f8" …), 0 if unsupported.
int ItemSize(const std::string& code) {
  if (code == "f8" || code == "i8") return 8;
  if (code == "f4" || code == "i4") return 4;
  if (code == "i2") return 2;
  if (code == "i1" || code == "u1" || code == "b1") return 1;
  return 0;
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
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::int64_t* d) {
  Write(path, shape, d, "<i8");
}
void WriteNpy(const std::string& path, const std::vector<std::int64_t>& shape,
              const std::uint8_t* d) {
  Write(path, shape, d, "|u1");
}

std::int64_t NpyArray::size() const {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

NpyHeader ParseNpyHeader(std::string_view text, const std::string& path) {
  return HeaderParser(text, path).Parse();
}

NpyArray ReadNpy(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  FRDP_THROW_UNLESS(in.good(), Str(path, ": cannot open file"));
  const std::uint64_t file_size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  return ReadNpy(in, file_size, path);
}

NpyArray ReadNpy(std::istream& in, std::uint64_t file_size, const std::string& path) {
  char magic[8] = {};
  in.read(magic, 8);
  FRDP_THROW_UNLESS(in.gcount() == 8 && std::memcmp(magic, "\x93NUMPY", 6) == 0,
                    Str(path, ": not a .npy file (bad magic)"));
  const int major = static_cast<unsigned char>(magic[6]);
  std::uint32_t hlen = 0;
  std::uint64_t offset = 0;
  if (major == 1) {
    unsigned char l[2] = {};
    in.read(reinterpret_cast<char*>(l), 2);
    hlen = l[0] | (l[1] << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    unsigned char l[4] = {};
    in.read(reinterpret_cast<char*>(l), 4);
    hlen = l[0] | (l[1] << 8) | (l[2] << 16) | (std::uint32_t(l[3]) << 24);
    offset = 12;
  } else {
    throw UserError(Str(path, ": unsupported .npy version ", major));
  }
  FRDP_THROW_UNLESS(in.good(), Str(path, ": truncated .npy header"));
  FRDP_THROW_UNLESS(hlen <= kMaxNpyHeaderBytes,
                    Str(path, ": .npy header of ", hlen, " bytes exceeds ", kMaxNpyHeaderBytes,
                        " (NumPy's limit)"));
  offset += hlen;
  FRDP_THROW_UNLESS(offset <= file_size, Str(path, ": truncated .npy header"));
  std::string text(hlen, '\0');
  in.read(text.data(), hlen);
  FRDP_THROW_UNLESS(in.gcount() == static_cast<std::streamsize>(hlen),
                    Str(path, ": truncated .npy header"));
  const NpyHeader h = ParseNpyHeader(text, path);
  FRDP_THROW_UNLESS(!h.fortran_order,
                    Str(path, ": Fortran-order arrays are not supported (save with C order)"));
  const std::string& d = h.descr;
  const bool has_order = !d.empty() && (d[0] == '<' || d[0] == '>' || d[0] == '|' || d[0] == '=');
  FRDP_THROW_UNLESS(!d.empty() && d[0] != '>',
                    Str(path, ": dtype '", d, "' is big endian or malformed; use little endian"));
  const std::string code = has_order ? d.substr(1) : d;
  const int item = ItemSize(code);
  FRDP_THROW_UNLESS(item > 0, Str(path, ": unsupported dtype '", d,
                                  "' (use float64, float32 or an integer type)"));
  // The element count and byte size, checked against overflow and against the file before
  // anything is allocated.
  std::uint64_t n = 1;
  for (std::int64_t dim : h.shape) {
    const std::uint64_t u = static_cast<std::uint64_t>(dim);
    FRDP_THROW_UNLESS(u == 0 || n <= std::numeric_limits<std::uint64_t>::max() / u / 8,
                      Str(path, ": shape's element count overflows"));
    n *= u;
  }
  const std::uint64_t bytes = n * static_cast<std::uint64_t>(item);
  FRDP_THROW_UNLESS(bytes <= file_size - offset,
                    Str(path, ": truncated data (expected ", n, " values of ", d, ", ", bytes,
                        " bytes; the file has ", file_size - offset, ")"));
  NpyArray a;
  a.shape = h.shape;
  a.descr = d;
  a.data.resize(n);
  // Converted in blocks, so a reader never holds a second copy of a large array.
  auto read_as = [&](auto tag) {
    using T = decltype(tag);
    constexpr std::uint64_t kBlock = 1 << 16;
    std::vector<T> buf(std::min<std::uint64_t>(n, kBlock));
    for (std::uint64_t at = 0; at < n; at += kBlock) {
      const std::uint64_t m = std::min(kBlock, n - at);
      in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(sizeof(T) * m));
      FRDP_THROW_UNLESS(in.gcount() == static_cast<std::streamsize>(sizeof(T) * m),
                        Str(path, ": truncated data (expected ", n, " values of ", d, ")"));
      for (std::uint64_t i = 0; i < m; ++i) a.data[at + i] = static_cast<double>(buf[i]);
    }
  };
  if (code == "f8")
    read_as(double{});
  else if (code == "f4")
    read_as(float{});
  else if (code == "i8")
    read_as(std::int64_t{});
  else if (code == "i4")
    read_as(std::int32_t{});
  else if (code == "i2")
    read_as(std::int16_t{});
  else if (code == "i1")
    read_as(std::int8_t{});
  else
    read_as(std::uint8_t{});  // u1, b1
  return a;
}

}  // namespace frdp
