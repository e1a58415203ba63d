// A ContinuousModel defined by a TOML model file (see file_model.h and
// models/examples/README.md for the format; the file is read by reader.cpp, its
// expressions checked by expression_check.cpp and evaluated in the workspace of
// expression_evaluator.cpp; for the sound mode, compiled once more by interval_program.cpp
// and enclosed over boxes in the interval arithmetic of interval.cpp).
//
// Semantics of the shorthands (s(x) ≤ 0 ⇔ x in the closed shape):
//   box      s(x) = max_k max(lo_k - x_k, x_k - hi_k)
//   ellipse  s(x) = Σ_k ((x_k - c_k) / r_k)² - 1        (circle: one radius, equal units)
// A constraint `inside_*` has h = s (safe in the closed shape), `outside_*` has h = -s (a
// violation strictly inside: an obstacle is the open shape). A goal entry `inside_*` holds
// iff s ≤ 0, `outside_*` iff s ≥ 0, `where = "expr"` iff the expression is nonzero; the
// goal is the intersection of its entries.
#include "models/file_model.h"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "models/file_model/expression_evaluator.h"
#include "models/file_model/interval_program.h"
#include "models/file_model/model_file_def.h"

namespace frdp::models {
namespace {

using namespace file_model;

class FileModel final : public ContinuousModel, public IntervalBounds {
 public:
  // `grid` (may be null) sizes the inflate = "cell" obstacles.
  FileModel(std::shared_ptr<const ModelFile> file, const ParamSet& params, const Grid* grid)
      : ContinuousModel(file->name(), params),
        file_(std::move(file)),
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
    // Constraints and the goal: the expressions of each form one muparser program, shapes
    // are evaluated here.
    FRDP_THROW_UNLESS(
        static_cast<int>(d.constraints.size()) <= kMaxConstraints,
        Str(d.path, ": ", d.constraints.size(), " constraints; at most ", kMaxConstraints));
    std::vector<Expr> h_exprs, g_exprs;
    constraints_ = Prepare(d.constraints, false, &h_exprs, grid);
    goal_ = Prepare(d.goal, true, &g_exprs, nullptr);
    programs_.rhs = ProgramOf(d.rhs);
    programs_.constraints = ProgramOf(h_exprs);
    programs_.goal = ProgramOf(g_exprs);
    programs_.num_constraints = static_cast<int>(h_exprs.size());
    programs_.num_goal = static_cast<int>(g_exprs.size());
    programs_.reward = d.reward.text;
    programs_.reward_in_goal = d.reward_in_goal.text;
    // The interval programs of the sound mode; a refusal is kept for interval_bounds().
    try {
      std::vector<std::string> states;
      for (const StateDef& s : d.states) states.push_back(s.name);
      for (const Expr& e : d.rhs) rhs_iv_.emplace_back(e, states, input_names_, constants_);
      for (const Expr& e : h_exprs) h_iv_.emplace_back(e, states, input_names_, constants_);
      for (const Expr& e : g_exprs) g_iv_.emplace_back(e, states, input_names_, constants_);
    } catch (const UserError& e) {
      interval_refusal_ = e.what();
    }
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

  std::unique_ptr<ModelWorkspace> NewWorkspace() const override {
    return std::make_unique<ExpressionWorkspace>(file_->def(), constants_, programs_);
  }

  void Rhs(const double* x, const double* u, double* xdot, ModelWorkspace* ws) const override {
    Of(ws).Rhs(x, u, xdot);
  }

  void Constraints(const double* x, double* h, ModelWorkspace* ws) const override {
    const double* r = programs_.num_constraints ? Of(ws).Constraints(x) : nullptr;
    for (size_t i = 0; i < constraints_.size(); ++i) {
      const Native& c = constraints_[i];
      h[i] = c.slot >= 0 ? r[c.slot] : (c.inside ? Shape(c, x) : -Shape(c, x));
    }
  }

