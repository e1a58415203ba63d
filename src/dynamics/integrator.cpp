#include "dynamics/integrator.h"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "common/error.h"

namespace frdp {

bool IntegratorOptions::IsValid(std::string* why) const {
  for (auto [v, name] : {std::pair{rtol, "rtol"}, std::pair{atol, "atol"}}) {
    if (!(v > 0 && std::isfinite(v))) {
      *why = Str(name, " must be a finite number > 0, got ", v);
      return false;
    }
  }
  if (between.substeps < 1 || between.substeps > 1000000) {
    *why = Str("between-sample substeps must be in [1, 1000000], got ", between.substeps);
    return false;
  }
  if (samples < 1 || samples > 1000) {
    *why = Str("samples per step (--hold) must be in [1, 1000], got ", samples);
    return false;
  }
  if (samples > 1 && between.on) {
    *why =
        "held actions (--hold) do not yet combine with the check between samples; give "
        "--between-samples false";
    return false;
  }
  if (max_steps < 1) {
    *why = Str("max_steps must be >= 1, got ", max_steps);
    return false;
  }
  return true;
}

struct FlowIntegrator::Impl {
  const ContinuousModel* model;
  IntegratorOptions options;
  int n;
  const double* u = nullptr;
  std::unique_ptr<ModelWorkspace> ws;  // the model's scratch for f, this integrator's own
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  bool bounded = false;      // ERKStepSetMaxStep is in force
  bool roots = false;        // the constraints are registered as root functions
  std::vector<double> h;     // constraint values at the current point
  std::vector<int> rootdir;  // +1 per constraint: crossings into h_i > 0 only

  static int Rhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->model->Rhs(N_VGetArrayPointer(y), self->u, N_VGetArrayPointer(ydot), self->ws.get());
    return 0;
  }
  // SUNDIALS root functions g_i(t, y) = h_i(y).
  static int Roots(realtype /*t*/, N_Vector y, realtype* g, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->model->Constraints(N_VGetArrayPointer(y), g, self->ws.get());
    return 0;
  }
  bool Violating(const double* x) {
    model->Constraints(x, h.data(), ws.get());
    for (double v : h)
      if (v > 0 || std::isnan(v)) return true;
    return false;
  }
  void BoundSteps(double max_step) {
    FRDP_ASSERT(ERKStepSetMaxStep(mem, max_step) == 0);
    bounded = max_step > 0;
  }
  void Start(const double* x0, const double* u_, double dt) {
    u = u_;
    std::memcpy(N_VGetArrayPointer(y), x0, sizeof(double) * n);
    FRDP_ASSERT(ERKStepReInit(mem, &Impl::Rhs, 0.0, y) == 0);
    FRDP_ASSERT(ERKStepSetStopTime(mem, dt) == 0);
  }
  [[noreturn]] void Fail(int flag, const double* x0) const {
    std::string xs, us;
    for (int i = 0; i < n; ++i) xs += Str(i ? ", " : "", x0[i]);
    for (size_t i = 0; i < model->action_names().size(); ++i) us += Str(i ? ", " : "", u[i]);
    throw UserError(Str("model '", model->name(), "': integration failed (ARKODE flag ", flag,
                        ") from x = [", xs, "] with u = [", us, "]"));
  }
};

FlowIntegrator::FlowIntegrator(const ContinuousModel& model, IntegratorOptions options)
    : impl_(std::make_unique<Impl>()) {
  FRDP_THROW_UNLESS(
      options.rtol > 0 && options.atol > 0,
      Str("integrator tolerances must be > 0, got rtol=", options.rtol, " atol=", options.atol));
  impl_->model = &model;
  impl_->ws = model.NewWorkspace();
  impl_->options = options;
  impl_->n = model.state_dim();
  FRDP_ASSERT(SUNContext_Create(nullptr, &impl_->ctx) == 0);
  impl_->y = N_VNew_Serial(impl_->n, impl_->ctx);
  FRDP_ASSERT(impl_->y != nullptr);
  N_VConst(0.0, impl_->y);
  impl_->mem = ERKStepCreate(&Impl::Rhs, 0.0, impl_->y, impl_->ctx);
  FRDP_ASSERT(impl_->mem != nullptr);
  FRDP_ASSERT(ERKStepSStolerances(impl_->mem, options.rtol, options.atol) == 0);
  FRDP_ASSERT(ERKStepSetUserData(impl_->mem, impl_.get()) == 0);
  FRDP_ASSERT(ERKStepSetMaxNumSteps(impl_->mem, options.max_steps) == 0);
}

