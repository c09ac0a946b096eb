// Locale-free, bounds-checked text scanning shared by the text readers (OBJ, OFF, ascii PLY/STL).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include "spheremorph/errors.h"

namespace spheremorph::detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/// A cursor over one buffer that knows its line number. Never reads outside [begin, end).
class TextCursor {
 public:
  TextCursor(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  bool at_end() const { return pos_ >= text_.size(); }
  std::size_t pos() const { return pos_; }
  std::int64_t line() const { return line_; }
  const std::string& name() const { return name_; }

  /// Skips spaces and tabs (and '\r'), not newlines.
  void skip_blanks() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  /// True at '\n' or end (after blanks).
  bool at_line_end() {
    skip_blanks();
    return pos_ >= text_.size() || text_[pos_] == '\n';
  }
  /// Moves past the next '\n' (or to the end).
  void next_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
  }
  /// The rest of the current line, not consumed.
  std::string_view rest_of_line() const {
    std::size_t e = pos_;
    while (e < text_.size() && text_[e] != '\n') ++e;
    return text_.substr(pos_, e - pos_);
  }
  /// The next blank-separated token on this line ("" at line end).
  std::string_view token() {
    skip_blanks();
    std::size_t b = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    return text_.substr(b, pos_ - b);
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void advance(std::size_t n = 1) { pos_ = std::min(text_.size(), pos_ + n); }

  [[noreturn]] void fail(ErrorCode code, const std::string& message) const {
    throw Error(code, message, Location{name_, line_, -1});
  }

 private:
  std::string_view text_;
  std::string name_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
};

/// A token for a message: at most 40 bytes, quoted, with non-printable bytes written as \xNN.
inline std::string quote_token(std::string_view tok) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s = "'";
  const std::size_t n = tok.size() < 40 ? tok.size() : 40;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(tok[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      s += static_cast<char>(c);
    } else {
      s += "\\x";
      s += kHex[c >> 4];
      s += kHex[c & 15];
    }
  }
  if (tok.size() > n) s += "...";
  return s + "'";
}

/// Parses a whole token as a double (accepts "nan", "inf", "-inf"; rejects "1.2.3", "1e99999",
/// "1,5", empty). Returns false on failure.
inline bool parse_double(std::string_view tok, double& out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (*b == '+') ++b;  // from_chars rejects a leading '+', files use it
  if (b == e) return false;
  auto [p, ec] = std::from_chars(b, e, out, std::chars_format::general);
  if (ec != std::errc() || p != e) return false;
  return true;
}

/// Parses a whole token as a signed 64-bit integer; `overflow` is set when the digits are valid but
/// the value does not fit. Returns false on failure.
inline bool parse_int64(std::string_view tok, std::int64_t& out, bool& overflow) {
  overflow = false;
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (*b == '+') ++b;
  if (b == e) return false;
  auto [p, ec] = std::from_chars(b, e, out);
  if (ec == std::errc::result_out_of_range) {
    overflow = true;
    return false;
  }
  return ec == std::errc() && p == e;
}

}  // namespace spheremorph::detail
