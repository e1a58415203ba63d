#include "models/file_model/interval_program.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "common/error.h"

namespace frdp::models::file_model {

enum class IntervalProgram::Op : std::uint8_t {
  kConst, kState, kInput,
  kNeg, kAdd, kSub, kMul, kDiv, kPow,
  kLt, kLe, kGt, kGe, kEq, kNe, kAnd, kOr, kIf,
  kSin, kCos, kTan, kAsin, kAcos, kAtan, kSinh, kCosh, kTanh, kAsinh, kAcosh, kAtanh,
  kExp, kLog, kLog2, kLog10, kSqrt, kAbs, kSign, kRint,
  kAtan2, kMin, kMax, kSum, kAvg
};

namespace {

using Op = IntervalProgram::Op;
using Node = IntervalProgram::Node;

struct FunctionName {
  const char* name;
  Op op;
  int argc;  // -1: one or more
};
constexpr FunctionName kFunctions[] = {
    {"sin", Op::kSin, 1},     {"cos", Op::kCos, 1},     {"tan", Op::kTan, 1},
    {"asin", Op::kAsin, 1},   {"acos", Op::kAcos, 1},   {"atan", Op::kAtan, 1},
    {"sinh", Op::kSinh, 1},   {"cosh", Op::kCosh, 1},   {"tanh", Op::kTanh, 1},
    {"asinh", Op::kAsinh, 1}, {"acosh", Op::kAcosh, 1}, {"atanh", Op::kAtanh, 1},
    {"exp", Op::kExp, 1},     {"log", Op::kLog, 1},     {"ln", Op::kLog, 1},
    {"log2", Op::kLog2, 1},   {"log10", Op::kLog10, 1}, {"sqrt", Op::kSqrt, 1},
    {"abs", Op::kAbs, 1},     {"sign", Op::kSign, 1},   {"rint", Op::kRint, 1},
    {"atan2", Op::kAtan2, 2}, {"min", Op::kMin, -1},    {"max", Op::kMax, -1},
    {"sum", Op::kSum, -1},    {"avg", Op::kAvg, -1},
};

bool IsVariadic(Op op) {
  return op == Op::kMin || op == Op::kMax || op == Op::kSum || op == Op::kAvg;
}

}  // namespace

// Recursive descent over muParser's grammar, lowest precedence first:
//   ternary := lor ['?' ternary ':' ternary]
//   lor := land {'||' land}      land := cmp {'&&' cmp}
//   cmp := add {('<' | '<=' | '>' | '>=' | '==' | '!=') add}
//   add := mul {('+' | '-') mul} mul := sign {('*' | '/') sign}
//   sign := ['-' | '+'] power    power := primary ['^' sign]
//   primary := number | name | name '(' ternary {',' ternary} ')' | '(' ternary ')'
class ProgramParser {
 public:
  ProgramParser(IntervalProgram& p, const std::vector<std::string>& states,
                const std::vector<std::string>& inputs, const Constants& constants)
      : p_(p), s_(p.expr_.text), states_(states), inputs_(inputs), constants_(constants) {}

  void Parse() {
    Ternary();
    Skip();
    if (i_ < s_.size()) Fail(Str("unexpected '", s_.substr(i_, 1), "'"));
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    throw UserError(Str(Quote(p_.expr_), ": ", why, " at column ", i_ + 1,
                        "; the sound mode cannot enclose this expression"));
  }
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Eat(const char* tok) {
    Skip();
    const size_t n = std::char_traits<char>::length(tok);
    if (s_.compare(i_, n, tok) != 0) return false;
    // '<' is not '<=', '=' is not '==' and so on; '|' and '&' come in pairs.
    if (n == 1 && i_ + 1 < s_.size() && s_[i_ + 1] == '=' &&
        (tok[0] == '<' || tok[0] == '>' || tok[0] == '='))
      return false;
    i_ += n;
    return true;
  }
  int Add(Node n) {
    if (IsVariadic(n.op)) {
      for (int k = 0; k < n.b; ++k) n.deps |= p_.nodes_[p_.args_[n.a + k]].deps;
    } else if (n.op != Op::kConst && n.op != Op::kState && n.op != Op::kInput) {
      for (int o : {n.a, n.b, n.c})
        if (o >= 0) n.deps |= p_.nodes_[o].deps;
    }
    p_.nodes_.push_back(n);
    return static_cast<int>(p_.nodes_.size()) - 1;
  }
  int Binary(Op op, int a, int b) { return Add(Node{op, a, b}); }

