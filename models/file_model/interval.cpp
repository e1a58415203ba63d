#include "models/file_model/interval.h"

#include <algorithm>
#include <numbers>

namespace frdp::models::file_model {
namespace {

constexpr int kTranscendentalUlps = 4;
constexpr double kPi = std::numbers::pi;

// Directed rounding of +, ×, ÷ and sqrt from their exact rounding error (error-free
// transformations: TwoSum, fma): a result that is exact stays as it is (so 10 − 10 is 0,
// not a denormal above it), an inexact one moves one ulp outwards. Below 1e-270 in
// magnitude, where the error may underflow, and on overflow every result moves.
constexpr double kTiny = 1e-270;
double Lower(double r, bool exact_below) { return exact_below ? Down(r) : r; }
double Upper(double r, bool exact_above) { return exact_above ? Up(r) : r; }
double SumError(double a, double b, double s) {  // exactly a + b − s (TwoSum)
  const double bb = s - a;
  return (a - (s - bb)) + (b - bb);
}
double AddDown(double a, double b) {
  const double s = a + b;
  return std::isfinite(s) ? Lower(s, SumError(a, b, s) < 0) : Down(s);
}
double AddUp(double a, double b) {
  const double s = a + b;
  return std::isfinite(s) ? Upper(s, SumError(a, b, s) > 0) : Up(s);
}
// The product of two ends with 0·∞ = 0.
double MulDown(double a, double b) {
  if (a == 0 || b == 0) return 0;
  const double p = a * b;
  if (!std::isfinite(p) || std::abs(p) < kTiny) return Down(p);
  return Lower(p, std::fma(a, b, -p) < 0);
}
double MulUp(double a, double b) {
  if (a == 0 || b == 0) return 0;
  const double p = a * b;
  if (!std::isfinite(p) || std::abs(p) < kTiny) return Up(p);
  return Upper(p, std::fma(a, b, -p) > 0);
}
// The sign of a/b − q for q = a/b rounded: that of the remainder a − q b (exact by fma)
// times that of b; 0 if exact, 2 if unknown (tiny or not finite).
int DivErrorSign(double a, double b, double q) {
  if (!std::isfinite(q) || std::abs(q) < kTiny || std::abs(a) < kTiny) return 2;
  const double r = std::fma(-q, b, a);
  return r == 0 ? 0 : ((r > 0) == (b > 0) ? 1 : -1);
}
double DivDown(double a, double b) {
  const double q = a / b;
  const int e = DivErrorSign(a, b, q);
  return e == 2 || e < 0 ? Down(q) : q;
}
double DivUp(double a, double b) {
  const double q = a / b;
  const int e = DivErrorSign(a, b, q);
  return e == 2 || e > 0 ? Up(q) : q;
}
Interval Checked(double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi)) return Entire();
  return {lo, hi};
}

// [lo, hi] of libm results, kTranscendentalUlps outwards, clipped to [min, max].
Interval OutT(double lo, double hi, double min = -kInf, double max = kInf) {
  if (std::isnan(lo) || std::isnan(hi)) return Entire();
  for (int k = 0; k < kTranscendentalUlps; ++k) {
    lo = Down(lo);
    hi = Up(hi);
  }
  return {std::max(lo, min), std::min(hi, max)};
}

template <class F>
Interval Increasing(const Interval& a, F f, double min = -kInf, double max = kInf) {
  return OutT(f(a.lo), f(a.hi), min, max);
}

// sin (phase = 0) or cos (phase = π/2) over [a, b]: the ends, and ±1 where an extremum
// lies inside. An extremum of sin is at π/2 + kπ, of cos at kπ: sin(x + phase) = ±1 at
// x = π/2 − phase + kπ, +1 for even k. Misplacing kπ by δ (rounding) changes the value at
// the end by O(δ²), far below the 4 ulps of widening for |x| ≤ 1e6; beyond, [−1, 1].
Interval Trig(const Interval& a, bool cosine) {
  if (!IsFinite(a) || a.hi - a.lo >= 2 * kPi || std::max(-a.lo, a.hi) > 1e6) return {-1, 1};
  const double fa = cosine ? std::cos(a.lo) : std::sin(a.lo);
  const double fb = cosine ? std::cos(a.hi) : std::sin(a.hi);
  double lo = std::min(fa, fb), hi = std::max(fa, fb);
  const double first = cosine ? 0.0 : kPi / 2;  // the extrema are at first + kπ
  for (double k = std::ceil((a.lo - first) / kPi); first + k * kPi <= a.hi; k += 1) {
    if (std::fmod(std::abs(k), 2.0) == 0)
      hi = 1;
    else
      lo = -1;
  }
  return OutT(lo, hi, -1, 1);
}

}  // namespace

