#include "models/file_model/interval.h"

#include <mpfr.h>

#include <algorithm>
#include <mutex>
#include <numbers>

namespace frdp::models::file_model {
namespace {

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

// Correctly rounded bounds from MPFR (see interval.h). MPFR's functions return the exact
// value rounded in the direction asked for, and a ternary value: 0 iff the rounded value
// is exact, otherwise its sign is that of rounded − exact.
using MpfrFn = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);
constexpr mpfr_prec_t kDoubleBits = 53;

std::mutex& NoTlsMutex() {
  static std::mutex m;
  return m;
}
// Around every use of MPFR here. MPFR's state (exponent range, the cache of π) is
// per thread when it is built with thread-local storage, as Debian's is; a build without
// it is serialized here. Every double, and every result rounded down to 53 bits whose
// double is finite or subnormal, must lie in MPFR's exponent range: the default range
// (±2^30) does, code elsewhere (CGAL's conversions to double) narrows it for a while, so
// it is widened here when it does not hold [2^−1074, 2^1024).
class MpfrScope {
 public:
  MpfrScope() {
    static const bool tls = mpfr_buildopt_tls_p() != 0;
    if (!tls) lock_ = std::unique_lock<std::mutex>(NoTlsMutex());
    emin_ = mpfr_get_emin();
    emax_ = mpfr_get_emax();
    narrow_ = emin_ > -1073 || emax_ < 1024;  // MPFR's exponents: x = m 2^e, 1/2 ≤ m < 1
    if (narrow_) {
      mpfr_set_emin(mpfr_get_emin_min());
      mpfr_set_emax(mpfr_get_emax_max());
    }
  }
  ~MpfrScope() {
    if (narrow_) {
      mpfr_set_emin(emin_);
      mpfr_set_emax(emax_);
    }
  }
  MpfrScope(const MpfrScope&) = delete;
  MpfrScope& operator=(const MpfrScope&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
  mpfr_exp_t emin_, emax_;
  bool narrow_;
};

// [⌊v⌋, ⌈v⌉] in doubles of the exact value v, from r = v rounded down to 53 bits and the
// ternary value t of that rounding. Rounding r down to a double gives ⌊v⌋: the doubles are
// 53-bit numbers, and rounding down twice onto nested sets is rounding down once (also
// below 2^−1022, where mpfr_get_d rounds to the subnormal's fewer bits, and above
// DBL_MAX, where it gives DBL_MAX). ⌈v⌉ is ⌊v⌋ when v is that double (t = 0 and r equal
// to it), otherwise the next double up (∞ above DBL_MAX). NaN gives NaN.
Interval Bracket(mpfr_srcptr r, int t) {
  if (mpfr_nan_p(r)) return {std::nan(""), std::nan("")};
  const double lo = mpfr_get_d(r, MPFR_RNDD);
  return {lo, t == 0 && mpfr_cmp_d(r, lo) == 0 ? lo : Up(lo)};
}
// [⌊f(x)⌋, ⌈f(x)⌉] from one correctly rounded evaluation.
Interval Cr(MpfrFn f, double x) {
  const MpfrScope scope;
  MPFR_DECL_INIT(mx, kDoubleBits);
  MPFR_DECL_INIT(r, kDoubleBits);
  mpfr_set_d(mx, x, MPFR_RNDN);  // exact
  return Bracket(r, f(r, mx, MPFR_RNDD));
}
// [⌊x^y⌋, ⌈x^y⌉] (IEEE 754 pow's special cases, as C's pow).
Interval CrPow(double x, double y) {
  const MpfrScope scope;
  MPFR_DECL_INIT(mx, kDoubleBits);
  MPFR_DECL_INIT(my, kDoubleBits);
  MPFR_DECL_INIT(r, kDoubleBits);
  mpfr_set_d(mx, x, MPFR_RNDN);
  mpfr_set_d(my, y, MPFR_RNDN);
  return Bracket(r, mpfr_pow(r, mx, my, MPFR_RNDD));
}

// [⌊lo⌋, ⌈hi⌉] (Entire if either is NaN).
Interval Span(const Interval& lo, const Interval& hi) { return Checked(lo.lo, hi.hi); }
// An increasing f over a: [⌊f(a.lo)⌋, ⌈f(a.hi)⌉].
Interval Increasing(const Interval& a, MpfrFn f) {
  const Interval l = Cr(f, a.lo);
  return Span(l, a.hi == a.lo ? l : Cr(f, a.hi));
}
Interval Decreasing(const Interval& a, MpfrFn f) {
  const Interval h = Cr(f, a.hi);
  return Span(h, a.hi == a.lo ? h : Cr(f, a.lo));
}

// Which integers k may have kπ + s in [lo, hi] (s = π/2 if half, else 0; lo, hi finite):
// kEven if some even k may, kOdd if some odd one may. A superset, never missing one:
// [lo/π − s/π, hi/π − s/π] is enclosed by rounding outwards with π's bounds from below and
// above (mpfr_const_pi rounded down and up), and its integers are counted exactly. P bits
// resolve the fraction of x/π to 2^(e − P) for |x| < 2^e (only tightness depends on it).
enum : unsigned { kEven = 1, kOdd = 2 };
template <mpfr_prec_t P>
unsigned PiMultiplesAt(double lo, double hi, bool half) {
  MPFR_DECL_INIT(pi_down, P);
  MPFR_DECL_INIT(pi_up, P);
  MPFR_DECL_INIT(first, P);
  MPFR_DECL_INIT(last, P);
  mpfr_const_pi(pi_down, MPFR_RNDD);
  mpfr_const_pi(pi_up, MPFR_RNDU);
  // first ≤ lo/π and last ≥ hi/π: divide by the bound of π that makes the quotient smaller
  // (larger), given the sign of the dividend.
  mpfr_set_d(first, lo, MPFR_RNDN);
  mpfr_div(first, first, lo >= 0 ? pi_up : pi_down, MPFR_RNDD);
  mpfr_set_d(last, hi, MPFR_RNDN);
  mpfr_div(last, last, hi >= 0 ? pi_down : pi_up, MPFR_RNDU);
  if (half) {
    mpfr_sub_d(first, first, 0.5, MPFR_RNDD);
    mpfr_sub_d(last, last, 0.5, MPFR_RNDU);
  }
  mpfr_ceil(first, first);  // integers of at most e bits: exact
  mpfr_floor(last, last);
  if (mpfr_cmp(first, last) > 0) return 0;
  mpfr_sub(last, last, first, MPFR_RNDN);  // the count − 1, exact
  if (mpfr_cmp_ui(last, 2) >= 0) return kEven | kOdd;
  mpfr_div_2ui(pi_down, first, 1, MPFR_RNDN);  // first / 2, exact
  const unsigned parity = mpfr_integer_p(pi_down) ? kEven : kOdd;
  return mpfr_zero_p(last) ? parity : kEven | kOdd;
}
unsigned PiMultiples(double lo, double hi, bool half) {
  const MpfrScope scope;
  // x/π < 2^1023 for every double: 1152 bits leave 128 of fraction; 128 bits leave 68 below 2^60.
  return std::max(-lo, hi) < 0x1p60 ? PiMultiplesAt<128>(lo, hi, half)
                                    : PiMultiplesAt<1152>(lo, hi, half);
}

// sin or cos over a: the ends, and ±1 where an extremum may lie inside: sin(x) = (−1)^k at
// x = π/2 + kπ, cos(x) = (−1)^k at x = kπ.
Interval Trig(const Interval& a, bool cosine) {
  if (!IsFinite(a) || a.hi - a.lo >= 2 * kPi) return {-1, 1};
  const MpfrFn f = cosine ? mpfr_cos : mpfr_sin;
  const Interval fa = Cr(f, a.lo), fb = a.hi == a.lo ? fa : Cr(f, a.hi);
  Interval r = Checked(std::min(fa.lo, fb.lo), std::max(fa.hi, fb.hi));
  const unsigned k = PiMultiples(a.lo, a.hi, !cosine);
  if (k & kEven) r.hi = 1;
  if (k & kOdd) r.lo = -1;
  return r;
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
  if (even && a.lo < 0 && a.hi > 0)  // straddles 0 with k > 0: from 0 to the larger end
    return Checked(0, CrPow(std::max(-a.lo, a.hi), k).hi);
  // Monotone on an interval not straddling 0 (or for odd k > 0).
  const Interval x = CrPow(a.lo, k), y = CrPow(a.hi, k);
  return Checked(std::min(x.lo, y.lo), std::max(x.hi, y.hi));
}

Interval PowConst(const Interval& a, double y) {
  if (y == std::floor(y) && std::abs(y) <= 1e15) return PowInt(a, y);
  if (a.lo < 0 || (y < 0 && a.lo <= 0)) return Entire();  // NaN (or ∞) on part of a
  const Interval l = CrPow(a.lo, y), h = CrPow(a.hi, y);
  return y > 0 ? Span(l, h) : Span(h, l);  // increasing in x for y > 0, else decreasing
}

Interval Pow(const Interval& a, const Interval& b) {
  if (a.lo <= 0) return Entire();
  if (!IsFinite(a) || !IsFinite(b)) return Exp(b * Log(a));
  // x^y = exp(y ln x) and y ln x is bilinear in (ln x, y), so both extremes over the box
  // are at its corners.
  Interval r = CrPow(a.lo, b.lo);
  for (const Interval& c : {CrPow(a.lo, b.hi), CrPow(a.hi, b.lo), CrPow(a.hi, b.hi)})
    r = Hull(r, c);
  return Checked(r.lo, r.hi);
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

Interval Exp(const Interval& a) { return Increasing(a, mpfr_exp); }

Interval Log(const Interval& a) {
  if (a.lo <= 0) return Entire();
  return Increasing(a, mpfr_log);
}
Interval Log2(const Interval& a) {
  if (a.lo <= 0) return Entire();
  return Increasing(a, mpfr_log2);
}
Interval Log10(const Interval& a) {
  if (a.lo <= 0) return Entire();
  return Increasing(a, mpfr_log10);
}

Interval Sin(const Interval& a) { return Trig(a, false); }
Interval Cos(const Interval& a) { return Trig(a, true); }

Interval Tan(const Interval& a) {
  if (!IsFinite(a) || a.hi - a.lo >= kPi) return Entire();
  // A pole π/2 + kπ that may lie within [lo, hi] makes tan unbounded; else it increases.
  if (PiMultiples(a.lo, a.hi, true) != 0) return Entire();
  return Increasing(a, mpfr_tan);
}

Interval Asin(const Interval& a) {
  if (a.lo < -1 || a.hi > 1) return Entire();
  return Increasing(a, mpfr_asin);
}
Interval Acos(const Interval& a) {
  if (a.lo < -1 || a.hi > 1) return Entire();
  return Decreasing(a, mpfr_acos);
}
Interval Atan(const Interval& a) { return Increasing(a, mpfr_atan); }
Interval Sinh(const Interval& a) { return Increasing(a, mpfr_sinh); }
Interval Cosh(const Interval& a) { return Increasing(Abs(a), mpfr_cosh); }
Interval Tanh(const Interval& a) { return Increasing(a, mpfr_tanh); }
Interval Asinh(const Interval& a) { return Increasing(a, mpfr_asinh); }
Interval Acosh(const Interval& a) {
  if (a.lo < 1) return Entire();
  return Increasing(a, mpfr_acosh);
}
Interval Atanh(const Interval& a) {
  if (a.lo <= -1 || a.hi >= 1) return Entire();
  return Increasing(a, mpfr_atanh);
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
