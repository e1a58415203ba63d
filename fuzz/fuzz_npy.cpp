// Fuzz target: the .npy reader (io/npy.h), as `frdp check` and `frdp verify` use it.
#include <cstdint>
#include <sstream>
#include <string>

#include "common/error.h"
#include "io/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const frdp::NpyArray a = frdp::ReadNpy(in, size, "fuzz.npy");
    // What was read is what the header promised.
    if (static_cast<std::int64_t>(a.data.size()) != a.size()) __builtin_trap();
  } catch (const frdp::UserError&) {
  }
  return 0;
}
