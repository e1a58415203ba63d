// Helpers shared by the solver, column-sweep and successor-table tests: the registered
// models with parameter overrides, their tables and F*, F^π by the direct solve, and the
// table layouts every storage test runs over (StorageCases).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/progress.h"
#include "dynamics/successors.h"
#include "frpi/fr_region_identification.h"
#include "model/grid_spec.h"
#include "model/registry.h"
#include "models/file_model.h"
#include "solve/q_value.h"
#include "solve/solver.h"

namespace frdp::solver_cases {

inline std::unique_ptr<Model> Make(const std::string& name, std::vector<std::string> sets = {}) {
  ParamSet p = FindModel(name).defaults();
  for (const auto& s : sets) p.SetAssignment(s);
  return MakeModel(name, p);
}

/// Stencil entries (node, weight) sorted by node, the weights of one node summed.
template <class Index>
std::vector<std::pair<Index, double>> MergedByNode(std::vector<std::pair<Index, double>> e) {
  std::sort(e.begin(), e.end());
  std::vector<std::pair<Index, double>> merged;
  for (const auto& [j, wj] : e) {
    if (!merged.empty() && merged.back().first == j) {
      merged.back().second += wj;
    } else {
      merged.emplace_back(j, wj);
    }
  }
  return merged;
}

inline SuccessorTable TableOf(const Model& m, const Grid* grid = nullptr) {
  Progress quiet(false);
  if (auto* tab = dynamic_cast<const TabularModel*>(&m)) return BuildSuccessors(*tab, {});
  return BuildSuccessors(dynamic_cast<const ContinuousModel&>(m), *grid, {}, quiet);
}

inline FrSolution Solve(const SuccessorTable& t, double gamma, Method method = Method::kGaussSeidel,
                        Semantics sem = Semantics::kExpected) {
  Progress quiet(false);
  SolverOptions o;
  o.method = method;
  o.semantics = sem;
  return SolveRiskyBellman(t, gamma, o, quiet);
}

// ‖T F1 - T F2‖∞ ≤ γ ‖F1 - F2‖∞ (to 1e-12 relative) for `trials` random F1, F2 on the free
// nodes and random policies, with T the FR operator D^π (eq. 4) and the risky Bellman
// operator D* (eq. 9), under each of `sems`.
inline void ExpectGammaContraction(const SuccessorTable& t, double gamma, int trials,
                                   const std::vector<Semantics>& sems, const std::string& label) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> pick(0, t.num_actions() - 1);
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<double> F1 = t.InitialValues(), F2 = F1, o1, o2;
    for (std::int64_t i : t.free_nodes()) {
      F1[i] = u(rng);
      F2[i] = u(rng);
    }
    std::vector<std::int32_t> pi(t.num_nodes());
    for (auto& a : pi) a = pick(rng);
    double d_in = 0;
    for (std::size_t i = 0; i < F1.size(); ++i) d_in = std::max(d_in, std::abs(F1[i] - F2[i]));
    for (int op = 0; op < 2; ++op) {
      for (Semantics sem : sems) {
        if (op == 0) {
          ApplyFrOperator(t, gamma, pi, F1, o1, sem);
          ApplyFrOperator(t, gamma, pi, F2, o2, sem);
        } else {
          ApplyRiskyBellman(t, gamma, F1, o1, sem);
          ApplyRiskyBellman(t, gamma, F2, o2, sem);
        }
        double d_out = 0;
        for (std::size_t i = 0; i < o1.size(); ++i)
          d_out = std::max(d_out, std::abs(o1[i] - o2[i]));
        EXPECT_LE(d_out, gamma * d_in * (1 + 1e-12)) << label << " op " << op;
      }
    }
  }
}

// F^π by Alg. 1's direct sparse solve (frpi/fr_region_identification.h).
inline std::vector<double> DirectFr(const SuccessorTable& t, double gamma,
                                    const std::vector<std::int32_t>& policy) {
  EvaluationOptions direct;
  direct.evaluation = Evaluation::kDirect;
  std::vector<double> F;
  EvaluatePolicy(FrSystem(t, gamma, policy), direct, F);
  return F;
}

