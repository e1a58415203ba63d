#include "analysis/problem.h"

#include <omp.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>

#include "analysis/run_json.h"
#include "analysis/run_record.h"
#include "common/error.h"
#include "common/memory.h"
#include "grid/cells.h"
#include "model/data_dirs.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "models/file_model/model_file_def.h"
#include "safety/layout.h"
#include "solve/memory_estimate.h"

namespace fs = std::filesystem;

namespace frdp::analysis {

const ContinuousModel* Problem::continuous() const {
  return dynamic_cast<const ContinuousModel*>(model.get());
}
const TabularModel* Problem::tabular() const {
  return dynamic_cast<const TabularModel*>(model.get());
}

namespace {

constexpr double kMaxMemoryBudget = 1125899906842624.0;  // 2^50 bytes


void CheckKeys(const toml::table& t, const std::string& where,
               const std::vector<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw UserError(Str(where, ": unknown key '", key, "' (expected ", list, ")"));
  }
}

template <typename T>
T Get(const toml::table& t, const char* key, T def, const std::string& where) {
  const auto node = t[key];
  if (!node) return def;
  if constexpr (std::is_same_v<T, double>) {
    FRDP_THROW_UNLESS(node.is_floating_point() || node.is_integer(),
                      Str(where, ": '", key, "' must be a number"));
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    FRDP_THROW_UNLESS(node.is_integer(), Str(where, ": '", key, "' must be an integer"));
  } else {
    FRDP_THROW_UNLESS(node.is_string(), Str(where, ": '", key, "' must be a string"));
  }
  return *node.template value<T>();
}

// The command line's value if given, else the config key's, else `def`.
template <typename T>
T Pick(const std::optional<T>& flag, const toml::table& t, const char* key, T def,
       const std::string& where) {
  return flag ? *flag : Get<T>(t, key, std::move(def), where);
}

// The top-level keys of a config hold the types the header comment shows.
void CheckConfigTypes(const toml::table& config, const std::string& where) {
  const auto require = [&](const char* key, bool ok, const char* what) {
    FRDP_THROW_UNLESS(!config[key] || ok,
                      Str(where, ": '", key, "' must be ", what, ", got ", config[key].type()));
  };
  require("model", config["model"].is_string(), "a string (a model name or model file)");
  require("grid", config["grid"].is_string() || config["grid"].is_table(),
          "a string (a grid name or file) or a [grid] table");
  require("out", config["out"].is_string(), "a string (the run directory)");
  FRDP_THROW_UNLESS(!config["out"] || !config["out"].value_or(std::string()).empty(),
                    Str(where, ": 'out' is empty"));
  require("solver", config["solver"].is_table(), "a [solver] table");
  require("integrator", config["integrator"].is_table(), "an [integrator] table");
}

// A config's `model = "path.toml"`: the path as given, else relative to the config's directory.
std::string ModelFilePath(const std::string& model, const std::string& config_path) {
  if (fs::is_regular_file(model)) return model;
  const fs::path beside = fs::path(config_path).parent_path() / model;
  FRDP_THROW_UNLESS(
      fs::is_regular_file(beside),
      Str(config_path, ": model file '", model, "' not found (neither as given nor in ",
          fs::path(config_path).parent_path().string(), ")"));
  return beside.string();
}

static_assert(BetweenSamples{}.substeps == models::kDefaultSubsteps);

// Safety between samples: the flag, else the config's [integrator] key, else the model
// file's (between_samples, on by default where it has obstacles); built-in models off.
void ResolveBetweenSamples(const ProblemArgs& args, const toml::table& integ_t,
                           const std::string& where, const models::ModelFile* file, Problem& p) {
  BetweenSamples& b = p.successors.integrator.between;
  if (file) b.on = file->between_samples();
  if (file && file->between_substeps() > 0) b.substeps = file->between_substeps();
  if (const auto v = integ_t["between_samples"]) {
    FRDP_THROW_UNLESS(v.is_boolean(), Str(where, ": 'between_samples' must be true or false"));
    b.on = *v.value<bool>();
  }
  b.substeps = static_cast<int>(Get<std::int64_t>(integ_t, "between_substeps", b.substeps, where));
  if (args.between_samples) b.on = *args.between_samples;
  if (args.between_substeps) b.substeps = *args.between_substeps;
  FRDP_THROW_UNLESS(!p.tabular() || !args.between_samples.value_or(false),
                    Str("model '", p.model->name(),
                        "' is tabular: it has no time between samples; drop --between-samples"));
  if (p.tabular()) b.on = false;
}

// Held actions (ProblemArgs::hold): the flag, else the config's [integrator] hold, else 1.
// A hold K > 1 makes the model's step K of its dt: dt := K·dt, gamma := gamma^K (so that F
// keeps its meaning, γ^N for arrival N of the original steps, up to the rounding to whole
// held steps); the K samples are checked by IntegratorOptions::samples.
int ResolveHold(const ProblemArgs& args, const toml::table& config, const std::string& where,
                const std::string& model_name, ParamSet* params) {
  std::int64_t hold = 1;
  if (const toml::table* it = config["integrator"].as_table())
    hold = Get<std::int64_t>(*it, "hold", hold, where + " [integrator]");
  if (args.hold) hold = *args.hold;
  FRDP_THROW_UNLESS(hold >= 1 && hold <= 1000,
                    Str("--hold must be a whole number of steps in [1, 1000], got ", hold));
  if (hold == 1) return 1;
  FRDP_THROW_UNLESS(params->Has("dt"), Str("model '", model_name,
                                           "' has no time step (parameter dt); --hold needs "
                                           "a continuous model"));
  params->Set("dt", Str(std::setprecision(17), params->Double("dt") * double(hold)));
  params->Set("gamma", Str(std::setprecision(17), std::pow(params->Double("gamma"), double(hold))));
  return static_cast<int>(hold);
}

}  // namespace

