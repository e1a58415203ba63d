// A ContinuousModel defined by a TOML model file (see file_model.h and
// models/examples/README.md for the format; the file is read by reader.cpp and its
// expressions checked by expression_check.cpp).
//
// Semantics of the shorthands (s(x) ≤ 0 ⇔ x in the closed shape):
//   box      s(x) = max_k max(lo_k - x_k, x_k - hi_k)
//   ellipse  s(x) = Σ_k ((x_k - c_k) / r_k)² - 1        (circle: one radius, equal units)
// A constraint `inside_*` has h = s (safe in the closed shape), `outside_*` has h = -s (a
// violation strictly inside: an obstacle is the open shape). A goal entry `inside_*` holds
// iff s ≤ 0, `outside_*` iff s ≥ 0, `where = "expr"` iff the expression is nonzero; the
// goal is the intersection of its entries.
#include "models/file_model.h"

#include <muParser.h>
#include <omp.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "models/file_model/model_file_def.h"

namespace frdp::models {
namespace {

using namespace file_model;

// ------------------------------------------------------------------ the model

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

// x[0..n) and y[0..n) have the same bits (the memo's key: a pure function of the same
// bits gives the same value; == would confuse -0 with 0).
[[gnu::always_inline]] inline bool EqualShort(const double* x, int n, const double* y) {
  const auto same = [&](int k) {
    return std::bit_cast<std::uint64_t>(x[k]) == std::bit_cast<std::uint64_t>(y[k]);
  };
  switch (n) {
    case 1:
      return same(0);
    case 2:
      return same(0) && same(1);
    case 3:
      return same(0) && same(1) && same(2);
    default:
      for (int k = 0; k < n; ++k)
        if (!same(k)) return false;
      return true;
  }
}

// Parameters as muparser constants.
using Constants = std::vector<std::pair<std::string, double>>;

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

std::atomic<std::uint64_t> g_next_model_id{1};

class FileModel final : public ContinuousModel {
 public:
  FileModel(std::shared_ptr<const ModelFile> file, const ParamSet& params)
      : ContinuousModel(file->name(), params),
        file_(std::move(file)),
        id_(g_next_model_id++),
        constants_(ConstantsOf(params)) {
    const ModelFileDef& d = file_->def();
    n_ = static_cast<int>(d.states.size());
    m_ = static_cast<int>(d.inputs.size());
    FRDP_THROW_UNLESS(dt() > 0 && std::isfinite(dt()),
                      Str(d.path, ": dt must be > 0 (seconds), got ", dt()));
    FRDP_THROW_UNLESS(gamma() > 0 && gamma() < 1,
                      Str(d.path, ": gamma must be in (0, 1), got ", gamma()));
    for (const StateDef& s : d.states) {
      StateAxis a{s.name, s.unit, Value(s.lo), Value(s.hi), s.periodic};
      FRDP_THROW_UNLESS(a.lo < a.hi, Str(s.where, ": state '", s.name, "' has an empty box: lo = ",
                                         a.lo, " is not below hi = ", a.hi));
      state_.push_back(a);
    }
    // The action set: the product of the inputs' grids, the first input slowest.
    std::vector<std::vector<double>> levels;
    std::int64_t total = 1;
    for (const InputDef& in : d.inputs) {
      input_names_.push_back(in.name);
      std::vector<double> v;
      if (!in.values.empty()) {
        for (const Scalar& s : in.values) v.push_back(Value(s));
      } else {
        const double lo = Value(in.lo), hi = Value(in.hi), nl = Value(in.levels);
        FRDP_THROW_UNLESS(
            lo <= hi, Str(in.where, ": input '", in.name, "' has lo = ", lo, " above hi = ", hi));
        FRDP_THROW_UNLESS(
            nl == std::floor(nl) && nl >= 2 && nl <= kMaxActions,
            Str(in.levels.is_expr ? in.levels.expr.where : in.where, ": input '", in.name,
                "' levels must be an integer in [2, ", kMaxActions, "], got ", nl));
        const int L = static_cast<int>(nl);
        // u_a = (lo (L-1-a) + hi a) / (L-1), the bounds exactly at both ends.
        for (int a = 0; a < L; ++a)
          v.push_back(a == 0 ? lo : a == L - 1 ? hi : (lo * (L - 1 - a) + hi * a) / (L - 1));
      }
      total *= static_cast<std::int64_t>(v.size());
      FRDP_THROW_UNLESS(total <= kMaxActions,
                        Str(in.where, ": more than ", kMaxActions, " actions"));
      levels.push_back(std::move(v));
    }
    actions_.assign(1, {});
    for (const auto& v : levels) {
      std::vector<std::vector<double>> next;
      for (const auto& a : actions_)
        for (double x : v) {
          next.push_back(a);
          next.back().push_back(x);
        }
      actions_ = std::move(next);
    }
    // Constraints and the goal: expressions go to one muparser program each, shapes are
    // evaluated here.
    FRDP_THROW_UNLESS(
        static_cast<int>(d.constraints.size()) <= kMaxConstraints,
        Str(d.path, ": ", d.constraints.size(), " constraints; at most ", kMaxConstraints));
    // h and g expressions form one program, evaluated once per point: the successor
    // builder asks Violates(x') and then InGoal(x') of the same successor.
    std::vector<Expr> state_exprs;
    constraints_ = Prepare(d.constraints, false, &state_exprs);
    goal_ = Prepare(d.goal, true, &state_exprs);
    state_program_ = Program(state_exprs);
    num_state_results_ = static_cast<int>(state_exprs.size());
    rhs_program_ = Program(d.rhs);
    reward_program_ = d.reward.text;
    reward_goal_program_ = d.reward_in_goal.text;
  }

