// frdp's Python module (frdp._core): models, grids, solve, runs, check, contours and verify
// over the same pipelines as the command line (src/analysis/). The frdp package
// (python/frdp/__init__.py) wraps it; docs/python.md walks through a use.
//
// Errors: frdp::UserError becomes ValueError with frdp's message, pybind11's argument
// mismatches TypeError. Long calls release the GIL and report to a Python callable through
// frdp::Progress; a Ctrl-C seen there (PyErr_CheckSignals) stops the run by Cancelled and
// re-raises KeyboardInterrupt.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "analysis/check_run.h"
#include "analysis/problem.h"
#include "analysis/contours.h"
#include "analysis/figures.h"
#include "analysis/run_record.h"
#include "analysis/safety_run.h"
#include "analysis/solve_run.h"
#include "analysis/verify_run.h"
#include "common/error.h"
#include "model/data_dirs.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/array_model.h"
#include "models/file_model.h"
#include "plots/run_figures.h"
#include "python_util.h"
#include "run_object.h"

namespace py = pybind11;
using namespace frdp;
using frdp::python::Run;

namespace {

// A model to solve: a name or model file with --set assignments, or arrays.
struct PyModel {
  std::string source;             // name or .toml path ("" for arrays)
  std::vector<std::string> sets;  // "name=value"
  std::optional<models::ArrayModelData> arrays;
  std::unique_ptr<Model> Make() const {
    if (arrays) return models::MakeArrayModel(*arrays);
    const std::string file_or_name = analysis::ShippedModelFile(source);
    if (file_or_name.ends_with(".toml")) {
      const auto file = models::ReadModelFile(file_or_name);
      ParamSet p = file->entry().defaults();
      for (const auto& s : sets) p.SetAssignment(s);
      return file->entry().make(p);
    }
    ParamSet p = FindModel(source).defaults();
    for (const auto& s : sets) p.SetAssignment(s);
    return FindModel(source).make(p);
  }
};

py::dict ModelInfo(const Model& m) {
  py::dict d;
  d["name"] = m.name();
  d["description"] = m.description();
  d["kind"] = m.kind() == Model::Kind::kTabular ? "tabular" : "continuous";
  d["params"] = python::ToPython(m.params().ToJson());
  py::list axes;
  for (const StateAxis& a : m.state()) {
    py::dict ad;
    ad["name"] = a.name, ad["unit"] = a.unit, ad["lo"] = a.lo, ad["hi"] = a.hi;
    ad["periodic"] = a.periodic;
    axes.append(ad);
  }
  d["state"] = axes;
  d["action_names"] = m.action_names();
  d["actions"] = m.actions();
  d["default_grid"] = m.default_grid();
  return d;
}

analysis::ProblemArgs Args(const py::dict& o) {
  analysis::ProblemArgs a;
  auto str = [&](const char* k, std::optional<std::string>& v) {
    if (o.contains(k) && !o[k].is_none()) v = o[k].cast<std::string>();
  };
  str("grid", a.grid), str("method", a.method), str("semantics", a.semantics);
  str("kernel", a.kernel), str("max_memory", a.max_memory), str("table", a.table);
  str("interpolation", a.interpolation), str("precision", a.precision);
  str("layout", a.layout), str("goal_nodes", a.goal_nodes);
  if (o.contains("tol") && !o["tol"].is_none()) a.tol = o["tol"].cast<double>();
  if (o.contains("max_sweeps") && !o["max_sweeps"].is_none())
    a.max_sweeps = o["max_sweeps"].cast<std::int64_t>();
  if (o.contains("rtol") && !o["rtol"].is_none()) a.rtol = o["rtol"].cast<double>();
  if (o.contains("atol") && !o["atol"].is_none()) a.atol = o["atol"].cast<double>();
  if (o.contains("threads") && !o["threads"].is_none()) a.threads = o["threads"].cast<int>();
  if (o.contains("hold") && !o["hold"].is_none()) a.hold = o["hold"].cast<int>();
  return a;
}

Run Solve(const PyModel& model, const py::dict& options, const py::object& report) {
  analysis::ProblemArgs args = Args(options);
  analysis::Problem p;
  if (model.arrays) {
    p = analysis::ProblemForModel(model.Make(), args);
  } else {
    args.model_or_config = model.source;
    args.sets = model.sets;
    p = analysis::ResolveProblem(args);
  }
  p.notes = !report.is_none();  // progress=False: no memory estimate line either
  return python::WithProgress(report, [&](Progress& progress) {
    return python::RunOfSolve(analysis::ComputeSolve(std::move(p), progress));
  });
}

check::Truth TruthOf(const Run& r, const std::string& f_array, const std::string& set) {
  check::Truth t;
  t.grid = r.grid();
  t.tabular = r.problem().tabular() != nullptr;
  t.set = ParseEnum<check::TruthSet>(set);
  t.zero_tol = r.ZeroTol(f_array);
  const double* F = static_cast<const double*>(r.Array(f_array).data());
  t.F.assign(F, F + t.grid.size());
  return t;
}

analysis::CheckRunOptions CheckOptions(const Run& r, const py::dict& o) {
  analysis::CheckRunOptions a;
  a.truth = r.dir.value_or("(in memory)");
  a.learned = o.contains("name") ? o["name"].cast<std::string>() : "learned";
  a.truth_array = o.contains("truth_array") ? o["truth_array"].cast<std::string>() : "F";
  a.convention = o.contains("convention") ? o["convention"].cast<std::string>() : "fr";
  a.truth_set = o.contains("truth_set") ? o["truth_set"].cast<std::string>() : "fr";
  a.level = o.contains("level") ? o["level"].cast<double>() : 0.0;
  if (o.contains("slices")) a.slices = o["slices"].cast<std::vector<std::string>>();
  auto opt = [&](const char* k, std::optional<double>& v) {
    if (o.contains(k) && !o[k].is_none()) v = o[k].cast<double>();
  };
  opt("min_iou", a.min_iou), opt("max_unsafe", a.max_unsafe);
  opt("max_missed", a.max_missed), opt("max_hausdorff", a.max_hausdorff);
  return a;
}

py::object CheckResult(const analysis::CheckReport& rep) {
  py::dict d = python::ToPython(rep.json);
  d["pass"] = rep.pass;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "frdp's C++ core: exact feasible reachable regions on state grids";
  python::RegisterExceptions(m);

  m.def("models", [] {
    py::list out;
    for (const ModelEntry& e : Models()) {
      py::dict d = ModelInfo(*e.make(e.defaults()));
      d["summary"] = e.summary;
      out.append(d);
    }
    return out;
  });
  m.def("_use_data_dir", [](const std::string& root) { SetDataDir(root); });
  m.def("_data_dirs", [] { return std::make_pair(GridDataDir(), ModelsDataDir()); });
  m.def("grids", [] {
    py::list out;
    for (const GridSpecInfo& g : ListGridSpecs()) {
      py::dict d;
      d["name"] = g.name, d["model"] = g.model, d["nodes"] = g.nodes;
      d["description"] = g.description, d["path"] = g.path;
      out.append(d);
    }
    return out;
  });

  py::class_<PyModel>(m, "Model")
      .def(py::init([](const std::string& source, const std::vector<std::string>& sets) {
             PyModel pm{source, sets, std::nullopt};
             pm.Make();  // validates the name, file and parameters now
             return pm;
           }),
           py::arg("source"), py::arg("sets") = std::vector<std::string>{})
      .def_static(
          "_from_arrays",
          [](std::int64_t states, int actions, python::Int64Array offsets, python::Int64Array next,
             python::DoubleArray prob, python::DoubleArray reward, python::Uint8Array goal,
             python::Uint8Array unsafe, std::vector<int> shape, double gamma, std::string name) {
            models::ArrayModelData d;
            d.states = states, d.actions = actions;
            d.offsets = python::ToVector(offsets), d.next = python::ToVector(next);
            d.prob = python::ToVector(prob), d.reward = python::ToVector(reward);
            d.goal = python::ToVector(goal), d.unsafe = python::ToVector(unsafe);
            d.shape = std::move(shape), d.gamma = gamma, d.name = std::move(name);
            PyModel pm{"", {}, std::move(d)};
            pm.Make();  // validates the arrays now
            return pm;
          })
      .def_property_readonly("info", [](const PyModel& pm) { return ModelInfo(*pm.Make()); })
      .def_readonly("source", &PyModel::source)
      .def_readonly("sets", &PyModel::sets);

  python::BindGrid(m);
  python::BindRun(m);
  python::BindControl(m);

  m.def("_solve", &Solve, py::arg("model"), py::arg("options"), py::arg("report"));
  m.def("_load", [](const std::string& dir) { return python::LoadRun(dir); });

  m.def("_check_grid", [](const Run& r,
                          py::array_t<double, py::array::c_style | py::array::forcecast> values,
                          const py::dict& o) {
    const analysis::CheckRunOptions a = CheckOptions(r, o);
    const check::Truth t = TruthOf(r, a.truth_array, a.truth_set);
    analysis::LearnedInput in;
    in.name = a.learned;
    std::vector<std::int64_t> shape(values.shape(), values.shape() + values.ndim());
    in.field = check::LearnedOnTruthGrid(
        std::vector<double>(values.data(), values.data() + values.size()), shape, t, a.learned);
    py::gil_scoped_release release;
    const analysis::CheckReport rep = analysis::CompareLearned(a, r.problem().model->name(), t, in);
    py::gil_scoped_acquire acquire;
    return CheckResult(rep);
  });
  m.def("_check_points", [](const Run& r,
                            py::array_t<double, py::array::c_style | py::array::forcecast> points,
                            py::array_t<double, py::array::c_style | py::array::forcecast> values,
                            const py::dict& o) {
    const analysis::CheckRunOptions a = CheckOptions(r, o);
    const check::Truth t = TruthOf(r, a.truth_array, a.truth_set);
    const int dim = t.grid.dim();
    FRDP_THROW_UNLESS(
        points.ndim() == 2 && points.shape(1) == dim,
        Str(a.learned, ": points must have shape (m, ", dim, "), got ndim ", points.ndim()));
    FRDP_THROW_UNLESS(values.ndim() == 1 && values.shape(0) == points.shape(0),
                      Str(a.learned, ": values must have shape (", points.shape(0), ",)"));
    analysis::LearnedInput in;
    in.name = a.learned;
    in.points.emplace();
    for (py::ssize_t k = 0; k < points.shape(0); ++k)
      check::AddLearnedPoint(t, std::vector<double>(points.data(k, 0), points.data(k, 0) + dim),
                             values.at(k), Str(a.learned, " point ", k), &*in.points);
    in.points->info = {
        {"source", a.learned}, {"kind", "scattered points"}, {"points", points.shape(0)}};
    py::gil_scoped_release release;
    const analysis::CheckReport rep = analysis::CompareLearned(a, r.problem().model->name(), t, in);
    py::gil_scoped_acquire acquire;
    return CheckResult(rep);
  });

  // Safety-Gymnasium's pseudo-lidar and compass at every node (frdp observations).
  m.def("_observations", [](const Run& r, const py::dict& o) {
    safety::LidarConfig cfg;
    if (o.contains("bins")) cfg.num_bins = o["bins"].cast<int>();
    if (o.contains("max_dist")) cfg.max_dist = o["max_dist"].cast<double>();
    if (o.contains("exp_gain")) cfg.exp_gain = o["exp_gain"].cast<double>();
    if (o.contains("alias")) cfg.alias = o["alias"].cast<bool>();
    std::optional<std::string> layout;
    if (o.contains("layout") && !o["layout"].is_none()) layout = o["layout"].cast<std::string>();
    const analysis::NodeObservations obs = analysis::ComputeObservations(
        r.grid(), r.result.at("model").at("params"), layout, cfg, r.dir.value_or("the run"));
    const auto array = [&](const std::vector<double>& v, py::ssize_t last) {
      std::vector<py::ssize_t> shape(obs.shape.begin(), obs.shape.end());
      shape.push_back(last);
      return py::array_t<double>(shape, v.data());  // a copy the array owns
    };
    py::dict d;
    d["hazards_lidar"] = array(obs.hazards, cfg.num_bins);
    d["goal_lidar"] = array(obs.goal, cfg.num_bins);
    if (!obs.vases.empty()) d["vases_lidar"] = array(obs.vases, cfg.num_bins);
    d["goal_compass"] = array(obs.compass, 2);
    d["body_x_offset"] = obs.body_x_offset;
    return d;
  });

  m.def("_verify", [](const std::string& dir, const py::dict& o, const py::object& report) {
    analysis::VerifyRunOptions v;
    v.run = dir;
    if (o.contains("samples")) v.checks.simulation.samples = o["samples"].cast<int>();
    if (o.contains("seed")) v.checks.seed = o["seed"].cast<std::uint64_t>();
    if (o.contains("simulate")) v.checks.simulate = o["simulate"].cast<bool>();
    if (o.contains("witness")) v.checks.witness = o["witness"].cast<bool>();
    if (o.contains("quiet")) v.quiet = o["quiet"].cast<bool>();
    const analysis::VerifyReport rep = python::WithProgress(report, [&](Progress& progress) {
      v.progress = &progress;
      return analysis::RunVerify(v);
    });
    py::dict d = python::ToPython(rep.json);
    return d;
  });
}