FlowIntegrator::~FlowIntegrator() {
  if (impl_->mem) ERKStepFree(&impl_->mem);
  if (impl_->y) N_VDestroy(impl_->y);
  if (impl_->ctx) SUNContext_Free(&impl_->ctx);
}

void FlowIntegrator::Step(const double* x0, const double* u, double dt, double* x1) {
  Impl& s = *impl_;
  if (s.bounded) s.BoundSteps(0);  // 0: no bound (SUNDIALS' default)
  if (s.roots) {
    FRDP_ASSERT(ERKStepRootInit(s.mem, 0, nullptr) == 0);
    s.roots = false;
  }
  s.Start(x0, u, dt);
  double* y = N_VGetArrayPointer(s.y);
  realtype t = 0;
  const int flag = ERKStepEvolve(s.mem, dt, s.y, &t, ARK_NORMAL);
  if (flag < 0) s.Fail(flag, x0);
  long nst = 0;
  ERKStepGetNumSteps(s.mem, &nst);
  steps_ += nst;
  std::memcpy(x1, y, sizeof(double) * s.n);
}

void FlowIntegrator::StepSampled(const double* x0, const double* u, double dt, int samples,
                                 double* xs) {
  const int n = impl_->n;
  const double h = dt / samples;
  for (int j = 0; j < samples; ++j) Step(j == 0 ? x0 : xs + (j - 1) * n, u, h, xs + j * n);
}

bool FlowIntegrator::StepChecked(const double* x0, const double* u, double dt, double* x1,
                                 double* t_hit) {
  Impl& s = *impl_;
  const int nc = s.model->num_constraints();
  if (!s.options.between.on || nc == 0) {
    Step(x0, u, dt, x1);
    *t_hit = dt;
    return false;
  }
  s.BoundSteps(s.options.between.max_step(dt));
  if (!s.roots) {
    FRDP_ASSERT(ERKStepRootInit(s.mem, nc, &Impl::Roots) == 0);
    s.rootdir.assign(nc, 1);
    FRDP_ASSERT(ERKStepSetRootDirection(s.mem, s.rootdir.data()) == 0);
    FRDP_ASSERT(ERKStepSetNoInactiveRootWarn(s.mem) == 0);
    s.h.resize(nc);
    s.roots = true;
  }
  s.Start(x0, u, dt);
  double* y = N_VGetArrayPointer(s.y);
  realtype t = 0;
  bool hit = false;
  // One internal step at a time: a located root or an internal step end inside {h_i > 0}
  // ends the step. A root where no h_i > 0 is a trajectory reaching a face of an obstacle
  // (safe: obstacles are open); it may slide along the face with h_i ≡ 0, which SUNDIALS
  // refuses as a root function, so the rest of this step is watched at the internal step
  // ends only (the same guarantee).
  while (t < dt) {
    const int flag = ERKStepEvolve(s.mem, dt, s.y, &t, ARK_ONE_STEP);
    if (flag < 0) s.Fail(flag, x0);
    if (s.Violating(y)) {
      hit = true;
      break;
    }
    if (flag == ARK_ROOT_RETURN) {
      FRDP_ASSERT(ERKStepRootInit(s.mem, 0, nullptr) == 0);
      s.roots = false;
    }
  }
  long nst = 0;
  ERKStepGetNumSteps(s.mem, &nst);
  steps_ += nst;
  std::memcpy(x1, y, sizeof(double) * s.n);
  *t_hit = t;
  return hit;
}

void FlowIntegrator::StepRecorded(const double* x0, const double* u, double dt, double* x1,
                                  std::vector<double>* path) {
  Impl& s = *impl_;
  if (s.roots) {
    FRDP_ASSERT(ERKStepRootInit(s.mem, 0, nullptr) == 0);
    s.roots = false;
  }
  s.BoundSteps(s.options.between.max_step(dt));
  s.Start(x0, u, dt);
  double* y = N_VGetArrayPointer(s.y);
  realtype t = 0;
  while (t < dt) {
    const int flag = ERKStepEvolve(s.mem, dt, s.y, &t, ARK_ONE_STEP);
    if (flag < 0) s.Fail(flag, x0);
    for (int d = 0; d < s.n; ++d) path->push_back(y[d] - x0[d]);
  }
  long nst = 0;
  ERKStepGetNumSteps(s.mem, &nst);
  steps_ += nst;
  std::memcpy(x1, y, sizeof(double) * s.n);
}

}  // namespace frdp