  std::string description() const override {
    const std::string& desc = file_->def().description;
    return desc.empty() ? "model file " + file_->path() : desc;
  }
  std::vector<StateAxis> state() const override { return state_; }
  std::vector<std::string> action_names() const override { return input_names_; }
  std::vector<double> default_levels() const override { return file_->def().fr_levels; }
  std::string default_grid() const override { return file_->def().default_grid; }
  std::vector<int> drift_free_axes() const override { return file_->def().drift_free; }
  int num_constraints() const override { return static_cast<int>(constraints_.size()); }
  std::vector<std::string> constraint_names() const override {
    std::vector<std::string> names;
    for (const Condition& c : file_->def().constraints) names.push_back(c.name);
    return names;
  }

  void Rhs(const double* x, const double* u, double* xdot) const override {
    Evaluator& ev = Local();
    Load(ev, x, u);
    int k = 0;
    const double* r = ev.rhs.Eval(k);
    CopyShort(r, n_, xdot);
  }

  void Constraints(const double* x, double* h) const override {
    const double* r = num_state_results_ ? StateValues(Local(), x) : nullptr;
    for (size_t i = 0; i < constraints_.size(); ++i) {
      const Native& c = constraints_[i];
      h[i] = c.slot >= 0 ? r[c.slot] : (c.inside ? Shape(c, x) : -Shape(c, x));
    }
  }

  bool InGoal(const double* x) const override {
    if (goal_.empty()) return false;
    for (const Native& c : goal_)
      if (c.slot < 0 && !(c.inside ? Shape(c, x) <= 0 : Shape(c, x) >= 0)) return false;
    if (!goal_has_expr_) return true;
    const double* r = StateValues(Local(), x);
    for (const Native& c : goal_)
      if (c.slot >= 0 && !(r[c.slot] != 0 && !std::isnan(r[c.slot]))) return false;
    return true;
  }

  double Reward(const double* x, const double* u) const override {
    const bool goal = InGoal(x);
    Evaluator& ev = Local();
    Load(ev, x, u);
    return goal ? ev.reward_goal.Eval() : ev.reward.Eval();
  }

  const ModelFile& file() const { return *file_; }
  void CheckAtNodes(const Grid& grid) const;

 private:
  // A constraint or goal entry ready to evaluate: an expression's slot in its program's
  // results, or a shape's axes and numbers.
  struct Native {
    int slot = -1;
    bool inside = true;
    bool box = true;
    std::vector<int> axes;
    std::vector<double> a, b;  // box lo/hi, or ellipse center/radius
  };

