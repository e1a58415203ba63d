// `frdp verify RUN` as a pipeline (SPEC §6): the run's arrays and result.json, the
// successor table rebuilt from its model, and every check of verify/run_verify.h on them.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/progress.h"
#include "verify/run_verify.h"

namespace frdp::analysis {

struct VerifyRunOptions {
  std::string run;               // run directory written by frdp solve or frdp frpi
  verify::VerifyOptions checks;  // its `progress` is set from `quiet`
  std::optional<int> threads;    // OpenMP threads (>= 1); else all cores
  bool quiet = false;            // no progress on stderr
  std::optional<bool> between_samples;  // the simulation's check between samples; else the run's
  std::optional<std::string> max_memory;  // as solve's --max-memory; else MemAvailable
  Progress* progress = nullptr;  // reports here instead of stderr when set (may cancel)
};

struct VerifyReport {
  verify::Report checks;
  nlohmann::json json;  // the verify.json document
  std::string model, grid;
  double seconds = 0;
};

/// Validates the options, reads the run (throws UserError if it is not a run or an array
/// is missing or corrupt), rebuilds its table and runs the checks. Writes nothing.
VerifyReport RunVerify(const VerifyRunOptions& options);

}  // namespace frdp::analysis
