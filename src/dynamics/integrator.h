// The successor map x' = Φ(x, u): ẋ = f(x, u) integrated over dt with u held constant
// (zero-order hold), by SUNDIALS ARKODE's explicit adaptive Runge–Kutta (ERKStep,
// default 4th-order table) to relative tolerance rtol and absolute tolerance atol.
//
//   FlowIntegrator flow(model, {1e-10, 1e-12});
//   flow.Step(x, model.actions()[a].data(), model.dt(), x_next);
//
// Safety between samples (`BetweenSamples`): with it on, StepChecked also watches the
// constraints over the whole step, h_i(x(t)) for t in (0, dt], by SUNDIALS root finding on
// h (ERKStepRootInit with direction +1: a crossing from h_i <= 0 to h_i > 0 is located by
// the Illinois method between two internal steps), with internal steps of at most
// dt / substeps, and h is evaluated at every internal step end as well (which also catches a
// trajectory that starts on a face, h_i = 0, and enters at once: SUNDIALS deactivates a root
// function that is zero at the start). Root finding detects sign changes between internal
// step ends only, so the guarantee is: a trajectory that stays inside {h_i > 0} for longer
// than one internal step, dt / substeps, is always caught. With |f_k| <= V_k on the box, a
// crossing of a box obstacle from one face to the opposite one along axis k takes at least
// w_k / V_k, so every such crossing of an obstacle wider than V_k dt / substeps is caught;
// a corner cut shallower than that may be missed.
//
// Held actions (`IntegratorOptions::samples` = K > 1, `frdp solve --hold K`): a step of the
// model is K steps of a finer sampled-time system with the action held over all K, and the
// goal, the constraints and the box are checked at each of its K samples t_j = j dt / K in
// order, the first terminal one deciding (StepSampled gives the K states). K = 1 checks the
// step's end only (SPEC §2).
//
// One FlowIntegrator per thread: it owns SUNDIALS memory and is not thread safe.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "model/model.h"

namespace frdp {

/// Whether a step that meets a constraint at any time in (0, dt] is a violation (see above).
struct BetweenSamples {
  bool on = false;
  int substeps = 8;  // internal steps are at most dt / substeps long
  double max_step(double dt) const { return dt / substeps; }
};

struct IntegratorOptions {
  double rtol = 1e-10;  // relative tolerance of ERKStep's error control
  double atol = 1e-12;  // absolute tolerance, in state units
  long max_steps = 100000;
  BetweenSamples between{};  // StepChecked's watch; Step and StepRecorded ignore `on`
  int samples = 1;           // held actions: the samples per step checked (see above)
  /// False (with the reason in *why) if an option is out of range.
  bool IsValid(std::string* why) const;
};

class FlowIntegrator {
 public:
  FlowIntegrator(const ContinuousModel& model, IntegratorOptions options);
  ~FlowIntegrator();
  FlowIntegrator(const FlowIntegrator&) = delete;
  FlowIntegrator& operator=(const FlowIntegrator&) = delete;

  /// x1 = Φ(x0, u) after `dt` seconds; x0, x1 have state_dim() entries. Throws UserError
  /// (naming the state and action) if the integration fails.
  void Step(const double* x0, const double* u, double dt, double* x1);
  /// As Step, with the constraints watched over the step when options.between.on: returns
  /// true (x1 = the state there, *t_hit its time in (0, dt]) at the first point of the step
  /// found with some h_i > 0 (NaN counts), else false with x1 = Φ(x0, u), *t_hit = dt.
  /// Without the watch (or without constraints): Step, and false.
  bool StepChecked(const double* x0, const double* u, double dt, double* x1, double* t_hit);
  /// x1 = Φ(x0, u) with internal steps of at most options.between.max_step(dt), appending
  /// x(t_j) - x0 at every internal step end t_j in (0, dt] to *path (state_dim() values
  /// each): a path that can be shifted along drift-free axes and checked at every node.
  void StepRecorded(const double* x0, const double* u, double dt, double* x1,
                    std::vector<double>* path);
  /// The K states x(j dt / K), j = 1..K, of a step held from x0 (K = `samples`), into
  /// xs[(j - 1) · state_dim() + d]: K Steps of dt / K, each from the previous end, so the
  /// last is the step's successor.
  void StepSampled(const double* x0, const double* u, double dt, int samples, double* xs);
  /// Internal RK steps taken so far.
  long steps() const { return steps_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long steps_ = 0;
};

}  // namespace frdp
