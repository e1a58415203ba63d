// Fuzz target: learned-point CSV files (check/check.h LoadLearnedCsv) as `frdp check
// --learned POINTS.csv` reads them, against ACC's coarse grid and a tabular 4x4 truth.
#include <cstdint>
#include <memory>
#include <string>

#include "check/check.h"
#include "common/error.h"
#include "fuzz_util.h"
#include "model/grid_spec.h"
#include "model/registry.h"

namespace {

frdp::check::Truth MakeTruth(bool tabular) {
  frdp::check::Truth t;
  if (tabular) {
    t.grid = frdp::Grid({{"row", "cell", 0, 3, 4, false}, {"col", "cell", 0, 3, 4, false}},
                        frdp::Interpolation::kMultilinear, "map-4x4");
  } else {
    const auto acc = frdp::MakeModel("acc", frdp::FindModel("acc").defaults());
    t.grid = frdp::LoadGrid("acc-coarse", *acc);
  }
  t.tabular = tabular;
  t.F.assign(static_cast<size_t>(t.grid.size()), 0.5);
  t.zero_tol = 1e-8;
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const frdp::check::Truth truths[2] = {MakeTruth(false), MakeTruth(true)};
  const std::string path = frdp::fuzz::WriteInput(data, size, "csv", "points.csv");
  for (const frdp::check::Truth& t : truths) {
    for (const char* column : {"", "value"}) {
      try {
        const frdp::check::LearnedPoints p = frdp::check::LoadLearnedCsv(path, t, column);
        if (p.dim != t.grid.dim() || p.x.size() != p.values.size() * p.dim) __builtin_trap();
      } catch (const frdp::UserError&) {
      }
    }
  }
  return 0;
}
