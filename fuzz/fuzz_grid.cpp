// Fuzz target: grid spec files (model/grid_spec.h) for the ACC and quadrotor models, as
// `frdp solve --grid FILE` reads them.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "common/error.h"
#include "model/grid_spec.h"
#include "model/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::unique_ptr<frdp::Model> acc =
      frdp::MakeModel("acc", frdp::FindModel("acc").defaults());
  static const std::unique_ptr<frdp::Model> quad =
      frdp::MakeModel("quad-hover", frdp::FindModel("quad-hover").defaults());
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("frdp-fuzz-grid-" + std::to_string(::getpid()) + ".toml"))
                                      .string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  for (const frdp::Model* m : {acc.get(), quad.get()}) {
    try {
      const frdp::Grid g = frdp::LoadGrid(path, *m);
      if (g.size() < 1 || g.dim() != m->state_dim()) __builtin_trap();
    } catch (const frdp::UserError&) {
    }
  }
  return 0;
}