  int Ternary() {
    const int c = Lor();
    if (!Eat("?")) return c;
    const int a = Ternary();
    if (!Eat(":")) Fail("expected ':' of '?:'");
    const int b = Ternary();
    return Add(Node{Op::kIf, a, b, c});
  }
  int Lor() {
    int a = Land();
    while (Eat("||")) a = Binary(Op::kOr, a, Land());
    return a;
  }
  int Land() {
    int a = Cmp();
    while (Eat("&&")) a = Binary(Op::kAnd, a, Cmp());
    return a;
  }
  int Cmp() {
    int a = AddSub();
    for (;;) {
      Op op;
      if (Eat("<="))
        op = Op::kLe;
      else if (Eat(">="))
        op = Op::kGe;
      else if (Eat("=="))
        op = Op::kEq;
      else if (Eat("!="))
        op = Op::kNe;
      else if (Eat("<"))
        op = Op::kLt;
      else if (Eat(">"))
        op = Op::kGt;
      else
        break;
      a = Binary(op, a, AddSub());
    }
    Skip();
    if (i_ < s_.size() && s_[i_] == '=')
      Fail("the assignment '=' has no interval enclosure (it changes a variable)");
    return a;
  }
  int AddSub() {
    int a = MulDiv();
    for (;;) {
      if (Eat("+"))
        a = Binary(Op::kAdd, a, MulDiv());
      else if (Eat("-"))
        a = Binary(Op::kSub, a, MulDiv());
      else
        return a;
    }
  }
  int MulDiv() {
    int a = Sign();
    for (;;) {
      if (Eat("*"))
        a = Binary(Op::kMul, a, Sign());
      else if (Eat("/"))
        a = Binary(Op::kDiv, a, Sign());
      else
        return a;
    }
  }
  int Sign() {
    if (Eat("-")) return Add(Node{Op::kNeg, Sign()});
    if (Eat("+")) return Sign();
    return Power();
  }
  int Power() {
    const int a = Primary();
    if (!Eat("^")) return a;
    return Binary(Op::kPow, a, Sign());
  }
  int Primary() {
    Skip();
    if (i_ >= s_.size()) Fail("incomplete expression");
    const char c = s_[i_];
    if (Eat("(")) {
      const int a = Ternary();
      if (!Eat(")")) Fail("expected ')'");
      return a;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (!std::isalpha(static_cast<unsigned char>(c)) && c != '_') Fail(Str("unexpected '", c, "'"));
    const size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      ++i_;
    const std::string name = s_.substr(start, i_ - start);
    if (Eat("(")) return Call(name);
    for (size_t k = 0; k < states_.size(); ++k)
      if (states_[k] == name) {
        Node n{Op::kState};
        n.index = static_cast<int>(k);
        n.deps = 1u << k;
        return Add(n);
      }
    for (size_t k = 0; k < inputs_.size(); ++k)
      if (inputs_[k] == name) {
        Node n{Op::kInput};
        n.index = static_cast<int>(k);
        return Add(n);
      }
    for (const auto& [cname, v] : constants_)
      if (cname == name) return Constant(v);
    if (name == "pi" || name == "_pi") return Constant(std::numbers::pi);
    if (name == "_e") return Constant(std::numbers::e);
    i_ = start;
    Fail(Str("unknown symbol '", name, "'"));
  }
  int Constant(double v) {
    Node n{Op::kConst};
    n.value = v;
    return Add(n);
  }
  // digits [. digits] [e [±] digits], as muParser reads them (strtod rounds correctly).
  int Number() {
    const size_t start = i_;
    const auto digits = [&] {
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    };
    digits();
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      digits();
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      size_t k = i_ + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      if (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) {
        i_ = k;
        digits();
      }
    }
    const std::string text = s_.substr(start, i_ - start);
    if (text == ".") Fail("unexpected '.'");
    return Constant(std::strtod(text.c_str(), nullptr));
  }
  int Call(const std::string& name) {
    const FunctionName* f = nullptr;
    for (const FunctionName& g : kFunctions)
      if (name == g.name) f = &g;
    if (f == nullptr)
      Fail(Str("the function '", name, "' has no interval enclosure (known: sin cos tan asin "
               "acos atan sinh cosh tanh asinh acosh atanh exp log ln log2 log10 sqrt abs sign "
               "rint atan2 min max sum avg)"));
    std::vector<int> args{Ternary()};
    while (Eat(",")) args.push_back(Ternary());
    if (!Eat(")")) Fail(Str("expected ')' after the arguments of '", name, "'"));
    if (f->argc >= 0 && static_cast<int>(args.size()) != f->argc)
      Fail(Str("'", name, "' takes ", f->argc, " argument(s), got ", args.size()));
    if (f->argc == 1) return Add(Node{f->op, args[0]});
    if (f->argc == 2) return Binary(f->op, args[0], args[1]);
    Node n{f->op};
    n.a = static_cast<int>(p_.args_.size());
    n.b = static_cast<int>(args.size());
    p_.args_.insert(p_.args_.end(), args.begin(), args.end());
    return Add(n);
  }

