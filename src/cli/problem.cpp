#include "cli/problem.h"

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <toml++/toml.h>

#include "common/error.h"
#include "common/memory.h"
#include "io/run_dir.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "solve/memory_estimate.h"

namespace fs = std::filesystem;

namespace frdp::cli {

const ContinuousModel* Problem::continuous() const {
  return dynamic_cast<const ContinuousModel*>(model.get());
}
const TabularModel* Problem::tabular() const {
  return dynamic_cast<const TabularModel*>(model.get());
}

void AddProblemOptions(CLI::App* cmd, ProblemArgs* a) {
  cmd->add_option("model", a->model_or_config,
                  "model name (see `frdp models`) or a config file CONFIG.toml")
      ->required();
  cmd->add_option("--grid,-g", a->grid,
                  "named grid (see `frdp grids`) or a grid .toml file; default: the model's");
  cmd->add_option("--set,-s", a->sets, "override a model parameter: --set name=value (repeatable)")
      ->take_all();
  cmd->add_option("--out,-o", a->out, "output run directory (default runs/<model>-<grid>)");
  cmd->add_option("--method", a->method, "fixed-point sweep: gauss-seidel (default) or jacobi");
  cmd->add_option("--kernel", a->kernel,
                  "risky-Bellman sweep: auto (default: the vectorised column sweep on "
                  "translation-invariant tables), columns, scalar");
  cmd->add_option("--tol", a->tol, "stop when the residual ||F - D F||_inf <= tol (default 1e-9)");
  cmd->add_option("--max-sweeps", a->max_sweeps, "sweep limit (default 1000000)");
  cmd->add_option("--semantics", a->semantics,
                  "expected (default) or sure: E[F(x')] replaced by the worst successor");
  cmd->add_option("--rtol", a->rtol, "ODE relative tolerance (default 1e-10)");
  cmd->add_option("--atol", a->atol, "ODE absolute tolerance (default 1e-12)");
  cmd->add_option("--max-memory", a->max_memory,
                  "refuse runs whose memory estimate exceeds this (bytes, or with k/M/G suffix); "
                  "default: MemAvailable");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all cores)");
  cmd->add_option("--table", a->table,
                  "successor storage: auto (default: translation-invariant where the model's "
                  "drift-free axes allow it), explicit, invariant");
  cmd->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
}

namespace {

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
  return static_cast<std::uint64_t>(v * mult);
}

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

}  // namespace

