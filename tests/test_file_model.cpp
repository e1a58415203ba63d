// Models as data: a TOML model file is one more ContinuousModel. The ACC written
// as a file gives the built-in ACC's F*, the format's features do what the README says, and
// every bad input is refused with the file, the line and the offending text.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <random>
#include <thread>

#include "common/error.h"
#include "dynamics/successors.h"
#include "file_model_util.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "solve/solver.h"

namespace frdp {
namespace {

TEST(FileModel, AccWrittenAsAFileGivesTheBuiltInFStarOnAccCoarse) {
  const auto builtin = MakeModel("acc", FindModel("acc").defaults());
  const auto file = MakeFromFile(Example("acc.toml"));
  const Grid grid = LoadGrid("acc-coarse", *builtin);
  Progress quiet(false);
  const auto& a = dynamic_cast<const ContinuousModel&>(*builtin);
  const auto& b = dynamic_cast<const ContinuousModel&>(*file);
  EXPECT_EQ(a.actions(), b.actions());
  EXPECT_EQ(a.drift_free_axes(), b.drift_free_axes());
  const SuccessorTable ta = BuildSuccessors(a, grid, {}, quiet);
  const SuccessorTable tb = BuildSuccessors(b, grid, {}, quiet);
  const FrSolution sa = SolveRiskyBellman(ta, a.gamma(), {}, quiet);
  const FrSolution sb = SolveRiskyBellman(tb, b.gamma(), {}, quiet);
  ASSERT_EQ(sa.summary.termination, Termination::kConverged);
  ASSERT_EQ(sb.summary.termination, Termination::kConverged);
  // Both are within their bound of their fixed point; the fixed points are the same F*.
  double diff = 0;
  for (std::int64_t i = 0; i < grid.size(); ++i) diff = std::max(diff, std::abs(sa.F[i] - sb.F[i]));
  EXPECT_LE(diff, sa.summary.bound + sb.summary.bound);
  for (std::int64_t i = 0; i < ta.num_nodes(); ++i)
    for (int u = 0; u < ta.num_actions(); ++u)
      ASSERT_DOUBLE_EQ(ta.reward(i, u), tb.reward(i, u)) << "pair " << i * ta.num_actions() + u;
}

TEST(FileModel, AccFileFunctionsMatchTheBuiltInPointwise) {
  const auto builtin = MakeModel("acc", FindModel("acc").defaults());
  const auto file = MakeFromFile(Example("acc.toml"));
  const auto& a = dynamic_cast<const ContinuousModel&>(*builtin);
  const auto& b = dynamic_cast<const ContinuousModel&>(*file);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ds(-12, 12), dv(-6, 6), u(-1, 1);
  const auto wa = a.NewWorkspace(), wb = b.NewWorkspace();
  EXPECT_EQ(wa, nullptr);  // the built-in needs no scratch
  ASSERT_NE(wb, nullptr);
  for (int t = 0; t < 2000; ++t) {
    const double x[2] = {t % 7 == 0 ? 0.1 : ds(rng), t % 11 == 0 ? -0.1 : dv(rng)},
                 uu[1] = {u(rng)};
    double fa[2], fb[2], ha[1], hb[1];
    a.Rhs(x, uu, fa, wa.get());
    b.Rhs(x, uu, fb, wb.get());
    a.Constraints(x, ha, wa.get());
    b.Constraints(x, hb, wb.get());
    ASSERT_EQ(fa[0], fb[0]);
    ASSERT_EQ(fa[1], fb[1]);
    ASSERT_EQ(ha[0], hb[0]);
    ASSERT_EQ(a.InGoal(x, wa.get()), b.InGoal(x, wb.get())) << x[0] << ", " << x[1];
    ASSERT_DOUBLE_EQ(a.Reward(x, uu, wa.get()), b.Reward(x, uu, wb.get()));
  }
}

// Everything an evaluation writes lives in the caller's workspace, so interleaving calls at
// different points, in different orders, on two threads gives the values a fresh workspace
// gives each call alone.
TEST(FileModel, WorkspacesGiveTheSameValuesForInterleavedCallsOnTwoThreads) {
  std::string t = kToy;
  t += "[[constraint]]\nh = \"q*q - 0.8\"\n[[goal]]\nwhere = \"q >= -0.05\"\n";
  t.insert(t.find("[params]"), "reward = \"-p*p - u*u\"\nreward_in_goal = \"2 + q\"\n");
  const auto file = models::ParseModelFile(t, "toy.toml");
  const auto m = file->entry().make(file->entry().defaults());
  const auto& c = dynamic_cast<const ContinuousModel&>(*m);
  const int N = 3000, A = c.num_actions();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-1, 1);
  std::vector<std::array<double, 2>> x(N);
  for (auto& p : x) p = {coord(rng), coord(rng)};
  x[7] = {0.05, 0.0};  // in the goal
  // Per point: f for every action, h, the goal, r for every action.
  const int W = 2 * A + 2 + 1 + A;
  const auto values = [&](int i, ModelWorkspace* ws, double* out) {
    for (int a = 0; a < A; ++a) c.Rhs(x[i].data(), c.actions()[a].data(), out + 2 * a, ws);
    c.Constraints(x[i].data(), out + 2 * A, ws);
    out[2 * A + 2] = c.InGoal(x[i].data(), ws);
    for (int a = 0; a < A; ++a)
      out[2 * A + 3 + a] = c.Reward(x[i].data(), c.actions()[a].data(), ws);
  };
  std::vector<double> fresh(static_cast<size_t>(N) * W);
  for (int i = 0; i < N; ++i) values(i, c.NewWorkspace().get(), &fresh[i * W]);
  EXPECT_EQ(fresh[7 * W + 2 * A + 2], 1.0);
  // Thread k visits the points in its own order and asks about a neighbour in between.
  std::vector<double> got[2] = {std::vector<double>(fresh.size()),
                                std::vector<double>(fresh.size())};
  std::vector<double> rewards[2] = {std::vector<double>(N * A), std::vector<double>(N * A)};
  const auto run = [&](int k) {
    const auto ws = c.NewWorkspace();
    double h[2], f[2];
    for (int j = 0; j < N; ++j) {
      const int i = k == 0 ? j : N - 1 - j, other = (i * 7 + 3) % N;
      values(i, ws.get(), &got[k][i * W]);
      c.Constraints(x[other].data(), h, ws.get());
      c.Rhs(x[other].data(), c.actions()[0].data(), f, ws.get());
      c.Rewards(x[i].data(), &rewards[k][i * A], ws.get());
      (void)c.InGoal(x[other].data(), ws.get());
    }
  };
  std::thread t0(run, 0), t1(run, 1);
  t0.join();
  t1.join();
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(got[k], fresh) << "thread " << k;
    for (int i = 0; i < N; ++i)
      for (int a = 0; a < A; ++a)
        ASSERT_EQ(rewards[k][i * A + a], fresh[i * W + 2 * A + 3 + a]) << "Rewards, point " << i;
  }
}

