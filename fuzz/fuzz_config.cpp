// Fuzz target: config files (analysis/problem.h) as `frdp solve CONFIG.toml` resolves them,
// with a small memory budget so that no accepted grid makes an input slow.
#include <cstdint>
#include <string>

#include "analysis/problem.h"
#include "common/error.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  frdp::analysis::ProblemArgs args;
  args.model_or_config = frdp::fuzz::WriteInput(data, size, "config", "run.toml");
  args.max_memory = "20M";
  args.quiet = true;
  try {
    const frdp::analysis::Problem p = frdp::analysis::ResolveProblem(args);
    if (p.grid.size() < 1 || p.out.empty()) __builtin_trap();
  } catch (const frdp::UserError&) {
  }
  return 0;
}
