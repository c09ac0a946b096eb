// Small numeric and message helpers shared by validation, the repairs and the sphere-map stage:
// one definition of "finite point", of a counted noun, of the locale-free text of a double, and
// of a compensated sum.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace spheremorph::detail {

/// Neumaier's compensated sum.
struct CompensatedSum {
  double sum = 0, carry = 0;
  void add(double x) {
    const double t = sum + x;
    carry += std::fabs(sum) >= std::fabs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  void add(const CompensatedSum& other) {
    add(other.sum);
    add(other.carry);
  }
  double value() const { return sum + carry; }
};

/// True when all three coordinates are finite (neither NaN nor infinite).
inline bool finite(const std::array<double, 3>& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

/// "1 face", "2 faces", "1 vertex", "3 vertices": a count and its noun, singular or plural
/// (`many` defaults to `one` with an "s" appended).
inline std::string count_of(std::int64_t n, const std::string& one, const std::string& many = "") {
  return std::to_string(n) + " " + (n == 1 ? one : many.empty() ? one + "s" : many);
}

/// The shortest text that reads back as exactly x ("0.1", "1e-310", "inf", "-nan"), independent of
/// the locale.
inline std::string shortest(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

/// x with 6 significant digits in the style of printf's %g ("0.000123457", "1.5e+20"),
/// independent of the locale: for measured quantities (volumes, areas) in messages.
inline std::string six_digits(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 6);
  return std::string(buf, res.ptr);
}

}  // namespace spheremorph::detail
