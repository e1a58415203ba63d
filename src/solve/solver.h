// The fixed-point solver for F* (risky Bellman, paper eq. 9) on a successor table, and the
// options and summary every certified solve in frdp shares (F^π and V^π of Alg. 1 and 2 in
// frpi/fr_region_identification.h, eq. 8's V*, the baselines).
//
// Jacobi: F_{k+1} = D F_k. Gauss–Seidel: the same update in place, node by node, in 16
// contiguous blocks of the free nodes that run in parallel (solve/sweep_loop.h,
// BlockGaussSeidel: bitwise identical results for any number of threads).
// On translation-invariant tables SolveRiskyBellman uses the vectorised column sweep by
// default (solve/column_sweep.h; SolverOptions::kernel), whose Gauss–Seidel orders the
// updates by sub-node columns, symmetric; same stopping rule and certificate.
// Stopping: the sweep stops once the certified residual r = ‖F - D F‖∞ ≤ tol. The solver
// returns D F (one last Jacobi application of the operator to the final sweep) so that the
// a-posteriori bound ‖D F - F*‖∞ ≤ γ/(1-γ) · r holds for exactly the array it returns
// (since ‖D F - F*‖ ≤ γ ‖F - F*‖ ≤ γ (r + ‖D F - F*‖)).
//
//   SolverOptions opt;                   // Gauss–Seidel, tol 1e-9
//   FrSolution s = SolveRiskyBellman(table, model.gamma(), opt, progress);
//   s.summary.bound;                     // ‖s.F - F*‖∞ ≤ bound
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/progress.h"
#include "dynamics/successors.h"
#include "solve/column_sweep.h"
#include "solve/fr_operator.h"
#include "solve/risky_bellman.h"

namespace frdp {

enum class Method { kGaussSeidel, kJacobi };
template <>
struct EnumNames<Method> {
  static constexpr std::string_view kWhat = "method";
  static constexpr EnumName<Method> kTable[] = {{Method::kGaussSeidel, "gauss-seidel"},
                                                {Method::kJacobi, "jacobi"},
                                                {Method::kGaussSeidel, "gs"}};
};

// How D* sweeps are computed. Scalar: node by node in node order (solve/q_value.h,
// solve/risky_bellman.h). Columns: the vectorised column sweep on translation-invariant tables
// (column_sweep.h), whose Gauss–Seidel orders the updates by sub-node column. Auto: columns where
// it applies. Policy evaluation (D^π, frpi/fr_region_identification.h) always uses the scalar
// path.
enum class SweepKernel { kAuto, kScalar, kColumns };
template <>
struct EnumNames<SweepKernel> {
  static constexpr std::string_view kWhat = "solver kernel";
  static constexpr EnumName<SweepKernel> kTable[] = {{SweepKernel::kAuto, "auto"},
                                                     {SweepKernel::kScalar, "scalar"},
                                                     {SweepKernel::kColumns, "columns"}};
};

// The value arrays of the column solve. Float64: every sweep in float64. Float32: the
// Gauss–Seidel sweeps hold float32 columns (Q computed in float64, each new value rounded
// to nearest), and every certification is one float64 application G = D* Y of the operator
// to the float32 values Y widened, written in node order: the residual r = ‖G - Y‖∞ and the
// bound γ/(1-γ)·r are exact for the float64 G returned, as in float64. The arrays are 12
// bytes per node at peak instead of 16 (solve/memory_estimate.h), but float32 values stall
// at a residual of about their resolution (a few 1e-8 for |F| < 1, times 1/(1-γ)·…; see
// bench/README.md): a tol below what they reach ends with Termination::kPrecisionLimit and
// the bound of the residual reached, never a claim of tol. Column kernel and Gauss–Seidel
// only.
enum class Precision { kFloat64, kFloat32 };
template <>
struct EnumNames<Precision> {
  static constexpr std::string_view kWhat = "precision";
  static constexpr EnumName<Precision> kTable[] = {{Precision::kFloat64, "float64"},
                                                   {Precision::kFloat32, "float32"}};
};

struct SolverOptions {
  Method method = Method::kGaussSeidel;
  SweepKernel kernel = SweepKernel::kAuto;
  SimdLevel simd = SimdLevel::kAuto;  // columns kernel: instruction set (auto = best here)
  double tol = 1e-9;                  // stop when ‖F - D F‖∞ ≤ tol
  std::int64_t max_sweeps = 1000000;
  Semantics semantics = Semantics::kExpected;
  /// Gauss–Seidel blocks (solve/sweep_loop.h BlockGaussSeidel, ColumnSweep::GaussSeidel):
  /// 0 = 16 where the table is large enough, else 1; n > 0 = n (at most one per free node
  /// or column). The distributed solve (src/distributed/) with this many blocks in all gives
  /// F bitwise equal to the one-process solve with the same n.
  int blocks = 0;
  Precision precision = Precision::kFloat64;  // SolveRiskyBellman's column solve only
  /// False (with the reason in *why) if an option is out of range.
  bool IsValid(std::string* why) const;
};

// kPrecisionLimit: a float32 solve whose values stopped improving above tol (the bound is
// that of the residual reached).
enum class Termination { kConverged, kMaxSweeps, kPrecisionLimit };
template <>
struct EnumNames<Termination> {
  static constexpr std::string_view kWhat = "termination";
  static constexpr EnumName<Termination> kTable[] = {
      {Termination::kConverged, "converged"},
      {Termination::kMaxSweeps, "max_sweeps"},
      {Termination::kPrecisionLimit, "precision_limit"}};
};

/// How a certified solve ended (Ceres' Solver::Summary): of F*, F^π, V^π, V* or a baseline.
struct SolveSummary {
  Termination termination = Termination::kMaxSweeps;
  std::int64_t sweeps = 0;  // operator applications, including the certifying ones
  double residual = 0;      // r = ‖X - T X‖∞ of the last sweep before the returned array
  double bound = 0;         // ‖returned X - fixed point‖∞ ≤ bound (γ/(1-γ) r after T)
  bool direct = false;      // a direct sparse solve (then sweeps = 1 certifying application)
  double seconds = 0;
  std::string kernel;           // SolveRiskyBellman: "scalar" or "columns/<simd level>"
  std::vector<double> history;  // SolveRiskyBellman: per-sweep change ‖F_{k+1} - F_k‖∞
};

/// The fixed point of one certified operator with its greedy policy: F* (eq. 9), or a
/// baseline's certificate (G, V_h, V_p in baselines/) in F.
struct FrSolution {
  std::vector<double> F;             // num_nodes + 2 values (sinks last)
  std::vector<std::int32_t> policy;  // greedy action per node, -1 on terminal nodes
  SolveSummary summary;
};

/// The column sweep's Gauss–Seidel blocks for `columns` columns: `requested` (SolverOptions::
/// blocks, at most `columns`) if > 0, else 16 on tables of at least 16 · 1024 free nodes
/// and 16 columns, else 1.
int ColumnBlocks(const SuccessorTable& t, std::int64_t columns, int requested);

/// F* by risky-Bellman iteration; policy is greedy with respect to the returned F.
/// `start` (empty, or num_nodes or num_nodes + 2 values) replaces the zero start on the free
/// nodes, e.g. a coarse solution interpolated onto this grid (a warm start); terminal nodes
/// keep their fixed values. D* is a γ-contraction, so any start reaches the same fixed point
/// and the certificate, which depends only on the final residual, is unchanged.
FrSolution SolveRiskyBellman(const SuccessorTable& t, double gamma, const SolverOptions& options,
                             Progress& progress, std::vector<double> start = {});

}  // namespace frdp
