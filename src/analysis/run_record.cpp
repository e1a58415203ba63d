#include "analysis/run_record.h"

#include <cmath>

#include "common/error.h"
#include "models/array_model.h"
#include "models/file_model.h"

namespace fs = std::filesystem;

namespace frdp::analysis {

std::vector<std::int64_t> NodeShape(const Grid& g) {
  std::vector<std::int64_t> s;
  for (const Axis& a : g.axes()) s.push_back(a.n);
  return s;
}

TableSummary SummarizeTable(const SuccessorTable& t) {
  TableSummary s;
  s.nodes = t.num_nodes();
  s.goal = t.count(NodeKind::kGoal);
  s.violation = t.count(NodeKind::kViolation);
  s.free = static_cast<std::int64_t>(t.free_nodes().size());
  s.num_actions = t.num_actions();
  s.stencil_size = t.stencil_size();
  s.invariant = t.invariant();
  s.stats = t.stats();
  return s;
}

nlohmann::json DescribeRun(const Problem& p, const SuccessorTable& t) {
  return DescribeRun(p, SummarizeTable(t));
}

nlohmann::json DescribeRun(const Problem& p, const TableSummary& t) {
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
  for (const Axis& a : p.grid.axes()) {
    axes.push_back({{"name", a.name},
                    {"unit", a.unit},
                    {"lo", a.lo},
                    {"hi", a.hi},
                    {"n", a.n},
                    {"periodic", a.periodic},
                    {"spacing", a.uniform() ? a.spacing() : a.min_spacing()}});
    if (!a.uniform()) {  // spacing is then the smallest one
      axes.back()["nodes"] = a.nodes;
      axes.back()["uniform"] = false;
    }
  }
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
                       {"integrations", t.stats.integrations},
                       {"drift_free_axes", c->drift_free_axes()}};
    const BetweenSamples& b = p.successors.integrator.between;
    if (b.on)
      j["integrator"]["between_samples"] = {
          {"substeps", b.substeps},
          {"max_internal_step", b.max_step(c->dt())},
          {"pairs_violating_between_samples", t.stats.pairs_between_samples},
          {"rule",
           "a step is a violation if some h_i > 0 at a point of (0, dt]: SUNDIALS root finding "
           "on h with internal steps <= dt/substeps (h checked at every internal step end; "
           "paths of drift-free sub-nodes shifted to each node); a stay in {h_i > 0} longer "
           "than dt/substeps is always caught"}};
    if (const int k = p.successors.integrator.samples; k > 1)
      j["integrator"]["hold"] = {
          {"steps", k},
          {"sample_dt", c->dt() / k},
          {"rule",
           "each step holds its action over `steps` samples of sample_dt; dt and gamma above are "
           "the held step's (--hold multiplied dt by steps and raised gamma to that power); the "
           "box, the constraints and the goal are checked at every sample in order, the first "
           "terminal one deciding"}};
    if (const std::string why = InvarianceNote(*c, p.grid); !why.empty())
      j["successors_note"] = why;
  } else {
    j["dt"] = nullptr;
  }
  json faces = json::array();
  for (int d = 0; d < p.grid.dim(); ++d)
    for (int side = 0; side < 2; ++side)
      faces.push_back(
          {{"axis", p.grid.axis(d).name},
           {"side", side ? "hi" : "lo"},
           {"count", t.stats.out_of_box_face.empty() ? 0 : t.stats.out_of_box_face[2 * d + side]}});
  j["nodes"] = {{"total", t.nodes}, {"goal", t.goal}, {"violation", t.violation}, {"free", t.free}};
  j["successors"] = {{"pairs", t.free * t.num_actions},
                     {"storage", t.invariant ? "invariant" : "explicit"},
                     {"invariant_fallbacks", t.stats.invariant_fallbacks},
                     {"pairs_wrapping", t.stats.pairs_wrapping},
                     {"to_goal", t.stats.pairs_to_goal},
                     {"to_violation", t.stats.pairs_to_violation},
                     {"stencil_size", t.stencil_size},
                     {"seconds", t.stats.seconds}};
  if (p.successors.goal_nodes_continue) j["successors"]["goal_nodes"] = "continue";
  j["out_of_box"] = {{"total", t.stats.out_of_box},
                     {"faces", faces},
                     {"note",
                      "(node, action) pairs of free nodes whose exact successor left the "
                      "box on a non-periodic axis; counted as violations"}};
  return j;
}

