// The interval bounds of model files (models/file_model/interval_program.h): the parser
// against muParser's own evaluation, enclosures of values and gradients at sampled points
// of random boxes (muParser values and central differences as the reference), exactness
// on affine expressions, refusals, and the bounds of whole model files
// (FileModel::interval_bounds: f, the Metzler bound, h and g).
#include <gtest/gtest.h>
#include <muParser.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "file_model_util.h"
#include "model/model.h"
#include "models/file_model/interval_program.h"

namespace frdp {
namespace {

using models::Expr;
using models::file_model::Constants;
using models::file_model::Interval;
using models::file_model::IntervalProgram;

const std::vector<std::string> kStates{"x", "y", "z"};
const std::vector<std::string> kInputs{"u"};
const Constants kConstants{{"k", 2.5}, {"c", -0.75}};

IntervalProgram Compile(const std::string& text) {
  return IntervalProgram(Expr{text, "test:1", "[test]"}, kStates, kInputs, kConstants);
}

// muParser's value of `text` at (x, u), with the same symbols.
class MuReference {
 public:
  explicit MuReference(const std::string& text) {
    for (size_t k = 0; k < kStates.size(); ++k) p_.DefineVar(kStates[k], &v_[k]);
    p_.DefineVar("u", &v_[3]);
    for (const auto& [name, value] : kConstants) p_.DefineConst(name, value);
    p_.DefineConst("pi", M_PI);
    p_.SetExpr(text);
  }
  double operator()(const double* x, double u) {
    for (int k = 0; k < 3; ++k) v_[k] = x[k];
    v_[3] = u;
    return p_.Eval();
  }

 private:
  mu::Parser p_;
  std::array<double, 4> v_{};
};

// Expressions over the whole language: precedence and associativity, every function,
// comparisons and logic, and the non-smooth and discontinuous ones.
const std::vector<std::string> kExpressions{
    "2*x - 3*y + 0.5*z + 1",
    "-x^2 + 2^-y*3 - z^2^0.5",
    "k*x*y/(1 + z^2) - c*u",
    "x - -y * -u",
    "sin(x)*cos(y) + tan(z/4)",
    "asin(x/4) + acos(y/4) + atan(z)",
    "sinh(x/2) - cosh(y/2) + tanh(z)",
    "asinh(x) + acosh(2 + y^2) + atanh(z/5)",
    "exp(x/3) + log(2 + y^2) + ln(3 + z) + log2(4 + x^2) + log10(5 + y^2)",
    "sqrt(1 + x^2 + y^2) * (z + u)",
    "atan2(y, x + 5) + atan2(x, 2 + z^2)",
    "abs(x - y) + min(x, y, z) - max(x, 2*y) + sum(x, y, z) / avg(x, u, 1)",
    "x < y ? x*z : y - z",
    "(x <= 0.3) + (y > z) * 2 - (x >= y) + (z == 1) - (x != y) + (x < 1 && y > -1 || z > 0.5)",
    "sign(x) * rint(y*2) + (x > 0 ? sqrt(x) : -x)",
    "x^3 - y^-2 + (1 + z^2)^-0.5 + (2 + x)^(1 + z/4)",
    "pi*x + _pi - _e",
};

TEST(IntervalProgram, EvaluatesAsMuParserDoes) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-3, 3);
  for (const std::string& e : kExpressions) {
    const IntervalProgram p = Compile(e);
    MuReference mu(e);
    for (int s = 0; s < 200; ++s) {
      const double x[3] = {U(rng), U(rng), U(rng)}, u = U(rng);
      const double want = mu(x, u), got = p.Value(x, &u);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(got)) << e;
        continue;
      }
      EXPECT_NEAR(got, want, 1e-12 * (1 + std::abs(want))) << e << " at " << x[0] << ", " << x[1]
                                                           << ", " << x[2] << ", u = " << u;
    }
  }
}

// A random box: centre in [−3, 3], half-widths from 1e-6 to 1 (log-uniform); points in it.
struct Box {
  std::array<Interval, 3> x;
};
Box RandomBox(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> C(-3, 3), W(-6, 0);
  Box b;
  for (auto& iv : b.x) {
    const double c = C(rng), r = std::pow(10.0, W(rng));
    iv = {c - r, c + r};
  }
  return b;
}