  // s(x) ≤ 0 ⇔ x in the closed shape (see the file comment).
  static double Shape(const Native& c, const double* x) {
    double s = c.box ? -std::numeric_limits<double>::infinity() : -1.0;
    for (size_t k = 0; k < c.axes.size(); ++k) {
      const double v = x[c.axes[k]];
      if (c.box) {
        s = std::max(s, std::max(c.a[k] - v, v - c.b[k]));
      } else {
        const double z = (v - c.a[k]) / c.b[k];
        s += z * z;
      }
    }
    return s;
  }

  static std::string Program(const std::vector<Expr>& exprs) {
    std::string p;
    for (const Expr& e : exprs) p += (p.empty() ? "(" : ",(") + e.text + ")";
    return p;
  }

  // Shapes with their numbers; expressions appended to `exprs`, their slot in its results.
  std::vector<Native> Prepare(const std::vector<Condition>& conds, bool goal,
                              std::vector<Expr>* exprs) {
    std::vector<Native> out;
    for (const Condition& c : conds) {
      Native n;
      n.inside = c.inside;
      if (c.kind == CondKind::kExpr) {
        n.slot = static_cast<int>(exprs->size());
        exprs->push_back(c.expr);
        if (goal) goal_has_expr_ = true;
      } else {
        n.box = c.kind == CondKind::kBox;
        n.axes = c.axes;
        for (size_t k = 0; k < c.axes.size(); ++k) {
          const StateAxis& s = state_[c.axes[k]];
          const double a = Value(c.a[k]), b = Value(c.b[k]);
          if (n.box) {
            FRDP_THROW_UNLESS(a <= b, Str(c.where, ": inconsistent box: ", c.key, " ", s.name,
                                          " = [", a, ", ", b, "] has lo above hi"));
            // A goal box that misses the state box can never be reached.
            FRDP_THROW_UNLESS(
                !goal || !c.inside || (a <= s.hi && b >= s.lo),
                Str(c.where, ": inconsistent box: ", c.key, " ", s.name, " = [", a, ", ", b,
                    "] lies outside the state box [", s.lo, ", ", s.hi, "]"));
          } else {
            FRDP_THROW_UNLESS(b > 0, Str(c.where, ": ", c.key, " radius along ", s.name,
                                         " must be > 0, got ", b));
          }
          n.a.push_back(a);
          n.b.push_back(b);
        }
      }
      out.push_back(n);
    }
    return out;
  }

  // The value of a number or a parameter expression under this model's parameters.
  double Value(const Scalar& s) const {
    if (!s.is_expr) return s.number;
    mu::Parser p;
    Define(p, constants_);
    p.SetExpr(s.expr.text);
    const double v = p.Eval();
    FRDP_THROW_UNLESS(std::isfinite(v),
                      Str(Quote(s.expr), " evaluates to ", v, " with the parameters given"));
    return v;
  }

  // One thread's compiled programs; variables are bound to `vars` = [x, u].
  struct Evaluator {
    explicit Evaluator(const FileModel& m) : vars(m.n_ + m.m_, 0.0) {
      const ModelFileDef& d = m.file_->def();
      const auto setup = [&](mu::Parser& p, const std::string& program) {
        for (int k = 0; k < m.n_; ++k) p.DefineVar(d.states[k].name, &vars[k]);
        for (int k = 0; k < m.m_; ++k) p.DefineVar(d.inputs[k].name, &vars[m.n_ + k]);
        Define(p, m.constants_);
        p.SetExpr(program);
        int results = 0;
        p.Eval(results);  // compiles to bytecode
      };
      setup(rhs, m.rhs_program_);
      if (m.num_state_results_) setup(state, m.state_program_);
      for (Memo& s : memo) s.r.resize(m.num_state_results_);
      setup(reward, m.reward_program_);
      setup(reward_goal, m.reward_goal_program_);
    }
    Evaluator(const Evaluator&) = delete;
    Evaluator& operator=(const Evaluator&) = delete;
    std::vector<double> vars;
    mu::Parser rhs, state, reward, reward_goal;
    // The last two points the state program ran at, and its results there: the successor
    // builder alternates r(x, u_a) (which asks g(x)) with h(x'_a) and g(x'_a).
    struct Memo {
      std::array<double, kMaxStates> x{};
      std::vector<double> r;
      bool valid = false;
    };
    std::array<Memo, 2> memo;
    int recent = 0;  // the slot used last
  };

