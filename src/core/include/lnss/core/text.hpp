// lnss/core/text.hpp — the small text helpers every parser shares.
//
// Conventions: ASCII only, independent of the locale. A blank is one of the six characters
// std::isspace accepts in the "C" locale: space, \t, \n, \v, \f, \r. Trimmed views point into
// the string they were cut from (an all-blank input gives an empty view at its start).
//
//   std::string_view v = text::trim("  IIR-M\r");   // "IIR-M"
//   std::string ext = text::lower(".OBJ");           // ".obj"
//   auto w = text::words("G13  24876U 97035A");      // {"G13", "24876U", "97035A"}
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace lnss::text {

//! Space, \t, \n, \v, \f or \r.
constexpr bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

//! `s` without trailing blanks.
constexpr std::string_view trimRight(std::string_view s) {
  while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
  return s;
}

//! `s` without leading blanks.
constexpr std::string_view trimLeft(std::string_view s) {
  while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
  return s;
}

//! `s` without leading and trailing blanks.
constexpr std::string_view trim(std::string_view s) { return trimLeft(trimRight(s)); }

//! The blank-separated words of `s` (views into it), in order; none for an all-blank `s`.
inline std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isBlank(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !isBlank(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

//! ASCII lower case (other bytes unchanged).
inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

//! ASCII upper case (other bytes unchanged).
inline std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return out;
}

//! Equal ignoring ASCII case.
constexpr bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const char x = a[i] >= 'A' && a[i] <= 'Z' ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
    const char y = b[i] >= 'A' && b[i] <= 'Z' ? static_cast<char>(b[i] - 'A' + 'a') : b[i];
    if (x != y) return false;
  }
  return true;
}

}  // namespace lnss::text