// ACC's exact verification is a property of the built-in's type, not of the name "acc".
TEST(FileModel, AModelFileNamedAccDeclaresNoExactReference) {
  const auto builtin = MakeModel("acc", FindModel("acc").defaults());
  const auto file = MakeFromFile(Example("acc.toml"));
  ASSERT_EQ(file->name(), "acc");
  EXPECT_EQ(dynamic_cast<const ContinuousModel&>(*builtin).exact_reference(),
            ExactReference::kAccBraking);
  EXPECT_EQ(dynamic_cast<const ContinuousModel&>(*file).exact_reference(), ExactReference::kNone);
}

TEST(FileModel, ParametersAreOverridableLikeABuiltInModel) {
  const auto file = models::ReadModelFile(Example("acc.toml"));
  ParamSet p = file->entry().defaults();
  p.SetAssignment("u_max=2");
  p.SetAssignment("num_actions=5");
  const auto m = file->entry().make(p);
  ASSERT_EQ(m->num_actions(), 5);
  EXPECT_EQ(m->actions().front()[0], -2.0);
  EXPECT_EQ(m->actions()[2][0], 0.0);
  EXPECT_EQ(m->actions().back()[0], 2.0);
  EXPECT_THROW(p.SetAssignment("num_actions=2.5"), UserError);
  p.SetAssignment("gamma=1.5");
  try {
    file->entry().make(p);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("gamma must be in (0, 1)"), std::string::npos) << e.what();
  }
}

