// The sound semantics (src/sound/): the growth bound against closed forms, the tube
// enclosure against exact ACC flows, ACC's bracket against the exact discrete braking set
// (verify/acc_exact.h), and the inner region's controller in closed-loop SUNDIALS
// simulation (ACC and the quadrotor).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <utility>
#include <vector>

#include "cli_util.h"
#include "common/progress.h"
#include "dynamics/integrator.h"
#include "file_model_util.h"
#include "io/npy.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "sound/bracket.h"
#include "sound/cell_image.h"
#include "sound/predecessors.h"
#include "sound_case.h"
#include "verify/acc_exact.h"
#include "verify/witness.h"

namespace frdp {
namespace {

// The radius is rounded upwards by a relative 1e-12: it lies in [exact, exact (1 + 2e-12)].
void ExpectUpwardsOf(double r, double exact) {
  EXPECT_GE(r, exact);
  EXPECT_LE(r, exact * (1 + 2e-12));
}

TEST(GrowthRadius, MatchesTheClosedFormOfANilpotentAndADiagonalBound) {
  const double L1[4] = {0, 1, 0, 0}, r0[2] = {0.05, 0.02};
  double r[2];
  sound::GrowthRadius(2, L1, 0.3, r0, r);  // e^{Lt} = [[1, t], [0, 1]]
  ExpectUpwardsOf(r[0], 0.05 + 0.3 * 0.02);
  ExpectUpwardsOf(r[1], 0.02);
  const double L2[4] = {-2, 0.5, 0, 1}, t = 0.7;
  sound::GrowthRadius(2, L2, t, r0, r);
  // r1 = r0_1 e^{t}; r0' = -2 r0 + 0.5 r1 ⇒ r0(t) = e^{-2t} r0_0 + 0.5 r0_1 (e^{t} − e^{-2t})/3.
  ExpectUpwardsOf(r[1], 0.02 * std::exp(t));
  ExpectUpwardsOf(r[0],
                  std::exp(-2 * t) * 0.05 + 0.5 * 0.02 * (std::exp(t) - std::exp(-2 * t)) / 3);
}

// An unbounded Jacobian entry (a model file's f that may jump in the tube) bounds nothing:
// the radius is infinite, so the image is the tube.
TEST(GrowthRadius, IsInfiniteWhenAnEntryOfTheBoundIs) {
  const double L[4] = {0, std::numeric_limits<double>::infinity(), 0, -1}, r0[2] = {0.1, 0.1};
  double r[2];
  sound::GrowthRadius(2, L, 0.1, r0, r);
  EXPECT_TRUE(std::isinf(r[0]) && std::isinf(r[1]));
}

TEST(TubeEnclosure, HoldsEveryExactAccTrajectoryOverTheStep) {
  ParamSet p = FindModel("acc").defaults();
  const auto model = MakeModel("acc", p);
  const auto& acc = static_cast<const ContinuousModel&>(*model);
  const double lo[2] = {1.0, -2.0}, hi[2] = {1.2, -1.7}, dt = 0.4;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (double u : {-1.0, 0.0, 0.6}) {
    double elo[2], ehi[2];
    ASSERT_TRUE(sound::TubeEnclosure(*acc.interval_bounds(), 2, lo, hi, &u, dt, elo, ehi));
    for (int k = 0; k < 2000; ++k) {
      const double s = lo[0] + (hi[0] - lo[0]) * U(rng), v = lo[1] + (hi[1] - lo[1]) * U(rng);
      const double t = dt * U(rng);
      const double st = s + v * t - u * t * t / 2, vt = v - u * t;  // the exact flow
      EXPECT_TRUE(elo[0] <= st && st <= ehi[0] && elo[1] <= vt && vt <= ehi[1]);
    }
  }
}

// The exact ACC flow's largest Δs over [t0, t1] from (s, v) under u (s(t) = s + v t − u t²/2).
double AccMaxDs(double s, double v, double u, double t0, double t1) {
  auto at = [&](double t) { return s + v * t - u * t * t / 2; };
  double best = std::max(at(t0), at(t1));
  if (u > 0 && v / u > t0 && v / u < t1) best = std::max(best, at(v / u));
  return best;
}

// The stepped tubes hold every exact ACC trajectory, step by step, and their Δs bound lies
// within the overhead derived in sound/cell_image.h: the chain's drift u τ t/2 (its endpoint
// keeps the sub-step's starting velocity) plus 0.6 u τ² for the last sub-step's Picard
// enclosure; TubeEnclosure's single Picard step lies 0.6 u dt² above (6 mm at dt = 0.1).
TEST(SteppedTubes, HoldEveryExactAccTrajectoryWithinTheirDerivedOverhead) {
  ParamSet p = FindModel("acc").defaults();
  const auto model = MakeModel("acc", p);
  const auto& b = *static_cast<const ContinuousModel&>(*model).interval_bounds();
  const double dt = 0.1;
  const int steps = 4, substeps = 32;
  const double tau = dt / substeps;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  for (const auto& [vlo, vhi] : {std::pair{0.3, 0.32}, {0.02, 0.04}, {-1.0, -0.9}}) {
    const double lo[2] = {1.0, vlo}, hi[2] = {1.02, vhi};
    for (double u : {1.0, 0.3, -0.6}) {
      std::vector<double> tubes(steps * 4);
      std::vector<const double*> anchor(steps, nullptr);
      ASSERT_TRUE(
          sound::SteppedTubes(b, 2, lo, hi, &u, dt, steps, substeps, anchor.data(), tubes.data()));
      for (int j = 0; j < steps; ++j) {
        const double* tl = &tubes[4 * j];
        const double* th = tl + 2;
        for (int k = 0; k < 500; ++k) {
          const double s = lo[0] + (hi[0] - lo[0]) * U(rng), v = vlo + (vhi - vlo) * U(rng);
          const double t = dt * (j + U(rng)), st = s + v * t - u * t * t / 2, vt = v - u * t;
          ASSERT_TRUE(tl[0] <= st && st <= th[0] && tl[1] <= vt && vt <= th[1])
              << "step " << j << ", u " << u << ": (" << st << ", " << vt << ") outside";
        }
        // Δs is largest at the corner (s_hi, v_hi): s(t) increases with both.
        const double exact = AccMaxDs(hi[0], vhi, u, j * dt, (j + 1) * dt);
        const double overhead =
            0.5 * std::abs(u) * tau * (j + 1) * dt + 0.6 * std::abs(u) * tau * tau;
        EXPECT_GE(th[0], exact - 1e-12);
        EXPECT_LE(th[0], exact + overhead + 1e-12) << "step " << j << ", u " << u;
      }
    }
  }
  // TubeEnclosure from a box still moving up at dt under full braking: 0.6 u dt² above.
  const double lo[2] = {1.0, 0.3}, hi[2] = {1.02, 0.32}, u = 1;
  double elo[2], ehi[2];
  ASSERT_TRUE(sound::TubeEnclosure(b, 2, lo, hi, &u, dt, elo, ehi));
  EXPECT_NEAR(ehi[0] - AccMaxDs(hi[0], hi[1], u, 0, dt), 0.6 * u * dt * dt, 1e-9);
}

// CellImages stores those tubes (anchored at the shorter holds' images): on acc-medium the
// full-braking tube of every hold lies within the stepped tubes' overhead (drift over at
// most two unanchored steps) of the exact maximum of Δs over the hold, where E alone lay
// 0.6 u (k dt)² above it.
TEST(SteppedTubes, AreTheTubesOfAccCellImages) {
  const SoundCase s = MakeSoundCase("acc", nullptr, "acc-medium");
  const auto& acc = s.cont();
  int brake = -1;
  for (int a = 0; a < acc.num_actions(); ++a)
    if (acc.actions()[a][0] == 1.0) brake = a;
  ASSERT_GE(brake, 0);
  const double dt = acc.dt(), tau = dt / sound::kTubeSubsteps, h = s.grid.axis(1).spacing();
  const sound::CellImages& im = *s.images;
  int checked = 0;
  for (int j = 0; j < s.grid.axis(1).n; j += 7) {
    const std::int64_t c = s.grid.axis(0).n / 2 * s.grid.stride(0) + j * s.grid.stride(1);
    const double sc = s.grid.axis(0).node(s.grid.axis(0).n / 2), vc = s.grid.axis(1).node(j);
    for (int q = 0; q < im.num_holds(); ++q) {
      const int move = brake * im.num_holds() + q, k = im.hold(move);
      double lo[2], hi[2];
      im.Tube(c, move, lo, hi);
      const double exact = AccMaxDs(sc + h / 2, vc + h / 2, 1.0, 0, k * dt);
      EXPECT_GE(hi[0], exact);
      EXPECT_LE(hi[0], exact + 0.5 * tau * 2 * dt + 0.6 * tau * tau + 1e-6)
          << "v " << vc << ", hold " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
}

// Points of a cell: its corners, its centre and seeded uniform samples.
std::vector<std::vector<double>> CellPoints(const Grid& g, std::int64_t c, int random,
                                            std::mt19937_64& rng) {
  const int n = g.dim();
  std::vector<double> lo(n), hi(n);
  sound::CellBox(g, c, lo.data(), hi.data());
  std::vector<std::vector<double>> pts;
  for (int corner = 0; corner < (1 << n); ++corner) {
    pts.emplace_back(n);
    for (int d = 0; d < n; ++d) pts.back()[d] = (corner >> d & 1) ? hi[d] : lo[d];
  }
  pts.emplace_back(n);
  for (int d = 0; d < n; ++d) pts.back()[d] = 0.5 * (lo[d] + hi[d]);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < random; ++k) {
    pts.emplace_back(n);
    for (int d = 0; d < n; ++d) pts.back()[d] = lo[d] + (hi[d] - lo[d]) * U(rng);
  }
  return pts;
}

// inner ⊆ exact discrete braking set ⊆ outer, and inner's N ≥ the exact minimum step count
// (`model`: the built-in acc, or models/examples/acc.toml with its automatic bounds).
void ExpectAccBracketAroundTheExactSet(const std::string& grid_name,
                                       const std::string& model = "acc") {
  const SoundCase s = SolveSoundCase(model, nullptr, grid_name);
  const verify::AccParams ap;  // the defaults are ACC's defaults
  std::mt19937_64 rng(7);
  std::int64_t checked_in = 0, checked_out = 0;
  for (std::int64_t c = 0; c < s.grid.size(); ++c) {
    const int N = s.bracket.inner_steps[c], M = s.bracket.outer_steps[c];
    if (N >= 0) {
      ASSERT_GE(M, 0) << "inner cell " << c << " outside the outer region";
      EXPECT_LE(M, N);
    }
    if (N < 0 && M >= 0) continue;  // undecided
    for (const auto& x : CellPoints(s.grid, c, 4, rng)) {
      const bool feasible = verify::AccFeasibleDiscrete(x[0], x[1], ap);
      if (N >= 0) {
        ++checked_in;
        ASSERT_TRUE(feasible) << grid_name << ": inner cell " << c << " holds the infeasible ("
                              << x[0] << ", " << x[1] << ")";
        // The inner region is safe between samples too (tube semantics), so inside the
        // continuous-time braking set, which the sampled one exceeds by u δ²/2.
        ASSERT_TRUE(verify::AccFeasibleContinuous(x[0], x[1], ap))
            << grid_name << ": inner cell " << c << " holds (" << x[0] << ", " << x[1]
            << "), infeasible in continuous time";
        const int kmin = verify::AccMinSteps(x[0], x[1], ap, N);
        ASSERT_GE(kmin, 0) << "the goal is not reachable within the inner bound N = " << N;
        ASSERT_LE(kmin, N);
      } else {
        ++checked_out;
        ASSERT_FALSE(feasible) << grid_name << ": cell " << c << " outside the outer region holds "
                               << "the feasible (" << x[0] << ", " << x[1] << ")";
      }
    }
  }
  EXPECT_GT(checked_in, 0);
  EXPECT_GT(checked_out, 0);
}

#ifdef FRDP_SOUND_LONG
TEST(SoundBracketLong, AccFineBracketsTheExactDiscreteBrakingSet) {
  ExpectAccBracketAroundTheExactSet("acc-fine");
}
TEST(SoundBracketLong, AccModelFileMediumBracketsTheExactDiscreteBrakingSet) {
  ExpectAccBracketAroundTheExactSet("acc-medium", Example("acc.toml"));
}
#else
TEST(SoundBracket, AccCoarseBracketsTheExactDiscreteBrakingSet) {
  ExpectAccBracketAroundTheExactSet("acc-coarse");
}
TEST(SoundBracket, AccMediumBracketsTheExactDiscreteBrakingSet) {
  ExpectAccBracketAroundTheExactSet("acc-medium");
}
TEST(SoundBracket, AccModelFileBracketsTheExactDiscreteBrakingSet) {
  ExpectAccBracketAroundTheExactSet("acc-coarse", Example("acc.toml"));
}
// acc.toml's automatic bounds are exact on its affine f and on its box and |ds| conditions,
// as the built-in's analytic ones are: the same bracket, cell for cell.
TEST(SoundBracket, AccModelFileGivesTheBuiltInBracket) {
  const SoundCase file = SolveSoundCase(Example("acc.toml"), nullptr, "acc-coarse");
  const SoundCase built_in = SolveSoundCase("acc", nullptr, "acc-coarse");
  EXPECT_EQ(file.bracket.inner_steps, built_in.bracket.inner_steps);
  EXPECT_EQ(file.bracket.outer_steps, built_in.bracket.outer_steps);
  EXPECT_EQ(file.bracket.inner_action, built_in.bracket.inner_action);
  EXPECT_GT(file.bracket.inner_cells, 0);
}
// The tables are filled in parallel by chunks of cells whose number follows the thread
// count; the lists, and so the fixed points' tie-breaks, must not depend on it.
TEST(SoundBracket, TheBracketAndItsControllerDoNotDependOnTheThreadCount) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const SoundCase one =
      SolveSoundCase("acc", nullptr, "acc-coarse", {"goal_ds=0.3", "goal_dv=0.3"});
  omp_set_num_threads(3);
  const SoundCase three =
      SolveSoundCase("acc", nullptr, "acc-coarse", {"goal_ds=0.3", "goal_dv=0.3"});
  omp_set_num_threads(threads);
  EXPECT_GT(one.bracket.inner_cells, 100);
  EXPECT_EQ(one.bracket.inner_steps, three.bracket.inner_steps);
  EXPECT_EQ(one.bracket.inner_action, three.bracket.inner_action);
  EXPECT_EQ(one.bracket.inner_hold, three.bracket.inner_hold);
  EXPECT_EQ(one.bracket.outer_steps, three.bracket.outer_steps);
}

TEST(SoundBracket, UndecidedVolumeShrinksFromCoarseToMedium) {
  const SoundCase coarse = SolveSoundCase("acc", nullptr, "acc-coarse");
  const SoundCase medium = SolveSoundCase("acc", nullptr, "acc-medium");
  auto undecided = [](const SoundCase& s) {
    return s.bracket.outer_volume - s.bracket.inner_volume;
  };
  // Linear in the spacing would be a factor 2 (h = 0.1 → 0.05).
  EXPECT_LE(undecided(medium), undecided(coarse) / 2);
  EXPECT_GT(medium.bracket.inner_volume, coarse.bracket.inner_volume);
}

// The cell of x with the least inner N among the cells containing it (−1 if none).
std::int64_t InnerCellOf(const SoundCase& s, const double* x) {
  const int n = s.grid.dim();
  std::int64_t best = -1;
  std::vector<double> lo(n, 0), hi(n, 0);
  for (int d = 0; d < n; ++d) lo[d] = hi[d] = x[d];
  std::vector<sound::CellRange> r(n);
  std::int64_t total = 1;
  for (int d = 0; d < n; ++d) {
    r[d] = sound::CellsMet(s.grid.axis(d), x[d], x[d]);
    if (r[d].count(s.grid.axis(d)) == 0) return -1;
    total *= r[d].count(s.grid.axis(d));
  }
  for (std::int64_t t = 0; t < total; ++t) {
    std::int64_t c = 0, rest = t;
    for (int d = n - 1; d >= 0; --d) {
      const int cnt = r[d].count(s.grid.axis(d)), an = s.grid.axis(d).n;
      c += ((r[d].j0 + rest % cnt) % an + an) % an * s.grid.stride(d);
      rest /= cnt;
    }
    const int N = s.bracket.inner_steps[c];
    if (N >= 0 && (best < 0 || N < s.bracket.inner_steps[best])) best = c;
  }
  return best;
}

// Closed loop under the inner controller from states sampled uniformly in inner cells: at a
// sample in the goal stop; else play the winning action of the (least-N) inner cell holding
// the state for its hold count, checking the constraints and the box at 20 points per step.
// Every run must reach the goal within the start cell's N steps without a violation.
void ExpectInnerControllerReachesTheGoal(const SoundCase& s, int samples) {
  const ContinuousModel& m = s.cont();
  const int n = s.grid.dim();
  std::vector<std::int64_t> inner;
  for (std::int64_t c = 0; c < s.grid.size(); ++c)
    if (s.bracket.inner_steps[c] > 0) inner.push_back(c);
  ASSERT_FALSE(inner.empty());
  FlowIntegrator flow(m, IntegratorOptions{});
  auto ws = m.NewWorkspace();
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, inner.size() - 1);
  std::vector<double> x(n), y(n);
  constexpr int kSub = 20;
  for (int k = 0; k < samples; ++k) {
    const std::int64_t start = inner[pick(rng)];
    x = CellPoints(s.grid, start, 1, rng).back();
    const int bound = s.bracket.inner_steps[start];
    int steps = 0;
    while (!m.InGoal(x.data(), ws.get())) {
      ASSERT_FALSE(m.Violates(x.data(), ws.get()));
      const std::int64_t c = InnerCellOf(s, x.data());
      ASSERT_GE(c, 0) << "left the inner region after " << steps << " steps";
      ASSERT_GE(s.bracket.inner_action[c], 0) << "in a goal cell but not in the goal";
      const double* u = m.actions()[s.bracket.inner_action[c]].data();
      for (int h = 0; h < s.bracket.inner_hold[c] * kSub; ++h) {
        flow.Step(x.data(), u, m.dt() / kSub, y.data());
        x = y;
        ASSERT_FALSE(m.Violates(x.data(), ws.get())) << "violation between samples";
        ASSERT_EQ(s.grid.OutsideFace(x.data()), -1) << "left the box";
      }
      s.grid.Wrap(x.data());
      steps += s.bracket.inner_hold[c];
      ASSERT_LE(steps, bound) << "more steps than the inner bound N";
    }
  }
}

TEST(SoundBracket, AccInnerControllerReachesTheGoalSafelyInSimulation) {
  ExpectInnerControllerReachesTheGoal(SolveSoundCase("acc", nullptr, "acc-medium"), 400);
}

TEST(SoundBracket, QuadHoverInnerControllerReachesTheGoalSafelyInSimulation) {
  // A small grid and a goal disc of radius 0.2 m, so that the inner region is not empty.
  const Grid g({{"x", "m", -0.8, 0.8, 17},
                {"z", "m", -0.5, 0.5, 11},
                {"xdot", "m/s", -1, 1, 5},
                {"zdot", "m/s", -1, 1, 5},
                {"theta", "rad", -0.25, 0.25, 5},
                {"thetadot", "rad/s", -1.5, 1.5, 5}});
  const SoundCase s =
      SolveSoundCase("quad-hover", &g, "", {"goal_r2=0.04", "dT_levels=-0.005,0,0.005"}, 2);
  EXPECT_GT(s.bracket.inner_cells, 0);
  ExpectInnerControllerReachesTheGoal(s, 200);
}

TEST(SoundBracket, UnicycleModelFileInnerControllerReachesTheGoalSafelyInSimulation) {
  // models/examples/unicycle.toml (three walls, bounds from its expressions) on a grid of
  // 0.25 m and 2π/24.
  const Grid g(
      {{"x", "m", 0, 10, 41}, {"y", "m", 0, 10, 41}, {"theta", "rad", -M_PI, M_PI, 24, true}});
  const SoundCase s = SolveSoundCase(Example("unicycle.toml"), &g, "");
  EXPECT_GT(s.bracket.inner_cells, 0);
  ExpectInnerControllerReachesTheGoal(s, 200);
}

// States sampled outside the outer region never reach the goal under any action sequence
// the witness search (verify/witness.h) tries, guided towards the outer region's least M; the
// same search from inner states finds witnesses (not for all: ACC's goal is small), so it
// is able to.
void ExpectNoWitnessOutsideTheOuterRegion(const SoundCase& s, int starts, int budget) {
  std::vector<double> guide(s.grid.size());
  for (std::int64_t c = 0; c < s.grid.size(); ++c)
    guide[c] =
        s.bracket.outer_steps[c] >= 0 ? std::pow(s.model->gamma(), s.bracket.outer_steps[c]) : -1.0;
  std::vector<std::vector<double>> outside, inside;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int64_t> pick(0, s.grid.size() - 1);
  while (static_cast<int>(outside.size()) < starts || static_cast<int>(inside.size()) < starts) {
    const std::int64_t c = pick(rng);
    auto& into = s.bracket.outer_steps[c] < 0 ? outside : inside;
    if (s.bracket.outer_steps[c] >= 0 && s.bracket.inner_steps[c] <= 0) continue;
    if (static_cast<int>(into.size()) < starts)
      into.push_back(CellPoints(s.grid, c, 1, rng).back());
  }
  verify::WitnessOptions o;
  o.budget = budget;
  o.horizon = 300;
  EXPECT_EQ(verify::SearchWitnesses(s.cont(), s.grid, guide, outside, o).found, 0);
  EXPECT_GT(verify::SearchWitnesses(s.cont(), s.grid, guide, inside, o).found, 0);
}

TEST(SoundBracket, NoAccWitnessStartsOutsideTheOuterRegion) {
  ExpectNoWitnessOutsideTheOuterRegion(SolveSoundCase("acc", nullptr, "acc-medium"), 40, 20000);
}

using test_util::CliTest;
using test_util::Frdp;
using SoundCli = CliTest;

TEST_F(SoundCli, SolveWritesTheBracketBesideTheInterpolatedAnswer) {
  const auto r = Frdp("solve acc --semantics sound --no-figures -q -o " + Out("run"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(std::ifstream(Out("run/result.json")));
  EXPECT_EQ(j["semantics"], "sound");
  const auto& snd = j["sound"];
  EXPECT_NEAR(snd["undecided"]["volume"].get<double>(),
              snd["outer"]["volume"].get<double>() - snd["inner"]["volume"].get<double>(), 1e-9);
  EXPECT_NEAR(snd["box_volume"].get<double>(), 20.0 * 10.0, 1e-9);  // the cells tile the box
  EXPECT_TRUE(snd["assumptions"].contains("integration_error_bound_max"));
  EXPECT_EQ(snd["assumptions"]["interval_bounds"], "analytic (the built-in model's own)");
  const NpyArray inner = ReadNpy(Out("run/inner.npy")), outer = ReadNpy(Out("run/outer.npy"));
  ASSERT_EQ(inner.shape, (std::vector<std::int64_t>{201, 101}));
  ASSERT_EQ(outer.shape, inner.shape);
  const NpyArray F = ReadNpy(Out("run/F.npy"));
  ASSERT_EQ(F.shape, inner.shape);
  std::int64_t in = 0;
  for (std::size_t i = 0; i < inner.data.size(); ++i) {
    if (inner.data[i] < 0) continue;
    ++in;
    EXPECT_GE(outer.data[i], 0);
  }
  EXPECT_EQ(in, snd["inner"]["cells"].get<std::int64_t>());
}

TEST_F(SoundCli, CheckSplitsErrorsIntoCertainAndUndecidedAgainstABracketTruth) {
  ASSERT_EQ(Frdp("solve acc --semantics sound --no-figures -q -o " + Out("run")).code, 0);
  const NpyArray inner = ReadNpy(Out("run/inner.npy")), outer = ReadNpy(Out("run/outer.npy"));
  std::int64_t n_outside = 0, n_inner = 0, n = static_cast<std::int64_t>(inner.data.size());
  for (std::int64_t i = 0; i < n; ++i) {
    n_outside += outer.data[i] < 0;
    n_inner += inner.data[i] >= 0;
  }
  ASSERT_GT(n_outside, 0);
  const std::vector<double> all(n, 1.0), none(n, -1.0);
  WriteNpy(Out("all.npy"), inner.shape, all.data());
  WriteNpy(Out("none.npy"), inner.shape, none.data());
  // Everything claimed FR: the cells outside the outer region are certain unsafe inclusions.
  auto r = Frdp("check --truth " + Out("run") + " --learned " + Out("all.npy") +
                " --max-certain-unsafe 0 --report " + Out("all.json"));
  EXPECT_EQ(r.code, 1) << r.output;
  auto j = nlohmann::json::parse(std::ifstream(Out("all.json")));
  EXPECT_EQ(j["bracket"]["certain_unsafe"].get<std::int64_t>(), n_outside);
  EXPECT_NEAR(j["bracket"]["certain_unsafe_fraction"].get<double>(), double(n_outside) / n, 1e-15);
  // Nothing claimed FR: every inner cell is a certain miss, and no unsafe inclusion.
  r = Frdp("check --truth " + Out("run") + " --learned " + Out("none.npy") +
           " --max-certain-unsafe 0 --max-certain-missed 0.5 --report " + Out("none.json"));
  EXPECT_EQ(r.code, 1) << r.output;
  j = nlohmann::json::parse(std::ifstream(Out("none.json")));
  EXPECT_EQ(j["bracket"]["certain_missed"].get<std::int64_t>(), n_inner);
  EXPECT_EQ(j["bracket"]["certain_unsafe"].get<std::int64_t>(), 0);
  // A truth run without a bracket refuses the bracket thresholds.
  ASSERT_EQ(Frdp("solve acc --no-figures -q -o " + Out("plain")).code, 0);
  r = Frdp("check --truth " + Out("plain") + " --learned " + Out("all.npy") +
           " --max-certain-unsafe 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--semantics sound"), std::string::npos) << r.output;
}

TEST_F(SoundCli, SolvesAModelFileWithItsAutomaticBounds) {
  const auto r = Frdp("solve " + Example("acc.toml") +
                      " --grid acc-coarse --semantics sound --no-figures -q -o " + Out("file"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(std::ifstream(Out("file/result.json")));
  const std::string how = j["sound"]["assumptions"]["interval_bounds"];
  EXPECT_EQ(how.rfind("from the model file's expressions", 0), 0u) << how;
  EXPECT_GT(j["sound"]["inner"]["cells"].get<std::int64_t>(), 0);
  EXPECT_TRUE(std::filesystem::exists(Out("file/inner.npy")));
}

TEST_F(SoundCli, ModelFilesWithoutEnclosuresAndTabularModelsAreRefused) {
  // An assignment in f has no enclosure: the sound mode names it; the grid mode takes it.
  const std::string path = Out("assign.toml");
  std::ofstream(path) << Edit("q = \"k*u\"", "q = \"(p = k*u)\"")
                      << "[grid]\nname = \"toy\"\n[[grid.axis]]\nname = \"p\"\nn = 11\n"
                         "[[grid.axis]]\nname = \"q\"\nn = 11\n";
  const auto file = Frdp("solve " + path + " --semantics sound -q -o " + Out("u"));
  EXPECT_EQ(file.code, 2);
  EXPECT_NE(file.output.find("assignment"), std::string::npos) << file.output;
  EXPECT_NE(file.output.find("(p = k*u)"), std::string::npos) << file.output;
  EXPECT_FALSE(std::filesystem::exists(Out("u")));
  const auto tab = Frdp("solve frozen-lake --semantics sound -q -o " + Out("f"));
  EXPECT_EQ(tab.code, 2);
  EXPECT_NE(tab.output.find("needs a continuous model"), std::string::npos) << tab.output;
}

TEST_F(SoundCli, NonUniformGridsAreRefusedBeforeAnyWork) {
  // Cells are boxes of the uniform spacing around the nodes: on a graded axis they would
  // neither tile the box nor cover it, so the bracket would not be sound.
  const std::string grid = Out("acc-graded.toml");
  std::ofstream(grid) << "model = \"acc\"\n[[axis]]\nname = \"ds\"\nn = 41\n"
                         "grade = {at = 0.0, ratio = 3.0}\n[[axis]]\nname = \"dv\"\nn = 21\n";
  const auto r = Frdp("solve acc --grid " + grid + " --semantics sound -q -o " + Out("graded"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("axis 'ds' of grid"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is non-uniform"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(Out("graded")));
}
#endif  // FRDP_SOUND_LONG

}  // namespace
}  // namespace frdp
