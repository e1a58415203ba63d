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

  static int Rhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->model->Rhs(N_VGetArrayPointer(y), self->u, N_VGetArrayPointer(ydot), self->ws.get());
    return 0;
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
  s.u = u;
  double* y = N_VGetArrayPointer(s.y);
  std::memcpy(y, x0, sizeof(double) * s.n);
  FRDP_ASSERT(ERKStepReInit(s.mem, &Impl::Rhs, 0.0, s.y) == 0);
  FRDP_ASSERT(ERKStepSetStopTime(s.mem, dt) == 0);
  realtype t = 0;
  const int flag = ERKStepEvolve(s.mem, dt, s.y, &t, ARK_NORMAL);
  if (flag < 0) {
    std::string xs, us;
    for (int i = 0; i < s.n; ++i) xs += Str(i ? ", " : "", x0[i]);
    for (size_t i = 0; i < s.model->action_names().size(); ++i) us += Str(i ? ", " : "", u[i]);
    throw UserError(Str("model '", s.model->name(), "': integration failed (ARKODE flag ", flag,
                        ") from x = [", xs, "] with u = [", us, "]"));
  }
  long nst = 0;
  ERKStepGetNumSteps(s.mem, &nst);
  steps_ += nst;
  std::memcpy(x1, y, sizeof(double) * s.n);
}

}  // namespace frdp
