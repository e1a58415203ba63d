#include "models/file_model/expression_evaluator.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace frdp::models::file_model {
namespace {

// Copies n doubles; the few of a state or an action inline (a memmove call would cost more
// than the copy, and these run several times per (node, action) pair).
[[gnu::always_inline]] inline void CopyShort(const double* from, int n, double* to) {
  switch (n) {
    case 4:
      to[3] = from[3];
      [[fallthrough]];
    case 3:
      to[2] = from[2];
      [[fallthrough]];
    case 2:
      to[1] = from[1];
      [[fallthrough]];
    case 1:
      to[0] = from[0];
      [[fallthrough]];
    case 0:
      return;
    default:
      std::copy(from, from + n, to);
  }
}

// Binds the states and inputs of `d` to vars = [x, u] and the parameters as constants.
void Bind(mu::Parser& p, const ModelFileDef& d, const Constants& constants, double* vars) {
  const size_t n = d.states.size();
  for (size_t k = 0; k < n; ++k) p.DefineVar(d.states[k].name, &vars[k]);
  for (size_t k = 0; k < d.inputs.size(); ++k) p.DefineVar(d.inputs[k].name, &vars[n + k]);
  Define(p, constants);
}

}  // namespace

Constants ConstantsOf(const ParamSet& p) {
  Constants c;
  for (const Param& q : p.all()) {
    if (const double* v = std::get_if<double>(&q.value)) c.emplace_back(q.name, *v);
    if (const std::int64_t* v = std::get_if<std::int64_t>(&q.value))
      c.emplace_back(q.name, static_cast<double>(*v));
  }
  return c;
}

void Define(mu::Parser& p, const Constants& constants) {
  bool has_pi = false;
  for (const auto& [name, v] : constants) {
    p.DefineConst(name, v);
    has_pi |= name == "pi";
  }
  if (!has_pi) p.DefineConst("pi", M_PI);
}

double Value(const Scalar& s, const Constants& constants) {
  if (!s.is_expr) return s.number;
  mu::Parser p;
  Define(p, constants);
  p.SetExpr(s.expr.text);
  const double v = p.Eval();
  FRDP_THROW_UNLESS(std::isfinite(v),
                    Str(Quote(s.expr), " evaluates to ", v, " with the parameters given"));
  return v;
}

double EvalOne(const Expr& e, const ModelFileDef& d, const Constants& c, const double* x,
               const double* u) {
  std::vector<double> vars(d.states.size() + d.inputs.size(), 0.0);
  std::copy(x, x + d.states.size(), vars.begin());
  if (u) std::copy(u, u + d.inputs.size(), vars.begin() + d.states.size());
  mu::Parser p;
  Bind(p, d, c, vars.data());
  p.SetExpr(e.text);
  return p.Eval();
}

std::string ProgramOf(const std::vector<Expr>& exprs) {
  std::string p;
  for (const Expr& e : exprs) p += (p.empty() ? "(" : ",(") + e.text + ")";
  return p;
}

ExpressionWorkspace::ExpressionWorkspace(const ModelFileDef& d, const Constants& constants,
                                         const Programs& programs)
    : n_(static_cast<int>(d.states.size())),
      m_(static_cast<int>(d.inputs.size())),
      vars_(n_ + m_, 0.0),
      has_constraints_(programs.num_constraints > 0),
      has_goal_(programs.num_goal > 0) {
  const auto setup = [&](mu::Parser& p, const std::string& program) {
    Bind(p, d, constants, vars_.data());
    p.SetExpr(program);
    int results = 0;
    p.Eval(results);  // compiles to bytecode
  };
  setup(rhs_, programs.rhs);
  if (has_constraints_) setup(constraints_, programs.constraints);
  if (has_goal_) setup(goal_, programs.goal);
  setup(reward_, programs.reward);
  setup(reward_in_goal_, programs.reward_in_goal);
}

void ExpressionWorkspace::Load(const double* x, const double* u) {
  CopyShort(x, n_, vars_.data());
  if (u) CopyShort(u, m_, vars_.data() + n_);
}

void ExpressionWorkspace::Rhs(const double* x, const double* u, double* xdot) {
  Load(x, u);
  int k = 0;
  CopyShort(rhs_.Eval(k), n_, xdot);
}

const double* ExpressionWorkspace::StateProgram(mu::Parser& p, bool compiled, const double* x) {
  FRDP_ASSERT(compiled);
  Load(x, nullptr);
  int k = 0;
  return p.Eval(k);
}

const double* ExpressionWorkspace::Constraints(const double* x) {
  return StateProgram(constraints_, has_constraints_, x);
}

const double* ExpressionWorkspace::Goal(const double* x) {
  return StateProgram(goal_, has_goal_, x);
}

double ExpressionWorkspace::Reward(const double* x, const double* u, bool in_goal) {
  Load(x, u);
  return in_goal ? reward_in_goal_.Eval() : reward_.Eval();
}

}  // namespace frdp::models::file_model
