// Fuzz target: a run directory's result.json as `frdp plot`, `check --truth` and `verify`
// load it (analysis/problem.h LoadRunProblem): the model, its parameters and the grid.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/problem.h"
#include "common/error.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = frdp::fuzz::WriteInput(data, size, "run", "result.json");
  nlohmann::json j;
  try {
    const frdp::analysis::Problem p =
        frdp::analysis::LoadRunProblem(std::filesystem::path(file).parent_path().string(), &j);
    if (p.grid.size() < 1 || !p.model) __builtin_trap();
  } catch (const frdp::UserError&) {
  }
  return 0;
}