  // The h and g expressions' values at x, from the memo if x is one of the last two points.
  const double* StateValues(Evaluator& ev, const double* x) const {
    for (int s = 0; s < 2; ++s) {
      Evaluator::Memo& m = ev.memo[s];
      if (m.valid && EqualShort(x, n_, m.x.data())) {
        ev.recent = s;
        return m.r.data();
      }
    }
    ev.recent = 1 - ev.recent;
    Evaluator::Memo& m = ev.memo[ev.recent];
    Load(ev, x, nullptr);
    int k = 0;
    const double* r = ev.state.Eval(k);
    CopyShort(r, num_state_results_, m.r.data());
    CopyShort(x, n_, m.x.data());
    m.valid = true;
    return m.r.data();
  }

  void Load(Evaluator& ev, const double* x, const double* u) const {
    CopyShort(x, n_, ev.vars.data());
    if (u) CopyShort(u, m_, ev.vars.data() + n_);
  }

  // This thread's evaluator for this model, built on first use. Keyed by a model id, not
  // the address, so a new model at a freed address never sees an old model's programs.
  Evaluator& Local() const {
    // The fast path is a trivially constructible thread_local (no TLS guard); the owning
    // list is touched only when a thread switches models.
    struct Last {
      std::uint64_t id;
      Evaluator* ev;
    };
    thread_local Last last{0, nullptr};
    if (last.id == id_) return *last.ev;
    thread_local std::vector<std::pair<std::uint64_t, std::unique_ptr<Evaluator>>> all;
    Evaluator* e = nullptr;
    for (auto& [id, ev] : all)
      if (id == id_) e = ev.get();
    if (!e) {
      // Bounded: evicting a live model's evaluator only costs a rebuild on its next use.
      if (all.size() >= 8) all.erase(all.begin());
      all.emplace_back(id_, std::make_unique<Evaluator>(*this));
      e = all.back().second.get();
    }
    last = {id_, e};
    return *e;
  }

  std::shared_ptr<const ModelFile> file_;
  std::uint64_t id_;
  Constants constants_;
  int n_ = 0, m_ = 0;
  std::vector<StateAxis> state_;
  std::vector<std::string> input_names_;
  std::vector<Native> constraints_, goal_;
  std::string rhs_program_, state_program_, reward_program_, reward_goal_program_;
  int num_state_results_ = 0;
  bool goal_has_expr_ = false;
};

// The value of one expression at (x, u), for diagnosing a non-finite value.
double EvalOne(const Expr& e, const ModelFileDef& d, const Constants& c, const double* x,
               const double* u) {
  std::vector<double> vars(d.states.size() + d.inputs.size(), 0.0);
  std::copy(x, x + d.states.size(), vars.begin());
  if (u) std::copy(u, u + d.inputs.size(), vars.begin() + d.states.size());
  mu::Parser p;
  for (size_t k = 0; k < d.states.size(); ++k) p.DefineVar(d.states[k].name, &vars[k]);
  for (size_t k = 0; k < d.inputs.size(); ++k)
    p.DefineVar(d.inputs[k].name, &vars[d.states.size() + k]);
  Define(p, c);
  p.SetExpr(e.text);
  return p.Eval();
}

void FileModel::CheckAtNodes(const Grid& grid) const {
  const ModelFileDef& d = file_->def();
  const std::int64_t N = grid.size();
  const int A = num_actions();
  std::vector<bool> drift_free(n_, false);
  for (int k : d.drift_free) drift_free[k] = true;
  std::int64_t bad = N;  // first node with a non-finite value
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::int64_t i = 0; i < N; ++i) {
    std::array<double, kMaxStates> x, f;
    std::array<double, kMaxConstraints> h;
    std::array<int, kMaxStates> multi;
    grid.Point(i, x.data());
    grid.Multi(i, multi.data());
    bool ok = true;
    Constraints(x.data(), h.data());
    for (int c = 0; c < num_constraints(); ++c) ok &= std::isfinite(h[c]);
    if (num_state_results_) {
      const double* r = StateValues(Local(), x.data());
      for (int j = 0; j < num_state_results_; ++j) ok &= std::isfinite(r[j]);
    }
    bool sub = true;  // f is integrated on the nodes whose drift-free coordinates are first
    for (int k = 0; k < n_; ++k) sub &= !drift_free[k] || multi[k] == 0;
    for (int a = 0; a < A && ok; ++a) {
      if (sub) {
        Rhs(x.data(), actions_[a].data(), f.data());
        for (int k = 0; k < n_; ++k) ok &= std::isfinite(f[k]);
      }
      ok &= std::isfinite(Reward(x.data(), actions_[a].data()));
    }
    if (!ok) bad = std::min(bad, i);
  }
  if (bad == N) return;

