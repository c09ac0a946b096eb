// Locale-free, bounds-checked text scanning shared by the text readers (OBJ, OFF, ascii PLY/STL).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include "spheremorph/core/errors.h"

namespace spheremorph::detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/// How TextCursor::next_token splits a text into tokens (the defaults: blanks separate tokens,
/// a line end ends them, nothing is a comment).
struct TokenRules {
  bool hash_comments = false;  ///< '#' starts a comment up to the line end, even inside a token
  bool continuation = false;   ///< a '\\' followed only by blanks joins the next line to this one
  bool cross_lines = false;    ///< line ends separate tokens like blanks do
};

/// A cursor over one buffer that knows its line number. Never reads outside [begin, end).
/// Lines end at '\n' ("\r\n" too, the '\r' being a blank); with `cr_line_ends`, a lone '\r'
/// (old Mac OS files) also ends a line, and "\r\n" counts as one line end.
class TextCursor {
 public:
  TextCursor(std::string_view text, std::string name, bool cr_line_ends = false)
      : text_(text), name_(std::move(name)), cr_(cr_line_ends) {}

  bool at_end() const { return pos_ >= text_.size(); }
  std::size_t pos() const { return pos_; }
  std::int64_t line() const { return line_; }
  const std::string& name() const { return name_; }

  /// True for a character that ends a line.
  bool is_line_end(char c) const { return c == '\n' || (cr_ && c == '\r'); }
  /// True for a character that separates tokens within a line.
  bool is_blank(char c) const { return is_space(c) && !(cr_ && c == '\r'); }

  /// Skips spaces and tabs (and '\r' unless it ends lines), not line ends.
  void skip_blanks() {
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
  }
  /// True at a line end or the end (after blanks).
  bool at_line_end() {
    skip_blanks();
    return pos_ >= text_.size() || is_line_end(text_[pos_]);
  }
  /// Moves past the next line end (or to the end).
  void next_line() {
    while (pos_ < text_.size() && !is_line_end(text_[pos_])) ++pos_;
    if (pos_ < text_.size()) {
      if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
      ++pos_;
      ++line_;
    }
  }
  /// The rest of the current line, not consumed.
  std::string_view rest_of_line() const {
    std::size_t e = pos_;
    while (e < text_.size() && !is_line_end(text_[e])) ++e;
    return text_.substr(pos_, e - pos_);
  }
  /// The next blank-separated token on this line ("" at line end).
  std::string_view token() {
    skip_blanks();
    std::size_t b = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    return text_.substr(b, pos_ - b);
  }
  /// The next token under `rules` ("" at the end of the line, at a comment when `rules` has
  /// them, or at the end of the text).
  std::string_view next_token(const TokenRules& rules);
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void advance(std::size_t n = 1) { pos_ = std::min(text_.size(), pos_ + n); }

  [[noreturn]] void fail(ErrorCode code, const std::string& message) const {
    throw Error(code, message, Location{name_, line_, -1});
  }

 private:
  std::string_view text_;
  std::string name_;
  bool cr_ = false;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
};

inline std::string_view TextCursor::next_token(const TokenRules& rules) {
  for (;;) {
    skip_blanks();
    if (pos_ >= text_.size()) return {};
    const char c = text_[pos_];
    if (rules.hash_comments && c == '#') {
      if (!rules.cross_lines) return {};
      next_line();
      continue;
    }
    if (is_line_end(c)) {
      if (!rules.cross_lines) return {};
      next_line();
      continue;
    }
    if (rules.continuation && c == '\\') {
      std::size_t i = pos_ + 1;
      while (i < text_.size() && is_blank(text_[i])) ++i;
      if (i >= text_.size() || is_line_end(text_[i])) {
        pos_ = i;
        next_line();
        continue;
      }
    }
    break;
  }
  const std::size_t b = pos_;
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (is_space(c) || c == '\n' || (rules.hash_comments && c == '#')) break;
    ++pos_;
  }
  return text_.substr(b, pos_ - b);
}

/// Checks the start of a text file for a byte order mark: a UTF-8 mark is skipped, a UTF-16 or
/// UTF-32 one (which the readers cannot parse) throws Error(BadHeader) at line 1, byte 0.
inline void skip_byte_order_mark(TextCursor& cur, std::string_view text) {
  const auto starts = [&](std::string_view mark) { return text.substr(0, mark.size()) == mark; };
  const char* encoding = nullptr;
  if (starts(std::string_view("\xFF\xFE\0\0", 4)) || starts(std::string_view("\0\0\xFE\xFF", 4))) {
    encoding = "UTF-32";
  } else if (starts("\xFE\xFF") || starts("\xFF\xFE")) {
    encoding = "UTF-16";
  }
  if (encoding != nullptr) {
    throw Error(ErrorCode::BadHeader,
                std::string("the file is ") + encoding + " encoded; save it as ASCII/UTF-8",
                Location{cur.name(), 1, 0});
  }
  if (cur.pos() == 0 && starts("\xEF\xBB\xBF")) cur.advance(3);
}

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