  bool InGoal(const double* x, ModelWorkspace* ws) const override {
    if (goal_.empty()) return false;
    for (const Native& c : goal_)
      if (c.slot < 0 && !(c.inside ? Shape(c, x) <= 0 : Shape(c, x) >= 0)) return false;
    if (!programs_.num_goal) return true;
    const double* r = Of(ws).Goal(x);
    for (const Native& c : goal_)
      if (c.slot >= 0 && !(r[c.slot] != 0 && !std::isnan(r[c.slot]))) return false;
    return true;
  }

  double Reward(const double* x, const double* u, ModelWorkspace* ws) const override {
    return Of(ws).Reward(x, u, InGoal(x, ws));
  }

  // g(x) once for all actions.
  void Rewards(const double* x, double* r, ModelWorkspace* ws) const override {
    const bool goal = InGoal(x, ws);
    ExpressionWorkspace& w = Of(ws);
    for (int a = 0; a < num_actions(); ++a) r[a] = w.Reward(x, actions_[a].data(), goal);
  }

  // Interval bounds (model/interval_bounds.h) from the expressions (interval_program.h)
  // and the shapes; see models/examples/README.md, "The sound mode".
  const IntervalBounds* interval_bounds() const override {
    FRDP_THROW_UNLESS(interval_refusal_.empty(), interval_refusal_);
    return this;
  }
  void RhsEnclosure(const double* lo, const double* hi, const double* u, double* flo,
                    double* fhi) const override {
    std::array<Interval, kMaxDim> x;
    for (int k = 0; k < n_; ++k) x[k] = {lo[k], hi[k]};
    for (int i = 0; i < n_; ++i) {
      const Interval v = rhs_iv_[i].Enclose(x.data(), u, nullptr);
      flo[i] = v.lo;
      fhi[i] = v.hi;
    }
  }
  void JacobianBound(const double* lo, const double* hi, const double* u,
                     double* L) const override {
    std::array<Interval, kMaxDim> x, grad;
    for (int k = 0; k < n_; ++k) x[k] = {lo[k], hi[k]};
    for (int i = 0; i < n_; ++i) {
      rhs_iv_[i].Enclose(x.data(), u, grad.data());
      for (int j = 0; j < n_; ++j) L[i * n_ + j] = i == j ? grad[j].hi : Mag(grad[j]);
    }
  }
  void ConstraintEnclosure(const double* lo, const double* hi, double* hlo,
                           double* hhi) const override {
    for (size_t i = 0; i < constraints_.size(); ++i)
      ConstraintEnclosureOf(static_cast<int>(i), lo, hi, &hlo[i], &hhi[i]);
  }
  void ConstraintEnclosureOf(int i, const double* lo, const double* hi, double* hlo,
                             double* hhi) const override {
    const Native& c = constraints_[i];
    bool first = true;
    ForEachWrapped(lo, hi, PeriodicUsed(c, h_iv_), [&](const Interval* x) {
      Interval v = Range(c, h_iv_, x);
      if (c.slot < 0 && !c.inside) v = -v;
      *hlo = first ? v.lo : std::min(*hlo, v.lo);
      *hhi = first ? v.hi : std::max(*hhi, v.hi);
      first = false;
    });
  }
  void GoalEnclosure(const double* lo, const double* hi, bool* inside,
                     bool* meets) const override {
    *inside = *meets = !goal_.empty();
    for (const Native& c : goal_) {
      bool all = true, some = false;
      ForEachWrapped(lo, hi, PeriodicUsed(c, g_iv_), [&](const Interval* x) {
        const Interval v = Range(c, g_iv_, x);
        if (c.slot >= 0) {  // the expression is nonzero
          all = all && (v.lo > 0 || v.hi < 0);
          some = some || !IsZero(v);
        } else {  // s <= 0 (inside) or s >= 0 (outside)
          all = all && (c.inside ? v.hi <= 0 : v.lo >= 0);
          some = some || (c.inside ? v.lo <= 0 : v.hi >= 0);
        }
      });
      *inside = *inside && all;
      *meets = *meets && some;
    }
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

  // Shapes with their numbers; expressions appended to `exprs`, their slot in its program's
  // results.
  std::vector<Native> Prepare(const std::vector<Condition>& conds, bool goal,
                              std::vector<Expr>* exprs, const Grid* grid) {
    std::vector<Native> out;
    for (const Condition& c : conds) {
      Native n;
      n.inside = c.inside;
      if (c.kind == CondKind::kExpr) {
        n.slot = static_cast<int>(exprs->size());
        exprs->push_back(c.expr);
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
          // inflate = "cell": open (lo - h/2, hi + h/2) ∋ x ⇔ the open cell (x ± h/2) meets
          // the open obstacle (lo, hi).
          const double grow = c.inflate_cell && grid ? grid->axis(c.axes[k]).spacing() / 2 : 0;
          n.a.push_back(a - grow);
          n.b.push_back(b + grow);
        }
      }
      out.push_back(n);
    }
    return out;
  }

