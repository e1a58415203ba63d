// The correctly rounded bounds of the transcendental functions and pow in interval.h,
// against MPFR at 200 bits as the oracle (a precision of its own, the true value taken
// between its roundings down and up) and, for the extrema of sin and cos and the poles of
// tan, against the sign changes of their derivatives (no π involved): every enclosure
// holds the exact values at many points of its operand; its ends are the floor and ceiling
// in doubles of the exact range (tight: widening by an ulp fails); the old bounds (libm
// widened by 4 ulps) hold the new ones. Seeded random intervals and hard points: near
// multiples of π/2, huge arguments, the ends of exp's range, log near 1, subnormals.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "models/file_model/interval.h"

namespace frdp {
namespace {

using models::file_model::Interval;
namespace fm = models::file_model;

constexpr mpfr_prec_t kBits = 200;
constexpr double kInf = std::numeric_limits<double>::infinity();
double Down(double x) { return std::nextafter(x, -kInf); }
double Up(double x) { return std::nextafter(x, kInf); }

// A 200-bit number.
class Big {
 public:
  explicit Big(double x = 0) {
    mpfr_init2(v_, kBits);
    mpfr_set_d(v_, x, MPFR_RNDN);
  }
  Big(const Big& o) {
    mpfr_init2(v_, kBits);
    mpfr_set(v_, o.v_, MPFR_RNDN);
  }
  Big& operator=(const Big& o) {
    mpfr_set(v_, o.v_, MPFR_RNDN);
    return *this;
  }
  ~Big() { mpfr_clear(v_); }
  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }

 private:
  mpfr_t v_;
};

std::string Str(const Interval& a) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << a.lo << ", " << a.hi << "]";
  return s.str();
}

// An exact real v with lo ≤ v ≤ hi (its roundings down and up at 200 bits).
struct Exact {
  Big lo, hi;
  bool nan() const { return mpfr_nan_p(lo.get()); }
  std::string str() const {
    char buf[128];
    mpfr_snprintf(buf, sizeof buf, "%.25Rg", lo.get());
    return buf;
  }
};
// f evaluated by `eval(result, rounding)`.
Exact Eval(const std::function<void(mpfr_ptr, mpfr_rnd_t)>& eval) {
  Exact e;
  eval(e.lo.get(), MPFR_RNDD);
  eval(e.hi.get(), MPFR_RNDU);
  return e;
}
using Fn1 = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);
Exact Of(Fn1 f, double x) {
  return Eval([&](mpfr_ptr r, mpfr_rnd_t d) { f(r, Big(x).get(), d); });
}
Exact PowOf(double x, double y) {
  return Eval([&](mpfr_ptr r, mpfr_rnd_t d) { mpfr_pow(r, Big(x).get(), Big(y).get(), d); });
}
Exact Constant(double v) {
  return Eval([&](mpfr_ptr r, mpfr_rnd_t) { mpfr_set_d(r, v, MPFR_RNDN); });
}
// The sign of v (0 only if v is 0 exactly, to 200 bits).
int Sign(const Exact& v) {
  return mpfr_sgn(v.lo.get()) > 0 ? 1 : mpfr_sgn(v.hi.get()) < 0 ? -1 : 0;
}

// v ∈ [r.lo, r.hi], proven by v's 200-bit roundings.
bool Holds(const Interval& r, const Exact& v) {
  return mpfr_cmp_d(v.lo.get(), r.lo) >= 0 && mpfr_cmp_d(v.hi.get(), r.hi) <= 0;
}
// lo is ⌊m⌋ in doubles (m the exact minimum): lo ≤ m, and lo ≥ ⌊m.lo⌋, which is ⌊m⌋ unless
// m is within 2^−200 of a double above m.lo (f(x) = 1 + x, or x(1 + O(x²)), at a tiny
// x), where it may be the double below: a slack of one ulp only where 200 bits cannot tell.
bool IsFloor(double lo, const Exact& m) {
  return mpfr_cmp_d(m.lo.get(), lo) >= 0 && lo >= mpfr_get_d(m.lo.get(), MPFR_RNDD);
}
bool IsCeiling(double hi, const Exact& M) {
  return mpfr_cmp_d(M.hi.get(), hi) <= 0 && hi <= mpfr_get_d(M.hi.get(), MPFR_RNDU);
}

