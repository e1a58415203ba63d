// The muparser runtime of a file model: its parameters as constants, and the workspace in
// which one thread evaluates the model's compiled programs. Internal to models/.
#pragma once

#include <muParser.h>

#include <string>
#include <utility>
#include <vector>

#include "model/model.h"
#include "models/file_model/model_file_def.h"

namespace frdp::models::file_model {

/// Parameters as muparser constants (the optimizer folds them into the bytecode).
using Constants = std::vector<std::pair<std::string, double>>;
Constants ConstantsOf(const ParamSet& p);
/// Defines `constants` in `p`, and pi unless a parameter is named pi.
void Define(mu::Parser& p, const Constants& constants);

/// The value of a number or of a parameter expression under `constants`. Throws UserError
/// if it is not finite.
double Value(const Scalar& s, const Constants& constants);
/// The value of one expression at (x, u) (u may be nullptr), for diagnosing a non-finite
/// value.
double EvalOne(const Expr& e, const ModelFileDef& d, const Constants& c, const double* x,
               const double* u);

/// A file model's expressions as muparser programs: comma-separated expressions give one
/// result each, in order.
struct Programs {
  std::string rhs;                        // f, one result per state
  std::string constraints;                // the [[constraint]] h expressions (shapes are native)
  std::string goal;                       // the [[goal]] where expressions
  std::string reward, reward_in_goal;     // one result each
  int num_constraints = 0, num_goal = 0;  // results of `constraints` and `goal`
};

/// The program of `exprs`: "(e1),(e2),...".
std::string ProgramOf(const std::vector<Expr>& exprs);

/// One thread's compiled programs of one file model, with the variables x and u they read.
/// Evaluating loads the arguments into the variables and runs one program; nothing else
/// carries over from one call to the next.
class ExpressionWorkspace final : public ModelWorkspace {
 public:
  ExpressionWorkspace(const ModelFileDef& d, const Constants& constants, const Programs& programs);
  ExpressionWorkspace(const ExpressionWorkspace&) = delete;
  ExpressionWorkspace& operator=(const ExpressionWorkspace&) = delete;

  /// f(x, u) into xdot.
  void Rhs(const double* x, const double* u, double* xdot);
  /// The constraint expressions' values at x (Programs::num_constraints of them).
  const double* Constraints(const double* x);
  /// The goal expressions' values at x (Programs::num_goal of them).
  const double* Goal(const double* x);
  /// r(x, u): the reward expression, or reward_in_goal if `in_goal`.
  double Reward(const double* x, const double* u, bool in_goal);

 private:
  void Load(const double* x, const double* u);
  // The results of a program of the state only at x; `compiled` says it has expressions.
  const double* StateProgram(mu::Parser& p, bool compiled, const double* x);

  int n_, m_;
  std::vector<double> vars_;  // [x, u], bound to every parser's variables
  mu::Parser rhs_, constraints_, goal_, reward_, reward_in_goal_;
  bool has_constraints_, has_goal_;
};

}  // namespace frdp::models::file_model
