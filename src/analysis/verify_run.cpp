#include "analysis/verify_run.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/problem.h"
#include "analysis/run_record.h"
#include "common/error.h"

namespace fs = std::filesystem;

namespace frdp::analysis {
VerifyReport RunVerify(const VerifyRunOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  SetThreads(o.threads);
  verify::VerifyOptions opt = o.checks;
  FRDP_THROW_UNLESS(opt.min_certified >= 0 && opt.min_certified <= 1,
                    Str("--min-certified must be in [0, 1], got ", opt.min_certified));
  FRDP_THROW_UNLESS(opt.min_success >= 0 && opt.min_success <= 1,
                    Str("--min-success must be in [0, 1], got ", opt.min_success));
  opt.progress = !o.quiet;

  nlohmann::json result;
  Problem p = LoadRunProblem(o.run, &result);
  FRDP_THROW_UNLESS(result.contains("solver") && result["solver"].contains("semantics"),
                    Str("run '", o.run, "' has no solver section in result.json"));
  const fs::path dir(o.run);
  verify::VerifyInputs in;
  in.model = p.model.get();
  in.grid = &p.grid;
  in.result = result;
  // With the sinks appended here, verify holds one copy of F, not two.
  in.F = verify::WithSinks(ReadNodeArray(dir, "F.npy", p.grid).data);
  in.policy = ReadPolicyArray(dir, "policy.npy", p.grid);
  if (fs::is_regular_file(dir / "region.npy")) {
    const std::vector<double> r = ReadNodeArray(dir, "region.npy", p.grid).data;
    in.region.resize(r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      in.region[i] = r[i] == std::round(r[i]) && std::abs(r[i]) < 100
                         ? static_cast<std::int8_t>(r[i])
                         : verify::kBadRegionLabel;
  }
  if (p.tabular()) {
    const bool sure = p.solver.semantics == Semantics::kSure;
    const std::string suffix = sure ? "_expected" : "_sure";
    if (fs::is_regular_file(dir / ("F" + suffix + ".npy"))) {
      in.F_secondary = ReadNodeArray(dir, "F" + suffix + ".npy", p.grid).data;
      in.policy_secondary = ReadPolicyArray(dir, "policy" + suffix + ".npy", p.grid);
    }
  }
  if (result.value("semantics", "") == "sound") {  // analysis/sound_run.h's arrays
    in.inner = ReadPolicyArray(dir, "inner.npy", p.grid);
    in.outer = ReadPolicyArray(dir, "outer.npy", p.grid);
    in.inner_policy = ReadPolicyArray(dir, "inner_policy.npy", p.grid);
    in.inner_hold = ReadPolicyArray(dir, "inner_hold.npy", p.grid);
    FRDP_THROW_UNLESS(result.contains("sound") && result["sound"].contains("inner"),
                      Str("run '", o.run, "': result.json says semantics sound but has no "
                          "'sound' section"));
  }
  if (fs::is_regular_file(dir / "trace.json")) {
    try {
      std::ifstream tin(dir / "trace.json");
      in.trace = nlohmann::json::parse(tin);
    } catch (const nlohmann::json::exception& e) {
      throw UserError(Str((dir / "trace.json").string(), ": malformed JSON: ", e.what()));
    }
  }
  opt.simulation.integrator = p.successors.integrator;
  // The table is rebuilt as the run was solved; the simulation may check more (or less).
  if (o.between_samples) opt.simulation.integrator.between.on = *o.between_samples;
  // The run's options were valid when it was solved; --between-samples may make them not.
  std::string why;
  FRDP_THROW_UNLESS(opt.simulation.integrator.IsValid(&why),
                    Str("run '", o.run, "' with --between-samples: ", why));

  Progress own_progress(!o.quiet);
  Progress& progress = o.progress ? *o.progress : own_progress;
  p.successors.rewards = false;  // the checks need no rewards
  if (o.max_memory) p.successors.memory_limit = ParseBytes(*o.max_memory);
  // Beside the table (and, as in a solve, value arrays), the checks hold F, the policy and
  // the labels (13 B per node) and at most four more value arrays at once (the contraction
  // pairs; the bracket holds two, and two per free node): refused before the build if that
  // does not fit (measured: 33-40 B per node above the solve's estimate, bench/README.md).
  const double held = 45.0 * static_cast<double>(p.grid.size());
  const SuccessorTable table = BuildTable(p, progress, held);  // rebuilt from the model
  in.table = &table;
  VerifyReport r;
  nlohmann::json summary;
  r.checks = verify::VerifySolution(in, opt, &summary);
  r.seconds = SecondsSince(start);
  r.model = p.model->name();
  r.grid = p.grid.name();

  nlohmann::json& j = r.json;
  j["run"] = o.run;
  j["model"] = r.model;
  j["grid"] = r.grid;
  j["passed"] = !r.checks.Failed();
  j["failed_checks"] = r.checks.FailedNames();
  j["checks"] = r.checks.ToJson();
  j["summary"] = summary;
  j["options"] = {{"seed", opt.seed},
                  {"samples", opt.simulation.samples},
                  {"sim_policy", ToString(opt.simulation.policy)},
                  {"horizon_factor", opt.simulation.horizon_factor},
                  {"max_steps", opt.simulation.max_steps},
                  {"min_certified", opt.min_certified},
                  {"min_success", opt.min_success},
                  {"band_cells", opt.band_cells},
                  {"interval_sweeps", opt.intervals.max_sweeps},
                  {"contraction_pairs", opt.contraction_pairs},
                  {"simulate", opt.simulate}};
  j["timings"] = {{"successors_s", table.stats().seconds}, {"total_s", r.seconds}};
  return r;
}

}  // namespace frdp::analysis