// A function of interval.h with its 200-bit oracle and libm's double version.
enum class Shape { kIncreasing, kDecreasing, kCosh, kSin, kCos, kTan };
struct Fn {
  std::string name;
  Interval (*interval)(const Interval&);
  Fn1 exact;
  double (*libm)(double);
  Shape shape;
  double lo, hi;  // random intervals are drawn within [lo, hi]
};
const std::vector<Fn> kFns{
    {"exp", fm::Exp, mpfr_exp, std::exp, Shape::kIncreasing, -745.2, 709.8},
    {"log", fm::Log, mpfr_log, std::log, Shape::kIncreasing, 1e-300, 1e300},
    {"log2", fm::Log2, mpfr_log2, std::log2, Shape::kIncreasing, 1e-300, 1e300},
    {"log10", fm::Log10, mpfr_log10, std::log10, Shape::kIncreasing, 1e-300, 1e300},
    {"sin", fm::Sin, mpfr_sin, std::sin, Shape::kSin, -1e6, 1e6},
    {"cos", fm::Cos, mpfr_cos, std::cos, Shape::kCos, -1e6, 1e6},
    {"tan", fm::Tan, mpfr_tan, std::tan, Shape::kTan, -1e6, 1e6},
    {"asin", fm::Asin, mpfr_asin, std::asin, Shape::kIncreasing, -1, 1},
    {"acos", fm::Acos, mpfr_acos, std::acos, Shape::kDecreasing, -1, 1},
    {"atan", fm::Atan, mpfr_atan, std::atan, Shape::kIncreasing, -1e20, 1e20},
    {"sinh", fm::Sinh, mpfr_sinh, std::sinh, Shape::kIncreasing, -710.4, 710.4},
    {"cosh", fm::Cosh, mpfr_cosh, std::cosh, Shape::kCosh, -710.4, 710.4},
    {"tanh", fm::Tanh, mpfr_tanh, std::tanh, Shape::kIncreasing, -30, 30},
    {"asinh", fm::Asinh, mpfr_asinh, std::asinh, Shape::kIncreasing, -1e300, 1e300},
    {"acosh", fm::Acosh, mpfr_acosh, std::acosh, Shape::kIncreasing, 1, 1e300},
    {"atanh", fm::Atanh, mpfr_atanh, std::atanh, Shape::kIncreasing, Up(-1.0), Down(1.0)},
};

// The exact minimum and maximum of f over a, unless the oracle cannot tell (sin and cos
// over π or more) or tan has a pole in a. Over less than π, sin (cos) has at most one
// critical point, where cos (−sin) changes sign, and tan at most one pole, where cos does.
struct Range {
  bool known = false, pole = false;
  Exact min, max;
};
Range TrueRange(const Fn& f, const Interval& a) {
  Range r;
  std::vector<Exact> c{Of(f.exact, a.lo), Of(f.exact, a.hi)};
  if (f.shape == Shape::kCosh && a.lo <= 0 && a.hi >= 0) c.push_back(Constant(1));
  if (f.shape == Shape::kSin || f.shape == Shape::kCos || f.shape == Shape::kTan) {
    if (a.hi - a.lo >= 3.14) return r;
    const bool cosine = f.shape == Shape::kCos;  // f' = −sin, else cos (and 1/cos² for tan)
    const int da = (cosine ? -1 : 1) * Sign(Of(cosine ? mpfr_sin : mpfr_cos, a.lo));
    const int db = (cosine ? -1 : 1) * Sign(Of(cosine ? mpfr_sin : mpfr_cos, a.hi));
    if (f.shape == Shape::kTan) {
      r.pole = da * db < 0;
      if (r.pole) return r;
    } else {
      if (da > 0 && db < 0) c.push_back(Constant(1));   // rises, then falls: a maximum
      if (da < 0 && db > 0) c.push_back(Constant(-1));  // falls, then rises: a minimum
    }
  }
  r.min = c[0];
  r.max = c[0];
  for (const Exact& e : c) {
    if (mpfr_cmp(e.lo.get(), r.min.lo.get()) < 0) r.min = e;
    if (mpfr_cmp(e.hi.get(), r.max.hi.get()) > 0) r.max = e;
  }
  r.known = true;
  return r;
}