TEST(IntervalProgram, EnclosesValuesAndDerivativesOnRandomBoxes) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> U(0, 1), In(-3, 3);
  std::int64_t checked = 0;
  for (const std::string& e : kExpressions) {
    const IntervalProgram p = Compile(e);
    MuReference mu(e);
    for (int b = 0; b < 300; ++b) {
      const Box box = RandomBox(rng);
      const double u = In(rng);
      std::array<Interval, 3> grad;
      const Interval v = p.Enclose(box.x.data(), &u, grad.data());
      EXPECT_LE(v.lo, v.hi) << e;
      for (int s = 0; s < 20; ++s) {
        double x[3];
        for (int k = 0; k < 3; ++k) x[k] = box.x[k].lo + (box.x[k].hi - box.x[k].lo) * U(rng);
        if (s < 8)  // the corners
          for (int k = 0; k < 3; ++k) x[k] = (s >> k & 1) ? box.x[k].hi : box.x[k].lo;
        const double f = mu(x, u);
        if (!std::isfinite(f)) continue;
        const double tol = 1e-12 * (1 + std::abs(f));
        ASSERT_TRUE(v.lo - tol <= f && f <= v.hi + tol)
            << e << " = " << f << " outside [" << v.lo << ", " << v.hi << "]";
        ++checked;
        // Central differences inside the box hold averages of the derivative along a segment
        // of the box, so they lie in the gradient's enclosure up to their error.
        for (int j = 0; j < 3; ++j) {
          const double h = 1e-5 * (box.x[j].hi - box.x[j].lo);
          if (x[j] - h < box.x[j].lo || x[j] + h > box.x[j].hi) continue;
          double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
          xp[j] += h;
          xm[j] -= h;
          const double fp = mu(xp, u), fm = mu(xm, u);
          if (!std::isfinite(fp) || !std::isfinite(fm)) continue;
          const double d = (fp - fm) / (2 * h);
          const double dtol = 1e-4 * (1 + std::abs(d)) + 1e-13 * (1 + std::abs(f)) / h;
          EXPECT_TRUE(grad[j].lo - dtol <= d && d <= grad[j].hi + dtol)
              << e << ": d/d" << kStates[j] << " = " << d << " outside [" << grad[j].lo << ", "
              << grad[j].hi << "] on the box around (" << x[0] << ", " << x[1] << ", " << x[2]
              << ")";
        }
      }
    }
  }
  EXPECT_GT(checked, 50000);
}

// On a point box the enclosure is a few ulps wide and the gradient is the derivative: a
// wrong rule is caught here even where a wide enclosure would still hold it.
TEST(IntervalProgram, IsTightOnPointBoxes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> In(-3, 3);
  for (const std::string& e : kExpressions) {
    const IntervalProgram p = Compile(e);
    MuReference mu(e);
    for (int s = 0; s < 100; ++s) {
      double x[3] = {In(rng), In(rng), In(rng)};
      const double u = In(rng);
      const std::array<Interval, 3> box{Interval{x[0], x[0]}, Interval{x[1], x[1]},
                                        Interval{x[2], x[2]}};
      std::array<Interval, 3> grad;
      const Interval v = p.Enclose(box.data(), &u, grad.data());
      const double f = mu(x, u);
      if (!std::isfinite(f)) continue;
      EXPECT_LE(v.hi - v.lo, 1e-13 * (1 + std::abs(f))) << e;
      for (int j = 0; j < 3; ++j) {
        if (!std::isfinite(grad[j].lo) || !std::isfinite(grad[j].hi)) continue;  // a jump here
        const double h = 1e-6;
        double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
        xp[j] += h;
        xm[j] -= h;
        const double d = (mu(xp, u) - mu(xm, u)) / (2 * h);
        if (!std::isfinite(d)) continue;
        // A kink or jump within h of the point (abs, min, a comparison) spoils the difference.
        if (std::abs(d - 0.5 * (grad[j].lo + grad[j].hi)) > 1e-4 * (1 + std::abs(d))) {
          const std::array<Interval, 3> wide{Interval{xm[0], xp[0]}, Interval{xm[1], xp[1]},
                                             Interval{xm[2], xp[2]}};
          std::array<Interval, 3> gw;
          p.Enclose(wide.data(), &u, gw.data());
          EXPECT_GT(gw[j].hi - gw[j].lo, 1e-6) << e << ": d/d" << kStates[j] << " = " << d
                                               << ", the rule gives " << grad[j].lo;
        }
      }
    }
  }
}

