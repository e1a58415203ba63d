// Range checks for numeric command-line options: the range is shown in --help and a value
// outside it (NaN included, which CLI::Range lets through) is refused, naming the flag.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "common/error.h"

namespace frdp::cli {
namespace detail {

template <typename T>
std::string ShowBound(T v) {
  if constexpr (std::is_floating_point_v<T>) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return Short(v);
  } else {
    return std::to_string(v);
  }
}

// Values v with lo <(=) v <= hi, never NaN; `open_lo` excludes lo itself.
template <typename T>
CLI::Validator Interval(T lo, T hi, bool open_lo) {
  bool open_hi = false;
  if constexpr (std::is_floating_point_v<T>) open_hi = std::isinf(hi);
  const std::string range =
      Str(open_lo ? "(" : "[", ShowBound(lo), ", ", ShowBound(hi), open_hi ? ")" : "]");
  return CLI::Validator(
      [lo, hi, open_lo, open_hi, range](std::string& input) -> std::string {
        T v{};
        if (!CLI::detail::lexical_cast(input, v)) return "'" + input + "' is not a number";
        const bool ok = (open_hi ? v < hi : v <= hi) && (open_lo ? v > lo : v >= lo);  // not NaN
        if (!ok) return Str("value ", input, " is not in ", range);
        return std::string{};
      },
      "in " + range);
}

}  // namespace detail

/// lo <= v <= hi; the description reads e.g. "in [0, 1]".
template <typename T>
CLI::Validator InRange(T lo, T hi) {
  return detail::Interval(lo, hi, false);
}

/// v >= lo (up to the type's largest; finite for floating point).
template <typename T>
CLI::Validator AtLeast(T lo) {
  if constexpr (std::is_floating_point_v<T>)
    return detail::Interval(lo, std::numeric_limits<T>::infinity(), false);
  else
    return detail::Interval(lo, std::numeric_limits<T>::max(), false);
}

/// 0 < v < inf.
inline CLI::Validator Positive() {
  return detail::Interval(0.0, std::numeric_limits<double>::infinity(), true);
}

}  // namespace frdp::cli