// The bounds before MPFR: libm's values at the ends moved 4 ulps outwards (glibc's
// measured errors are at most 2), sin and cos with extrema located in double precision
// and [−1, 1] beyond 1e6, tan unbounded within 1e-9 of a pole or beyond 1e6.
double Out(double v, int dir) {
  for (int k = 0; k < 4; ++k) v = std::nextafter(v, dir * kInf);
  return v;
}
Interval OldBounds(const Fn& f, const Interval& a) {
  constexpr double kPi = std::numbers::pi;
  const double fa = f.libm(a.lo), fb = f.libm(a.hi);
  switch (f.shape) {
    case Shape::kIncreasing:
      return {Out(fa, -1), Out(fb, 1)};
    case Shape::kDecreasing:
      return {Out(fb, -1), Out(fa, 1)};
    case Shape::kCosh: {  // over |a|
      const double m_lo = a.lo >= 0 ? a.lo : a.hi <= 0 ? -a.hi : 0.0;
      const double m_hi = std::max(std::abs(a.lo), std::abs(a.hi));
      return {std::max(Out(std::cosh(m_lo), -1), 1.0), Out(std::cosh(m_hi), 1)};
    }
    case Shape::kTan: {
      if (a.hi - a.lo >= kPi || std::max(-a.lo, a.hi) > 1e6) return {-kInf, kInf};
      const double k = std::ceil((a.lo - 1e-9 - kPi / 2) / kPi);
      if (kPi / 2 + k * kPi <= a.hi + 1e-9) return {-kInf, kInf};
      return {Out(fa, -1), Out(fb, 1)};
    }
    default: {
      if (a.hi - a.lo >= 2 * kPi || std::max(-a.lo, a.hi) > 1e6) return {-1, 1};
      double lo = std::min(fa, fb), hi = std::max(fa, fb);
      const double first = f.shape == Shape::kCos ? 0.0 : kPi / 2;
      for (double k = std::ceil((a.lo - first) / kPi); first + k * kPi <= a.hi; k += 1) {
        if (std::fmod(std::abs(k), 2.0) == 0)
          hi = 1;
        else
          lo = -1;
      }
      return {std::max(Out(lo, -1), -1.0), std::min(Out(hi, 1), 1.0)};
    }
  }
}

// A random interval within [lo, hi]: its centre uniform or log-uniform in magnitude, its
// width 0 (a fifth of them), relative or absolute, from 1e-16 to about 3.
Interval RandomInterval(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> U(0, 1);
  double c = lo + (hi - lo) * U(rng);
  if (U(rng) < 0.5) {
    const double top = std::log10(std::max(std::abs(lo), std::abs(hi)));
    c = std::clamp((U(rng) < 0.5 ? -1 : 1) * std::pow(10.0, -3 + (top + 3) * U(rng)), lo, hi);
  }
  const double k = U(rng);
  const double w = k < 0.2   ? 0
                   : k < 0.6 ? std::abs(c) * std::pow(10.0, -16 + 16 * U(rng))
                             : std::pow(10.0, -10 + 10.5 * U(rng));
  return {std::max(lo, c - w / 2), std::min(hi, c + w / 2)};
}
// The ends and n random points of a.
std::vector<double> PointsOf(std::mt19937_64& rng, const Interval& a, int n) {
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> x{a.lo, a.hi};
  for (int i = 0; i < n; ++i) x.push_back(std::clamp(a.lo + (a.hi - a.lo) * U(rng), a.lo, a.hi));
  return x;
}

