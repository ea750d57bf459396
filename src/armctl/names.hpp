#pragma once
/// @file
/// Names a user types: the nearest known name for a did-you-mean hint, and the one table per enum
/// that maps its values to the words used in scenario files, reports and JSON (both directions).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace armctl {

/// Levenshtein distance, case-insensitive.
int edit_distance(const std::string& a, const std::string& b);
/// The known name nearest to `word`, if it is close enough to be a plausible typo.
std::optional<std::string> nearest(const std::string& word, const std::vector<std::string>& known);
/// " (did you mean 'x'?)" for the nearest known name, or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& known);
/// "a, b, c"
std::string join(const std::vector<std::string>& words, const std::string& sep = ", ");
/// f(0), f(1), ..., f(n - 1) joined by `sep`, e.g. one number per joint: "1.2 / 3.4".
/// @param n    how many
/// @param f    i -> std::string
/// @param sep  between two of them
template <typename F>
std::string per_joint(int n, F f, const char* sep = " / ") {
  std::string s;
  for (int i = 0; i < n; ++i) {
    if (i) s += sep;
    s += f(i);
  }
  return s;
}

/// One table per enum: {value, name} pairs, e.g.
///   inline constexpr EnumTable<Mode, 2> kModeNames{{{Mode::continuous, "continuous"}, ...}};
template <typename E, std::size_t N>
using EnumTable = std::array<std::pair<E, const char*>, N>;

/// The name of `value` in `table`, "?" if it has none.
template <typename E, std::size_t N>
const char* enum_name(const EnumTable<E, N>& table, E value) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  return "?";
}

/// The value named `name` (exact, case-sensitive), or nullopt.
template <typename E, std::size_t N>
std::optional<E> enum_value(const EnumTable<E, N>& table, const std::string& name) {
  for (const auto& [v, n] : table)
    if (name == n) return v;
  return std::nullopt;
}

/// Every name of the table, in its order (for error messages and help).
template <typename E, std::size_t N>
std::vector<std::string> enum_names(const EnumTable<E, N>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.second);
  return out;
}

}  // namespace armctl
