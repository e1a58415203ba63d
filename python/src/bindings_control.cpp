// The controller and the closed-loop simulation of a run in frdp._core: the C++ controller
// of `frdp simulate` (control/controller.h) at any states, and the simulate pipeline
// (analysis/simulate_run.h Simulate, WriteSimulation), both with the GIL released. No
// second implementation: run.simulate's arrays are those `frdp simulate` writes.
#include <omp.h>
#include <pybind11/stl.h>

#include <exception>
#include <memory>
#include <mutex>

#include "analysis/simulate_run.h"
#include "common/error.h"
#include "control/controller.h"
#include "python_util.h"
#include "run_object.h"

namespace frdp::python {
namespace {

using control::Controller;
using control::ControllerKind;

const double* FOf(const Run& r) {
  const NodeArray& a = r.Array("F");
  FRDP_THROW_UNLESS(a.dtype == "float64", "run: F is not float64");
  return static_cast<const double*>(a.data());
}

const std::int32_t* PolicyOf(const Run& r) {
  const auto it = r.arrays.find("policy");
  if (it == r.arrays.end() || it->second.dtype != "int32") return nullptr;
  return static_cast<const std::int32_t*>(it->second.data());
}

const ContinuousModel& ContinuousOf(const Run& r) {
  const ContinuousModel* m = r.problem().continuous();
  FRDP_THROW_UNLESS(m, Str("model '", r.problem().model->name(),
                           "' is tabular: its controller is run.policy itself"));
  return *m;
}

// Moves a vector into a NumPy array that owns it (no copy).
template <typename T>
py::array_t<T> Own(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* held = new std::vector<T>(std::move(v));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, held->data(), owner);
}

// A run's controller at states given from Python: (dim,) or (k, dim), each finite and in
// the box (analysis::CheckState, frdp's message). A batch is split over OpenMP threads,
// one Controller each (it owns its integrator); one state uses the object's own.
class PyController {
 public:
  PyController(py::object run, const std::string& mode)
      : owner_(std::move(run)),
        run_(owner_.cast<const Run&>()),
        model_(ContinuousOf(run_)),
        F_(FOf(run_)),
        policy_(PolicyOf(run_)),
        kind_(ParseEnum<ControllerKind>(mode)),
        single_(Make()) {}

  std::unique_ptr<Controller> Make() const {
    return std::make_unique<Controller>(model_, run_.grid(), F_, policy_, kind_,
                                        run_.problem().successors.integrator);
  }
  const Grid& grid() const { return run_.grid(); }
  const ContinuousModel& model() const { return model_; }
  ControllerKind kind() const { return kind_; }
  std::int64_t integrations() const { return integrations_; }

  // Checks the states; returns k (rows) and whether one state was given as (dim,).
  std::pair<py::ssize_t, bool> Rows(const DoubleArray& x) const {
    const int dim = grid().dim();
    const bool one = x.ndim() == 1;
    std::string got;
    for (py::ssize_t d = 0; d < x.ndim(); ++d) got += Str(d ? ", " : "", x.shape(d));
    FRDP_THROW_UNLESS((one && x.shape(0) == dim) || (x.ndim() == 2 && x.shape(1) == dim),
                      Str("controller: states must have shape (", dim, ",) or (k, ", dim,
                          "), got (", got, x.ndim() == 1 ? ",)" : ")"));
    const py::ssize_t k = one ? 1 : x.shape(0);
    for (py::ssize_t i = 0; i < k; ++i)
      analysis::CheckState(grid(), x.data() + i * dim, dim, one ? "state" : Str("state ", i));
    return {k, one};
  }

  // body(controller, i, state) for every row, the GIL released.
  template <typename Body>
  void ForEach(const double* x, py::ssize_t k, Body body) {
    py::gil_scoped_release release;
    const int dim = grid().dim();
    if (k == 1) {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::int64_t before = single_->integrations();
      body(*single_, 0, x);
      integrations_ += single_->integrations() - before;
      return;
    }
    std::exception_ptr failure;
    bool failed = false;
    std::int64_t integrations = 0;
#pragma omp parallel reduction(+ : integrations)
    {
      std::unique_ptr<Controller> c;
      try {
        c = Make();
      } catch (...) {
#pragma omp critical(frdp_python_controller)
        if (!failure) failure = std::current_exception();
#pragma omp atomic write
        failed = true;
      }
#pragma omp for schedule(dynamic, 16)
      for (py::ssize_t i = 0; i < k; ++i) {
        bool stop;
#pragma omp atomic read
        stop = failed;
        if (stop || !c) continue;
        try {
          body(*c, i, x + i * dim);
        } catch (...) {  // an exception must not leave an OpenMP region
#pragma omp critical(frdp_python_controller)
          if (!failure) failure = std::current_exception();
#pragma omp atomic write
          failed = true;
        }
      }
      if (c) integrations += c->integrations();
    }
    if (failure) std::rethrow_exception(failure);
    std::lock_guard<std::mutex> lock(mutex_);
    integrations_ += integrations;
  }