// The checks of one function over one interval; returns whether the tightness was tested.
bool CheckOne(const Fn& f, const Interval& a, std::mt19937_64& rng, int points) {
  const Interval r = f.interval(a);
  const std::string where = f.name + " over " + Str(a);
  EXPECT_LE(r.lo, r.hi) << where;
  for (double x : PointsOf(rng, a, points)) {
    const Exact v = Of(f.exact, x);
    if (!v.nan()) {
      EXPECT_TRUE(Holds(r, v)) << where << ": f(" << x << ") = " << v.str() << " outside [" << r.lo
                               << ", " << r.hi << "]";
    }
  }
  const Interval old = OldBounds(f, a);
  EXPECT_TRUE(old.lo <= r.lo && r.hi <= old.hi)
      << where << ": [" << r.lo << ", " << r.hi << "] not within the old [" << old.lo << ", "
      << old.hi << "]";
  const Range range = TrueRange(f, a);
  if (range.pole) {
    EXPECT_TRUE(r.lo == -kInf && r.hi == kInf) << where << ": a pole inside";
  }
  if (!range.known) return false;
  EXPECT_TRUE(IsFloor(r.lo, range.min))
      << where << ": lo " << r.lo << ", exact min " << range.min.str();
  EXPECT_TRUE(IsCeiling(r.hi, range.max))
      << where << ": hi " << r.hi << ", exact max " << range.max.str();
  return true;
}

TEST(Interval, TranscendentalsAreTheFloorAndCeilingOfTheExactRangeOnRandomIntervals) {
  std::mt19937_64 rng(14);
  for (const Fn& f : kFns) {
    int tight = 0;
    for (int i = 0; i < 300; ++i) tight += CheckOne(f, RandomInterval(rng, f.lo, f.hi), rng, 12);
    EXPECT_GT(tight, 200) << f.name;
  }
}

const Fn& Named(const std::string& name) {
  return *std::find_if(kFns.begin(), kFns.end(), [&](const Fn& f) { return f.name == name; });
}

