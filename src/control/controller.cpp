#include "control/controller.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.h"

namespace frdp::control {

Outcome SuccessorOutcome(const ContinuousModel& model, ModelWorkspace* ws, const Grid& grid,
                         double* x) {
  if (grid.OutsideFace(x) >= 0) return Outcome::kLeftBox;
  grid.Wrap(x);
  if (model.Violates(x, ws)) return Outcome::kViolation;
  return model.InGoal(x, ws) ? Outcome::kGoal : kNotTerminal;
}

double SuccessorValue(const ContinuousModel& model, ModelWorkspace* ws, const Grid& grid,
                      const double* F, double* x, Outcome* terminal) {
  *terminal = SuccessorOutcome(model, ws, grid, x);
  switch (*terminal) {
    case Outcome::kGoal:
      return 1;
    case kNotTerminal:
      return grid.Interpolate(x, F);
    default:
      return -1;  // violation, left the box
  }
}

Outcome StepBeforeItsEnd(const ContinuousModel& model, ModelWorkspace* ws, const Grid& grid,
                         FlowIntegrator& flow, const double* x, const double* u, int samples,
                         double* scratch, double* out) {
  const double dt = model.dt();
  if (samples == 1) {
    double t_hit = dt;  // StepChecked is Step when the check is off or there are no constraints
    const bool met = flow.StepChecked(x, u, dt, out, &t_hit);
    return met && t_hit < dt ? Outcome::kViolationBetween : kNotTerminal;
  }
  const int n = grid.dim();
  flow.StepSampled(x, u, dt, samples, scratch);
  for (int j = 0; j < samples - 1; ++j) {
    std::copy(scratch + j * n, scratch + (j + 1) * n, out);
    const Outcome t = SuccessorOutcome(model, ws, grid, out);
    if (t != kNotTerminal) return t;
  }
  std::copy(scratch + (samples - 1) * n, scratch + samples * n, out);
  return kNotTerminal;
}

std::int64_t NearestNode(const Grid& grid, const double* x) {
  std::array<int, kMaxDim> m;
  for (int d = 0; d < grid.dim(); ++d) m[d] = grid.axis(d).Nearest(x[d]);
  return grid.Index(m.data());
}

Controller::Controller(const ContinuousModel& model, const Grid& grid, const double* F,
                       const std::int32_t* policy, ControllerKind kind,
                       const IntegratorOptions& options)
    : model_(model),
      grid_(grid),
      F_(F),
      policy_(policy),
      kind_(kind),
      flow_(model, options),
      ws_(model.NewWorkspace()),
      trial_(grid.dim()),
      between_(options.between.on && model.num_constraints() > 0),
      samples_(options.samples),
      held_(options.samples > 1 ? options.samples * grid.dim() : 0) {
  FRDP_THROW_UNLESS(kind != ControllerKind::kTable || policy,
                    "the table controller needs the run's policy.npy");
}

double Controller::StepValue(const double* x, int a, double* out, Outcome* terminal) {
  ++integrations_;
  *terminal = StepBeforeItsEnd(model_, ws_.get(), grid_, flow_, x, model_.actions()[a].data(),
                               samples_, held_.data(), out);
  if (*terminal != kNotTerminal) return *terminal == Outcome::kGoal ? 1 : -1;
  return SuccessorValue(model_, ws_.get(), grid_, F_, out, terminal);
}

ControlStep Controller::Act(const double* x, double* next) {
  const int n = grid_.dim();
  ControlStep best;
  if (kind_ == ControllerKind::kTable) {
    best.action = std::max(0, policy_[NearestNode(grid_, x)]);
    best.value = StepValue(x, best.action, next, &best.terminal);
    return best;
  }
  best.value = -2;
  for (int a = 0; a < model_.num_actions(); ++a) {
    Outcome t;
    const double v = StepValue(x, a, trial_.data(), &t);
    if (v > best.value) {  // strict: ties keep the first action, as the solver does
      best = {a, v, t};
      std::copy(trial_.begin(), trial_.begin() + n, next);
    }
  }
  return best;
}

void Controller::ActionValues(const double* x, double* values) {
  for (int a = 0; a < model_.num_actions(); ++a) {
    Outcome t;
    values[a] = StepValue(x, a, trial_.data(), &t);
  }
}

}  // namespace frdp::control