TEST(FileModel, UnicycleHasAPeriodicHeadingAndDriftFreePosition) {
  const auto file = models::ReadModelFile(Example("unicycle.toml"));
  const auto m = file->entry().make(file->entry().defaults());
  const auto& c = dynamic_cast<const ContinuousModel&>(*m);
  const auto s = c.state();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[2].periodic);
  EXPECT_DOUBLE_EQ(s[2].hi - s[2].lo, 2 * M_PI);
  EXPECT_EQ(c.drift_free_axes(), (std::vector<int>{0, 1}));
  EXPECT_EQ(c.num_actions(), 3);
  EXPECT_EQ(c.num_constraints(), 3);
  EXPECT_EQ(c.constraint_names()[0], "wall A");
  const double in_wall[3] = {2.3, 3, 0}, free[3] = {1, 1, 0}, goal[3] = {9, 9, 1};
  const auto ws = c.NewWorkspace();
  EXPECT_TRUE(c.Violates(in_wall, ws.get()));
  EXPECT_FALSE(c.Violates(free, ws.get()));
  EXPECT_TRUE(c.InGoal(goal, ws.get()));
  EXPECT_FALSE(c.InGoal(free, ws.get()));
  ASSERT_NE(file->grid(), nullptr);
  const Grid g = GridFromToml(*file->grid(), c, "unicycle-coarse", "unicycle.toml [grid]");
  EXPECT_EQ(g.size(), 51 * 51 * 32);
  EXPECT_TRUE(g.axis(2).periodic);
}

TEST(FileModel, InputsFormTheProductOfTheirGridsFirstInputSlowest) {
  std::string t = kToy;
  t.replace(t.find("values = [-1, 1]"), 16,
            "values = [-1, 1]\n[[action]]\nname = \"w\"\nlo = 0\nhi = \"k\"\nlevels = 3");
  t.replace(t.find("q = \"k*u\""), 9, "q = \"k*u + w\"");
  const auto file = models::ParseModelFile(t, "toy.toml");
  const auto m = file->entry().make(file->entry().defaults());
  EXPECT_EQ(m->action_names(), (std::vector<std::string>{"u", "w"}));
  const std::vector<std::vector<double>> expected = {{-1, 0}, {-1, 1}, {-1, 2},
                                                     {1, 0},  {1, 1},  {1, 2}};
  EXPECT_EQ(m->actions(), expected);
  const auto& c = dynamic_cast<const ContinuousModel&>(*m);
  const double x[2] = {0.5, 0.25}, u[2] = {1, 2};
  double f[2];
  c.Rhs(x, u, f, c.NewWorkspace().get());
  EXPECT_EQ(f[0], 0.25);
  EXPECT_EQ(f[1], 4.0);
  EXPECT_EQ(c.drift_free_axes(), (std::vector<int>{0}));
}