nlohmann::json DescribeSolve(const SolverOptions& o, const SolveSummary& s) {
  nlohmann::json j = {
      {"method", ToString(o.method)},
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
  if (o.blocks > 0) j["blocks"] = o.blocks;  // absent: the automatic choice
  // Absent: float64. Float32 sweeps are certified in float64 (the bound is F's).
  if (o.precision != Precision::kFloat64) j["precision"] = ToString(o.precision);
  return j;
}

void WriteResultJson(const RunDir& dir, const nlohmann::json& j) {
  WriteFileAtomic(dir.Path("result.json"), j.dump(2) + "\n");
}

namespace {
const char* const kModelArrays[] = {"offsets", "next", "prob", "reward", "goal", "unsafe"};
}  // namespace

void WriteModelArrays(const RunDir& dir, const Model& model, nlohmann::json& j) {
  const models::ArrayModelData* d = models::ArrayDataOf(model);
  if (!d) return;
  nlohmann::json files = {{"states", d->states},
                          {"actions", d->actions},
                          {"shape", d->shape},
                          {"note",
                           "the transitions of a tabular model given as arrays: outcomes of "
                           "(s, a) are entries offsets[s*actions+a] .. offsets[s*actions+a+1] "
                           "of next, prob and reward; goal and unsafe one flag per state"}};
  auto n = [](const auto& v) { return std::vector<std::int64_t>{std::int64_t(v.size())}; };
  const auto write = [&](const char* name, const auto& v) {
    const std::string file = Str("model_", name, ".npy");
    WriteNpy(dir.Path(file), n(v), v.data());
    files[name] = file;
  };
  write("offsets", d->offsets), write("next", d->next), write("prob", d->prob);
  write("reward", d->reward), write("goal", d->goal), write("unsafe", d->unsafe);
  j["model"]["arrays"] = files;
}

std::unique_ptr<Model> ReadModelArrays(const fs::path& dir, const nlohmann::json& model) {
  const std::string where = (dir / "result.json").string() + ": model.arrays";
  const nlohmann::json& a = model.at("arrays");
  FRDP_THROW_UNLESS(a.is_object(), where + " is not an object");
  models::ArrayModelData d;
  try {
    d.states = a.at("states").get<std::int64_t>();
    d.actions = a.at("actions").get<int>();
    d.shape = a.at("shape").get<std::vector<int>>();
    d.name = model.at("name").get<std::string>();
    d.gamma = model.at("params").at("gamma").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw UserError(Str(where, ": ", e.what()));
  }
  std::vector<std::vector<double>> v;
  for (const char* name : kModelArrays) {
    FRDP_THROW_UNLESS(a.contains(name) && a[name].is_string(),
                      Str(where, " has no file for '", name, "'"));
    const std::string file = a[name].get<std::string>();
    FRDP_THROW_UNLESS(file.find('/') == std::string::npos && file.find("..") == std::string::npos,
                      Str(where, ".", name, " names '", file, "' outside the run"));
    const fs::path path = dir / file;
    FRDP_THROW_UNLESS(fs::is_regular_file(path),
                      Str("run '", dir.string(), "' has no ", file, " (its tabular model)"));
    NpyArray arr = ReadNpy(path.string());
    FRDP_THROW_UNLESS(arr.shape.size() == 1, Str(path.string(), " is not one-dimensional"));
    for (double x : arr.data)
      FRDP_THROW_UNLESS(
          std::isfinite(x) &&
              (std::string(name) == "prob" || std::string(name) == "reward" || x == std::floor(x)),
          Str(path.string(), " holds ", x, ", not ",
              std::string(name) == "prob" || std::string(name) == "reward" ? "a finite number"
                                                                           : "an integer"));
    v.push_back(std::move(arr.data));
  }
  d.offsets.assign(v[0].begin(), v[0].end());
  d.next.assign(v[1].begin(), v[1].end());
  d.prob = std::move(v[2]);
  d.reward = std::move(v[3]);
  for (double x : v[4]) d.goal.push_back(x != 0);
  for (double x : v[5]) d.unsafe.push_back(x != 0);
  return models::MakeArrayModel(std::move(d));
}

NpyArray ReadNodeArray(const fs::path& dir, const std::string& file, const Grid& grid) {
  const fs::path path = dir / file;
  FRDP_THROW_UNLESS(fs::is_regular_file(path), Str("run '", dir.string(), "' has no ", file));
  NpyArray a = ReadNpy(path.string());
  const auto shape = NodeShape(grid);
  std::string want, got;
  for (auto s : shape) want += Str(want.empty() ? "" : ", ", s);
  for (auto s : a.shape) got += Str(got.empty() ? "" : ", ", s);
  FRDP_THROW_UNLESS(a.shape == shape, Str(path.string(), " has shape (", got,
                                          "), but the run's grid has shape (", want, ")"));
  for (double v : a.data)
    FRDP_THROW_UNLESS(std::isfinite(v), Str(path.string(), " contains a non-finite value"));
  return a;
}

std::vector<std::int32_t> ReadPolicyArray(const fs::path& dir, const std::string& file,
                                          const Grid& grid) {
  const NpyArray a = ReadNodeArray(dir, file, grid);
  std::vector<std::int32_t> p(a.data.size());
  for (size_t i = 0; i < p.size(); ++i) {
    FRDP_THROW_UNLESS(a.data[i] == std::floor(a.data[i]),
                      Str(file, " entry ", i, " is ", a.data[i], ", not an action index"));
    p[i] = static_cast<std::int32_t>(a.data[i]);
  }
  return p;
}

}  // namespace frdp::analysis