// A 3-D file model whose one drift-free axis (phi, periodic) sits between the two others,
// so the sub-node is scattered over axes 0 and 2, and whose phase moves both ways by up to
// several cells per step (phi' = 40 (q + r)): stencils wrap across the seam from either
// side, partly and wholly.
inline constexpr char kScatteredModel[] = R"toml(name = "scattered"
dt = 0.05
gamma = 0.95
[[state]]
name = "q"
unit = "1"
lo = -1.0
hi = 1.0
[[state]]
name = "phi"
unit = "rad"
lo = 0.0
hi = "2*pi"
periodic = true
[[state]]
name = "r"
unit = "1"
lo = -1.0
hi = 1.0
[[action]]
name = "u"
values = [-1, 0, 1]
[dynamics]
q = "u - q"
phi = "40*(q + r)"
r = "0.5*u - r*q"
[[constraint]]
h = "abs(r) - 0.9"
[[goal]]
where = "abs(phi - 3) + abs(q) <= 0.4"
)toml";

inline std::string WriteScatteredModel(const std::string& extra = "") {
  const std::string path = ::testing::TempDir() + "/scattered-model.toml";
  std::ofstream(path) << extra << kScatteredModel;
  return path;
}

struct StorageCase {
  std::string label;
  std::function<std::unique_ptr<Model>()> model;
  std::function<Grid(const Model&)> grid;
  bool wraps;  // pairs of class PairClass::kWraps expected
};

inline std::ostream& operator<<(std::ostream& os, const StorageCase& c) { return os << c.label; }

inline Grid UniformGrid(const Model& m, std::vector<int> n, Interpolation interp) {
  std::vector<Axis> axes;
  const auto state = dynamic_cast<const ContinuousModel&>(m).state();
  for (size_t d = 0; d < state.size(); ++d)
    axes.push_back(
        {state[d].name, state[d].unit, state[d].lo, state[d].hi, n[d], state[d].periodic});
  return Grid(axes, interp);
}

inline std::vector<StorageCase> StorageCases() {
  // ω·dt in phase cells of an 8-node phase axis: 1.5 (o = 1: partial and whole wraps) and
  // -1.5 (o = -2 ≡ 6), on a circle small enough (radius 0.05) that the reference's jump of
  // 1.5 cells (0.06 m) keeps some successors within the tracking constraint.
  const double cell = 2 * M_PI / 8 / 0.02;
  return {
      {"acc_leading", [] { return Make("acc"); },
       [](const Model& m) { return LoadGrid("acc-coarse", m); }, false},
      {"quad_hover_leading", [] { return Make("quad-hover"); },
       [](const Model& m) {
         return UniformGrid(m, {7, 7, 7, 7, 7, 7}, Interpolation::kSimplex);
       },
       false},
      {"quad_track_coarse", [] { return Make("quad-track"); },
       [](const Model& m) { return LoadGrid("quad-track-coarse", m); }, true},
      {"quad_track_fast_phase",
       [cell] {
         return Make("quad-track", {Str("omega=", 1.5 * cell), "radius=0.05"});
       },
       [](const Model& m) {
         return UniformGrid(m, {5, 5, 3, 3, 3, 3, 8}, Interpolation::kSimplex);
       },
       true},
      {"quad_track_backward_phase",
       [cell] {
         return Make("quad-track", {Str("omega=", -1.5 * cell), "radius=0.05"});
       },
       [](const Model& m) {
         return UniformGrid(m, {5, 5, 3, 3, 3, 3, 8}, Interpolation::kMultilinear);
       },
       true},
      {"scattered_periodic",
       [] {
         const auto file = models::ReadModelFile(WriteScatteredModel());
         return file->entry().make(file->entry().defaults());
       },
       [](const Model& m) {
         return UniformGrid(m, {9, 12, 7}, Interpolation::kMultilinear);
       },
       true},
  };
}

/// Greedy policies `a` and `b` of two solutions agree at every free node whose best action
/// under the reference F beats the second best by more than `margin` (elsewhere near-ties
/// may go either way). Adds a failure at the first node where they differ, naming it, and
/// returns how many nodes had a clear best action up to there.
inline std::int64_t ExpectPoliciesAgreeWhereClear(const SuccessorTable& t,
                                                  const std::vector<double>& F, Semantics sem,
                                                  double margin,
                                                  const std::vector<std::int32_t>& a,
                                                  const std::vector<std::int32_t>& b,
                                                  const std::string& what) {
  std::int64_t clear = 0;
  for (std::int64_t i : t.free_nodes()) {
    double best = -2, second = -2;
    for (int k = 0; k < t.num_actions(); ++k) {
      const double q = QValue(t, F.data(), i, k, sem);
      second = q > best ? best : std::max(second, q);
      best = std::max(best, q);
    }
    if (best - second <= margin) continue;
    ++clear;
    if (a[i] != b[i]) {
      ADD_FAILURE() << what << " node " << i << ": policies " << a[i] << " and " << b[i]
                    << " differ where the best action is clear by " << best - second;
      return clear;
    }
  }
  return clear;
}

}  // namespace frdp::solver_cases