 private:
  py::object owner_;  // the Python Run: keeps the problem and the arrays alive
  const Run& run_;
  const ContinuousModel& model_;
  const double* F_;
  const std::int32_t* policy_;
  ControllerKind kind_;
  std::unique_ptr<Controller> single_;
  std::mutex mutex_;
  std::int64_t integrations_ = 0;
};

// The chosen action at every state: index, control values, V of the successor, the
// successor and its outcome code (outcome.npy's; timeout = not terminal).
py::dict Act(PyController& c, const DoubleArray& x) {
  const auto [k, one] = c.Rows(x);
  const int dim = c.grid().dim();
  const auto& actions = c.model().actions();
  const int m = static_cast<int>(actions[0].size());
  std::vector<std::int64_t> index(k);
  std::vector<std::int8_t> outcome(k);
  std::vector<double> u(k * m), value(k), next(k * dim);
  c.ForEach(x.data(), k, [&](Controller& ctl, py::ssize_t i, const double* xi) {
    const control::ControlStep s = ctl.Act(xi, &next[i * dim]);
    index[i] = s.action;
    value[i] = s.value;
    outcome[i] = static_cast<std::int8_t>(s.terminal);
    for (int j = 0; j < m; ++j) u[i * m + j] = actions[s.action][j];
  });
  py::dict d;
  if (one) {
    d["action"] = index[0], d["value"] = value[0], d["outcome"] = outcome[0];
    d["u"] = Own(std::move(u), {m});
    d["next"] = Own(std::move(next), {dim});
  } else {
    d["action"] = Own(std::move(index), {k});
    d["value"] = Own(std::move(value), {k});
    d["outcome"] = Own(std::move(outcome), {k});
    d["u"] = Own(std::move(u), {k, m});
    d["next"] = Own(std::move(next), {k, dim});
  }
  return d;
}

py::array ActionValues(PyController& c, const DoubleArray& x) {
  const auto [k, one] = c.Rows(x);
  const int A = c.model().num_actions();
  std::vector<double> q(k * A);
  c.ForEach(x.data(), k, [&](Controller& ctl, py::ssize_t i, const double* xi) {
    ctl.ActionValues(xi, &q[i * A]);
  });
  if (one) return Own(std::move(q), {A});
  return Own(std::move(q), {k, A});
}

// run.simulate: analysis::Simulate on the run's problem and arrays, the files' arrays
// (TrajectoryArrays) moved into NumPy, and WriteSimulation when `out` is given.
py::dict SimulateRun(py::object self, const py::object& starts, const py::dict& o,
                     const py::object& report) {
  const Run& r = self.cast<const Run&>();
  analysis::SimulateRunOptions opt;
  opt.start_name = "x0";
  if (!starts.is_none()) {
    const DoubleArray x = starts.cast<DoubleArray>();
    FRDP_THROW_UNLESS(x.ndim() == 2, "x0 must have shape (ndim,) or (k, ndim)");
    for (py::ssize_t i = 0; i < x.shape(0); ++i)
      opt.starts.emplace_back(x.data() + i * x.shape(1), x.data() + (i + 1) * x.shape(1));
  }
  if (o.contains("steps")) opt.steps = o["steps"].cast<int>();
  if (o.contains("samples")) opt.samples = o["samples"].cast<int>();
  if (o.contains("seed")) opt.seed = o["seed"].cast<std::uint64_t>();
  if (o.contains("controller"))
    opt.controller = ParseEnum<ControllerKind>(o["controller"].cast<std::string>());
  if (o.contains("threads") && !o["threads"].is_none()) opt.threads = o["threads"].cast<int>();
  if (o.contains("figure")) opt.figure = o["figure"].cast<bool>();
  std::string out;
  if (o.contains("out") && !o["out"].is_none()) out = o["out"].cast<std::string>();
  const analysis::SimulateInput in{r.problem(), FOf(r), PolicyOf(r), analysis::RunBound(r.result),
                                   r.dir.value_or("(in memory)")};
  analysis::SimulateReport rep = WithProgress(report, [&](Progress& progress) {
    analysis::SimulateReport s = analysis::Simulate(in, opt, &progress);
    if (!out.empty()) analysis::WriteSimulation(in, s, opt, out);
    return s;
  });
  analysis::SimulateArrays a = analysis::TrajectoryArrays(rep, r.grid().dim(), opt.steps);
  py::dict d;
  d["states"] = Own(std::move(a.states), {a.n, a.steps + 1, a.dim});
  d["actions"] = Own(std::move(a.actions), {a.n, a.steps});
  d["F"] = Own(std::move(a.values), {a.n, a.steps + 1});
  d["outcome"] = Own(std::move(a.outcome), {a.n});
  d["length"] = Own(std::move(a.length), {a.n});
  d["summary"] = ToPython(rep.json);
  d["dir"] = out.empty() ? py::object(py::none()) : py::object(py::str(out));
  return d;
}

}  // namespace

void BindControl(py::module_& m) {
  py::class_<PyController>(m, "Controller")
      .def(py::init<py::object, const std::string&>(), py::arg("run"),
           py::arg("mode") = "lookahead")
      .def("act", &Act, py::arg("states"),
           "the action at each state: dict of action (index), u (its control values), value "
           "(V of the successor), next (the successor), outcome (outcome.npy's code)")
      .def("action_values", &ActionValues, py::arg("states"),
           "V(Φ(x, u_a)) for every action a: (A,) for one state, (k, A) for k")
      .def_property_readonly("mode", [](const PyController& c) { return ToString(c.kind()); })
      .def_property_readonly("actions", [](const PyController& c) { return c.model().actions(); })
      .def_property_readonly("action_names",
                             [](const PyController& c) { return c.model().action_names(); })
      .def_property_readonly("integrations", &PyController::integrations);
  m.def("_simulate", &SimulateRun, py::arg("run"), py::arg("starts"), py::arg("options"),
        py::arg("report"));
}

}  // namespace frdp::python