TEST(IntervalProgram, EnclosesAffineExpressionsExactly) {
  const IntervalProgram p = Compile("2*x - 3*y + 0.5*z + 1 - k*u");
  const std::array<Interval, 3> box{Interval{1, 2}, Interval{-1, 0.5}, Interval{0, 4}};
  const double u = 2;
  std::array<Interval, 3> grad;
  const Interval v = p.Enclose(box.data(), &u, grad.data());
  // 2x ∈ [2, 4], −3y ∈ [−1.5, 3], z/2 ∈ [0, 2], 1, −2.5·2 = −5: all exact in binary.
  EXPECT_EQ(v, (Interval{-3.5, 5}));
  EXPECT_EQ(grad[0], (Interval{2, 2}));
  EXPECT_EQ(grad[1], (Interval{-3, -3}));
  EXPECT_EQ(grad[2], (Interval{0.5, 0.5}));
  // Inexact constants: the exact range [0.2, 0.1 + 0.2] of the doubles 0.1 and 0.2, held
  // within an ulp.
  const IntervalProgram q = Compile("0.1*x + 0.2");
  const std::array<Interval, 3> unit{Interval{0, 1}, Interval{0, 0}, Interval{0, 0}};
  const Interval w = q.Enclose(unit.data(), nullptr, nullptr);
  EXPECT_LE(w.lo, 0.2);
  EXPECT_GE(w.lo, 0.2 - 1e-16);
  EXPECT_GE(w.hi, 0.30000000000000004 - 1e-16);
  EXPECT_LE(w.hi, 0.3 + 2e-16);
}

TEST(IntervalProgram, UndefinedOrUnboundedPartsAreEntire) {
  const std::array<Interval, 3> box{Interval{-1, 1}, Interval{1, 2}, Interval{0, 1}};
  for (const char* e : {"sqrt(x)", "log(x)", "y/x", "tan(y)", "asin(2*x)", "x^0.5"}) {
    const Interval v = Compile(e).Enclose(box.data(), nullptr, nullptr);
    EXPECT_TRUE(std::isinf(v.lo) && std::isinf(v.hi)) << e << ": [" << v.lo << ", " << v.hi << "]";
  }
  // A jump inside the box: Entire along what it depends on, the hull of the branches'
  // gradients elsewhere.
  std::array<Interval, 3> grad;
  Compile("x > 0 ? y : 2*y").Enclose(box.data(), nullptr, grad.data());
  EXPECT_TRUE(std::isinf(grad[0].hi));
  EXPECT_EQ(grad[1], (Interval{1, 2}));
  EXPECT_EQ(grad[2], (Interval{0, 0}));
}

TEST(IntervalProgram, RefusesWhatItCannotEnclose) {
  const auto refused = [](const std::string& text, const std::string& needle) {
    try {
      Compile(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const UserError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("\"" + text + "\""), std::string::npos) << m;  // names the expression
      EXPECT_NE(m.find(needle), std::string::npos) << m;
    }
  };
  refused("x = 3", "assignment");
  refused("foo(x) + 1", "'foo'");
  refused("sin(x, y)", "'sin'");
}

// ------------------------------------------------------------ whole model files

// A model with every kind of condition: an h expression, a circle obstacle, an ellipse
// constraint, a goal of a where expression and a box across the seam of a periodic axis.
const std::string kShapes = R"toml(name = "shapes"
dt = 0.1
gamma = 0.9
[[state]]
name = "x"
lo = -2.0
hi = 2.0
[[state]]
name = "y"
lo = -2.0
hi = 2.0
[[state]]
name = "th"
lo = "-pi"
hi = "pi"
periodic = true
[[action]]
name = "w"
values = [-1, 1]
[dynamics]
x = "cos(th) + 0.1*y^2"
y = "sin(th)*abs(x)"
th = "w - 0.5*sin(th - x)"
[[constraint]]
h = "x^2 - y - 3"
[[constraint]]
outside_circle = { center = { x = 0.5, y = -0.5 }, radius = 0.4 }
[[constraint]]
inside_ellipse = { center = { x = 0, y = 0 }, radii = { x = 1.9, y = 1.8 } }
[[goal]]
where = "x + y > 1"
[[goal]]
inside_box = { th = [-3.1, 3.1] }
)toml";

