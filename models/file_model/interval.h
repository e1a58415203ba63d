// Interval arithmetic with outward rounding, for the sound mode's bounds of model-file
// expressions (interval_program.h). Internal to models/.
//
// An Interval [lo, hi] stands for a set of reals; every operation returns an interval that
// holds the exact real result for every choice of the operands in theirs:
//   - + − × ÷ and sqrt are correctly rounded (IEEE 754, round-to-nearest); their exact
//     rounding error is recovered (TwoSum for + −, fma for × ÷ sqrt), and an end whose
//     exact value lies beyond the rounded one moves one ulp outwards (nextafter), so exact
//     results stay exact (an affine expression of exact operands is enclosed exactly);
//   - the transcendental functions (and pow) are bounded by MPFR, correctly rounded: each
//     end is the double just below (above) the exact value of the function at an end of
//     the operand, or the exact value if it is a double (interval.cpp: Bracket), so their
//     bounds are proofs given MPFR's documented guarantee of correct rounding in every
//     rounding direction, and the tightest doubles; monotone functions take their ends'
//     values, sin and cos add ±1 and tan is unbounded where an extremum or pole kπ + s
//     may lie inside, located with π's bounds from MPFR (mpfr_const_pi rounded down and
//     up) so that none is missed (at 128 bits below 2^60 and 1152 above, enough to tell
//     the fraction of x/π for every double: only tightness depends on the precision).
// The double-precision point evaluations (muParser, IntervalProgram::Value and the
// step's constants) still call libm.
// Where a function is undefined or unbounded on part of the operand (sqrt or log of an
// interval reaching below 0, division by an interval holding 0, tan over a pole) the
// result is Entire() = [−∞, ∞]: the sound mode then finds no finite enclosure and says so.
// Products take 0·∞ = 0 at the ends (IEEE 1788: ∞ is not a member of an interval); an
// exactly-zero factor gives exactly zero, unless the other factor is unbounded (it may be
// undefined there, and 0·NaN is NaN: a NaN constraint counts as a violation).
//
// Boost.Interval was the alternative; it is not used because its transcendental functions
// (rounded_transc_std) call the same libm under a changed rounding mode, which glibc does
// not promise to honour, and the semantics needed here (Entire on a domain error, the
// Clarke hulls of interval_program.cpp) are not its own. MPFI (interval functions over
// MPFR) would give the same bounds at more cost: another dependency (libmpfi-dev), and
// multi-precision interval objects to allocate and convert per operation, where MPFR at
// 53 bits (a dependency of CGAL already) gives each bound directly.
#pragma once

#include <cmath>
#include <limits>

namespace frdp::models::file_model {

struct Interval {
  double lo = 0, hi = 0;
  bool operator==(const Interval&) const = default;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline Interval Entire() { return {-kInf, kInf}; }
inline Interval Point(double v) { return {v, v}; }
inline bool IsZero(const Interval& a) { return a.lo == 0 && a.hi == 0; }
inline bool Contains(const Interval& a, double v) { return a.lo <= v && v <= a.hi; }
inline bool IsFinite(const Interval& a) { return std::isfinite(a.lo) && std::isfinite(a.hi); }
/// The smallest interval holding both.
inline Interval Hull(const Interval& a, const Interval& b) {
  return {std::fmin(a.lo, b.lo), std::fmax(a.hi, b.hi)};
}
/// max |v| over a.
inline double Mag(const Interval& a) { return std::fmax(std::abs(a.lo), std::abs(a.hi)); }

/// One ulp outwards (infinities stay; a lower bound of +∞ becomes the largest double).
inline double Down(double x) { return std::nextafter(x, -kInf); }
inline double Up(double x) { return std::nextafter(x, kInf); }

Interval operator-(const Interval& a);
Interval operator+(const Interval& a, const Interval& b);
Interval operator-(const Interval& a, const Interval& b);
Interval operator*(const Interval& a, const Interval& b);
Interval operator/(const Interval& a, const Interval& b);

Interval Sqr(const Interval& a);
/// a^k for an integer k (k = 0 gives 1, as std::pow does even at 0).
Interval PowInt(const Interval& a, double k);
/// a^y for a constant y (integer y: PowInt; otherwise a must be ≥ 0, and > 0 if y < 0).
Interval PowConst(const Interval& a, double y);
/// a^b for an interval exponent: exp(b log a), a > 0.
Interval Pow(const Interval& a, const Interval& b);

Interval Abs(const Interval& a);
Interval Sqrt(const Interval& a);
Interval Exp(const Interval& a);
Interval Log(const Interval& a);    // natural logarithm (muParser's log and ln)
Interval Log2(const Interval& a);
Interval Log10(const Interval& a);
Interval Sin(const Interval& a);
Interval Cos(const Interval& a);
Interval Tan(const Interval& a);
Interval Asin(const Interval& a);
Interval Acos(const Interval& a);
Interval Atan(const Interval& a);
Interval Sinh(const Interval& a);
Interval Cosh(const Interval& a);
Interval Tanh(const Interval& a);
Interval Asinh(const Interval& a);
Interval Acosh(const Interval& a);
Interval Atanh(const Interval& a);
/// atan2(y, x) of muParser (the angle of the point (x, y)); [−π, π] (widened) where the box
/// meets the negative x-axis or the origin.
Interval Atan2(const Interval& y, const Interval& x);
Interval Min(const Interval& a, const Interval& b);
Interval Max(const Interval& a, const Interval& b);

}  // namespace frdp::models::file_model