// A --max-memory budget: whole bytes, optionally with a k/M/G (10^3, 10^6, 10^9) suffix.
std::uint64_t ParseBytes(const std::string& s) {
  FRDP_THROW_UNLESS(!s.empty(), "--max-memory is empty");
  double mult = 1;
  std::string num = s;
  const char last = s.back();
  if (last == 'k' || last == 'K') mult = 1e3;
  if (last == 'M') mult = 1e6;
  if (last == 'G') mult = 1e9;
  if (mult != 1) num.pop_back();
  char* end = nullptr;
  const double v = std::strtod(num.c_str(), &end);
  FRDP_THROW_UNLESS(end == num.c_str() + num.size() && !num.empty() && v > 0,
                    Str("--max-memory expects bytes like 8G or 500M, got '", s, "'"));
  const double bytes = v * mult;
  FRDP_THROW_UNLESS(std::isfinite(bytes) && bytes <= kMaxMemoryBudget,
                    Str("--max-memory must be at most 2^50 bytes (1.1e15), got '", s, "'"));
  FRDP_THROW_UNLESS(bytes >= 1 && bytes == std::floor(bytes),
                    Str("--max-memory must be a whole number of bytes >= 1, got '", s, "'"));
  return static_cast<std::uint64_t>(bytes);
}