Problem ResolveProblem(const ProblemArgs& args) {
  Problem p;
  toml::table config;
  std::string model_name = args.model_or_config;
  // A .toml argument is a model file if it has [[state]] tables, else a config file.
  std::shared_ptr<const models::ModelFile> model_file;
  if (args.model_or_config.ends_with(".toml")) {
    p.config_path = args.model_or_config;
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
  for (const auto& s : args.sets) params.SetAssignment(s);
  p.model = entry.make(params);

  // Grid.
  if (const TabularModel* tab = p.tabular()) {
    FRDP_THROW_UNLESS(args.grid.empty() && !config["grid"],
                      Str("model '", model_name, "' is tabular and has its own grid; drop --grid"));
    p.grid = tab->grid();
    p.grid_source = p.grid.name();
  } else if (!args.grid.empty()) {
    p.grid = LoadGrid(args.grid, *p.model);
    p.grid_source = args.grid;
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

  // Solver and integrator options: defaults, config, then flags.
  const std::string sw = p.config_path + " [solver]";
  const std::string iw = p.config_path + " [integrator]";
  toml::table solver_t, integ_t;
  if (const toml::table* t = config["solver"].as_table()) solver_t = *t;
  if (const toml::table* t = config["integrator"].as_table()) integ_t = *t;
  CheckKeys(solver_t, sw, {"method", "tol", "max_sweeps", "semantics", "kernel"});
  CheckKeys(integ_t, iw, {"rtol", "atol"});
  p.solver.method = ParseEnum<Method>(args.method.empty()
                                    ? Get<std::string>(solver_t, "method", "gauss-seidel", sw)
                                    : args.method);
  p.solver.semantics = ParseEnum<Semantics>(
      args.semantics.empty() ? Get<std::string>(solver_t, "semantics", "expected", sw)
                             : args.semantics);
  p.solver.kernel = ParseEnum<SweepKernel>(
      args.kernel.empty() ? Get<std::string>(solver_t, "kernel", "auto", sw) : args.kernel);
  p.solver.tol = args.tol != 0 ? args.tol : Get<double>(solver_t, "tol", 1e-9, sw);
  p.solver.max_sweeps = args.max_sweeps != 0
                            ? args.max_sweeps
                            : Get<std::int64_t>(solver_t, "max_sweeps", 1000000, sw);
  std::string why;
  FRDP_THROW_UNLESS(p.solver.IsValid(&why), "solver options: " + why);
  p.successors.integrator.rtol = args.rtol != 0 ? args.rtol : Get<double>(integ_t, "rtol", 1e-10, iw);
  p.successors.integrator.atol = args.atol != 0 ? args.atol : Get<double>(integ_t, "atol", 1e-12, iw);
  FRDP_THROW_UNLESS(p.successors.integrator.rtol > 0 && p.successors.integrator.atol > 0,
                    "integrator tolerances rtol and atol must be > 0");
  if (!args.max_memory.empty()) p.successors.memory_limit = ParseBytes(args.max_memory);
  if (!args.table.empty()) p.successors.storage = ParseEnum<TableStorage>(args.table);
  FRDP_THROW_UNLESS(args.threads >= 0, Str("--threads must be >= 0, got ", args.threads));
  if (args.threads > 0) omp_set_num_threads(args.threads);
  // A file model's expressions must be finite at every node (named if not).
  models::CheckFileModelAtNodes(*p.model, p.grid);

  p.out = !args.out.empty() ? args.out
                            : config["out"].value_or(
                                  Str("runs/", p.model->name(), "-", p.grid.name()));
  return p;
}

Problem LoadRunProblem(const std::string& run_dir, nlohmann::json* result) {
  const fs::path dir(run_dir);
  const fs::path rj = dir / "result.json";
  FRDP_THROW_UNLESS(fs::is_directory(dir), Str("run '", run_dir, "' is not a directory"));
  FRDP_THROW_UNLESS(fs::is_regular_file(rj),
                    Str("run '", run_dir, "' has no result.json: not a frdp run directory"));
  nlohmann::json j;
  try {
    std::ifstream in(rj);
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str(rj.string(), ": malformed JSON: ", e.what()));
  }
  const std::string where = rj.string();
  try {
    Problem p;
    const std::string name = j.at("model").at("name").get<std::string>();
    // A file model is rebuilt from the text recorded in the run, not from the file, which
    // may have changed since.
    std::shared_ptr<const models::ModelFile> model_file;
    if (j.at("model").contains("file_text"))
      model_file = models::ParseModelFile(j.at("model").at("file_text").get<std::string>(),
                                          j.at("model").at("file").get<std::string>());
    const ModelEntry entry = model_file ? model_file->entry() : FindModel(name);
    ParamSet params = entry.defaults();
    params.SetFromJson(j.at("model").at("params"), where);
    p.model = entry.make(params);
    if (const TabularModel* tab = p.tabular()) {
      p.grid = tab->grid();
    } else {
      std::vector<Axis> axes;
      for (const auto& a : j.at("grid").at("axes"))
        axes.push_back({a.at("name").get<std::string>(), a.at("unit").get<std::string>(),
                        a.at("lo").get<double>(), a.at("hi").get<double>(), a.at("n").get<int>(),
                        a.at("periodic").get<bool>()});
      p.grid = Grid(axes, ParseEnum<Interpolation>(j.at("grid").at("interpolation").get<std::string>()),
                    j.at("grid").at("name").get<std::string>());
      p.successors.integrator.rtol = j.at("integrator").at("rtol").get<double>();
      p.successors.integrator.atol = j.at("integrator").at("atol").get<double>();
    }
    p.grid_source = j.at("grid").at("source").get<std::string>();
    if (j.contains("solver")) {
      const auto& s = j.at("solver");
      p.solver.method = ParseEnum<Method>(s.at("method").get<std::string>());
      p.solver.semantics = ParseEnum<Semantics>(s.at("semantics").get<std::string>());
      p.solver.tol = s.at("tol").get<double>();
      p.solver.max_sweeps = s.at("max_sweeps").get<std::int64_t>();
    }
    p.out = run_dir;
    *result = std::move(j);
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str(where, ": not a frdp result (", e.what(), ")"));
  }
}

SuccessorTable BuildTable(const Problem& p, Progress& progress) {
  if (const TabularModel* tab = p.tabular()) return BuildSuccessors(*tab, p.successors);
  const TableLayout layout = PlanTableLayout(*p.continuous(), p.grid, p.successors);
  if (progress.enabled())
    std::fprintf(stderr, "[frdp] %s on %s: %lld nodes x %d actions, %s table, memory estimate %s\n",
                 p.model->name().c_str(), p.grid.name().c_str(),
                 static_cast<long long>(p.grid.size()), p.model->num_actions(),
                 layout.invariant() ? "invariant" : "explicit",
                 FormatBytes(EstimateSolveBytes(layout)).c_str());
  RequireSolveMemory(p.grid, layout, p.successors.memory_limit);
  return BuildSuccessors(*p.continuous(), p.grid, p.successors, progress);
}