struct FileCase {
  std::unique_ptr<Model> model;
  const ContinuousModel& cont() const { return static_cast<const ContinuousModel&>(*model); }
};
FileCase FromText(const std::string& text) {
  const auto file = models::ParseModelFile(text, "shapes.toml");
  return {file->entry().make(file->entry().defaults())};
}
FileCase FromExample(const std::string& name) { return {MakeFromFile(Example(name))}; }

// Random sub-boxes of the state box (a periodic axis may reach past its ends, as cells do).
std::vector<double> RandomSubBox(const ContinuousModel& m, std::mt19937_64& rng, double* lo,
                                 double* hi) {
  std::uniform_real_distribution<double> U(0, 1);
  const auto axes = m.state();
  std::vector<double> width(axes.size());
  for (size_t k = 0; k < axes.size(); ++k) {
    const double span = axes[k].hi - axes[k].lo, w = span * std::pow(10.0, -3 * U(rng));
    const double ext = axes[k].periodic ? 0.2 * span : 0;
    lo[k] = axes[k].lo - ext + (span + 2 * ext - w) * U(rng);
    hi[k] = lo[k] + w;
    width[k] = w;
  }
  return width;
}

// f(x, u) ∈ RhsEnclosure, and the Metzler bound dominates central differences of f.
void ExpectRhsBoundsHold(const FileCase& c) {
  const ContinuousModel& m = c.cont();
  const IntervalBounds& b = *m.interval_bounds();
  const int n = m.state_dim();
  auto ws = m.NewWorkspace();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> lo(n), hi(n), flo(n), fhi(n), L(n * n), x(n), f(n), fp(n), fm(n);
  for (int t = 0; t < 400; ++t) {
    const auto width = RandomSubBox(m, rng, lo.data(), hi.data());
    const double* u = m.actions()[t % m.num_actions()].data();
    b.RhsEnclosure(lo.data(), hi.data(), u, flo.data(), fhi.data());
    b.JacobianBound(lo.data(), hi.data(), u, L.data());
    for (int s = 0; s < 20; ++s) {
      for (int k = 0; k < n; ++k) x[k] = lo[k] + (hi[k] - lo[k]) * U(rng);
      m.Rhs(x.data(), u, f.data(), ws.get());
      for (int i = 0; i < n; ++i)
        ASSERT_TRUE(flo[i] <= f[i] && f[i] <= fhi[i]) << m.name() << ": f_" << i << " = " << f[i];
      for (int j = 0; j < n; ++j) {
        const double h = 1e-5 * width[j];
        if (x[j] - h < lo[j] || x[j] + h > hi[j]) continue;
        std::vector<double> xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        m.Rhs(xp.data(), u, fp.data(), ws.get());
        m.Rhs(xm.data(), u, fm.data(), ws.get());
        for (int i = 0; i < n; ++i) {
          const double d = (fp[i] - fm[i]) / (2 * h), tol = 1e-4 * (1 + std::abs(d)) + 1e-13 / h;
          if (i == j)
            EXPECT_GE(L[i * n + j] + tol, d) << m.name() << " L_" << i << j;
          else
            EXPECT_GE(L[i * n + j] + tol, std::abs(d)) << m.name() << " L_" << i << j;
        }
      }
    }
  }
}

TEST(FileModelBounds, RhsAndMetzlerBoundHoldOnTheExamplesAndAShapesModel) {
  ExpectRhsBoundsHold(FromExample("unicycle.toml"));
  ExpectRhsBoundsHold(FromExample("bicycle_maze.toml"));
  ExpectRhsBoundsHold(FromExample("acc.toml"));
  ExpectRhsBoundsHold(FromText(kShapes));
}