namespace {

// A task layout sets the goal and hazard parameters of a model that has exactly as many
// hazards (hazard_1_x ... hazard_n_y) as the layout.
void ApplyLayout(const std::string& path, const std::string& model, ParamSet* params) {
  const safety::Layout l = safety::ReadLayout(path);
  const int n = static_cast<int>(l.hazards.size());
  int m = 0;
  while (params->Has(Str("hazard_", m + 1, "_x"))) ++m;
  FRDP_THROW_UNLESS(params->Has("goal_x") && m > 0,
                    Str("--layout ", path, ": model '", model,
                        "' has no goal_x and hazard_1_x parameters to set"));
  FRDP_THROW_UNLESS(m == n,
                    Str("--layout ", path, " has ", n, " hazards, model '", model, "' has ", m));
  for (const std::string& a : safety::LayoutAssignments(l)) params->SetAssignment(a);
}


// Interpolation, solver, integrator, memory and thread options of a problem whose model and
// grid are set: defaults, then the config's tables, then the command line's flags; the
// memory estimate before any per-node work.
void ResolveOptions(const ProblemArgs& args, const toml::table& config,
                    const std::string& model_name, const models::ModelFile* model_file,
                    const ParamSet& params, Problem& p) {
  if (args.interpolation) {
    FRDP_THROW_UNLESS(!p.tabular(), Str("model '", model_name,
                                        "' is tabular: its grid has no interpolation; drop "
                                        "--interpolation"));
    p.grid = Grid(p.grid.axes(), ParseEnum<Interpolation>(*args.interpolation), p.grid.name());
  }

  // Solver and integrator options: defaults, config, then flags.
  const std::string sw = p.config_path + " [solver]";
  const std::string iw = p.config_path + " [integrator]";
  toml::table solver_t, integ_t;
  if (const toml::table* t = config["solver"].as_table()) solver_t = *t;
  if (const toml::table* t = config["integrator"].as_table()) integ_t = *t;
  CheckKeys(solver_t, sw, {"method", "tol", "max_sweeps", "semantics", "kernel", "blocks",
                       "precision", "goal_nodes"});
  CheckKeys(integ_t, iw, {"rtol", "atol", "between_samples", "between_substeps", "hold"});
  // Absent values keep the options structs' defaults.
  SolverOptions& so = p.solver;
  so.method = ParseEnum<Method>(Pick(args.method, solver_t, "method", ToString(so.method), sw));
  so.semantics =
      ParseEnum<Semantics>(Pick(args.semantics, solver_t, "semantics", ToString(so.semantics), sw));
  so.kernel =
      ParseEnum<SweepKernel>(Pick(args.kernel, solver_t, "kernel", ToString(so.kernel), sw));
  so.precision = ParseEnum<Precision>(
      Pick(args.precision, solver_t, "precision", ToString(so.precision), sw));
  so.tol = Pick(args.tol, solver_t, "tol", so.tol, sw);
  so.max_sweeps = Pick(args.max_sweeps, solver_t, "max_sweeps", so.max_sweeps, sw);
  const std::int64_t blocks = Pick(args.blocks, solver_t, "blocks", std::int64_t{so.blocks}, sw);
  FRDP_THROW_UNLESS(blocks >= 0 && blocks <= std::numeric_limits<int>::max(),
                    Str(sw, ": blocks must be in [0, 2^31), got ", blocks));
  so.blocks = static_cast<int>(blocks);
  std::string why;
  FRDP_THROW_UNLESS(so.IsValid(&why), "solver options: " + why);
  IntegratorOptions& io = p.successors.integrator;
  io.rtol = Pick(args.rtol, integ_t, "rtol", io.rtol, iw);
  io.atol = Pick(args.atol, integ_t, "atol", io.atol, iw);
  ResolveBetweenSamples(args, integ_t, iw, model_file, p);
  FRDP_THROW_UNLESS(io.IsValid(&why), "integrator options: " + why);
  if (args.max_memory) p.successors.memory_limit = ParseBytes(*args.max_memory);
  if (args.table) p.successors.storage = ParseEnum<TableStorage>(*args.table);
  const std::string goal_nodes = Pick(args.goal_nodes, solver_t, "goal_nodes",
                                      std::string("terminal"), sw);
  FRDP_THROW_UNLESS(goal_nodes == "terminal" || goal_nodes == "continue",
                    Str(sw, ": goal_nodes must be terminal or continue, got '", goal_nodes, "'"));
  FRDP_THROW_UNLESS(goal_nodes == "terminal" || !p.tabular(),
                    Str("model '", model_name, "' is tabular: its goal states are absorbing; "
                                               "drop --goal-nodes continue"));
  p.successors.goal_nodes_continue = goal_nodes == "continue";
  SetThreads(args.threads);
  // The memory estimate comes before any per-node work, such as the check that a file
  // model's expressions are finite at every node (named if not).
  if (!args.whole_grid_memory) {
    // the caller refuses what does not fit
  } else if (const ContinuousModel* c = p.continuous()) {
    // Without rewards, as `frdp solve` builds the table: commands that store them are
    // checked again with them by BuildTable.
    SuccessorOptions no_rewards = p.successors;
    no_rewards.rewards = false;
    RequireSolveMemory(p.grid, PlanTableLayout(*c, p.grid, no_rewards),
                       p.successors.memory_limit, p.solver.kernel, p.solver.precision);
  } else {
    // A tabular model's outcomes per pair are known only once listed; one per pair is a
    // lower bound that refuses oversized maps before the listing allocates.
    TableLayout lower;
    lower.num_nodes = p.tabular()->num_states();
    lower.num_actions = p.model->num_actions();
    lower.K = 1;
    RequireSolveMemory(p.grid, lower, p.successors.memory_limit);
  }
  // inflate = "cell" obstacles are sized by the run's grid.
  if (model_file && model_file->inflates_by_cell())
    p.model = model_file->MakeOnGrid(params, p.grid);
  models::CheckFileModelAtNodes(*p.model, p.grid);
}

}  // namespace

