// Fuzz target: grid spec files (model/grid_spec.h) for the ACC and quadrotor models, as
// `frdp solve --grid FILE` reads them.
#include <cstdint>
#include <memory>
#include <string>

#include "common/error.h"
#include "fuzz_util.h"
#include "model/grid_spec.h"
#include "model/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::unique_ptr<frdp::Model> acc =
      frdp::MakeModel("acc", frdp::FindModel("acc").defaults());
  static const std::unique_ptr<frdp::Model> quad =
      frdp::MakeModel("quad-hover", frdp::FindModel("quad-hover").defaults());
  const std::string path = frdp::fuzz::WriteInput(data, size, "grid", "grid.toml");
  for (const frdp::Model* m : {acc.get(), quad.get()}) {
    try {
      const frdp::Grid g = frdp::LoadGrid(path, *m);
      if (g.size() < 1 || g.dim() != m->state_dim()) __builtin_trap();
    } catch (const frdp::UserError&) {
    }
  }
  return 0;
}