  // An enclosure over the box x of a condition's expression, or of a shape's s (interval
  // arithmetic as in interval.h).
  static Interval Range(const Native& c, const std::vector<IntervalProgram>& programs,
                        const Interval* x) {
    if (c.slot >= 0) return programs[c.slot].Enclose(x, nullptr, nullptr);
    Interval s = c.box ? Interval{-kInf, -kInf} : Interval{-1, -1};
    for (size_t k = 0; k < c.axes.size(); ++k) {
      const Interval& v = x[c.axes[k]];
      if (c.box)
        s = Max(s, Max(Point(c.a[k]) - v, v - Point(c.b[k])));
      else
        s = s + Sqr((v - Point(c.a[k])) / Point(c.b[k]));
    }
    return s;
  }

  // The periodic states a condition reads (bit k: state k).
  std::uint32_t PeriodicUsed(const Native& c, const std::vector<IntervalProgram>& programs) const {
    std::uint32_t used = 0;
    if (c.slot >= 0)
      used = programs[c.slot].states_used();
    else
      for (int k : c.axes) used |= 1u << k;
    std::uint32_t periodic = 0;
    for (int k = 0; k < n_; ++k)
      if (state_[k].periodic) periodic |= 1u << k;
    return used & periodic;
  }

  // Calls fn(x) for boxes x that together hold every state of [lo, hi] wrapped into the
  // state box along the periodic states in `axes` (the model evaluates its conditions at
  // wrapped states, and a cell or tube box may reach across the seam): per such axis one
  // piece, or two where the wrapped box crosses the seam, or the whole axis.
  template <class Fn>
  void ForEachWrapped(const double* lo, const double* hi, std::uint32_t axes, Fn&& fn) const {
    std::array<Interval, kMaxDim> x;
    for (int k = 0; k < n_; ++k) x[k] = {lo[k], hi[k]};
    Wrapped(x, axes, 0, fn);
  }
  template <class Fn>
  void Wrapped(std::array<Interval, kMaxDim>& x, std::uint32_t axes, int k, Fn& fn) const {
    while (k < n_ && !(axes >> k & 1)) ++k;
    if (k == n_) {
      fn(x.data());
      return;
    }
    const Interval whole{state_[k].lo, state_[k].hi}, box = x[k];
    const double period = whole.hi - whole.lo;
    std::array<Interval, 3> pieces;
    int count = 0;
    if (box.hi - box.lo >= period) {
      pieces[count++] = whole;
    } else {  // shift lo into [L, L + P), outwards; the parts beyond either end wrap around
      const Interval s = box - Point(period) * Point(std::floor((box.lo - whole.lo) / period));
      pieces[count++] = {std::max(s.lo, whole.lo), std::min(s.hi, whole.hi)};
      if (s.hi > whole.hi) pieces[count++] = {whole.lo, (s - Point(period)).hi};
      if (s.lo < whole.lo) pieces[count++] = {(s + Point(period)).lo, whole.hi};
    }
    for (int p = 0; p < count; ++p) {
      x[k] = pieces[p];
      Wrapped(x, axes, k + 1, fn);
    }
    x[k] = box;
  }