// The model files shipped in models/safety/ answer to their names ("point-goal" is
// models/safety/point_goal.toml) unless a built-in model has the name.
std::string ShippedModelFile(const std::string& name) {
  if (name.ends_with(".toml")) return name;
  for (const ModelEntry& e : Models())
    if (e.name == name) return name;
  std::string stem = name;
  std::replace(stem.begin(), stem.end(), '-', '_');
  const std::string path = Str(ModelsDataDir(), "/safety/", stem, ".toml");
  return fs::is_regular_file(path) ? path : name;
}

Problem ProblemForModel(std::unique_ptr<Model> model, const ProblemArgs& args) {
  Problem p;
  p.model = std::move(model);
  FRDP_THROW_UNLESS(args.sets.empty(), "parameters of a model object are set when it is made");
  FRDP_THROW_UNLESS(args.hold.value_or(1) == 1,
                    "a model object's dt and gamma are set when it is made; hold is not "
                    "available for it");
  if (const TabularModel* tab = p.tabular()) {
    FRDP_THROW_UNLESS(!args.grid, Str("model '", p.model->name(),
                                      "' is tabular and has its own grid; drop --grid"));
    p.grid = tab->grid();
    p.grid_source = p.grid.name();
  } else {
    const std::string g = args.grid.value_or(p.model->default_grid());
    FRDP_THROW_UNLESS(!g.empty(),
                      Str("model '", p.model->name(), "' has no default grid; give a grid"));
    p.grid = LoadGrid(g, *p.model);
    p.grid_source = g;
  }
  ResolveOptions(args, toml::table{}, p.model->name(), nullptr, p.model->params(), p);
  p.out = args.out.value_or(Str("runs/", p.model->name(), "-", p.grid.name()));
  return p;
}

Problem ResolveProblem(const ProblemArgs& args) {
  Problem p;
  toml::table config;
  std::string model_name = args.model_or_config;
  const std::string model_arg = ShippedModelFile(args.model_or_config);
  // A .toml argument is a model file if it has [[state]] tables, else a config file.
  std::shared_ptr<const models::ModelFile> model_file;
  if (model_arg.ends_with(".toml")) {
    p.config_path = model_arg;
    FRDP_THROW_UNLESS(fs::is_regular_file(p.config_path),
                      Str("config file '", p.config_path, "' not found"));
    try {
      config = toml::parse_file(p.config_path);
    } catch (const toml::parse_error& e) {
      throw UserError(Str(p.config_path, ":", e.source().begin.line, ":", e.source().begin.column,
                          ": malformed TOML: ", e.description()));
    }
    if (models::IsModelFile(config)) {
      model_file = models::ReadModelFile(p.config_path);
      p.config_path.clear();
      config = toml::table{};
    } else {
      CheckKeys(config, p.config_path, {"model", "grid", "out", "params", "solver", "integrator"});
      CheckConfigTypes(config, p.config_path);
      const auto m = config["model"].value<std::string>();
      FRDP_THROW_UNLESS(m.has_value(), Str(p.config_path,
                                           ": needs model = \"NAME\" (or [[state]] tables, if it "
                                           "is meant as a model file)"));
      model_name = *m;
      if (model_name.ends_with(".toml"))
        model_file = models::ReadModelFile(ModelFilePath(model_name, p.config_path));
    }
  }

  // Model parameters: defaults, then the config's [params], then --set.
  const ModelEntry entry = model_file ? model_file->entry() : FindModel(model_name);
  ParamSet params = entry.defaults();
  if (const toml::table* t = config["params"].as_table()) {
    params.SetFromToml(*t, p.config_path + " [params]");
  } else {
    FRDP_THROW_UNLESS(!config["params"], Str(p.config_path, ": [params] must be a table"));
  }
  if (args.layout) ApplyLayout(*args.layout, entry.name, &params);
  for (const auto& s : args.sets) params.SetAssignment(s);
  const int hold = ResolveHold(args, config, p.config_path, entry.name, &params);
  p.model = entry.make(params);
  p.successors.integrator.samples = hold;

  // Grid.
  if (const TabularModel* tab = p.tabular()) {
    FRDP_THROW_UNLESS(!args.grid && !config["grid"],
                      Str("model '", model_name, "' is tabular and has its own grid; drop --grid"));
    p.grid = tab->grid();
    p.grid_source = p.grid.name();
  } else if (args.grid) {
    p.grid = LoadGrid(*args.grid, *p.model);
    p.grid_source = *args.grid;
  } else if (const toml::table* gt = config["grid"].as_table()) {
    p.grid = GridFromToml(*gt, *p.model, "inline", p.config_path + " [grid]");
    p.grid_source = p.config_path + " [grid]";
  } else if (model_file && model_file->grid() && !config["grid"]) {
    const toml::table& gt = *model_file->grid();
    p.grid = GridFromToml(gt, *p.model, gt["name"].value_or(std::string("inline")),
                          model_file->path() + " [grid]");
    p.grid_source = model_file->path() + " [grid]";
  } else {
    const std::string g = config["grid"].value_or(p.model->default_grid());
    FRDP_THROW_UNLESS(!g.empty(), Str("model '", p.model->name(),
                                      "' has no [grid] and no default_grid; give --grid"));
    p.grid = LoadGrid(g, *p.model);
    p.grid_source = g;
  }

  ResolveOptions(args, config, model_name, model_file.get(), params, p);
  p.out = args.out ? *args.out
                   : config["out"].value_or(Str("runs/", p.model->name(), "-", p.grid.name()));
  return p;
}

