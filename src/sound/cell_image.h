// Cells and their images for the sound semantics (`frdp solve --semantics sound`).
//
// Cells. Node i of the grid stands for the box of the spacing's width centred on it,
// clipped to the state box B on non-periodic axes:
//   C_i = Π_d [x_d − h_d/2, x_d + h_d/2] ∩ [lo_d, hi_d]     (x the node, h the spacing),
// so the cells tile B and every array of cells has the grid's shape (inner.npy and outer.npy
// align with F.npy). On a periodic axis the cell wraps around.
//
// Images (growth bound, Reissig–Weber–Rungger 2016, SCOTS). For a cell with centre c and
// half-widths r0 (taken unclipped, a superset of the clipped cell) and an action u held
// over dt:
//   1. Tube. An a-priori enclosure E ⊇ {x(t) : x(0) ∈ C, t ∈ [0, dt]} by the Picard step:
//      a box E with C + [0, τ]·f(E, u) ⊆ E encloses every solution over [0, τ]
//      (f(E, u) ⊆ IntervalBounds::RhsEnclosure); τ = dt/m with m = 1, 2, 4, … 64 sub-steps,
//      each starting from the previous enclosure, E their hull.
//   2. Radius. L = IntervalBounds::JacobianBound(E, u), a Metzler bound of ∂f/∂x on E, which
//      is convex and holds both trajectories, so |Φ(x, u) − Φ(c, u)| ≤ r(dt) componentwise
//      for x ∈ C, with r' = L r, r(0) = r0: r(dt) = e^{L dt} r0 (non-negative since L is
//      Metzler).
//   3. Centre and integration error. Φ(c, u) by SUNDIALS (dynamics/integrator.h) at the run's
//      tolerances, and again at tolerances 100× tighter; the error bound used is
//         ε_d = 10 (|Φ_d − Φ_tight,d| + rtol |Φ_d| + atol),
//      an a-posteriori estimate (ARKODE's error control is not a proof; result.json states
//      the largest ε used).
//   4. Image I = [Φ(c) − r − ε, Φ(c) + r + ε] ∩ E, and every box widened by a relative
//      1e-9 (of the axis' extent) for rounding, which is far below any spacing.
//   5. The tube stored (the inner region's safety check) is E ∩ the hull of SteppedTubes
//      over the hold's steps, anchored at the images of the shorter holds: E alone
//      overestimates how far the state goes within a step by a constant (0.6 u dt² of Δs on
//      ACC, 6 mm), which on fine grids is many cells.
// Drift-free axes (uniform ones, dynamics/table_layout.h) make all of this translation-
// invariant along them, so it is computed once per value of the other coordinates.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/progress.h"
#include "dynamics/integrator.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp::sound {

/// Per axis, the closed range of cells a box [a, b] meets: j0..j1. On a non-periodic axis
/// clipped to [0, n−1] (empty if j0 > j1); on a periodic axis unwrapped (j mod n is the
/// cell), the whole axis when j1 − j0 + 1 ≥ n.
struct CellRange {
  int j0, j1;
  int count(const Axis& ax) const {
    if (j1 < j0) return 0;
    return ax.periodic ? std::min(j1 - j0 + 1, ax.n) : j1 - j0 + 1;
  }
};
/// (Inline, with floor and ceil by integer conversion where the value fits: it runs for
/// every image the bracket enumerates.) Unclipped: the range on the axis extended beyond
/// its ends (as on a periodic axis), which CellsMet clips on a non-periodic one.
inline constexpr double kCellSlack = 1e-9;  // cells touched within rounding count as met
inline CellRange CellsMetUnclipped(const Axis& ax, double a, double b) {
  const double h = ax.spacing();
  constexpr double kSlack = kCellSlack;
  constexpr double kFits = 1e9;
  const double qa = (a - ax.lo) / h - 0.5 - kSlack, qb = (b - ax.lo) / h + 0.5 + kSlack;
  auto ceil_int = [](double q) {
    if (!(std::abs(q) < kFits)) return static_cast<int>(std::ceil(q));
    const int t = static_cast<int>(q);  // truncation towards zero
    return t + (q > t ? 1 : 0);
  };
  auto floor_int = [](double q) {
    if (!(std::abs(q) < kFits)) return static_cast<int>(std::floor(q));
    const int t = static_cast<int>(q);
    return t - (q < t ? 1 : 0);
  };
  return CellRange{ceil_int(qa), floor_int(qb)};
}
inline CellRange CellsMet(const Axis& ax, double a, double b) {
  CellRange r = CellsMetUnclipped(ax, a, b);
  if (!ax.periodic) {
    r.j0 = std::max(r.j0, 0);
    r.j1 = std::min(r.j1, ax.n - 1);
  }
  return r;
}

/// The clipped cell of node `index` (dim entries each).
void CellBox(const Grid& grid, std::int64_t index, double* lo, double* hi);
/// Its volume.
double CellVolume(const Grid& grid, std::int64_t index);

/// The tube enclosure (step 1 above) of the box [lo, hi] under action u over [0, dt];
/// false if no sub-step count up to 64 gives one.
bool TubeEnclosure(const IntervalBounds& b, int n, const double* lo, const double* hi,
                   const double* u, double dt, double* elo, double* ehi);
