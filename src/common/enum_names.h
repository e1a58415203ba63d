// Enum ⇄ string, from one table per enum: the names used on the command line, in config
// files and in result.json. An enum opts in by specialising EnumNames next to its
// declaration; the first name listed for a value is its canonical name, later ones are
// accepted aliases.
//
//   enum class Method { kGaussSeidel, kJacobi };
//   template <> struct EnumNames<Method> {
//     static constexpr std::string_view kWhat = "method";
//     static constexpr EnumName<Method> kTable[] = {
//         {Method::kGaussSeidel, "gauss-seidel"}, {Method::kJacobi, "jacobi"},
//         {Method::kGaussSeidel, "gs"}};
//   };
//   ToString(Method::kJacobi)        // "jacobi"
//   ParseEnum<Method>("gs")          // Method::kGaussSeidel
//   ParseEnum<Method>("sor")         // throws UserError:
//                                    //   unknown method 'sor' (expected gauss-seidel or jacobi)
#pragma once

#include <string>
#include <string_view>

#include "common/error.h"

namespace frdp {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

/// Specialise with `kWhat` (what the value is, for messages) and `kTable`.
template <typename E>
struct EnumNames;

template <typename E>
concept NamedEnum = requires {
  EnumNames<E>::kWhat;
  EnumNames<E>::kTable;
};

/// The canonical name of `v`.
template <NamedEnum E>
std::string ToString(E v) {
  for (const auto& e : EnumNames<E>::kTable)
    if (e.value == v) return std::string(e.name);
  FRDP_ASSERT(!"enum value without a name");
  return {};
}

/// The canonical names, "a, b or c".
template <NamedEnum E>
std::string EnumChoices() {
  std::string out;
  const auto& t = EnumNames<E>::kTable;
  int listed = 0, canonical = 0;
  auto is_canonical = [&](std::size_t i) {
    for (std::size_t j = 0; j < i; ++j)
      if (t[j].value == t[i].value) return false;
    return true;
  };
  for (std::size_t i = 0; i < std::size(t); ++i) canonical += is_canonical(i);
  for (std::size_t i = 0; i < std::size(t); ++i) {
    if (!is_canonical(i)) continue;
    if (listed)
      out += ++listed == canonical ? " or " : ", ";
    else
      ++listed;
    out += t[i].name;
  }
  return out;
}

/// The value named `s` (canonical name or alias); throws UserError naming `s` and the
/// choices otherwise.
template <NamedEnum E>
E ParseEnum(std::string_view s) {
  for (const auto& e : EnumNames<E>::kTable)
    if (e.name == s) return e.value;
  throw UserError(
      Str("unknown ", EnumNames<E>::kWhat, " '", s, "' (expected ", EnumChoices<E>(), ")"));
}

}  // namespace frdp
