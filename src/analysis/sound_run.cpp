#include "analysis/sound_run.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "analysis/figures.h"
#include "analysis/run_record.h"
#include "common/error.h"
#include "common/memory.h"
#include "io/npy.h"
#include "io/run_dir.h"
#include "models/file_model.h"
#include "plots/run_figures.h"
#include "regions/regions.h"

namespace frdp::analysis {

nlohmann::json DescribeBracket(const sound::Bracket& b, const sound::CellImages& images,
                               double box_volume) {
  const double undecided = b.outer_volume - b.inner_volume;
  return {
      {"cells", "the box of the spacing's width centred on each node, clipped to the state box"},
      {"inner", {{"cells", b.inner_cells}, {"volume", b.inner_volume}, {"layers", b.inner_layers}}},
      {"outer", {{"cells", b.outer_cells}, {"volume", b.outer_volume}, {"layers", b.outer_layers}}},
      {"undecided",
       {{"cells", b.outer_cells - b.inner_cells},
        {"volume", undecided},
        {"fraction_of_box", undecided / box_volume}}},
      {"box_volume", box_volume},
      {"predecessors", b.invariant ? "invariant" : "explicit"},
      {"predecessor_entries", b.predecessor_entries},
      {"assumptions",
       {{"action", "held constant over each step dt (zero-order hold)"},
        {"inner_constraints",
         "checked on an enclosure of the whole tube over [0, dt] of every step, leaving the "
         "state box on a non-periodic axis counts as a violation"},
        {"outer_constraints",
         "checked at the sampling instants only (so the bracket holds for "
         "both readings of safety between samples)"},
        {"goal", "checked at the sampling instants (the image after dt)"},
        {"integration_error",
         "10 (|Phi - Phi_tight| + rtol |Phi| + atol) per axis, Phi_tight at tolerances 100x "
         "tighter: an a-posteriori estimate, not a proof"},
        {"integration_error_bound_max", images.max_error()},
        {"rounding", "every derived box widened by 1e-9 of its axis' extent"}}},
      {"arrays",
       {{"inner",
         {{"file", "inner.npy"},
          {"dtype", "int32"},
          {"note", "N >= 0: every state of the cell is FR and F >= gamma^N; -1 not inner"}}},
        {"outer",
         {{"file", "outer.npy"},
          {"dtype", "int32"},
          {"note", "M >= 0: F <= gamma^M on the cell; -1: no state of the cell is FR"}}},
        {"inner_policy",
         {{"file", "inner_policy.npy"},
          {"dtype", "int32"},
          {"note",
           "the action that won the inner cell; -1 on goal cells and "
           "outside the inner region"}}},
        {"inner_hold",
         {{"file", "inner_hold.npy"},
          {"dtype", "int32"},
          {"note",
           "steps the inner controller holds that action (1, 2, 4, ...; "
           "0 where inner_policy is -1)"}}}}},
      {"timings",
       {{"images_s", images.seconds()},
        {"bracket_s", b.seconds},
        {"bracket_checks_s", b.checks_seconds},
        {"bracket_table_s", b.table_seconds},
        {"bracket_inner_s", b.inner_seconds},
        {"bracket_outer_s", b.outer_seconds},
        {"bracket_checks_cpu_s", b.checks_cpu_seconds},
        {"bracket_table_cpu_s", b.table_cpu_seconds},
        {"bracket_inner_cpu_s", b.inner_cpu_seconds},
        {"bracket_outer_cpu_s", b.outer_cpu_seconds}}}};
}

SoundSolveReport RunSoundSolve(const ProblemArgs& args, const SolveRunOptions& options,
                               const SoundRunOptions& sound) {
  const auto start = std::chrono::steady_clock::now();
  FRDP_THROW_UNLESS(args.semantics == "sound", "RunSoundSolve needs --semantics sound");
  ProblemArgs interpolated = args;
  interpolated.semantics.reset();
  Problem p = ResolveProblem(interpolated);
  const ContinuousModel* model = p.continuous();
  FRDP_THROW_UNLESS(model != nullptr,
                    Str("--semantics sound needs a continuous model; '", p.model->name(),
                        "' is tabular (use --semantics sure for its guaranteed region)"));
  FRDP_THROW_UNLESS(p.successors.integrator.samples == 1,
                    "--semantics sound holds actions itself (--sound-hold); drop --hold");
  FRDP_THROW_UNLESS(model->interval_bounds() != nullptr,
                    Str("--semantics sound: model '", model->name(),
                        "' gives no interval bounds of f, its Jacobian, h and g over a box "
                        "(ContinuousModel::interval_bounds); the built-in acc, quad-hover and "
                        "quad-track and model files give them"));
  for (const Axis& ax : p.grid.axes())  // cells are boxes of the uniform spacing around nodes
    FRDP_THROW_UNLESS(ax.uniform(),
                      Str("--semantics sound: axis '", ax.name, "' of grid '", p.grid.name(),
                          "' is non-uniform; the sound mode's cells (a box of the spacing "
                          "around each node) need uniform axes"));
  RunDir::ValidateTarget(p.out);
  Progress progress(!args.quiet);
  RequireMemory(Str("the sound mode's cell images on grid '", p.grid.name(), "'"),
                sound::CellImages::EstimateBytes(*model, p.grid, sound.max_hold),
                p.successors.memory_limit);

  SoundSolveReport r;
  nlohmann::json described;
  {
    const sound::CellImages images(*model, p.grid, p.successors.integrator, sound.max_hold,
                                   progress);
    r.bracket = sound::SolveBracket(*model, p.grid, images, p.successors.memory_limit, progress,
                                    p.successors.storage);
    for (std::int64_t c = 0; c < p.grid.size(); ++c) r.box_volume += sound::CellVolume(p.grid, c);
    described = DescribeBracket(r.bracket, images, r.box_volume);
    described["assumptions"]["interval_bounds"] =
        models::FileOf(*model) != nullptr
            ? "from the model file's expressions: interval arithmetic with outward rounding "
              "(basic operations exact or one ulp out, transcendental functions and pow "
              "the floor and ceiling of their exact values, correctly rounded by MPFR) and "
              "forward-mode gradients"
            : "analytic (the built-in model's own)";
    described["memory_estimate_bytes"] =
        sound::CellImages::EstimateBytes(*model, p.grid, sound.max_hold) +
        sound::EstimateBracketBytes(p.grid, images, r.bracket.invariant);
    described["max_hold_steps"] = sound.max_hold;
  }
  const sound::Bracket& b = r.bracket;
  const double gamma = model->gamma();
  auto extra = [&](const Problem& solved, const FrSolution& sol, const RunDir& dir,
                   nlohmann::json& j, std::vector<std::string>& figures) {
    const Grid& grid = solved.grid;
    const auto shape = NodeShape(grid);
    WriteNpy(dir.Path("inner.npy"), shape, b.inner_steps.data());
    WriteNpy(dir.Path("outer.npy"), shape, b.outer_steps.data());
    WriteNpy(dir.Path("inner_policy.npy"), shape, b.inner_action.data());
    WriteNpy(dir.Path("inner_hold.npy"), shape, b.inner_hold.data());
    const double tol = sol.summary.bound;
    for (std::int64_t c = 0; c < grid.size(); ++c) {
      const double lower = b.inner_steps[c] >= 0 ? std::pow(gamma, b.inner_steps[c]) : -1.0;
      const double upper = b.outer_steps[c] >= 0 ? std::pow(gamma, b.outer_steps[c]) : 0.0;
      if (sol.F[c] < lower - tol || sol.F[c] > upper + tol) ++r.outside_bracket;
      const bool fr = Classify(sol.F[c], tol) == RegionLabel::kFr;
      if ((fr && b.outer_steps[c] < 0) || (!fr && b.inner_steps[c] >= 0)) ++r.label_outside_bracket;
    }
    described["interpolated_outside_bracket"] = {
        {"value_nodes", r.outside_bracket},
        {"fr_label_nodes", r.label_outside_bracket},
        {"note",
         "nodes where the interpolated F* of this grid leaves [lower, upper] of its "
         "cell by more than its certified bound; nodes labelled FR outside the outer "
         "region or not FR inside the inner region"}};
    if (options.figures) {
      std::vector<double> in(grid.size()), out(grid.size()), fr(grid.size());
      for (std::int64_t c = 0; c < grid.size(); ++c) {
        in[c] = b.inner_steps[c] >= 0;
        out[c] = b.outer_steps[c] >= 0;
        fr[c] = Classify(sol.F[c], tol) == RegionLabel::kFr;
      }
      const Slice slice = FigureSlice(grid, options.slice, std::nullopt);
      std::filesystem::create_directories(dir.Path("figures"));
      WriteFileAtomic(dir.Path("figures/bracket.svg"),
                      plots::BracketSvg(grid, slice, in, out, fr,
                                        Str(model->name(), " on ", grid.name(),
                                            ": sound bracket of the FR region")));
      figures.push_back("figures/bracket.svg");
    }
    j["semantics"] = "sound";
    j["sound"] = described;
  };
  r.interpolated = SolveAndWrite(p, options, progress, start, extra);
  r.model = r.interpolated.model;
  r.grid = r.interpolated.grid;
  r.dir = r.interpolated.dir;
  return r;
}

}  // namespace frdp::analysis