TEST(FileModel, ShapesFollowTheirDocumentedSemantics) {
  std::string t = kToy;
  t += "[[constraint]]\nname = \"rock\"\noutside_circle = { center = { p = 0.5, q = 0.5 }, radius "
       "= 0.25 }\n";
  t += "[[goal]]\nwhere = \"q >= 0\"\n";
  t.replace(t.find("unit = \"m/s\""), 12, "unit = \"m\"");
  const auto file = models::ParseModelFile(t, "toy.toml");
  const auto m = file->entry().make(file->entry().defaults());
  const auto& c = dynamic_cast<const ContinuousModel&>(*m);
  double h[2];
  const double centre[2] = {0.5, 0.5}, rim[2] = {0.75, 0.5}, away[2] = {-0.5, -0.5};
  const auto ws = c.NewWorkspace();
  c.Constraints(centre, h, ws.get());
  EXPECT_DOUBLE_EQ(h[1], 1.0);  // h = 1 - |x - c|^2 / r^2
  c.Constraints(rim, h, ws.get());
  EXPECT_DOUBLE_EQ(h[1], 0.0);  // the rim is safe: the obstacle is the open disc
  EXPECT_FALSE(c.Violates(rim, ws.get()));
  EXPECT_TRUE(c.Violates(centre, ws.get()));
  EXPECT_EQ(c.constraint_names()[0], "abs(p) - 0.9 <= 0");
  EXPECT_EQ(c.constraint_names()[1], "rock");
  // The goal is the intersection of its entries: the box on p and q >= 0.
  const double g1[2] = {0.1, 0.0}, g2[2] = {0.05, -0.01}, g3[2] = {0.11, 0.5};
  EXPECT_TRUE(c.InGoal(g1, ws.get()));
  EXPECT_FALSE(c.InGoal(g2, ws.get()));
  EXPECT_FALSE(c.InGoal(g3, ws.get()));
  EXPECT_FALSE(c.InGoal(away, ws.get()));
  EXPECT_EQ(c.Reward(g1, centre, ws.get()), 1.0);  // reward_in_goal defaults to 1, reward to 0
  EXPECT_EQ(c.Reward(away, centre, ws.get()), 0.0);
}

TEST(FileModel, EvaluationIsThreadSafe) {
  const auto m = MakeFromFile(Example("unicycle.toml"));
  const auto& c = dynamic_cast<const ContinuousModel&>(*m);
  const int N = 20000;
  std::vector<double> serial(N), parallel(N);
  auto f = [&](int i, ModelWorkspace* ws) {
    const double x[3] = {0.1 + 1e-4 * i, 0.2, -3 + 3e-4 * i}, u[1] = {1.0};
    double xdot[3];
    c.Rhs(x, u, xdot, ws);
    return xdot[0] + 10 * xdot[1] + 100 * xdot[2] + c.Reward(x, u, ws) + c.Violates(x, ws) +
           c.InGoal(x, ws);
  };
  const auto ws = c.NewWorkspace();
  for (int i = 0; i < N; ++i) serial[i] = f(i, ws.get());
#pragma omp parallel
  {
    const auto thread_ws = c.NewWorkspace();
#pragma omp for schedule(dynamic, 16)
    for (int i = 0; i < N; ++i) parallel[i] = f(i, thread_ws.get());
  }
  EXPECT_EQ(serial, parallel);
}

TEST(FileModel, DriftFreeDeclarationIsCheckedAgainstTheEquations) {
  const std::string t = Edit("name = \"toy\"", "name = \"toy\"\ndrift_free = [\"q\"]");
  ExpectRefused(t, {"toy.toml:2: drift_free declares 'q', but", "[dynamics] p = \"q\" uses it"});
  const auto ok =
      models::ParseModelFile(Edit("name = \"toy\"", "name = \"toy\"\ndrift_free = []"), "toy.toml");
  EXPECT_TRUE(ok->entry().make(ok->entry().defaults())->state_dim() == 2);
  EXPECT_TRUE(dynamic_cast<const ContinuousModel&>(*ok->entry().make(ok->entry().defaults()))
                  .drift_free_axes()
                  .empty());
}

TEST(FileModel, ATomlFileIsAModelFileIffItHasStateTables) {
  EXPECT_TRUE(models::IsModelFile(toml::parse(kToy)));
  EXPECT_FALSE(models::IsModelFile(toml::parse("model = \"acc\"\ngrid = \"acc-coarse\"\n")));
}

