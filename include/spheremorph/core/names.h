// names.h: one name table per enum. Each public enum of the library (error codes, formats,
// initial maps, objectives, feature modes, merged-vertex origins, pipeline stages) has exactly one
// table of (value, name) pairs; its name, its parse and the list of names that the CLI's
// validators, `--help` text and messages show all come from that table.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace spheremorph {

/// One row of a name table.
template <class E>
struct NamedValue {
  E value;
  const char* name;
};

/// The (value, name) pairs of one enum, in the order the names are listed.
template <class E, std::size_t N>
struct NameTable {
  std::array<NamedValue<E>, N> rows;

  /// The name of `value`; `fallback` when the table does not have it (a value cast from an
  /// integer that names no enumerator). Never throws.
  constexpr const char* name(E value, const char* fallback = "unknown") const {
    for (const NamedValue<E>& r : rows) {
      if (r.value == value) return r.name;
    }
    return fallback;
  }

  /// The value named `name` (exact, case-sensitive); nullopt when no row has it. Never throws.
  constexpr std::optional<E> parse(std::string_view name) const {
    for (const NamedValue<E>& r : rows) {
      if (name == r.name) return r.value;
    }
    return std::nullopt;
  }

  /// Every name, in table order (for CLI validators). Never throws.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    out.reserve(N);
    for (const NamedValue<E>& r : rows) out.emplace_back(r.name);
    return out;
  }

  /// The names as prose: "a, b or c" (`last` joins the last two). Never throws.
  std::string list(std::string_view last = " or ") const {
    std::string s;
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) s += i + 1 == N ? std::string(last) : std::string(", ");
      s += rows[i].name;
    }
    return s;
  }
};

/// Deduces N: `make_name_table<E>({{{E::A, "a"}, {E::B, "b"}}})`. Never throws.
template <class E, std::size_t N>
constexpr NameTable<E, N> make_name_table(const NamedValue<E> (&rows)[N]) {
  NameTable<E, N> t{};
  for (std::size_t i = 0; i < N; ++i) t.rows[i] = rows[i];
  return t;
}

}  // namespace spheremorph