Interval operator-(const Interval& a) { return {-a.hi, -a.lo}; }

Interval operator+(const Interval& a, const Interval& b) {
  return Checked(AddDown(a.lo, b.lo), AddUp(a.hi, b.hi));
}

Interval operator-(const Interval& a, const Interval& b) {
  return Checked(AddDown(a.lo, -b.hi), AddUp(a.hi, -b.lo));
}

Interval operator*(const Interval& a, const Interval& b) {
  // Zero times a value that may be undefined (Entire, or unbounded) may be NaN.
  if (IsZero(a) || IsZero(b)) return IsFinite(a) && IsFinite(b) ? Interval{0, 0} : Entire();
  const double lo = std::min({MulDown(a.lo, b.lo), MulDown(a.lo, b.hi), MulDown(a.hi, b.lo),
                              MulDown(a.hi, b.hi)});
  const double hi =
      std::max({MulUp(a.lo, b.lo), MulUp(a.lo, b.hi), MulUp(a.hi, b.lo), MulUp(a.hi, b.hi)});
  return Checked(lo, hi);
}

Interval operator/(const Interval& a, const Interval& b) {
  if (b.lo <= 0 && b.hi >= 0) return Entire();
  if (IsZero(a)) return {0, 0};
  for (double x : {a.lo, a.hi})
    for (double y : {b.lo, b.hi})
      if (std::isnan(x / y)) return Entire();
  const double lo = std::min({DivDown(a.lo, b.lo), DivDown(a.lo, b.hi), DivDown(a.hi, b.lo),
                              DivDown(a.hi, b.hi)});
  const double hi =
      std::max({DivUp(a.lo, b.lo), DivUp(a.lo, b.hi), DivUp(a.hi, b.lo), DivUp(a.hi, b.hi)});
  return Checked(lo, hi);
}

Interval Abs(const Interval& a) {
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return -a;
  return {0, std::max(-a.lo, a.hi)};
}

Interval Sqr(const Interval& a) {
  const Interval m = Abs(a);
  return {std::max(MulDown(m.lo, m.lo), 0.0), MulUp(m.hi, m.hi)};
}

Interval PowInt(const Interval& a, double k) {
  if (k == 0) return {1, 1};
  if (k == 1) return a;
  if (k == 2) return Sqr(a);
  const bool even = std::fmod(std::abs(k), 2.0) == 0;
  if (k < 0 && a.lo <= 0 && a.hi >= 0) return Entire();
  if (even && a.lo < 0 && a.hi > 0) {  // straddles 0 with k > 0: from 0 to the larger end
    const Interval r = OutT(0, std::pow(std::max(-a.lo, a.hi), k), 0);
    return {0, r.hi};
  }
  // Monotone on an interval not straddling 0 (or for odd k > 0).
  const double x = std::pow(a.lo, k), y = std::pow(a.hi, k);
  return OutT(std::min(x, y), std::max(x, y), even ? 0.0 : -kInf);
}

Interval PowConst(const Interval& a, double y) {
  if (y == std::floor(y) && std::abs(y) <= 1e15) return PowInt(a, y);
  if (a.lo < 0 || (y < 0 && a.lo <= 0)) return Entire();  // NaN (or ∞) on part of a
  if (y > 0) return Increasing(a, [y](double v) { return std::pow(v, y); }, 0);
  return OutT(std::pow(a.hi, y), std::pow(a.lo, y), 0);
}

Interval Pow(const Interval& a, const Interval& b) {
  if (a.lo <= 0) return Entire();
  return Exp(b * Log(a));
}