// ---------------------------------------------------------------- bad input

TEST(FileModelErrors, UnknownSymbolIsNamedWithFileLineAndTheKnownSymbols) {
  const std::string t = Edit("q = \"k*u\"", "q = \"k*uu\"");
  ExpectRefused(
      t, {Str("toy.toml:", LineOf(t, "q = "), ": [dynamics] q = \"k*uu\": unknown symbol 'uu'"),
          "inputs u", "parameters gamma, dt, k"});
}

TEST(FileModelErrors, AnInputInAConstraintIsNamedAsSuch) {
  const std::string t = Edit("h = \"abs(p) - 0.9\"", "h = \"abs(p) - u\"");
  ExpectRefused(t, {Str("toy.toml:", LineOf(t, "h = ")), "unknown symbol 'u'",
                    "'u' is an input, and constraints and the goal depend on the state only"});
}

TEST(FileModelErrors, WrongArityIsNamedWithTheFunction) {
  const std::string t = Edit("p = \"q\"", "p = \"sin(q, 2)\"");
  ExpectRefused(
      t, {Str("toy.toml:", LineOf(t, "p = "),
              ": [dynamics] p = \"sin(q, 2)\": wrong number of arguments for function 'sin'")});
  const std::string t2 = Edit("p = \"q\"", "p = \"atan2(q)\"");
  ExpectRefused(t2, {"wrong number of arguments for function 'atan2'"});
  // [lo, hi] boxes have two entries.
  const std::string t3 =
      Edit("inside_box = { p = [-0.1, 0.1] }", "inside_box = { p = [-0.1, 0, 0.1] }");
  ExpectRefused(t3,
                {Str("toy.toml:", LineOf(t3, "inside_box")), "p must be [lo, hi], got 3 values"});
}

TEST(FileModelErrors, SyntaxErrorsQuoteTheExpression) {
  const std::string t = Edit("q = \"k*u\"", "q = \"k*/u\"");
  ExpectRefused(
      t, {Str("toy.toml:", LineOf(t, "q = "), ": [dynamics] q = \"k*/u\": Unexpected operator")});
  ExpectRefused(Edit("q = \"k*u\"", "q = \"k, u\""), {"expected one value, got 2"});
}

TEST(FileModelErrors, StateWithoutAnEquationIsNamed) {
  const std::string t = Edit("q = \"k*u\"", "");
  ExpectRefused(t, {Str("toy.toml:", LineOf(t, "name = \"q\"") - 1,
                        ": state 'q' has no equation in [dynamics]")});
  const std::string t2 = Edit("q = \"k*u\"", "q = \"k*u\"\nr = \"0\"");
  ExpectRefused(t2, {Str("toy.toml:", LineOf(t2, "r = "),
                         ": [dynamics] names 'r', which is not a state (states: p, q)")});
}

TEST(FileModelErrors, NaNAtANodeIsNamedWithTheNodesCoordinates) {
  const std::string t = Edit("q = \"k*u\"", "q = \"k*u*sqrt(p + 0.5)\"");
  const auto file = models::ParseModelFile(t, "toy.toml");
  const auto m = file->entry().make(file->entry().defaults());
  const Grid g({{"p", "m", -1, 1, 5, false}, {"q", "m/s", -1, 1, 3, false}},
               Interpolation::kMultilinear, "g5");
  try {
    models::CheckFileModelAtNodes(*m, g);
    FAIL();
  } catch (const UserError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(Str("toy.toml:", LineOf(t, "q = "),
                           ": [dynamics] q = \"k*u*sqrt(p + 0.5)\" is NaN")),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("at the grid node (p = -1, q = -1) with action (u = -1)"), std::string::npos)
        << msg;
  }
  // A NaN constraint and a NaN reward are found too.
  for (const auto& [line, by] : std::vector<std::pair<std::string, std::string>>{
           {"h = ", "h = \"log(p)\""}, {"name = \"toy\"", "name = \"toy\"\nreward = \"0/0\""}}) {
    const auto f = models::ParseModelFile(Edit(line, by), "toy.toml");
    EXPECT_THROW(models::CheckFileModelAtNodes(*f->entry().make(f->entry().defaults()), g),
                 UserError)
        << by;
  }
  const auto fine = MakeFromFile(Example("acc.toml"));
  EXPECT_NO_THROW(models::CheckFileModelAtNodes(*fine, LoadGrid("acc-coarse", *fine)));
}

