// frdp simulate RUN: closed-loop trajectories of a continuous run under its controller
// (control/controller.h), written into RUN/simulate (or -o DIR). Exit 0 written, 2 bad input.
#include <cstdio>
#include <memory>
#include <sstream>

#include "analysis/simulate_run.h"
#include "cli/commands.h"
#include "common/error.h"

namespace frdp::cli {
namespace {

struct SimulateArgs {
  analysis::SimulateRunOptions run;
  std::vector<std::string> from;
  std::string controller = ToString(control::ControllerKind::kLookahead);
  bool no_figure = false;
};

// "2,0" or "2 0" -> {2, 0}.
std::vector<double> ParseState(const std::string& text) {
  std::string s = text;
  for (char& ch : s)
    if (ch == ',') ch = ' ';
  std::istringstream in(s);
  std::vector<double> x;
  std::string tok;
  while (in >> tok) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    FRDP_THROW_UNLESS(used == tok.size(), Str("--from '", text, "': '", tok, "' is not a number"));
    x.push_back(v);
  }
  FRDP_THROW_UNLESS(!x.empty(), Str("--from '", text, "' has no values"));
  return x;
}

int RunSimulate(SimulateArgs& a) {
  for (const std::string& f : a.from) a.run.starts.push_back(ParseState(f));
  a.run.controller = ParseEnum<control::ControllerKind>(a.controller);
  a.run.figure = !a.no_figure;
  const analysis::SimulateReport r = analysis::RunSimulate(a.run);
  const auto& counts = r.json.at("outcomes");
  std::printf("simulate %s (%s controller): %zu trajectories, %lld integrations\n",
              a.run.run.c_str(), a.controller.c_str(), r.trajectories.size(),
              static_cast<long long>(r.integrations));
  std::printf("  goal %d  violation %d  left_box %d  timeout %d\n", counts["goal"].get<int>(),
              counts["violation"].get<int>(), counts["left_box"].get<int>(),
              counts["timeout"].get<int>());
  std::printf("  wrote %s\n", r.dir.c_str());
  return 0;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "closed-loop trajectories of a run's controller (SUNDIALS); writes states.npy, "
      "actions.npy, F.npy, outcome.npy, length.npy, trajectories.csv, simulate.json and "
      "trajectories.svg");
  cmd->add_option("run", a->run.run, "run directory of a continuous model")->required();
  cmd->add_option("--from", a->from, "start state 'x1,x2,...' (repeatable)")->take_all();
  cmd->add_option("--samples", a->run.samples,
                  "also this many seeded uniform starts from the claimed FR region")
      ->capture_default_str();
  cmd->add_option("--seed", a->run.seed, "seed of the sampled starts")->capture_default_str();
  cmd->add_option("--controller", a->controller,
                  "lookahead (argmax_a of the interpolated F at the exact successor, ties to "
                  "the first action) or table (policy.npy at the nearest node)")
      ->capture_default_str();
  cmd->add_option("--steps", a->run.steps, "horizon per trajectory in steps")
      ->capture_default_str();
  cmd->add_option("-o,--out", a->run.out, "output directory (default RUN/simulate)");
  cmd->add_flag("--no-figure", a->no_figure, "do not write trajectories.svg");
  cmd->add_option("--threads", a->run.threads, "OpenMP threads, >= 1 (default: all cores)");
  cmd->footer("Exit codes: 0 written, 2 bad input (not a run, tabular model, bad start).");
  cmd->callback([a, exit_code]() { *exit_code = RunSimulate(*a); });
}

}  // namespace frdp::cli