Interval Sqrt(const Interval& a) {
  if (a.lo < 0) return Entire();
  // sqrt is correctly rounded; the sign of √v − r is that of v − r² (exact by fma).
  const auto down = [](double v) {
    const double r = std::sqrt(v);
    return !std::isfinite(r) || v < kTiny ? Down(r) : Lower(r, std::fma(-r, r, v) < 0);
  };
  const auto up = [](double v) {
    const double r = std::sqrt(v);
    return !std::isfinite(r) || v < kTiny ? Up(r) : Upper(r, std::fma(-r, r, v) > 0);
  };
  return {std::max(down(a.lo), 0.0), up(a.hi)};
}

Interval Exp(const Interval& a) { return Increasing(a, [](double v) { return std::exp(v); }, 0); }

Interval Log(const Interval& a) {
  if (a.lo <= 0) return Entire();
  return Increasing(a, [](double v) { return std::log(v); });
}
Interval Log2(const Interval& a) {
  if (a.lo <= 0) return Entire();
  return Increasing(a, [](double v) { return std::log2(v); });
}
Interval Log10(const Interval& a) {
  if (a.lo <= 0) return Entire();
  return Increasing(a, [](double v) { return std::log10(v); });
}

Interval Sin(const Interval& a) { return Trig(a, false); }
Interval Cos(const Interval& a) { return Trig(a, true); }

Interval Tan(const Interval& a) {
  if (!IsFinite(a) || a.hi - a.lo >= kPi || std::max(-a.lo, a.hi) > 1e6) return Entire();
  // The poles are at π/2 + kπ; one within [lo, hi] (or within 1e-9 of it, for rounding)
  // makes tan unbounded.
  const double k = std::ceil((a.lo - 1e-9 - kPi / 2) / kPi);
  if (kPi / 2 + k * kPi <= a.hi + 1e-9) return Entire();
  return Increasing(a, [](double v) { return std::tan(v); });
}

Interval Asin(const Interval& a) {
  if (a.lo < -1 || a.hi > 1) return Entire();
  return Increasing(a, [](double v) { return std::asin(v); }, -2, 2);
}
Interval Acos(const Interval& a) {
  if (a.lo < -1 || a.hi > 1) return Entire();
  return OutT(std::acos(a.hi), std::acos(a.lo), 0, 4);
}
Interval Atan(const Interval& a) {
  return Increasing(a, [](double v) { return std::atan(v); }, -2, 2);
}
Interval Sinh(const Interval& a) { return Increasing(a, [](double v) { return std::sinh(v); }); }
Interval Cosh(const Interval& a) {
  const Interval m = Abs(a);
  return OutT(std::cosh(m.lo), std::cosh(m.hi), 1);
}
Interval Tanh(const Interval& a) {
  return Increasing(a, [](double v) { return std::tanh(v); }, -1, 1);
}
Interval Asinh(const Interval& a) {
  return Increasing(a, [](double v) { return std::asinh(v); });
}
Interval Acosh(const Interval& a) {
  if (a.lo < 1) return Entire();
  return Increasing(a, [](double v) { return std::acosh(v); }, 0);
}
Interval Atanh(const Interval& a) {
  if (a.lo <= -1 || a.hi >= 1) return Entire();
  return Increasing(a, [](double v) { return std::atanh(v); });
}

Interval Atan2(const Interval& y, const Interval& x) {
  // Away from the cut along the negative x-axis atan2 is continuous: for x > 0 it is
  // atan(y/x), for y > 0 π/2 − atan(x/y), for y < 0 −π/2 − atan(x/y).
  const Interval kHalfPi{Down(kPi / 2), Up(kPi / 2)};
  if (x.lo > 0) return Atan(y / x);
  if (y.lo > 0) return kHalfPi - Atan(x / y);
  if (y.hi < 0) return -kHalfPi - Atan(x / y);
  return {Down(-kPi), Up(kPi)};
}

Interval Min(const Interval& a, const Interval& b) {
  return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
}
Interval Max(const Interval& a, const Interval& b) {
  return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
}

}  // namespace frdp::models::file_model