std::vector<std::int64_t> NodeShape(const Grid& g) {
  std::vector<std::int64_t> s;
  for (const Axis& a : g.axes()) s.push_back(a.n);
  return s;
}

nlohmann::json DescribeRun(const Problem& p, const SuccessorTable& t) {
  using nlohmann::json;
  const Model& m = *p.model;
  json j;
  j["frdp_version"] = "0.1.0";
  json model = {{"name", m.name()},
                {"kind", m.kind() == Model::Kind::kTabular ? "tabular" : "continuous"},
                {"description", m.description()},
                {"params", m.params().ToJson()}};
  if (const models::ModelFile* f = models::FileOf(m)) {
    model["file"] = f->path();
    model["file_text"] = f->text();
  }
  if (!p.config_path.empty()) j["config"] = p.config_path;
  j["model"] = model;
  json axes = json::array();
  for (const Axis& a : p.grid.axes())
    axes.push_back({{"name", a.name}, {"unit", a.unit}, {"lo", a.lo}, {"hi", a.hi}, {"n", a.n},
                    {"periodic", a.periodic}, {"spacing", a.spacing()}});
  j["grid"] = {{"name", p.grid.name()},
               {"source", p.grid_source},
               {"interpolation", ToString(p.grid.interpolation())},
               {"nodes", p.grid.size()},
               {"cell_volume", p.grid.cell_volume()},
               {"axes", axes}};
  j["action_names"] = m.action_names();
  j["actions"] = m.actions();
  j["gamma"] = m.gamma();
  if (const ContinuousModel* c = p.continuous()) {
    j["dt"] = c->dt();
    j["integrator"] = {{"method", "SUNDIALS ARKODE ERKStep (adaptive explicit RK)"},
                       {"rtol", p.successors.integrator.rtol},
                       {"atol", p.successors.integrator.atol},
                       {"integrations", t.stats().integrations},
                       {"drift_free_axes", c->drift_free_axes()}};
  } else {
    j["dt"] = nullptr;
  }
  json faces = json::array();
  for (int d = 0; d < p.grid.dim(); ++d)
    for (int side = 0; side < 2; ++side)
      faces.push_back(
          {{"axis", p.grid.axis(d).name},
           {"side", side ? "hi" : "lo"},
           {"count",
            t.stats().out_of_box_face.empty() ? 0 : t.stats().out_of_box_face[2 * d + side]}});
  std::int64_t goal_nodes = 0, violation_nodes = 0;
  for (NodeKind k : t.kinds()) {
    goal_nodes += k == NodeKind::kGoal;
    violation_nodes += k == NodeKind::kViolation;
  }
  j["nodes"] = {{"total", t.num_nodes()},
                {"goal", goal_nodes},
                {"violation", violation_nodes},
                {"free", static_cast<std::int64_t>(t.free_nodes().size())}};
  j["successors"] = {{"pairs", static_cast<std::int64_t>(t.free_nodes().size()) * t.num_actions()},
                     {"storage", t.invariant() ? "invariant" : "explicit"},
                     {"invariant_fallbacks", t.stats().invariant_fallbacks},
                     {"pairs_wrapping", t.stats().pairs_wrapping},
                     {"to_goal", t.stats().pairs_to_goal},
                     {"to_violation", t.stats().pairs_to_violation},
                     {"stencil_size", t.stencil_size()},
                     {"seconds", t.stats().seconds}};
  j["out_of_box"] = {{"total", t.stats().out_of_box},
                     {"faces", faces},
                     {"note",
                      "(node, action) pairs of free nodes whose exact successor left the "
                      "box on a non-periodic axis; counted as violations"}};
  return j;
}

nlohmann::json DescribeSolve(const SolverOptions& o, const SolveSummary& s) {
  return {{"method", ToString(o.method)},
          {"semantics", ToString(o.semantics)},
          {"tol", o.tol},
          {"max_sweeps", o.max_sweeps},
          {"termination", ToString(s.termination)},
          {"sweeps", s.sweeps},
          {"kernel", s.kernel},
          {"residual", s.residual},
          {"bound", s.bound},
          {"bound_definition", "||F - F_fixed_point||_inf <= gamma/(1-gamma) * residual"},
          {"seconds", s.seconds}};
}

void WriteResultJson(const RunDir& dir, const nlohmann::json& j) {
  WriteFileAtomic(dir.Path("result.json"), j.dump(2) + "\n");
}

}  // namespace frdp::cli
