// Runs a libFuzzer-style target (LLVMFuzzerTestOneInput) without libFuzzer, so the default
// build and test suite exercise every parser on malformed input: each file of the seed
// corpus, then seeded mutations of them (byte flips, inserts, deletions, chunk copies and
// tokens that parsers care about: brackets, quotes, signs, huge numbers, nan).
//
//   fuzz_npy CORPUS_DIR [--mutations N] [--seed S]
//
// A refusal is the target's own business (it catches frdp::UserError). Any exception that
// escapes the target fails the run; the input is written to crash-<target>-<k> in the
// current directory first. A crash or sanitizer report ends the process, as under libFuzzer.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

const char* const kTokens[] = {"{",    "}",     "(",  ")",   "[",    "]",     ",",    "'",
                               "\"",   ":",     "=",  "\n",  "-",    "+",     "0",    "1",
                               "-1",   "True",  "nan", "inf", "1e308", "9999999999999999999",
                               "4611686018427387904", "0x10", "\\",   "#",     "[[",   "]]"};

Bytes Mutate(const Bytes& seed, std::mt19937_64& rng) {
  Bytes b = seed;
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t pos = b.empty() ? 0 : rng() % (b.size() + 1);
    switch (rng() % 6) {
      case 0:  // flip a bit
        if (!b.empty()) b[std::min(pos, b.size() - 1)] ^= std::uint8_t(1u << (rng() % 8));
        break;
      case 1:  // random byte
        b.insert(b.begin() + pos, std::uint8_t(rng()));
        break;
      case 2:  // delete a run
        if (!b.empty()) {
          const std::size_t at = std::min(pos, b.size() - 1);
          const std::size_t len = std::min<std::size_t>(1 + rng() % 8, b.size() - at);
          b.erase(b.begin() + at, b.begin() + at + len);
        }
        break;
      case 3: {  // a token
        const std::string t = kTokens[rng() % std::size(kTokens)];
        b.insert(b.begin() + pos, t.begin(), t.end());
        break;
      }
      case 4:  // copy a chunk elsewhere
        if (b.size() > 2) {
          const std::size_t from = rng() % b.size();
          const std::size_t len = std::min<std::size_t>(1 + rng() % 32, b.size() - from);
          const Bytes chunk(b.begin() + from, b.begin() + from + len);
          b.insert(b.begin() + std::min(pos, b.size()), chunk.begin(), chunk.end());
        }
        break;
      default:  // truncate
        b.resize(pos);
        break;
    }
  }
  return b;
}

bool Run(const Bytes& input, const std::string& target, long k) {
  try {
    LLVMFuzzerTestOneInput(input.data(), input.size());
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: input %ld: uncaught %s\n", target.c_str(), k, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: input %ld: uncaught non-standard exception\n", target.c_str(), k);
  }
  const std::string name = "crash-" + target + "-" + std::to_string(k);
  std::ofstream(name, std::ios::binary)
      .write(reinterpret_cast<const char*>(input.data()), input.size());
  std::fprintf(stderr, "%s: wrote %s\n", target.c_str(), name.c_str());
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [--mutations N] [--seed S]\n", argv[0]);
    return 2;
  }
  long mutations = 10000;
  std::uint64_t seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--mutations") mutations = std::stol(argv[i + 1]);
    else if (flag == "--seed") seed = std::stoull(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  const std::string target = std::filesystem::path(argv[0]).filename().string();
  std::vector<Bytes> seeds;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(argv[1]))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());  // the same order, so a seed reproduces a run
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (seeds.empty()) {
    std::fprintf(stderr, "%s: no seed files in %s\n", target.c_str(), argv[1]);
    return 2;
  }
  long failures = 0, k = 0;
  for (const Bytes& s : seeds) failures += !Run(s, target, k++);
  std::mt19937_64 rng(seed);
  for (long m = 0; m < mutations; ++m)
    failures += !Run(Mutate(seeds[rng() % seeds.size()], rng), target, k++);
  std::printf("%s: %zu seeds and %ld mutations (seed %llu): %ld failures\n", target.c_str(),
              seeds.size(), mutations, static_cast<unsigned long long>(seed), failures);
  return failures ? 1 : 0;
}