  double Value(const Scalar& s) const { return file_model::Value(s, constants_); }

  // The workspace a caller passes is one this model made (NewWorkspace).
  static ExpressionWorkspace& Of(ModelWorkspace* ws) {
    FRDP_ASSERT(ws != nullptr);
    return *static_cast<ExpressionWorkspace*>(ws);
  }

  std::shared_ptr<const ModelFile> file_;
  Constants constants_;
  int n_ = 0, m_ = 0;
  std::vector<StateAxis> state_;
  std::vector<std::string> input_names_;
  std::vector<Native> constraints_, goal_;
  Programs programs_;
  std::vector<IntervalProgram> rhs_iv_, h_iv_, g_iv_;  // per state; per h and goal slot
  std::string interval_refusal_;                       // why there are no interval bounds
};

void FileModel::CheckAtNodes(const Grid& grid) const {
  const ModelFileDef& d = file_->def();
  const std::int64_t N = grid.size();
  const int A = num_actions();
  std::vector<bool> drift_free(n_, false);
  for (int k : d.drift_free) drift_free[k] = true;
  std::int64_t bad = N;  // first node with a non-finite value
#pragma omp parallel reduction(min : bad)
  {
    const std::unique_ptr<ModelWorkspace> ws = NewWorkspace();
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < N; ++i) {
      std::array<double, kMaxDim> x, f;
      std::array<double, kMaxConstraints> h;
      std::array<int, kMaxDim> multi;
      grid.Point(i, x.data());
      grid.Multi(i, multi.data());
      bool ok = true;
      Constraints(x.data(), h.data(), ws.get());
      for (int c = 0; c < num_constraints(); ++c) ok &= std::isfinite(h[c]);
      if (programs_.num_goal) {
        const double* r = Of(ws.get()).Goal(x.data());
        for (int j = 0; j < programs_.num_goal; ++j) ok &= std::isfinite(r[j]);
      }
      bool sub = true;  // f is integrated on the nodes whose drift-free coordinates are first
      for (int k = 0; k < n_; ++k) sub &= !drift_free[k] || multi[k] == 0;
      for (int a = 0; a < A && ok; ++a) {
        if (sub) {
          Rhs(x.data(), actions_[a].data(), f.data(), ws.get());
          for (int k = 0; k < n_; ++k) ok &= std::isfinite(f[k]);
        }
        ok &= std::isfinite(Reward(x.data(), actions_[a].data(), ws.get()));
      }
      if (!ok) bad = std::min(bad, i);
    }
  }
  if (bad == N) return;

  // Name the expression, the node and the action.
  std::array<double, kMaxDim> x;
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
  const bool goal = InGoal(x.data(), NewWorkspace().get());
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
            return std::make_unique<FileModel>(self, p, nullptr);
          }};
}

bool ModelFile::between_samples() const {
  return def_->between_samples.value_or(HasObstacles(def_->constraints));
}
int ModelFile::between_substeps() const { return def_->between_substeps; }
bool ModelFile::inflates_by_cell() const {
  for (const Condition& c : def_->constraints)
    if (c.inflate_cell) return true;
  return false;
}
std::unique_ptr<Model> ModelFile::MakeOnGrid(const ParamSet& params, const Grid& grid) const {
  return std::make_unique<FileModel>(shared_from_this(), params, &grid);
}

const ModelFile* FileOf(const Model& model) {
  const auto* f = dynamic_cast<const FileModel*>(&model);
  return f ? &f->file() : nullptr;
}

void CheckFileModelAtNodes(const Model& model, const Grid& grid) {
  if (const auto* f = dynamic_cast<const FileModel*>(&model)) f->CheckAtNodes(grid);
}

}  // namespace frdp::models
