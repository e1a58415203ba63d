// The .npy reader against NumPy itself: every file NumPy refuses is refused with a
// UserError, every file both accept reads to the same shape and values; plus the reader's
// messages and its size checks before allocation.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/npy.h"

namespace fs = std::filesystem;

namespace {

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("frdp_test_io_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// A version 1.0 file with the given header text and data bytes.
std::string WriteRaw(const std::string& dir, const std::string& name, const std::string& header,
                     const std::string& data) {
  const std::string path = dir + "/" + name;
  std::ofstream f(path, std::ios::binary);
  f.write("\x93NUMPY\x01\x00", 8);
  const char len[2] = {static_cast<char>(header.size() & 0xff),
                       static_cast<char>(header.size() >> 8)};
  f.write(len, 2);
  f << header << data;
  return path;
}

std::string Refusal(const std::string& path) {
  try {
    frdp::ReadNpy(path);
  } catch (const frdp::UserError& e) {
    return e.what();
  }
  return "";
}

TEST(Npy, WrittenArraysReadBackWithShapeAndValues) {
  const std::string dir = TempDir("roundtrip");
  const std::vector<double> v = {0.5, -1, 2, 3, 4, 1e300};
  frdp::WriteNpy(dir + "/a.npy", {2, 3}, v.data());
  const frdp::NpyArray a = frdp::ReadNpy(dir + "/a.npy");
  EXPECT_EQ(a.shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(a.descr, "<f8");
  EXPECT_EQ(a.data, v);
  const std::vector<std::int8_t> l = {1, -1, 0};
  frdp::WriteNpy(dir + "/l.npy", {3}, l.data());
  EXPECT_EQ(frdp::ReadNpy(dir + "/l.npy").data, (std::vector<double>{1, -1, 0}));
}

TEST(Npy, ParsesTheHeaderDictLikePython) {
  const frdp::NpyHeader h = frdp::ParseNpyHeader(
      "{ \"shape\" : (4 , 5 ,), 'fortran_order':True,'descr':'<i4', }  \n", "x.npy");
  EXPECT_EQ(h.descr, "<i4");
  EXPECT_TRUE(h.fortran_order);
  EXPECT_EQ(h.shape, (std::vector<std::int64_t>{4, 5}));
  EXPECT_TRUE(frdp::ParseNpyHeader("{'descr': '<f8', 'fortran_order': False, 'shape': ()}", "x.npy")
                  .shape.empty());
}

TEST(Npy, MalformedHeadersAreRefusedNamingTheProblem) {
  const std::string base = "{'descr': '<f8', 'fortran_order': False, ";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {base + "'shape': (-2,)}", "a dimension must be a non-negative integer"},
      {base + "'shape': (2)}", "shape must be a tuple"},
      {base + "'shape': (2,), 'x': 1}", "unknown key 'x'"},
      {"{'descr': '<f8', 'fortran_order': False}", "missing key 'shape'"},
      {base + "'shape': (2,)} trailing", "text after the header's closing brace"},
      {"{'descr': '<f8', 'fortran_order': 1, 'shape': (2,)}", "must be True or False"},
      {base + "'shape': (" + std::string(40, '9') + ",)}", "does not fit in 64 bits"},
      {base + "'descr': '<f4', 'shape': (2,)}", "key 'descr' given twice"},
  };
  for (const auto& [header, why] : bad) {
    try {
      frdp::ParseNpyHeader(header, "bad.npy");
      ADD_FAILURE() << "accepted: " << header;
    } catch (const frdp::UserError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad.npy: malformed .npy header at byte "), std::string::npos) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << header << " -> " << msg;
    }
  }
}

TEST(Npy, ShapesAreCheckedAgainstTheFileBeforeAllocation) {
  const std::string dir = TempDir("sizes");
  const std::string h = "{'descr': '<f8', 'fortran_order': False, 'shape': ";
  // 10^12 float64 values would need 8 TB: refused from the header and the file size alone.
  EXPECT_NE(Refusal(WriteRaw(dir, "huge.npy", h + "(1000000000000,)}", std::string(8, '\0')))
                .find("truncated data (expected 1000000000000 values of <f8, 8000000000000 "
                      "bytes; the file has 8)"),
            std::string::npos);
  EXPECT_NE(Refusal(WriteRaw(dir, "ovf.npy", h + "(4, 4611686018427387904)}", ""))
                .find("shape's element count overflows"),
            std::string::npos);
  EXPECT_NE(
      Refusal(WriteRaw(dir, "fortran.npy", "{'descr': '<f8', 'fortran_order': True, 'shape': (1,)}",
                       std::string(8, '\0')))
          .find("Fortran-order arrays are not supported"),
      std::string::npos);
  EXPECT_NE(Refusal(WriteRaw(dir, "be.npy",
                             "{'descr': '>f8', 'fortran_order': False, "
                             "'shape': (1,)}",
                             std::string(8, '\0')))
                .find("big endian"),
            std::string::npos);
  EXPECT_NE(Refusal(WriteRaw(dir, "long.npy", h + "(1,)}" + std::string(10001, ' '),
                             std::string(8, '\0')))
                .find("exceeds 10000"),
            std::string::npos);
}

// tests/npy_corpus.py writes hand-made and mutated files with NumPy's verdict on each.
TEST(Npy, RefusesEveryFileNumpyRefusesAndReadsTheOthersAlike) {
  const std::string dir = TempDir("corpus");
  const std::string cmd =
      std::string(FRDP_PYTHON) + " " + FRDP_SOURCE_DIR + "/tests/npy_corpus.py " + dir + " 7 400";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << " (needs Debian's python3-numpy)";
  std::ifstream verdicts(dir + "/verdicts.txt");
  std::string line;
  int rejected = 0, accepted = 0, refused_too = 0;
  while (std::getline(verdicts, line)) {
    std::istringstream in(line);
    std::string name, verdict;
    in >> name >> verdict;
    const std::string path = dir + "/" + name + ".npy";
    if (verdict == "reject") {
      ++rejected;
      EXPECT_NE(Refusal(path), "") << name << ": NumPy refuses it, frdp read it";
      continue;
    }
    ++accepted;
    std::vector<std::int64_t> shape;
    std::string tok;
    while (in >> tok && tok != ";") shape.push_back(std::stoll(tok));
    std::vector<double> values;
    while (in >> tok) values.push_back(std::strtod(tok.c_str(), nullptr));  // subnormals too
    try {
      const frdp::NpyArray a = frdp::ReadNpy(path);
      EXPECT_EQ(a.shape, shape) << name;
      EXPECT_EQ(a.data, values) << name;
    } catch (const frdp::UserError&) {
      ++refused_too;  // stricter than Python's literal syntax: allowed, counted
    }
  }
  EXPECT_GT(rejected, 100);
  EXPECT_GE(accepted, 12);
  EXPECT_LE(refused_too, accepted / 4) << "frdp refuses too many files NumPy reads";
  std::printf(
      "corpus: %d refused by NumPy (all refused by frdp), %d read by NumPy (%d of them "
      "refused by frdp)\n",
      rejected, accepted, refused_too);
}

}  // namespace