// Where libm and naive bounds go wrong: ends near multiples of π/2 (the double nearest, its
// neighbours, and the double nearest a multiple of π/2 in relative terms,
// 6381956970095103·2^797), huge arguments, the ends of exp's range (overflow above
// ln DBL_MAX ≈ 709.78, subnormal results below −708.4, 0 below −745.13), log near 1,
// subnormal arguments; each as a point and as intervals of a few ulps around it.
TEST(Interval, TranscendentalsAreTheFloorAndCeilingOfTheExactRangeAtHardPoints) {
  constexpr double kPi = std::numbers::pi, kMax = std::numeric_limits<double>::max();
  constexpr double kDen = std::numeric_limits<double>::denorm_min();
  std::vector<double> trig{0x1.6ac5b262ca1ffp+849, 1e22, 1e300, kMax, 1e6, kDen, 1e-300};
  for (int k : {1, 2, 3, 4, 5, 7, 8, 100, 1 << 20, 1 << 30}) trig.push_back(k * (kPi / 2));
  const std::vector<std::pair<std::string, std::vector<double>>> hard{
      {"sin", trig},
      {"cos", trig},
      {"tan", trig},
      {"exp",
       {709.782712893384, 709.7827128933841, -708.3964185322641, -708.4, -745.1332191019411,
        -745.1332191019412, -745.2, 0, kDen, 1e-300, 1e-17}},
      {"log",
       {1, 1 + 0x1p-52, 1 - 0x1p-53, 1 + 1e-10, 1 - 1e-10, kMax, kDen, 2.2250738585072014e-308}},
      {"log2", {1, 2, 1 + 0x1p-52, 1 - 0x1p-53, kMax, kDen}},
      {"log10", {1, 10, 1000, 1 + 0x1p-52, 1 - 0x1p-53, kMax, kDen}},
      {"asin", {1, -1, 1 - 0x1p-53, 0.5, kDen, 0}},
      {"acos", {1, -1, 1 - 0x1p-53, 0.5, 0}},
      {"atan", {kMax, -kMax, 1e300, 1, kDen, 0}},
      {"sinh", {710.4758600739439, 710.475860073944, -710.4758600739439, 1e-300, 0}},
      {"cosh", {710.4758600739439, 710.475860073944, 0, 1e-8, -1e-8}},
      {"tanh", {19.061547465398498, 19.0615474653985, 22, -22, kDen, 0}},
      {"asinh", {kMax, -kMax, 1e-300, 0}},
      {"acosh", {1, 1 + 0x1p-52, kMax}},
      {"atanh", {1 - 0x1p-53, -1 + 0x1p-53, 0.5, kDen, 0}},
  };
  std::mt19937_64 rng(15);
  for (const auto& [name, xs] : hard) {
    const Fn& f = Named(name);
    for (double x0 : xs) {
      for (double x : {x0, -x0}) {
        const std::vector<Interval> around{
            {x, x}, {Down(x), x}, {x, Up(x)}, {Down(Down(x)), Up(Up(x))}};
        for (const Interval& a : around)  // within the domain, where f is finite
          if (mpfr_number_p(Of(f.exact, a.lo).lo.get()) &&
              mpfr_number_p(Of(f.exact, a.hi).lo.get()))
            CheckOne(f, a, rng, 4);
      }
    }
  }
  // The values that decide: an extremum or pole just inside, and the exact cases.
  const double h = kPi / 2;  // below π/2; the next double is above it
  EXPECT_EQ(fm::Sin({h, Up(h)}).hi, 1);
  EXPECT_LT(fm::Sin({h, h}).lo, 1);
  EXPECT_EQ(fm::Cos({kPi, Up(kPi)}).lo, -1);  // kPi < π
  EXPECT_EQ(fm::Tan({h, Up(h)}), (Interval{-kInf, kInf}));
  EXPECT_GT(fm::Tan({h, h}).lo, 1.6e16);
  EXPECT_LT(fm::Tan({Up(h), Up(h)}).hi, -6e15);
  EXPECT_EQ(fm::Exp({0, 0}), (Interval{1, 1}));
  EXPECT_EQ(fm::Exp({709.7827128933841, kInf}), (Interval{kMax, kInf}));
  EXPECT_EQ(fm::Exp({-kInf, -745.2}), (Interval{0, kDen}));
  EXPECT_EQ(fm::Log({1, 1}), (Interval{0, 0}));
  EXPECT_EQ(fm::Log2({8, 8}), (Interval{3, 3}));
  EXPECT_EQ(fm::Log10({1000, 1000}), (Interval{3, 3}));
  EXPECT_EQ(fm::Sin({0, 0}), (Interval{0, 0}));
  EXPECT_EQ(fm::Sin({kDen, kDen}), (Interval{0, kDen}));  // sin x < x
  EXPECT_EQ(fm::Cos({0, 0}), (Interval{1, 1}));
  EXPECT_EQ(fm::Tanh({22, kInf}), (Interval{Down(1.0), 1}));
  EXPECT_EQ(fm::Atan({-kInf, kInf}), (Interval{-Up(kPi / 2), Up(kPi / 2)}));
}