/// Tighter tubes, one per step [j dt, (j+1) dt] of `steps` steps of the box [lo, hi] under
/// u: each step is cut into `substeps` sub-steps (a power of two, so that they add up to dt
/// exactly), each enclosed by a Picard step (as in TubeEnclosure) from an enclosure S of the
/// set at its start, and the step's tube is their hull. S starts as the box; after a
/// sub-step with enclosure C it is (S + τ·f(C)) ∩ C (every solution stays in C, so its
/// change over τ lies in τ·f(C)), and at the start of step j it is intersected with
/// anchor[j] (2·n doubles: lo, hi) where anchor[j] is not null (j ≥ 1; an enclosure of the
/// set at j·dt, such as an image). The single Picard step over [0, dt] of TubeEnclosure
/// encloses Δs on ACC by s + dt·max v, 0.6 u dt² above the trajectory's maximum (its hull
/// keeps the initial velocity for the whole step); these tubes by about u τ dt / 2.
/// tubes: steps × 2·n doubles (lo, hi of each). False if a Picard step fails.
bool SteppedTubes(const IntervalBounds& b, int n, const double* lo, const double* hi,
                  const double* u, double dt, int steps, int substeps, const double* const* anchor,
                  double* tubes);
/// The sub-steps per dt of the tubes CellImages stores (SteppedTubes).
inline constexpr int kTubeSubsteps = 32;
/// r = e^{L dt} r0 for a Metzler L (n×n, row-major), rounded upwards by a relative 1e-12;
/// infinite if an entry of L is (or is NaN).
void GrowthRadius(int n, const double* L, double dt, const double* r0, double* r);

/// The images and tubes of every (cell, move), stored relative to the node per value of
/// the non-drift-free coordinates. A move is an action held for k steps, k = 1, 2, 4, …
/// ≤ max_hold (the image after k·dt, the tube over [0, k·dt]): holding longer lets the
/// inner region leave a cell whose one-step image still meets it. Move m is action
/// m / num_holds() held hold(m) steps; moves with hold 1 are the one-step images.
class CellImages {
 public:
  /// Throws UserError if the model gives no interval bounds, max_hold is outside
  /// [1, 1024], or a one-step tube enclosure fails (dt too large for the Picard step),
  /// naming the model, the node and the action. A longer hold without an enclosure gets
  /// the whole space as image and tube (never used by the inner region).
  CellImages(const ContinuousModel& model, const Grid& grid, const IntegratorOptions& options,
             int max_hold, Progress& progress);

  /// Bytes the images of this model on this grid take (for refusing before allocation).
  static double EstimateBytes(const ContinuousModel& model, const Grid& grid, int max_hold);

  int num_moves() const { return num_moves_; }
  int num_holds() const { return static_cast<int>(holds_.size()); }
  int action(int move) const { return move / num_holds(); }
  int hold(int move) const { return holds_[move % num_holds()]; }

  /// The image and the tube of node `index`'s cell under move a, as absolute boxes.
  void Image(std::int64_t index, int a, double* lo, double* hi) const {
    RelativeBox(index, a, 0, lo, hi);
  }
  void Tube(std::int64_t index, int a, double* lo, double* hi) const {
    RelativeBox(index, a, 1, lo, hi);
  }
  /// The boxes of node `index`'s cell relative to the node, per move a at a·4·dim: image lo,
  /// image hi, tube lo, tube hi (dim entries each); the absolute box adds the node's
  /// coordinates, as Image and Tube do.
  const double* RelativeBoxes(std::int64_t index) const {
    return &rel_[static_cast<std::size_t>(Key(index)) * num_moves_ * 4 * dim_];
  }
  /// Cells with the same key (equal coordinates off the drift-free axes) have the same
  /// relative boxes; keys are 0 .. num_keys() − 1.
  std::int64_t Key(std::int64_t index) const;
  std::int64_t num_keys() const { return num_keys_; }
  bool drift_free(int d) const { return key_stride_[d] == 0; }
  /// The key is Σ_d coordinate_d · key_stride(d) over the other axes (C order over them).
  std::int64_t key_stride(int d) const { return key_stride_[d]; }
  /// The most cells one image can meet (an upper bound, for memory estimates).
  std::int64_t max_cells_met() const { return max_cells_met_; }
  /// The largest integration error bound ε used, per axis (dim entries).
  const std::vector<double>& max_error() const { return max_error_; }
  /// Centre integrations done (run tolerances and tight), and the seconds they took.
  std::int64_t integrations() const { return integrations_; }
  double seconds() const { return seconds_; }

 private:
  void RelativeBox(std::int64_t index, int a, int part, double* lo, double* hi) const;
  const Grid& grid_;
  int dim_, num_moves_ = 0;
  std::int64_t num_keys_ = 0;
  std::vector<int> holds_;
  std::vector<std::int64_t> key_stride_;  // per axis, 0 on drift-free axes
  // Per (key, action): image lo, hi and tube lo, hi relative to the node, 4·dim doubles.
  std::vector<double> rel_;
  std::vector<double> max_error_;
  std::int64_t max_cells_met_ = 0, integrations_ = 0;
  double seconds_ = 0;
};

}  // namespace frdp::sound