TEST(FileModelErrors, InconsistentUnitsAreRefused) {
  std::string t =
      kToy + "[[constraint]]\noutside_circle = { center = { p = 0, q = 0 }, radius = 0.1 }\n";
  ExpectRefused(t, {Str("toy.toml:", LineOf(t, "outside_circle")),
                    "inconsistent units: [[constraint]] outside_circle spans p [m] and q [m/s]; "
                    "use an ellipse"});
  t = kToy +
      "[[constraint]]\noutside_ellipse = { center = { p = 0, q = 0 }, radii = { p = 0.1, q = 0.2 } "
      "}\n";
  EXPECT_NO_THROW(models::ParseModelFile(t, "toy.toml"));
}

TEST(FileModelErrors, InconsistentBoxesAreRefused) {
  std::string t = Edit("hi = 1.0", "hi = -2.0");
  ExpectRefused(t, {Str("toy.toml:", LineOf(t, "[[state]]")),
                    "state 'p' has an empty box: lo = -1 is not below hi = -2"});
  t = Edit("inside_box = { p = [-0.1, 0.1] }", "inside_box = { p = [3, 4] }");
  ExpectRefused(
      t, {Str("toy.toml:", LineOf(t, "[[goal]]")),
          "inconsistent box: [[goal]] inside_box p = [3, 4] lies outside the state box [-1, 1]"});
  t = Edit("inside_box = { p = [-0.1, 0.1] }", "inside_box = { p = [0.1, -0.1] }");
  ExpectRefused(t, {"has lo above hi"});
  t = Edit("values = [-1, 1]", "lo = 1\nhi = -1\nlevels = 3");
  ExpectRefused(t, {"input 'u' has lo = 1 above hi = -1"});
  t = Edit("values = [-1, 1]", "lo = -1\nhi = 1\nlevels = \"k + 0.5\"");
  ExpectRefused(t, {Str("toy.toml:", LineOf(t, "levels")),
                    "levels must be an integer in [2, 100000], got 2.5"});
}

TEST(FileModelErrors, StructuralMistakesAreNamed) {
  ExpectRefused(Edit("name = \"toy\"", "name = \"toy\"\nmodel = \"acc\""),
                {"toy.toml:2: a model file has [[state]] tables and no model"});
  ExpectRefused(Edit("dt = 0.1", "dtt = 0.1"),
                {"toy.toml:2: the model file has unknown key 'dtt'"});
  ExpectRefused(Edit("k = { value = 2.0, unit = \"1/s^2\" }", "u = 2.0"),
                {"'u' is both a parameter and a input"});
  ExpectRefused(Edit("unit = \"m\"", "unit = \"m\"\nperiodc = true"),
                {"toy.toml:9: state 'p' has unknown key 'periodc'"});
  ExpectRefused(kToy + "[[goal]]\nwhere = \"p > 0\"\ninside_box = { q = [0, 1] }\n",
                {"needs exactly one of where"});
  ExpectRefused(Edit("gamma = 0.9", ""), {"a model file needs gamma = <number>"});
  ExpectRefused("name = \"toy\"\n[[state]\n", {"toy.toml:2:", "malformed TOML"});
  // A key after [[goal]] belongs to the goal table: TOML's rule, named by line.
  ExpectRefused(kToy + "reward = \"-p^2\"\n", {"[[goal]] has unknown key 'reward'"});
}

}  // namespace
}  // namespace frdp
