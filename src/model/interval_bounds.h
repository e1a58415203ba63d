// Interval bounds of a continuous model over a box, for the sound semantics (src/sound/):
// what a model gives so that cell images and the tube over [0, dt] can be enclosed.
// A box is lo[d] ≤ x_d ≤ hi[d] (state_dim() entries each); every bound must hold for every
// point of the box (an enclosure), and may be loose.
//
//   const IntervalBounds* b = model.interval_bounds();   // nullptr: no sound mode (a model
//                                                        // file may throw UserError instead)
//   b->RhsEnclosure(lo, hi, u, flo, fhi);                // f(box, u) ⊆ [flo, fhi]
//   b->JacobianBound(lo, hi, u, L);                      // Metzler bound of ∂f/∂x
//
// Rounding: the built-in models compute their bounds in double precision with
// round-to-nearest; src/sound/ widens every box it derives by a relative margin far above
// the rounding error. Model files compute theirs with outward rounding
// (models/file_model/interval.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace frdp {

/// Ranges of elementary functions over [a, b] (a ≤ b), for writing the bounds below.
inline void AbsRange(double a, double b, double* lo, double* hi) {
  *lo = (a <= 0 && b >= 0) ? 0.0 : std::min(std::abs(a), std::abs(b));
  *hi = std::max(std::abs(a), std::abs(b));
}
inline void SquareRange(double a, double b, double* lo, double* hi) {
  AbsRange(a, b, lo, hi);
  *lo *= *lo;
  *hi *= *hi;
}
/// cos over [a, b]: the end values, and ±1 where a multiple of π lies inside.
inline void CosRange(double a, double b, double* lo, double* hi) {
  constexpr double kPi = std::numbers::pi;
  if (b - a >= 2 * kPi) {
    *lo = -1;
    *hi = 1;
    return;
  }
  *lo = std::min(std::cos(a), std::cos(b));
  *hi = std::max(std::cos(a), std::cos(b));
  // k π ∈ [a, b] for k = ceil(a/π) .. floor(b/π): cos = +1 at even k, -1 at odd k.
  for (double k = std::ceil(a / kPi); k * kPi <= b; k += 1) {
    if (std::fmod(std::abs(k), 2.0) == 0)
      *hi = 1;
    else
      *lo = -1;
  }
}
inline void SinRange(double a, double b, double* lo, double* hi) {
  CosRange(a - std::numbers::pi / 2, b - std::numbers::pi / 2, lo, hi);
}

class IntervalBounds {
 public:
  virtual ~IntervalBounds() = default;
  /// [flo_i, fhi_i] ⊇ { f_i(x, u) : x ∈ box } for the action u.
  virtual void RhsEnclosure(const double* lo, const double* hi, const double* u, double* flo,
                            double* fhi) const = 0;
  /// A Metzler bound L (row-major n×n) of the Jacobian over the box:
  /// L_ii ≥ ∂f_i/∂x_i and L_ij ≥ |∂f_i/∂x_j| (i ≠ j) at every point of the box (where f is
  /// only Lipschitz, of every element of Clarke's generalized Jacobian). An entry may be +∞
  /// where f may jump inside the box; the growth bound then gives up (sound/cell_image.h).
  virtual void JacobianBound(const double* lo, const double* hi, const double* u,
                             double* L) const = 0;
  /// [hlo_i, hhi_i] ⊇ { h_i(x) : x ∈ box } for every constraint (num_constraints() entries).
  virtual void ConstraintEnclosure(const double* lo, const double* hi, double* hlo,
                                   double* hhi) const = 0;
  /// The same for constraint i alone (i < num_constraints() ≤ 32); by default the i-th of
  /// ConstraintEnclosure.
  virtual void ConstraintEnclosureOf(int i, const double* lo, const double* hi, double* hlo,
                                     double* hhi) const {
    double l[32], h[32];
    ConstraintEnclosure(lo, hi, l, h);
    *hlo = l[i];
    *hhi = h[i];
  }
  /// *inside: every point of the box is in the goal (may be false when unsure);
  /// *meets: some point of the box may be in the goal (false only when none is).
  virtual void GoalEnclosure(const double* lo, const double* hi, bool* inside,
                             bool* meets) const = 0;
};

}  // namespace frdp