Problem LoadRunProblem(const std::string& run_dir, nlohmann::json* result) {
  const fs::path dir(run_dir);
  const fs::path rj = dir / "result.json";
  FRDP_THROW_UNLESS(fs::is_directory(dir), Str("run '", run_dir, "' is not a directory"));
  FRDP_THROW_UNLESS(fs::is_regular_file(rj),
                    Str("run '", run_dir, "' has no result.json: not a frdp run directory"));
  nlohmann::json j = ReadJsonFile(rj);
  const JsonField r(j, rj.string());
  Problem p;
  const JsonField model = r.at("model");
  const std::string name = model.at("name").string();
  // A file model is rebuilt from the text recorded in the run, not from the file, which
  // may have changed since.
  std::shared_ptr<const models::ModelFile> model_file;
  if (model.contains("file_text"))
    model_file = models::ParseModelFile(model.at("file_text").string(), model.at("file").string());
  ParamSet params;
  if (model.contains("arrays")) {  // a tabular model from arrays: stored in the run
    p.model = ReadModelArrays(dir, model.json());
  } else {
    const ModelEntry entry = model_file ? model_file->entry() : FindModel(name);
    params = entry.defaults();
    params.SetFromJson(model.at("params").json(), rj.string());
    p.model = entry.make(params);
  }
  const JsonField grid = r.at("grid");
  if (const TabularModel* tab = p.tabular()) {
    p.grid = tab->grid();
  } else {
    std::vector<Axis> axes;
    const JsonField ja = grid.at("axes");
    constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
    for (size_t i = 0; i < ja.size(); ++i) {
      const JsonField a = ja.at(i);
      axes.push_back({a.at("name").string(), a.at("unit").string(), a.at("lo").number(),
                      a.at("hi").number(), static_cast<int>(a.at("n").integer(-kIntMax, kIntMax)),
                      a.at("periodic").boolean(), {}});
      if (a.contains("nodes")) {
        const JsonField nodes = a.at("nodes");
        for (size_t k = 0; k < nodes.size(); ++k) axes.back().nodes.push_back(nodes.at(k).number());
      }
    }
    p.grid = Grid(axes, ParseEnum<Interpolation>(grid.at("interpolation").string()),
                  grid.at("name").string());
    p.successors.integrator.rtol = r.at("integrator").at("rtol").number();
    p.successors.integrator.atol = r.at("integrator").at("atol").number();
    // Written only when on (runs without the key checked constraints at the instants).
    if (r.at("integrator").contains("between_samples")) {
      const JsonField b = r.at("integrator").at("between_samples");
      p.successors.integrator.between.on = true;
      p.successors.integrator.between.substeps =
          static_cast<int>(b.at("substeps").integer(1, 1000000));
    }
    // Written only for held actions (the recorded dt and gamma are the held step's already).
    if (r.at("integrator").contains("hold"))
      p.successors.integrator.samples =
          static_cast<int>(r.at("integrator").at("hold").at("steps").integer(1, 1000));
    if (model_file && model_file->inflates_by_cell())
      p.model = model_file->MakeOnGrid(params, p.grid);
    // Written only when "continue" (older runs have terminal goal nodes).
    if (r.contains("successors") && r.at("successors").contains("goal_nodes"))
      p.successors.goal_nodes_continue = r.at("successors").at("goal_nodes").string() == "continue";
  }
  p.grid_source = grid.at("source").string();
  if (r.contains("solver")) {
    const JsonField s = r.at("solver");
    p.solver.method = ParseEnum<Method>(s.at("method").string());
    p.solver.semantics = ParseEnum<Semantics>(s.at("semantics").string());
    p.solver.tol = s.at("tol").number();
    p.solver.max_sweeps = s.at("max_sweeps").integer();
  }
  p.out = run_dir;
  *result = std::move(j);
  return p;
}

