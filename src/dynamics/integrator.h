// The successor map x' = Φ(x, u): ẋ = f(x, u) integrated over dt with u held constant
// (zero-order hold), by SUNDIALS ARKODE's explicit adaptive Runge–Kutta (ERKStep,
// default 4th-order table) to relative tolerance rtol and absolute tolerance atol.
//
//   FlowIntegrator flow(model, {1e-10, 1e-12});
//   flow.Step(x, model.actions()[a].data(), model.dt(), x_next);
//
// One FlowIntegrator per thread: it owns SUNDIALS memory and is not thread safe.
#pragma once

#include <memory>
#include <string>

#include "model/model.h"

namespace frdp {

struct IntegratorOptions {
  double rtol = 1e-10;  // relative tolerance of ERKStep's error control
  double atol = 1e-12;  // absolute tolerance, in state units
  long max_steps = 100000;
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
  /// Internal RK steps taken so far.
  long steps() const { return steps_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long steps_ = 0;
};

}  // namespace frdp