  IntervalProgram& p_;
  const std::string& s_;
  const std::vector<std::string>& states_;
  const std::vector<std::string>& inputs_;
  const Constants& constants_;
  size_t i_ = 0;
};

IntervalProgram::IntervalProgram(const Expr& e, const std::vector<std::string>& states,
                                 const std::vector<std::string>& inputs,
                                 const Constants& constants)
    : expr_(e), num_states_(static_cast<int>(states.size())) {
  FRDP_ASSERT(states.size() <= 32);
  ProgramParser(*this, states, inputs, constants).Parse();
}

namespace {

// Certainly nonzero / certainly zero (a NaN of muParser counts as true; an Entire interval
// stands for it and decides nothing).
const Interval kLn2{Down(std::numbers::ln2), Up(std::numbers::ln2)};
const Interval kLn10{Down(std::numbers::ln10), Up(std::numbers::ln10)};

bool SurelyTrue(const Interval& a) { return a.lo > 0 || a.hi < 0; }
bool SurelyFalse(const Interval& a) { return IsZero(a); }
Interval Truth(bool surely_true, bool surely_false) {
  return surely_true ? Interval{1, 1} : surely_false ? Interval{0, 0} : Interval{0, 1};
}

// muParser's value of one node given its operands' values v (double precision).
double PointOf(const Node& n, const double* v, const std::vector<int>& args, const double* x,
               const double* u) {
  const double a = n.a >= 0 ? v[n.a] : 0, b = n.b >= 0 ? v[n.b] : 0;
  switch (n.op) {
    case Op::kConst: return n.value;
    case Op::kState: return x[n.index];
    case Op::kInput: return u[n.index];
    case Op::kNeg: return -a;
    case Op::kAdd: return a + b;
    case Op::kSub: return a - b;
    case Op::kMul: return a * b;
    case Op::kDiv: return a / b;
    case Op::kPow: return std::pow(a, b);
    case Op::kLt: return a < b;
    case Op::kLe: return a <= b;
    case Op::kGt: return a > b;
    case Op::kGe: return a >= b;
    case Op::kEq: return a == b;
    case Op::kNe: return a != b;
    case Op::kAnd: return a && b;
    case Op::kOr: return a || b;
    case Op::kIf: return v[n.c] != 0 || std::isnan(v[n.c]) ? a : b;
    case Op::kSin: return std::sin(a);
    case Op::kCos: return std::cos(a);
    case Op::kTan: return std::tan(a);
    case Op::kAsin: return std::asin(a);
    case Op::kAcos: return std::acos(a);
    case Op::kAtan: return std::atan(a);
    case Op::kSinh: return std::sinh(a);
    case Op::kCosh: return std::cosh(a);
    case Op::kTanh: return std::tanh(a);
    case Op::kAsinh: return std::asinh(a);
    case Op::kAcosh: return std::acosh(a);
    case Op::kAtanh: return std::atanh(a);
    case Op::kExp: return std::exp(a);
    case Op::kLog: return std::log(a);
    case Op::kLog2: return std::log2(a);
    case Op::kLog10: return std::log10(a);
    case Op::kSqrt: return std::sqrt(a);
    case Op::kAbs: return a >= 0 ? a : -a;
    case Op::kSign: return a < 0 ? -1.0 : a > 0 ? 1.0 : 0.0;
    case Op::kRint: return std::floor(a + 0.5);
    case Op::kAtan2: return std::atan2(a, b);
    case Op::kMin:
    case Op::kMax:
    case Op::kSum:
    case Op::kAvg: {
      double r = v[args[n.a]];
      for (int k = 1; k < n.b; ++k) {
        const double w = v[args[n.a + k]];
        r = n.op == Op::kMin ? std::min(r, w) : n.op == Op::kMax ? std::max(r, w) : r + w;
      }
      return n.op == Op::kAvg ? r / n.b : r;
    }
  }
  return 0;
}

}  // namespace

double IntervalProgram::Value(const double* x, const double* u) const {
  thread_local std::vector<double> v;
  v.resize(nodes_.size());
  for (size_t k = 0; k < nodes_.size(); ++k) v[k] = PointOf(nodes_[k], v.data(), args_, x, u);
  return v.back();
}

Interval IntervalProgram::Enclose(const Interval* x, const double* u, Interval* grad) const {
  const int N = static_cast<int>(nodes_.size()), n = num_states_;
  thread_local std::vector<Interval> val, g;
  thread_local std::vector<double> pv;
  val.resize(N);
  pv.resize(N);
  if (grad) g.assign(static_cast<size_t>(N) * n, Interval{0, 0});
  for (int k = 0; k < N; ++k) {
    const Node& nd = nodes_[k];
    if (nd.deps == 0) {  // a constant of the step: double precision, as the model computes it
      pv[k] = PointOf(nd, pv.data(), args_, nullptr, u);
      val[k] = Point(pv[k]);
      continue;
    }
    const bool operands = !IsVariadic(nd.op);  // a and b are nodes (variadic: into args_)
    const Interval A = operands && nd.a >= 0 ? val[nd.a] : Interval{};
    const Interval B = operands && nd.b >= 0 ? val[nd.b] : Interval{};
    Interval* gk = grad ? &g[static_cast<size_t>(k) * n] : nullptr;
    const Interval* ga = grad && operands && nd.a >= 0 ? &g[static_cast<size_t>(nd.a) * n] : nullptr;
    const Interval* gb = grad && operands && nd.b >= 0 ? &g[static_cast<size_t>(nd.b) * n] : nullptr;
    // gk[j] = f(j) on the states the node depends on (0 elsewhere, already).
    const auto each = [&](auto&& f) {
      if (gk)
        for (int j = 0; j < n; ++j)
          if (nd.deps >> j & 1) gk[j] = f(j);
    };
    const auto chain = [&](const Interval& D) {  // a smooth function of operand a
      if (gk) each([&](int j) { return D * ga[j]; });
    };
    const auto jump = [&] { each([](int) { return Entire(); }); };
    Interval& V = val[k];
    switch (nd.op) {
      case Op::kConst:
      case Op::kInput: break;  // deps == 0
      case Op::kState:
        V = x[nd.index];
        if (gk) gk[nd.index] = {1, 1};
        break;
      case Op::kNeg:
        V = -A;
        each([&](int j) { return -ga[j]; });
        break;
      case Op::kAdd:
        V = A + B;
        each([&](int j) { return ga[j] + gb[j]; });
        break;
      case Op::kSub:
        V = A - B;
        each([&](int j) { return ga[j] - gb[j]; });
        break;
      case Op::kMul:
        V = A * B;
        each([&](int j) { return ga[j] * B + A * gb[j]; });
        break;
      case Op::kDiv:
        V = A / B;
        each([&](int j) { return (ga[j] - V * gb[j]) / B; });
        break;
      case Op::kPow:
        if (nodes_[nd.b].deps == 0) {  // x^y, y a constant of the step
          const double y = pv[nd.b];
          V = PowConst(A, y);
          if (y == 0) break;
          const bool integer = y == std::floor(y);
          const Interval D =
              Point(y) * (integer ? PowConst(A, y - 1)
                                  : Hull(PowConst(A, Down(y - 1)), PowConst(A, Up(y - 1))));
          chain(D);
        } else if (A.lo > 0) {  // x^y = exp(y log x)
          V = Pow(A, B);
          const Interval LA = Log(A);
          each([&](int j) { return V * (gb[j] * LA + B * ga[j] / A); });
        } else {
          V = Entire();
          jump();
        }
        break;
      case Op::kLt:
      case Op::kLe:
      case Op::kGt:
      case Op::kGe:
      case Op::kEq:
      case Op::kNe: {
        bool yes = false, no = false;
        switch (nd.op) {
          case Op::kLt: yes = A.hi < B.lo, no = A.lo >= B.hi; break;
          case Op::kLe: yes = A.hi <= B.lo, no = A.lo > B.hi; break;
          case Op::kGt: yes = A.lo > B.hi, no = A.hi <= B.lo; break;
          case Op::kGe: yes = A.lo >= B.hi, no = A.hi < B.lo; break;
          default: {
            const bool equal = A.lo == A.hi && B.lo == B.hi && A.lo == B.lo;
            const bool apart = A.hi < B.lo || B.hi < A.lo;
            yes = nd.op == Op::kEq ? equal : apart;
            no = nd.op == Op::kEq ? apart : equal;
          }
        }
        V = Truth(yes, no);
        if (!yes && !no) jump();
        break;
      }
      case Op::kAnd:
      case Op::kOr: {
        const bool ta = SurelyTrue(A), tb = SurelyTrue(B), fa = SurelyFalse(A), fb = SurelyFalse(B);
        V = nd.op == Op::kAnd ? Truth(ta && tb, fa || fb) : Truth(ta || tb, fa && fb);
        if (V.lo != V.hi) jump();
        break;
      }
      case Op::kIf: {
        const Interval C = val[nd.c];
        if (SurelyTrue(C)) {
          V = A;
          each([&](int j) { return ga[j]; });
        } else if (SurelyFalse(C)) {
          V = B;
          each([&](int j) { return gb[j]; });
        } else {  // either branch; a jump along what the condition depends on
          V = Hull(A, B);
          const std::uint32_t cdeps = nodes_[nd.c].deps;
          each([&](int j) { return (cdeps >> j & 1) ? Entire() : Hull(ga[j], gb[j]); });
        }
        break;
      }
      case Op::kSin: V = Sin(A); chain(Cos(A)); break;
      case Op::kCos: V = Cos(A); chain(-Sin(A)); break;
      case Op::kTan: V = Tan(A); chain(Point(1) + Sqr(V)); break;
      case Op::kAsin: V = Asin(A); chain(Point(1) / Sqrt(Point(1) - Sqr(A))); break;
      case Op::kAcos: V = Acos(A); chain(-(Point(1) / Sqrt(Point(1) - Sqr(A)))); break;
      case Op::kAtan: V = Atan(A); chain(Point(1) / (Point(1) + Sqr(A))); break;
      case Op::kSinh: V = Sinh(A); chain(Cosh(A)); break;
      case Op::kCosh: V = Cosh(A); chain(Sinh(A)); break;
      case Op::kTanh: V = Tanh(A); chain(Point(1) - Sqr(V)); break;
      case Op::kAsinh: V = Asinh(A); chain(Point(1) / Sqrt(Sqr(A) + Point(1))); break;
      case Op::kAcosh: V = Acosh(A); chain(Point(1) / Sqrt(Sqr(A) - Point(1))); break;
      case Op::kAtanh: V = Atanh(A); chain(Point(1) / (Point(1) - Sqr(A))); break;
      case Op::kExp: V = Exp(A); chain(V); break;
      case Op::kLog: V = Log(A); chain(Point(1) / A); break;
      case Op::kLog2: V = Log2(A); chain(Point(1) / (A * kLn2)); break;
      case Op::kLog10: V = Log10(A); chain(Point(1) / (A * kLn10)); break;
      case Op::kSqrt: V = Sqrt(A); chain(Point(1) / (Point(2) * V)); break;
      case Op::kAbs:
        V = Abs(A);
        chain(A.lo >= 0 ? Interval{1, 1} : A.hi <= 0 ? Interval{-1, -1} : Interval{-1, 1});
        break;
      case Op::kSign:
        V = {A.lo > 0 ? 1.0 : A.hi < 0 || A.lo < 0 ? -1.0 : 0.0,
             A.hi < 0 ? -1.0 : A.lo > 0 || A.hi > 0 ? 1.0 : 0.0};
        if (V.lo != V.hi) jump();
        break;
      case Op::kRint:  // muParser's rint is floor(x + 0.5)
        V = {std::floor(Down(A.lo + 0.5)), std::floor(Up(A.hi + 0.5))};
        if (V.lo != V.hi) jump();
        break;
      case Op::kAtan2: {
        V = Atan2(A, B);
        if (!(B.lo > 0 || A.lo > 0 || A.hi < 0)) {  // across the cut or the origin
          jump();
          break;
        }
        const Interval R = Sqr(A) + Sqr(B);
        each([&](int j) { return (B * ga[j] - A * gb[j]) / R; });
        break;
      }
      case Op::kMin:
      case Op::kMax:
      case Op::kSum:
      case Op::kAvg: {
        const int* arg = &args_[nd.a];
        V = val[arg[0]];
        for (int i = 1; i < nd.b; ++i)
          V = nd.op == Op::kMin   ? Min(V, val[arg[i]])
              : nd.op == Op::kMax ? Max(V, val[arg[i]])
                                  : V + val[arg[i]];
        if (nd.op == Op::kAvg) V = V / Point(nd.b);
        // min and max: the hull of the gradients of the arguments that can be extreme.
        const auto can_be = [&](int i) {
          const Interval& w = val[arg[i]];
          return nd.op == Op::kMin ? w.lo <= V.hi : nd.op == Op::kMax ? w.hi >= V.lo : true;
        };
        each([&](int j) {
          Interval r{0, 0};
          bool first = true;
          for (int i = 0; i < nd.b; ++i) {
            const Interval& gi = g[static_cast<size_t>(arg[i]) * n + j];
            if (nd.op == Op::kSum || nd.op == Op::kAvg) {
              r = r + gi;
            } else if (can_be(i)) {
              r = first ? gi : Hull(r, gi);
              first = false;
            }
          }
          return nd.op == Op::kAvg ? r / Point(nd.b) : r;
        });
        break;
      }
    }
  }
  if (grad) std::copy(g.end() - n, g.end(), grad);
  return val.back();
}

}  // namespace frdp::models::file_model