// h(x) ∈ ConstraintEnclosure; in the goal ⇒ meets; inside ⇒ every sample in the goal.
void ExpectConditionBoundsHold(const FileCase& c) {
  const ContinuousModel& m = c.cont();
  const IntervalBounds& b = *m.interval_bounds();
  const int n = m.state_dim(), nh = m.num_constraints();
  const auto axes = m.state();
  auto ws = m.NewWorkspace();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> lo(n), hi(n), hlo(nh), hhi(nh), x(n), h(nh);
  std::int64_t in_goal = 0, inside_boxes = 0, missed_boxes = 0;
  for (int t = 0; t < 3000; ++t) {
    RandomSubBox(m, rng, lo.data(), hi.data());
    if (t % 2) {  // every other box small around a goal state (a small goal is rarely hit)
      for (int tries = 0; tries < 100000; ++tries) {
        for (int k = 0; k < n; ++k) x[k] = axes[k].lo + (axes[k].hi - axes[k].lo) * U(rng);
        if (m.InGoal(x.data(), ws.get())) break;
      }
      for (int k = 0; k < n; ++k) {
        const double r = 1e-3 * (axes[k].hi - axes[k].lo) * U(rng);
        lo[k] = x[k] - r;
        hi[k] = x[k] + r;
      }
    }
    b.ConstraintEnclosure(lo.data(), hi.data(), hlo.data(), hhi.data());
    bool inside = false, meets = false;
    b.GoalEnclosure(lo.data(), hi.data(), &inside, &meets);
    inside_boxes += inside;
    missed_boxes += !meets;
    for (int s = 0; s < 30; ++s) {
      for (int k = 0; k < n; ++k) x[k] = lo[k] + (hi[k] - lo[k]) * U(rng);
      for (int k = 0; k < n; ++k)  // the model evaluates conditions at wrapped states
        if (axes[k].periodic) {
          const double P = axes[k].hi - axes[k].lo;
          x[k] -= P * std::floor((x[k] - axes[k].lo) / P);
        }
      m.Constraints(x.data(), h.data(), ws.get());
      for (int i = 0; i < nh; ++i)
        ASSERT_TRUE(hlo[i] <= h[i] && h[i] <= hhi[i]) << m.name() << ": h_" << i << " = " << h[i]
                                                      << " outside [" << hlo[i] << ", " << hhi[i]
                                                      << "]";
      const bool g = m.InGoal(x.data(), ws.get());
      in_goal += g;
      if (g) {
        ASSERT_TRUE(meets) << m.name() << ": a goal state in a box that misses the goal";
      }
      if (inside) {
        ASSERT_TRUE(g) << m.name() << ": a state outside the goal in an inside box";
      }
    }
  }
  EXPECT_GT(in_goal, 0) << m.name();  // the checks were exercised both ways
  EXPECT_GT(inside_boxes, 0) << m.name();
  EXPECT_GT(missed_boxes, 0) << m.name();
}

TEST(FileModelBounds, ConstraintAndGoalEnclosuresHoldIncludingAcrossAPeriodicSeam) {
  ExpectConditionBoundsHold(FromText(kShapes));
  ExpectConditionBoundsHold(FromExample("unicycle.toml"));
  ExpectConditionBoundsHold(FromExample("acc.toml"));
}

TEST(FileModelBounds, AGoalAcrossTheSeamIsMetFromTheOtherSide) {
  // The box th ∈ [3.11, π + 0.1] reaches past the seam: unwrapped it misses the goal's
  // th ∈ [−3.1, 3.1], wrapped it holds th ∈ [−π, −π + 0.1], which meets it.
  const FileCase c = FromText(kShapes);
  const IntervalBounds& b = *c.cont().interval_bounds();
  const double lo[3] = {1, 1, 3.11}, hi[3] = {1.1, 1.1, M_PI + 0.1};
  bool inside = true, meets = false;
  b.GoalEnclosure(lo, hi, &inside, &meets);
  EXPECT_TRUE(meets);
  EXPECT_FALSE(inside);
  const double lo2[3] = {1, 1, 3.11}, hi2[3] = {1.1, 1.1, 3.13};  // wholly outside
  b.GoalEnclosure(lo2, hi2, &inside, &meets);
  EXPECT_FALSE(meets);
}

TEST(FileModelBounds, AModelFileWithAnAssignmentIsRefusedInTheSoundModeOnly) {
  const std::string text = Edit("q = \"k*u\"", "q = \"(p = k*u)\"");
  const auto file = models::ParseModelFile(text, "toy.toml");
  const auto model = file->entry().make(file->entry().defaults());  // the grid mode takes it
  try {
    static_cast<const ContinuousModel&>(*model).interval_bounds();
    ADD_FAILURE() << "interval bounds of an assignment";
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("(p = k*u)"), std::string::npos) << m;
    EXPECT_NE(m.find("assignment"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace frdp