  // Name the expression, the node and the action.
  std::array<double, kMaxStates> x;
  grid.Point(bad, x.data());
  std::string node;
  for (int k = 0; k < n_; ++k) node += Str(k ? ", " : "", state_[k].name, " = ", Short(x[k], 10));
  const auto fail = [&](const Expr& e, double v, const double* u) {
    std::string action;
    if (u)
      for (int k = 0; k < m_; ++k)
        action += Str(k ? ", " : "", input_names_[k], " = ", Short(u[k], 10));
    throw UserError(Str(Quote(e), " is ", std::isnan(v) ? "NaN" : Str(v), " at the grid node (",
                        node, ")", u ? " with action (" + action + ")" : std::string(),
                        ": expressions must be finite on the whole grid '", grid.name(), "'"));
  };
  for (const auto* conds : {&d.constraints, &d.goal})
    for (const Condition& c : *conds)
      if (c.kind == CondKind::kExpr) {
        const double v = EvalOne(c.expr, d, constants_, x.data(), nullptr);
        if (!std::isfinite(v)) fail(c.expr, v, nullptr);
      }
  const bool goal = InGoal(x.data());
  for (const auto& u : actions_) {
    for (const Expr& e : d.rhs) {
      const double v = EvalOne(e, d, constants_, x.data(), u.data());
      if (!std::isfinite(v)) fail(e, v, u.data());
    }
    const Expr& r = goal ? d.reward_in_goal : d.reward;
    const double v = EvalOne(r, d, constants_, x.data(), u.data());
    if (!std::isfinite(v)) fail(r, v, u.data());
  }
  FRDP_ASSERT(false);  // the parallel pass saw a non-finite value at this node
}

}  // namespace

// ------------------------------------------------------------------ public API

ModelFile::ModelFile(std::unique_ptr<ModelFileDef> def) : def_(std::move(def)) {}
ModelFile::~ModelFile() = default;
const std::string& ModelFile::path() const { return def_->path; }
const std::string& ModelFile::text() const { return def_->text; }
const std::string& ModelFile::name() const { return def_->name; }
const toml::table* ModelFile::grid() const { return def_->grid.get(); }

ModelEntry ModelFile::entry() const {
  std::shared_ptr<const ModelFile> self = shared_from_this();
  return {def_->name, def_->description.empty() ? "model file " + def_->path : def_->description,
          [self]() { return self->def().defaults; },
          [self](const ParamSet& p) -> std::unique_ptr<Model> {
            return std::make_unique<FileModel>(self, p);
          }};
}

const ModelFile* FileOf(const Model& model) {
  const auto* f = dynamic_cast<const FileModel*>(&model);
  return f ? &f->file() : nullptr;
}

void CheckFileModelAtNodes(const Model& model, const Grid& grid) {
  if (const auto* f = dynamic_cast<const FileModel*>(&model)) f->CheckAtNodes(grid);
}

}  // namespace frdp::models
