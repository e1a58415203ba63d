// A model-file expression compiled for interval evaluation with forward-mode
// differentiation: the automatic interval bounds of file models in the sound mode
// (FileModel::interval_bounds, model/interval_bounds.h). Internal to models/.
//
// The parser reads the muParser language the expression checker accepts (numbers,
// parameters and pi, _pi, _e as constants, states, inputs, + − * / ^, unary ±, parentheses,
// < <= > >= == !=, &&, ||, ?:, and muParser's functions: sin cos tan asin acos atan sinh
// cosh tanh asinh acosh atanh exp log ln log2 log10 sqrt abs sign rint atan2, and the
// variadic min max sum avg) with muParser's precedences and associativities (^ binds
// tighter than a sign and is right-associative: -2^2 = -4, 2^3^2 = 512, 2^-2*3 = 0.75)
// into a tape. A construct without an enclosure (muParser's assignment `=`) is refused with
// a UserError naming the expression; the definitions are already expanded in the text.
//
// Evaluation over a box of states, with the inputs at the action's values:
//   - subexpressions of constants and inputs only are the step's constants and are computed
//     in double precision as the model computes them;
//   - every other node is an interval (interval.h: outward rounding) holding its real value
//     for every state in the box, and its gradient w.r.t. the states an interval vector
//     holding every derivative: the chain rule evaluated in interval arithmetic. Where the
//     expression is not smooth but Lipschitz (abs at 0, min and max at a tie) the gradient
//     holds Clarke's generalized gradient (the hull of the one-sided ones), which is what
//     the mean-value bound of a growth bound needs. Where it may jump inside the box (a
//     comparison, &&, ||, ?:, sign or rint whose outcome the box does not decide, atan2
//     across its cut) the gradient is Entire along every state the jump depends on, so a
//     growth bound over such a box is infinite and the cell image falls back to the tube.
//   Undefined points (sqrt or log below 0, division by an interval holding 0) make the
//   value Entire (interval.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "models/file_model/expression_evaluator.h"  // Constants
#include "models/file_model/interval.h"
#include "models/file_model/model_file_def.h"

namespace frdp::models::file_model {

class IntervalProgram {
 public:
  /// Compiles `e` over the states and inputs named (x and u in this order) with
  /// `constants` (the parameters; pi unless a parameter is named pi; muParser's _pi, _e).
  /// Throws UserError naming the expression and the construct it cannot enclose.
  IntervalProgram(const Expr& e, const std::vector<std::string>& states,
                  const std::vector<std::string>& inputs, const Constants& constants);

  /// The value at the point x (u may be nullptr if the expression uses no input), in
  /// double precision as muParser computes it.
  double Value(const double* x, const double* u) const;
  /// An enclosure of the value over the box x[k] (state k; only the states the expression
  /// uses are read), the inputs at u; with `grad` (num_states entries) also an enclosure
  /// of the gradient w.r.t. the states (see the file comment).
  Interval Enclose(const Interval* x, const double* u, Interval* grad) const;

  /// Bit k set iff the expression uses state k.
  std::uint32_t states_used() const { return nodes_.empty() ? 0 : nodes_.back().deps; }
  const Expr& expr() const { return expr_; }

  enum class Op : std::uint8_t;
  struct Node {
    Op op;
    int a = -1, b = -1, c = -1;  // operands (tape indices); variadic: args_[a .. a + b)
    double value = 0;             // constant
    int index = -1;               // state or input
    std::uint32_t deps = 0;       // states the node depends on (bit k: state k)
  };

 private:
  friend class ProgramParser;
  Expr expr_;
  int num_states_ = 0;
  std::vector<Node> nodes_;  // post-order: operands before their node; the last is the root
  std::vector<int> args_;
};

}  // namespace frdp::models::file_model