int MaxThreads() { return std::max(64, 4 * omp_get_num_procs()); }

void SetThreads(std::optional<int> threads) {
  if (!threads) return;
  FRDP_THROW_UNLESS(*threads >= 1, Str("--threads must be >= 1, got ", *threads));
  FRDP_THROW_UNLESS(*threads <= MaxThreads(), Str("--threads must be <= ", MaxThreads(),
                                                  " (4 per core, at least 64), got ", *threads));
  omp_set_num_threads(*threads);
}

std::string InvarianceNote(const ContinuousModel& model, const Grid& grid) {
  std::string axes;
  for (int d : model.drift_free_axes())
    if (!grid.axis(d).uniform()) axes += (axes.empty() ? "'" : ", '") + grid.axis(d).name + "'";
  if (axes.empty()) return "";
  return Str("drift-free axes ", axes,
             " are non-uniform on this grid, so translations along them "
             "do not map nodes onto nodes: they are sub-node axes of the table (stencils stored "
             "per node along them)",
             InvariantStorageApplies(model, grid)
                 ? ""
                 : "; no uniform drift-free axis is left: explicit table");
}

RegionReport ProblemRegions(const Problem& p, const std::vector<double>& F, double zero_tol) {
  const std::vector<double> levels = p.model->default_levels();
  if (p.tabular()) return CountRegions(F, p.grid.size(), zero_tol, 1.0, levels);
  RegionReport r = p.grid.uniform()
                       ? CountRegions(F, p.grid.size(), zero_tol, p.grid.cell_volume(), levels)
                       : CountRegions(
                             F, p.grid.size(), zero_tol,
                             [&](std::int64_t i) { return p.grid.NodeVolume(i); }, levels);
  const CellCounts c = CountCellsByCorners(p.grid, [&](std::int64_t i) { return F[i] > zero_tol; });
  r.has_cells = true;
  r.cells_fr = {c.all.count, c.all.volume};
  r.cells_straddling = {c.some.count, c.some.volume};
  r.cells_not_fr = {c.none.count, c.none.volume};
  return r;
}

SuccessorTable BuildTable(const Problem& p, Progress& progress, double held_bytes) {
  if (const TabularModel* tab = p.tabular()) return BuildSuccessors(*tab, p.successors);
  const TableLayout layout = PlanTableLayout(*p.continuous(), p.grid, p.successors);
  const double estimate =
      EstimateSolveBytes(layout, p.solver.kernel, p.solver.precision) + held_bytes;
  if (progress.enabled() && p.notes)
    std::fprintf(stderr, "[frdp] %s on %s: %lld nodes x %d actions, %s table, memory estimate %s\n",
                 p.model->name().c_str(), p.grid.name().c_str(),
                 static_cast<long long>(p.grid.size()), p.model->num_actions(),
                 layout.invariant() ? "invariant" : "explicit",
                 FormatBytes(estimate).c_str());
  if (progress.enabled() && p.notes) {
    const std::string note = InvarianceNote(*p.continuous(), p.grid);
    if (!note.empty()) std::fprintf(stderr, "[frdp] %s\n", note.c_str());
  }
  RequireSolveMemory(p.grid, layout, p.successors.memory_limit, p.solver.kernel,
                     p.solver.precision, held_bytes);
  SuccessorTable table = BuildSuccessors(*p.continuous(), p.grid, p.successors, progress);
  if (const double beyond = table.stats().runs_beyond_budget_bytes;
      beyond > 0 && progress.enabled() && p.notes)
    std::fprintf(stderr,
                 "[frdp] memory estimate revised to %s: the goal and constraint sets cross the "
                 "grid's lines more often than the estimate's run budget (%s more of row runs, "
                 "checked against the memory left)\n",
                 FormatBytes(estimate + beyond).c_str(), FormatBytes(beyond).c_str());
  return table;
}

}  // namespace frdp::analysis