// x^y for a constant y (integer: PowInt, which is even about 0 for even y; otherwise
// monotone on x ≥ 0) and for an interval y (extremes at the corners for x > 0).
TEST(Interval, PowIsTheFloorAndCeilingOfTheExactRange) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> U(0, 1);
  int tight = 0;
  for (int i = 0; i < 600; ++i) {
    const bool integer = i % 2 == 0;
    const double y = integer ? std::round(-7 + 14 * U(rng)) : -5 + 10 * U(rng);
    const Interval a = integer ? RandomInterval(rng, -10, 10) : RandomInterval(rng, 0, 100);
    if (y < 0 && a.lo <= 0) continue;  // a pole (or 0^y, y < 0)
    const Interval r = fm::PowConst(a, y);
    const std::string where = Str(a) + "^" + Str(Interval{y, y});
    for (double x : PointsOf(rng, a, 12))
      EXPECT_TRUE(Holds(r, PowOf(x, y))) << where << " at " << x;
    std::vector<Exact> c{PowOf(a.lo, y), PowOf(a.hi, y)};
    const bool even = std::fmod(y, 2.0) == 0;
    if (a.lo < 0 && a.hi > 0 && y > 0 && even) c.push_back(Constant(0));
    Exact m = c[0], M = c[0];
    for (const Exact& e : c) {
      if (mpfr_cmp(e.lo.get(), m.lo.get()) < 0) m = e;
      if (mpfr_cmp(e.hi.get(), M.hi.get()) > 0) M = e;
    }
    EXPECT_TRUE(IsFloor(r.lo, m) && IsCeiling(r.hi, M))
        << where << " = [" << r.lo << ", " << r.hi << "], exact [" << m.str() << ", " << M.str()
        << "]";
    // The old bounds: std::pow at the ends 4 ulps out.
    if (y != 0 && y != 1 && y != 2) {
      const double p = std::pow(a.lo, y), q = std::pow(a.hi, y);
      const double lo = c.size() == 3 ? 0.0 : std::min(p, q), hi = std::max(p, q);
      EXPECT_TRUE(Out(lo, -1) <= r.lo && r.hi <= Out(hi, 1)) << where;
    }
    // An interval exponent around y.
    const Interval b{y - 0.5 * U(rng), y + 0.5 * U(rng)};
    if (a.lo <= 0) continue;
    const Interval rb = fm::Pow(a, b);
    std::vector<Exact> corners{PowOf(a.lo, b.lo), PowOf(a.lo, b.hi), PowOf(a.hi, b.lo),
                               PowOf(a.hi, b.hi)};
    for (double x : PointsOf(rng, a, 3))
      for (double z : PointsOf(rng, b, 3))
        EXPECT_TRUE(Holds(rb, PowOf(x, z))) << where << " at " << x << "^" << z;
    m = corners[0];
    M = corners[0];
    for (const Exact& e : corners) {
      if (mpfr_cmp(e.lo.get(), m.lo.get()) < 0) m = e;
      if (mpfr_cmp(e.hi.get(), M.hi.get()) > 0) M = e;
    }
    EXPECT_TRUE(IsFloor(rb.lo, m) && IsCeiling(rb.hi, M)) << where;
    ++tight;
  }
  EXPECT_GT(tight, 200);
  EXPECT_EQ(fm::PowConst({4, 4}, 0.5), (Interval{2, 2}));
  EXPECT_EQ(fm::PowConst({-2, 3}, 4), (Interval{0, 81}));
  EXPECT_EQ(fm::PowConst({-2, -2}, -3), (Interval{-0.125, -0.125}));
  EXPECT_EQ(fm::Pow({2, 4}, {0.5, 2}), (Interval{Down(std::sqrt(2.0)), 16}));  // RN(√2) > √2
}

// MPFR's state is per thread, and its exponent range is global to the thread: the bounds
// are the same from several threads at once and under a narrowed range (which CGAL's
// conversions set for a while), and the range is left as it was.
TEST(Interval, BoundsDoNotDependOnThreadsOrMpfrsExponentRange) {
  const std::vector<Interval> as{{-745.2, -700}, {0.5, 1.5}, {1e22, 1e22}, {709, 709.78}};
  std::vector<Interval> serial;
  for (const Interval& a : as)
    for (const Fn& f : kFns) serial.push_back(f.interval(a));
  std::vector<std::thread> threads;
  std::vector<int> bad(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 50; ++rep) {
        size_t k = 0;
        for (const Interval& a : as)
          for (const Fn& f : kFns)
            bad[t] += !(f.interval(a) == serial[k++] || std::isnan(serial[k - 1].lo));
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(bad, std::vector<int>(4, 0));

  const mpfr_exp_t emin = mpfr_get_emin(), emax = mpfr_get_emax();
  mpfr_set_emin(-100);
  mpfr_set_emax(100);
  size_t k = 0;
  for (const Interval& a : as)
    for (const Fn& f : kFns) {
      const Interval r = f.interval(a);
      EXPECT_TRUE(r == serial[k] || std::isnan(serial[k].lo))
          << f.name << " over [" << a.lo << ", " << a.hi << "]";
      ++k;
    }
  EXPECT_EQ(mpfr_get_emin(), -100);
  EXPECT_EQ(mpfr_get_emax(), 100);
  mpfr_set_emin(emin);
  mpfr_set_emax(emax);
}

}  // namespace
}  // namespace frdp
